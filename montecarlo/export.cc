#include "montecarlo/export.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include "engine/common/atomic_file.h"
#include "renders/report.h"

namespace lama::montecarlo {
namespace {

using nlohmann::json;

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string Html(const std::string& s) { return render::Escape(s); }

std::vector<std::string> ParameterNames(const json& study) {
  std::vector<std::string> names;
  for (const json& g : study.at("grid")) names.push_back(g.at("name").get<std::string>());
  for (const json& v : study.at("vary")) names.push_back(v.at(0).get<std::string>());
  return names;
}

double Value(const TrialRecord& r, const std::string& name) {
  for (const auto& [n, v] : r.values) {
    if (n == name) return v;
  }
  return std::nan("");
}

json Rate(std::int64_t successes, std::int64_t trials) {
  const auto [lo, hi] = WilsonInterval(successes, trials);
  return {{"trials", trials},
          {"successes", successes},
          {"success_rate", trials > 0 ? json(static_cast<double>(successes) / trials) : json()},
          {"ci95", {lo, hi}}};
}

// Success against one parameter: a point per grid value, or per bin of the drawn values.
struct Point {
  double x = 0;
  std::int64_t trials = 0;
  std::int64_t successes = 0;
};

std::vector<Point> Series(const std::vector<TrialRecord>& trials, const std::string& arm,
                          const std::string& name, bool grid) {
  std::map<double, Point> by_value;
  double lo = INFINITY, hi = -INFINITY;
  for (const TrialRecord& r : trials) {
    if (r.arm != arm) continue;
    lo = std::min(lo, Value(r, name));
    hi = std::max(hi, Value(r, name));
  }
  constexpr int kBins = 8;
  for (const TrialRecord& r : trials) {
    if (r.arm != arm) continue;
    double x = Value(r, name);
    if (!grid && hi > lo) {
      const int bin = std::min(kBins - 1, static_cast<int>((x - lo) / (hi - lo) * kBins));
      x = lo + (bin + 0.5) * (hi - lo) / kBins;
    }
    Point& p = by_value[x];
    p.x = x;
    ++p.trials;
    p.successes += r.success ? 1 : 0;
  }
  std::vector<Point> out;
  for (const auto& [x, p] : by_value) out.push_back(p);
  return out;
}

const char* kColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"};

std::string PlotSvg(const json& study, const std::vector<TrialRecord>& trials,
                    const std::string& name, bool grid, const std::string& unit) {
  const double W = 560, H = 300, left = 60, right = 20, top = 20, bottom = 50;
  std::vector<std::pair<std::string, std::vector<Point>>> series;
  double lo = INFINITY, hi = -INFINITY;
  for (const json& a : study.at("arms")) {
    const std::string arm = a.at("name").get<std::string>();
    series.emplace_back(arm, Series(trials, arm, name, grid));
    for (const Point& p : series.back().second) {
      lo = std::min(lo, p.x);
      hi = std::max(hi, p.x);
    }
  }
  if (!(hi >= lo)) return "";
  const double pad = hi > lo ? 0.05 * (hi - lo) : (lo != 0 ? 0.1 * std::abs(lo) : 1.0);
  lo -= pad;
  hi += pad;
  auto X = [&](double x) { return left + (x - lo) / (hi - lo) * (W - left - right); };
  auto Y = [&](double y) { return top + (1 - y) * (H - top - bottom); };
  std::string s = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" "
      "font-family=\"sans-serif\" font-size=\"11\">\n",
      W, H);
  s += fmt::format(
      "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" "
      "stroke=\"#888\"/>\n",
      left, top, W - left - right, H - top - bottom);
  for (double y : {0.0, 0.25, 0.5, 0.75, 1.0}) {
    s += fmt::format(
        "<line x1=\"{}\" x2=\"{}\" y1=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"#ddd\"/>"
        "<text x=\"{}\" y=\"{:.1f}\" text-anchor=\"end\">{:.0f}%</text>\n",
        left, W - right, Y(y), Y(y), left - 4, Y(y) + 4, 100 * y);
  }
  for (int i = 0; i <= 4; ++i) {
    const double x = lo + pad + (hi - lo - 2 * pad) * i / 4.0;
    s += fmt::format("<text x=\"{:.1f}\" y=\"{}\" text-anchor=\"middle\">{:.4g}</text>\n", X(x),
                     H - bottom + 14, x);
  }
  s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{} ({}){}</text>\n",
                   (left + W - right) / 2, H - 12, Html(name), Html(unit),
                   grid ? "" : ", drawn values in 8 bins");
  for (std::size_t k = 0; k < series.size(); ++k) {
    const char* color = kColors[k % 6];
    const double shift = (static_cast<double>(k) - (series.size() - 1) / 2.0) * 4;
    std::string path;
    for (const Point& p : series[k].second) {
      const auto [clo, chi] = WilsonInterval(p.successes, p.trials);
      const double px = X(p.x) + shift;
      const double rate = static_cast<double>(p.successes) / p.trials;
      s += fmt::format(
          "<line x1=\"{0:.1f}\" x2=\"{0:.1f}\" y1=\"{1:.1f}\" y2=\"{2:.1f}\" stroke=\"{3}\"/>"
          "<circle cx=\"{0:.1f}\" cy=\"{4:.1f}\" r=\"3.5\" fill=\"{3}\"><title>{5}: {6}/{7} "
          "[{8:.3f}, {9:.3f}]</title></circle>\n",
          px, Y(clo), Y(chi), color, Y(rate), Html(series[k].first), p.successes, p.trials, clo,
          chi);
      path += fmt::format("{}{:.1f},{:.1f}", path.empty() ? "M" : " L", px, Y(rate));
    }
    s += fmt::format("<path d=\"{}\" fill=\"none\" stroke=\"{}\" stroke-opacity=\"0.5\"/>\n", path,
                     color);
    s += fmt::format("<text x=\"{}\" y=\"{}\" fill=\"{}\">&#9679; {}</text>\n", left + 8,
                     top + 14 + 14 * k, color, Html(series[k].first));
  }
  return s + "</svg>\n";
}

}  // namespace

std::pair<double, double> WilsonInterval(std::int64_t successes, std::int64_t trials) {
  if (trials <= 0) return {0.0, 1.0};
  const double z = 1.959963984540054;
  const double n = static_cast<double>(trials);
  const double p = static_cast<double>(successes) / n;
  const double denom = 1 + z * z / n;
  const double center = (p + z * z / (2 * n)) / denom;
  const double half = z * std::sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom;
  return {std::max(0.0, center - half), std::min(1.0, center + half)};
}

std::string TrialsCsv(const json& study, const std::vector<TrialRecord>& trials) {
  const std::vector<std::string> names = ParameterNames(study);
  std::string out = "trial,arm,cell,replicate,seed";
  for (const std::string& n : names) out += "," + n;
  out +=
      ",success,goal_met,failing_statement,location,termination,predicted,observed,matched,"
      "unexpected,missed,sim_time_s,message\n";
  for (const TrialRecord& r : trials) {
    out += fmt::format("{},{},{},{},{}", r.trial, CsvField(r.arm), r.cell, r.replicate, r.seed);
    for (const std::string& n : names) out += fmt::format(",{}", Value(r, n));
    out += fmt::format(",{},{},{},{},{},{},{},{},{},{},{},{}\n", r.success ? 1 : 0,
                       r.goal_met ? (*r.goal_met ? "1" : "0") : "", CsvField(r.failing_statement),
                       CsvField(r.location), r.termination, r.predicted, r.observed, r.matched,
                       r.unexpected, r.missed, r.sim_time_s, CsvField(r.message));
  }
  return out;
}

json Summary(const json& study, const std::vector<TrialRecord>& trials,
             const std::vector<SessionRecord>& sessions, std::int64_t expected) {
  json s;
  s["study"] = study.at("name");
  s["scenario"] = study.at("scenario").at("file");
  s["seed"] = study.at("seed");
  json params = json::array();
  for (const json& g : study.at("grid")) {
    params.push_back({{"name", g.at("name")}, {"unit", g.at("unit")}, {"grid", g.at("values")}});
  }
  for (const json& v : study.at("vary")) {
    params.push_back({{"name", v.at(0)}, {"unit", v.at(2)}, {"distribution", v.at(1)}});
  }
  s["parameters"] = params;
  std::int64_t successes = 0, goal_met = 0;
  std::int64_t predicted = 0, observed = 0, matched = 0, unexpected = 0, missed = 0;
  double sim = 0;
  std::map<std::pair<std::string, std::string>, std::int64_t> failures;
  for (const TrialRecord& r : trials) {
    successes += r.success ? 1 : 0;
    goal_met += r.goal_met.value_or(false) ? 1 : 0;
    predicted += r.predicted;
    observed += r.observed;
    matched += r.matched;
    unexpected += r.unexpected;
    missed += r.missed;
    sim += r.sim_time_s;
    if (!r.success) ++failures[{r.location, r.failing_statement}];
  }
  const std::int64_t n = static_cast<std::int64_t>(trials.size());
  s["expected_trials"] = expected;
  s["complete"] = n == expected;
  const json rate = Rate(successes, n);
  for (const char* k : {"trials", "successes", "success_rate", "ci95"}) s[k] = rate[k];
  s["goal_met"] = goal_met;
  std::vector<std::pair<std::pair<std::string, std::string>, std::int64_t>> sorted(failures.begin(),
                                                                                   failures.end());
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const auto& a, const auto& b) { return a.second > b.second; });
  json f = json::array();
  for (const auto& [key, count] : sorted) {
    f.push_back({{"location", key.first},
                 {"statement", key.second},
                 {"count", count},
                 {"share", static_cast<double>(count) / n}});
  }
  s["failures"] = f;
  s["contacts"] = {
      {"predicted", predicted},
      {"observed", observed},
      {"matched", matched},
      {"unexpected", unexpected},
      {"missed", missed},
      // Predicted: matched, or standing (docs/predictions.md) - all but the unexpected.
      {"precision",
       observed > 0 ? json(static_cast<double>(observed - unexpected) / observed) : json()},
      {"recall",
       matched + missed > 0 ? json(static_cast<double>(matched) / (matched + missed)) : json()}};
  s["sim_time_s"] = sim;
  json arms = json::array();
  for (const json& a : study.at("arms")) {
    const std::string name = a.at("name").get<std::string>();
    std::map<int, std::pair<std::int64_t, std::int64_t>> cells;  // cell -> (successes, trials)
    std::map<int, json> cell_values;
    std::int64_t arm_s = 0, arm_n = 0;
    for (const TrialRecord& r : trials) {
      if (r.arm != name) continue;
      ++arm_n;
      arm_s += r.success ? 1 : 0;
      auto& c = cells[r.cell];
      c.first += r.success ? 1 : 0;
      ++c.second;
      if (!cell_values.contains(r.cell)) {
        json v = json::object();
        for (const json& g : study.at("grid")) {
          const std::string axis = g.at("name").get<std::string>();
          v[axis] = Value(r, axis);
        }
        cell_values[r.cell] = v;
      }
    }
    // An arm without a program file runs the scenario's plan compiled for each world (lama
    // compile): its program is null.
    const std::string program = a.at("program").get<std::string>();
    json arm = {{"name", name}, {"program", program.empty() ? json(nullptr) : json(program)}};
    arm.update(Rate(arm_s, arm_n));
    json cs = json::array();
    for (const auto& [cell, c] : cells) {
      json entry = {{"cell", cell}, {"values", cell_values[cell]}};
      entry.update(Rate(c.first, c.second));
      cs.push_back(entry);
    }
    arm["cells"] = cs;
    arms.push_back(arm);
  }
  s["arms"] = arms;
  // Throughput: sessions of one shard ran one after another, shards at the same time.
  std::map<std::string, std::pair<std::int64_t, double>> by_shard;
  std::int64_t core_trials = 0;
  double core_seconds = 0;
  for (const SessionRecord& r : sessions) {
    by_shard[r.shard].first += r.trials;
    by_shard[r.shard].second += r.elapsed_s;
    core_trials += r.trials;
    core_seconds += r.elapsed_s * std::max(1, r.jobs);
  }
  double per_s = 0;
  for (const auto& [shard, t] : by_shard) per_s += t.second > 0 ? t.first / t.second : 0;
  s["trials_per_s"] = per_s;
  s["trials_per_s_per_core"] = core_seconds > 0 ? core_trials / core_seconds : 0.0;
  s["sessions"] = static_cast<std::int64_t>(sessions.size());
  return s;
}

std::string ReportHtml(const json& study, const std::vector<TrialRecord>& trials,
                       const json& summary) {
  std::string h = "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>lama montecarlo: " +
                  Html(summary.at("study").get<std::string>()) +
                  "</title>\n<style>body{font-family:sans-serif;margin:2em;max-width:70em}"
                  "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #ccc;"
                  "padding:3px 8px;text-align:left}th{background:#f3f3f3}</style></head><body>\n";
  const auto ci = [](const json& c) {
    return fmt::format("[{:.3f}, {:.3f}]", c.at(0).get<double>(), c.at(1).get<double>());
  };
  const auto rate = [](const json& r) {
    return r.is_null() ? std::string("-") : fmt::format("{:.1f}%", 100 * r.get<double>());
  };
  h +=
      "<h1>Monte-Carlo study: " + Html(summary.at("study").get<std::string>()) + "</h1>\n<table>\n";
  h += "<tr><th>scenario</th><td>" + Html(summary.at("scenario").get<std::string>()) +
       "</td></tr>\n";
  h += "<tr><th>seed</th><td>" + Html(summary.at("seed").get<std::string>()) + "</td></tr>\n";
  h += fmt::format("<tr><th>trials</th><td>{} of {}</td></tr>\n", summary.at("trials").dump(),
                   summary.at("expected_trials").dump());
  h += fmt::format("<tr><th>success</th><td>{} ({} successes), 95% interval {}</td></tr>\n",
                   rate(summary.at("success_rate")), summary.at("successes").dump(),
                   ci(summary.at("ci95")));
  for (const json& p : summary.at("parameters")) {
    h += "<tr><th>" + Html(p.at("name").get<std::string>()) + "</th><td>" +
         Html(p.contains("grid") ? "grid " + p.at("grid").dump() : p.at("distribution").dump()) +
         "</td></tr>\n";
  }
  const json& c = summary.at("contacts");
  h += fmt::format(
      "<tr><th>contacts</th><td>{} predicted, {} observed, {} matched, {} unexpected, {} missed; "
      "precision {}, recall {}</td></tr>\n",
      c.at("predicted").dump(), c.at("observed").dump(), c.at("matched").dump(),
      c.at("unexpected").dump(), c.at("missed").dump(), rate(c.at("precision")),
      rate(c.at("recall")));
  h += "</table>\n<h2>Arms</h2>\n<table><tr><th>arm</th><th>cell</th><th>trials</th>"
       "<th>success</th><th>95% interval</th></tr>\n";
  for (const json& a : summary.at("arms")) {
    h += fmt::format("<tr><th>{}</th><td>all</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
                     Html(a.at("name").get<std::string>()), a.at("trials").dump(),
                     rate(a.at("success_rate")), ci(a.at("ci95")));
    for (const json& cell : a.at("cells")) {
      if (cell.at("values").empty()) continue;
      h += fmt::format("<tr><td></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
                       Html(cell.at("values").dump()), cell.at("trials").dump(),
                       rate(cell.at("success_rate")), ci(cell.at("ci95")));
    }
  }
  h += "</table>\n<h2>Success against each varied parameter</h2>\n";
  bool any = false;
  for (const json& p : summary.at("parameters")) {
    const bool grid = p.contains("grid");
    if (!grid && p.at("distribution").get<std::string>().starts_with("fixed")) continue;
    h += PlotSvg(study, trials, p.at("name").get<std::string>(), grid,
                 p.at("unit").get<std::string>());
    any = true;
  }
  if (!any) h += "<p>Nothing varies beyond the run's own seeded errors.</p>\n";
  h += "<h2>Failures by statement</h2>\n<table><tr><th>location</th><th>statement</th>"
       "<th>trials</th></tr>\n";
  for (const json& f : summary.at("failures")) {
    h += fmt::format("<tr><td>{}</td><td><code>{}</code></td><td>{}</td></tr>\n",
                     Html(f.at("location").get<std::string>()),
                     Html(f.at("statement").get<std::string>()), f.at("count").dump());
  }
  h += "</table>\n<p>Per-trial results: <a href=\"trials.csv\">trials.csv</a>; all of them in "
       "trials.db (SQLite).</p>\n</body></html>\n";
  return h;
}

std::string SummaryText(const json& s) {
  const auto line = [](const std::string& label, const json& r) {
    return fmt::format("{}: {}/{} succeeded, {}, 95% interval [{:.3f}, {:.3f}]\n", label,
                       r.at("successes").dump(), r.at("trials").dump(),
                       r.at("success_rate").is_null()
                           ? std::string("no trials")
                           : fmt::format("{:.1f}%", 100 * r.at("success_rate").get<double>()),
                       r.at("ci95").at(0).get<double>(), r.at("ci95").at(1).get<double>());
  };
  std::string out = line(fmt::format("{} ({} of {} trials)", s.at("study").get<std::string>(),
                                     s.at("trials").dump(), s.at("expected_trials").dump()),
                         s);
  if (s.at("arms").size() > 1 || s.at("arms").at(0).at("cells").size() > 1) {
    for (const json& a : s.at("arms")) {
      const json& program = a.at("program");
      out += line(
          fmt::format("  arm {} ({})", a.at("name").get<std::string>(),
                      program.is_null()
                          ? std::string("compiled by lama compile")
                          : std::filesystem::path(program.get<std::string>()).filename().string()),
          a);
      if (a.at("cells").size() < 2) continue;
      for (const json& c : a.at("cells")) out += line("    " + c.at("values").dump(), c);
    }
  }
  int shown = 0;
  for (const json& f : s.at("failures")) {
    if (shown++ == 5) break;
    out += fmt::format("  failed {} times at {}: {}\n", f.at("count").dump(),
                       f.at("location").get<std::string>(), f.at("statement").get<std::string>());
  }
  out += fmt::format("{:.2f} trials/s ({:.2f} per core)\n", s.at("trials_per_s").get<double>(),
                     s.at("trials_per_s_per_core").get<double>());
  return out;
}

json ExportResults(const TrialStore& store, std::int64_t expected, const std::string& dir) {
  const json study = json::parse(store.fingerprint());
  const std::vector<TrialRecord> trials = store.Trials();
  const json summary = Summary(study, trials, store.Sessions(), expected);
  namespace fs = std::filesystem;
  WriteFileAtomically((fs::path(dir) / "trials.csv").string(), TrialsCsv(study, trials));
  WriteFileAtomically((fs::path(dir) / "summary.json").string(), summary.dump(2) + "\n");
  WriteFileAtomically((fs::path(dir) / "report.html").string(), ReportHtml(study, trials, summary));
  return summary;
}

}  // namespace lama::montecarlo
