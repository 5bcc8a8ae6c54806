#include "renders/report.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "engine/common/atomic_file.h"

namespace lama::render {

std::string Escape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

namespace {

// A "nice" tick step for a span: 1, 2 or 5 times a power of ten, about `count` ticks.
double TickStep(double span, int count) {
  if (span <= 0) return 1.0;
  const double raw = span / count;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * p >= raw) return m * p;
  }
  return 10 * p;
}

double EndTime(const ReportData& d) {
  double t = 0.0;
  for (const ReportMotion& m : d.motions) t = std::max(t, m.end_s);
  if (!d.forces.empty()) t = std::max(t, d.forces.back().t);
  return t > 0 ? t : 1.0;
}

// The plot area of both SVGs: x from time, left margin for labels.
struct Frame {
  double width = 960, left = 70, right = 20;
  double t_end = 1.0;
  double X(double t) const { return left + (width - left - right) * t / t_end; }
};

// Motion bands (alternating shade) with their indices along the top of [top, bottom].
std::string MotionBands(const ReportData& d, const Frame& f, double top, double bottom) {
  std::string s;
  for (const ReportMotion& m : d.motions) {
    const double x0 = f.X(m.start_s), x1 = f.X(m.end_s);
    s += fmt::format(
        "<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"{}\"/>\n", x0,
        top, std::max(0.5, x1 - x0), bottom - top, m.index % 2 ? "#f2f2f2" : "#e6e9f0");
    if (x1 - x0 > 14) {
      s += fmt::format(
          "<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"10\" text-anchor=\"middle\" "
          "fill=\"#666\">{}</text>\n",
          (x0 + x1) / 2, top + 11, m.index);
    }
  }
  return s;
}

std::string TimeAxis(const Frame& f, double y) {
  std::string s = fmt::format(
      "<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"#333\"/>\n", f.X(0),
      y, f.X(f.t_end), y);
  const double step = TickStep(f.t_end, 10);
  for (double t = 0; t <= f.t_end + 1e-9; t += step) {
    s += fmt::format(
        "<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\" stroke=\"#333\"/>"
        "<text x=\"{0:.1f}\" y=\"{3:.1f}\" font-size=\"11\" text-anchor=\"middle\">{4:g}</text>\n",
        f.X(t), y, y + 4, y + 16, std::round(t / step) * step);
  }
  s += fmt::format(
      "<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"11\" text-anchor=\"end\">simulated time "
      "(s)</text>\n",
      f.X(f.t_end), y + 30);
  return s;
}

}  // namespace

std::string ForcePlotSvg(const ReportData& d) {
  Frame f;
  f.t_end = EndTime(d);
  const double height = 380, top = 20, mid = 250, bottom = 330;  // forces above, torque below
  double fmax = 0.1, rmax = 0.001;
  for (const ForceSample& s : d.forces) {
    fmax = std::max({fmax, std::abs(s.x), std::abs(s.y), std::abs(s.z)});
    rmax = std::max(rmax, std::abs(s.r));
  }
  std::string svg = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{:.0f}\" height=\"{:.0f}\" "
      "font-family=\"sans-serif\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
      f.width, height);
  svg += MotionBands(d, f, top, bottom);
  auto y_force = [&](double v) { return top + 14 + (mid - top - 24) * (0.5 - 0.5 * v / fmax); };
  auto y_torque = [&](double v) { return mid + 8 + (bottom - mid - 12) * (0.5 - 0.5 * v / rmax); };
  // Zero lines and scales.
  svg += fmt::format(
      "<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{2:.1f}\" y2=\"{1:.1f}\" stroke=\"#999\" "
      "stroke-dasharray=\"3,3\"/>\n<line x1=\"{0:.1f}\" y1=\"{3:.1f}\" x2=\"{2:.1f}\" "
      "y2=\"{3:.1f}\" stroke=\"#999\" stroke-dasharray=\"3,3\"/>\n",
      f.X(0), y_force(0), f.X(f.t_end), y_torque(0));
  svg += fmt::format(
      "<text x=\"4\" y=\"{:.1f}\" font-size=\"11\">{:+.2g} N</text>\n<text x=\"4\" y=\"{:.1f}\" "
      "font-size=\"11\">{:+.2g} N</text>\n<text x=\"4\" y=\"{:.1f}\" font-size=\"11\">{:+.2g} N "
      "m</text>\n<text x=\"4\" y=\"{:.1f}\" font-size=\"11\">{:+.2g} N m</text>\n",
      y_force(fmax) + 4, fmax, y_force(-fmax), -fmax, y_torque(rmax) + 4, rmax, y_torque(-rmax),
      -rmax);
  struct Series {
    const char* name;
    const char* color;
    double ForceSample::*field;
    bool torque;
  };
  const Series series[] = {{"xforce", "#d62728", &ForceSample::x, false},
                           {"yforce", "#2ca02c", &ForceSample::y, false},
                           {"zforce", "#1f77b4", &ForceSample::z, false},
                           {"rforce", "#9467bd", &ForceSample::r, true}};
  int legend = 0;
  for (const Series& s : series) {
    std::string points;
    for (const ForceSample& p : d.forces) {
      const double v = p.*(s.field);
      points += fmt::format("{:.1f},{:.1f} ", f.X(p.t), s.torque ? y_torque(v) : y_force(v));
    }
    if (!points.empty()) {
      svg += fmt::format(
          "<polyline fill=\"none\" stroke=\"{}\" stroke-width=\"1.2\" points=\"{}\"/>\n", s.color,
          points);
    }
    svg += fmt::format(
        "<rect x=\"{0:.0f}\" y=\"{1:.0f}\" width=\"12\" height=\"3\" fill=\"{2}\"/><text "
        "x=\"{3:.0f}\" y=\"{4:.0f}\" font-size=\"11\">{5}</text>\n",
        f.X(0) + 10 + 80 * legend, top - 10, s.color, f.X(0) + 26 + 80 * legend, top - 6, s.name);
    ++legend;
  }
  svg += TimeAxis(f, bottom + 6);
  svg += "</svg>\n";
  return svg;
}

std::string ContactTimelineSvg(const ReportData& d) {
  Frame f;
  f.left = 300;
  f.t_end = EndTime(d);
  // One row per feature pair, in order of first appearance.
  std::vector<std::string> rows;
  std::map<std::string, int> row_of;
  for (const ReportMotion& m : d.motions) {
    for (const ReportContact& c : m.contacts) {
      const std::string key = c.a + "  -  " + c.b;
      if (row_of.emplace(key, static_cast<int>(rows.size())).second) rows.push_back(key);
    }
  }
  const double top = 20, row_h = 18;
  const double bottom = top + 16 + row_h * std::max<std::size_t>(rows.size(), 1);
  std::string svg = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{:.0f}\" height=\"{:.0f}\" "
      "font-family=\"sans-serif\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
      f.width, bottom + 40);
  svg += MotionBands(d, f, top, bottom);
  if (rows.empty()) {
    svg += fmt::format(
        "<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"12\" fill=\"#666\">no contacts</text>\n",
        f.X(0) + 10, top + 30);
  }
  for (std::size_t i = 0; i < rows.size(); ++i) {
    svg += fmt::format(
        "<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"10\" text-anchor=\"end\">{}</text>\n",
        f.left - 6, top + 16 + row_h * (static_cast<double>(i) + 0.7), Escape(rows[i]));
  }
  for (const ReportMotion& m : d.motions) {
    for (const ReportContact& c : m.contacts) {
      const double y = top + 16 + row_h * (row_of[c.a + "  -  " + c.b] + 0.5);
      const char* color = c.verdict == "matched"    ? "#2ca02c"
                          : c.verdict == "standing" ? "#999999"
                                                    : "#d62728";
      if (c.verdict == "missed") {
        svg += fmt::format(
            "<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"5\" fill=\"none\" stroke=\"#ff7f0e\" "
            "stroke-width=\"2\"><title>missed in motion {}</title></circle>\n",
            f.X(c.time_s), y, m.index);
      } else {
        svg += fmt::format(
            "<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"4\" fill=\"{}\"><title>{} in motion {} at "
            "{:.4f} s</title></circle>\n",
            f.X(c.time_s), y, color, c.verdict, m.index, c.time_s);
      }
    }
  }
  svg += fmt::format(
      "<circle cx=\"10\" cy=\"{0:.0f}\" r=\"4\" fill=\"#2ca02c\"/><text x=\"18\" y=\"{1:.0f}\" "
      "font-size=\"11\">matched</text><circle cx=\"90\" cy=\"{0:.0f}\" r=\"4\" "
      "fill=\"#d62728\"/><text x=\"98\" y=\"{1:.0f}\" font-size=\"11\">unexpected</text><circle "
      "cx=\"185\" cy=\"{0:.0f}\" r=\"5\" fill=\"none\" stroke=\"#ff7f0e\" "
      "stroke-width=\"2\"/><text x=\"194\" y=\"{1:.0f}\" font-size=\"11\">missed</text><circle "
      "cx=\"255\" cy=\"{0:.0f}\" r=\"4\" fill=\"#999999\"/><text x=\"263\" y=\"{1:.0f}\" "
      "font-size=\"11\">standing (fitted, held, clamped)</text>\n",
      bottom + 22, bottom + 26);
  svg += TimeAxis(f, bottom + 2);
  svg += "</svg>\n";
  return svg;
}

std::string ReportHtml(const ReportData& d) {
  std::string h =
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" +
      Escape(d.title) +
      "</title>\n<style>\n"
      "body{font-family:sans-serif;margin:24px;max-width:1100px;color:#222}\n"
      "h1{font-size:22px} h2{font-size:17px;margin-top:28px;border-bottom:1px solid #ccc}\n"
      "table{border-collapse:collapse} td,th{padding:2px 8px;text-align:left;vertical-align:top}\n"
      ".summary td:first-child{color:#555}\n"
      ".ok{color:#1a7f37;font-weight:bold} .bad{color:#c62828;font-weight:bold}\n"
      ".program{font-family:monospace;font-size:12px}\n"
      ".program td.n{color:#999;text-align:right} .program td.c{white-space:pre}\n"
      ".program tr.motion td.c{background:#eef3ff} .program tr.fired td.c{background:#ffe3e3}\n"
      ".program td.o{font-family:sans-serif;font-size:11px;color:#333}\n"
      ".frames img{width:320px;margin:4px;border:1px solid #ccc}\n"
      ".frames figure{display:inline-block;margin:0}\n"
      ".frames figcaption{font-size:11px;color:#555;max-width:320px}\n"
      "pre{background:#f6f6f6;padding:8px}\n"
      "</style>\n</head>\n<body data-video=\"" +
      std::string(d.video.empty() ? "none" : "loading") + "\" data-failed=\"\">\n";
  h += "<h1>" + Escape(d.title) + " <span class=\"" +
       (d.success ? "ok\">SUCCESS" : "bad\">FAILED") + "</span></h1>\n<table class=\"summary\">\n";
  for (const auto& [label, value] : d.summary) {
    h += "<tr><td>" + Escape(label) + "</td><td>" + Escape(value) + "</td></tr>\n";
  }
  h += "</table>\n";
  if (!d.video.empty()) {
    h += "<h2>Video</h2>\n<video id=\"video\" src=\"" + Escape(d.video) +
         "\" controls muted autoplay playsinline width=\"640\"></video>\n";
  }
  h += "<h2>Plan</h2>\n";
  h += d.plan.empty() ? "<p>The scenario gives no plan: the program was given.</p>\n"
                      : "<pre>" + Escape(d.plan) + "</pre>\n";
  h += "<h2>Wrist forces</h2>\n<img src=\"forces.svg\" alt=\"wrist forces over time\">\n";
  h += "<h2>Contacts</h2>\n<img src=\"contacts.svg\" alt=\"contact timeline\">\n";

  // The program, each motion line with its outcome.
  std::map<int, std::vector<const ReportMotion*>> by_line;
  for (const ReportMotion& m : d.motions) by_line[m.line].push_back(&m);
  h += "<h2>Program</h2>\n<table class=\"program\">\n";
  for (std::size_t i = 0; i < d.program.size(); ++i) {
    const int line = static_cast<int>(i) + 1;
    const auto it = by_line.find(line);
    const bool fired = d.error_line && *d.error_line == line;
    std::string outcome;
    if (it != by_line.end()) {
      for (const ReportMotion* m : it->second) {
        int matched = 0, standing = 0, unexpected = 0, missed = 0;
        for (const ReportContact& c : m->contacts) {
          matched += c.verdict == "matched";
          standing += c.verdict == "standing";
          unexpected += c.verdict == "unexpected";
          missed += c.verdict == "missed";
        }
        outcome += fmt::format(
            "<div><b>#{}</b> {} <span class=\"{}\">{}</span>{}; contacts: {} matched, {} "
            "standing, {} unexpected, {} missed</div>",
            m->index, m->step.empty() ? "" : Escape(m->step), m->termination_ok ? "ok" : "bad",
            m->observed,
            m->expected.empty() ? " (not predicted)" : " (predicted " + m->expected + ")", matched,
            standing, unexpected, missed);
      }
    }
    if (fired) outcome += "<div class=\"bad\">ERROR: " + Escape(d.error_message) + "</div>";
    const char* cls = fired ? " class=\"fired\"" : (it != by_line.end() ? " class=\"motion\"" : "");
    h += fmt::format(
        "<tr{}><td class=\"n\">{}</td><td class=\"c\">{}</td><td class=\"o\">{}</td></tr>\n", cls,
        line, Escape(d.program[i]), outcome);
  }
  h += "</table>\n";

  h += "<h2>Key frames</h2>\n<div class=\"frames\">\n";
  bool any = false;
  for (const ReportMotion& m : d.motions) {
    if (m.keyframe.empty()) continue;
    any = true;
    h += fmt::format(
        "<figure><img src=\"{}\" alt=\"after motion {}\"><figcaption>after #{} (line {}, {:.3f} "
        "s): {}</figcaption></figure>\n",
        Escape(m.keyframe), m.index, m.index, m.line, m.end_s, m.observed);
  }
  if (!any) h += "<p>No frames were rendered.</p>\n";
  h += "</div>\n";
  // For browser checks: the video's state and the resources that failed, on <body>.
  h += "<script>\n"
       "(function(){var b=document.body;\n"
       "document.addEventListener('error',function(e){var t=e.target;"
       "if(t&&(t.src||t.currentSrc)){b.dataset.failed=(b.dataset.failed+' '+(t.currentSrc||t.src))"
       ".trim();if(t.tagName==='VIDEO')b.dataset.video='error';}},true);\n"
       "var v=document.getElementById('video');if(v){\n"
       "v.addEventListener('loadeddata',function(){if(b.dataset.video==='loading')"
       "b.dataset.video='loaded';});\n"
       "v.addEventListener('timeupdate',function(){if(v.currentTime>0)b.dataset.video='playing';});"
       "\n"
       "var p=v.play();if(p&&p.catch)p.catch(function(){});}})();\n"
       "</script>\n</body>\n</html>\n";
  return h;
}

void WriteReport(const ReportData& data, const std::string& dir) {
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  WriteFileAtomically((fs::path(dir) / "forces.svg").string(), ForcePlotSvg(data));
  WriteFileAtomically((fs::path(dir) / "contacts.svg").string(), ContactTimelineSvg(data));
  WriteFileAtomically((fs::path(dir) / "report.html").string(), ReportHtml(data));
}

}  // namespace lama::render
