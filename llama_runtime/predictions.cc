#include "llama_runtime/predictions.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "engine/common/error.h"

namespace lama {
namespace {

using nlohmann::json;

// Line and column of a byte offset in `text` (both 1-based).
SourceLocation LocationOf(const std::string& file, const std::string& text, std::size_t byte) {
  SourceLocation where{file, 1, 1};
  for (std::size_t i = 0; i < byte && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++where.line;
      where.col = 1;
    } else {
      ++where.col;
    }
  }
  return where;
}

// Reading one object with paths for messages ("motions[2].contacts[0].axis").
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void Fail(const std::string& path, const std::string& what) const {
    throw InputError(SourceLocation{file_}, path + ": " + what);
  }
  const json& Member(const json& o, const std::string& path, const char* key) const {
    if (!o.is_object()) Fail(path, "expected an object");
    auto it = o.find(key);
    if (it == o.end()) Fail(path, std::string("missing member '") + key + "'");
    return *it;
  }
  std::string String(const json& o, const std::string& path, const char* key) const {
    const json& v = Member(o, path, key);
    if (!v.is_string()) Fail(path + "." + key, "expected a string");
    return v.get<std::string>();
  }
  double Number(const json& o, const std::string& path, const char* key) const {
    const json& v = Member(o, path, key);
    if (!v.is_number()) Fail(path + "." + key, "expected a number");
    return v.get<double>();
  }
  bool Bool(const json& o, const std::string& path, const char* key, bool fallback) const {
    auto it = o.find(key);
    if (it == o.end()) return fallback;
    if (!it->is_boolean()) Fail(path + "." + key, "expected true or false");
    return it->get<bool>();
  }
  const json& Array(const json& o, const std::string& path, const char* key) const {
    const json& v = Member(o, path, key);
    if (!v.is_array()) Fail(path + "." + key, "expected an array");
    return v;
  }

 private:
  std::string file_;
};

// "standing": [["PISTON-PIN", "PISTON"], ...] (optional; docs/predictions.md).
std::vector<std::pair<std::string, std::string>> ReadStanding(const json& m,
                                                              const std::string& path,
                                                              const Reader& r) {
  std::vector<std::pair<std::string, std::string>> out;
  if (!m.contains("standing")) return out;
  const json& pairs = r.Array(m, path, "standing");
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const json& p = pairs[k];
    if (!p.is_array() || p.size() != 2 || !p[0].is_string() || !p[1].is_string())
      r.Fail(path + ".standing[" + std::to_string(k) + "]",
             "expected a pair of object names, [\"PISTON-PIN\", \"PISTON\"]");
    out.emplace_back(p[0].get<std::string>(), p[1].get<std::string>());
  }
  return out;
}

std::optional<Termination> TerminationFromString(const std::string& s) {
  for (Termination t : {Termination::kPosition, Termination::kForce, Termination::kTime}) {
    if (s == ToString(t)) return t;
  }
  return std::nullopt;
}

}  // namespace

bool PredictedMotion::Standing(const std::string& a, const std::string& b) const {
  const std::string oa = a.substr(0, a.find('/'));
  const std::string ob = b.substr(0, b.find('/'));
  return std::any_of(standing.begin(), standing.end(), [&](const auto& p) {
    return (p.first == oa && p.second == ob) || (p.first == ob && p.second == oa);
  });
}

namespace {

// "prelude_lines": [first, last] (optional): the program lines of a motion's prelude.
void ReadPrelude(const json& m, const std::string& path, const Reader& r, PredictedMotion* pm) {
  if (!m.contains("prelude_lines")) return;
  const json& lines = r.Array(m, path, "prelude_lines");
  if (lines.size() != 2 || !lines[0].is_number_integer() || !lines[1].is_number_integer() ||
      lines[0].get<int>() < 1 || lines[1].get<int>() < lines[0].get<int>() ||
      lines[1].get<int>() >= pm->source.line) {
    r.Fail(path + ".prelude_lines",
           "expected [first, last]: program lines before the motion's, first <= last");
  }
  pm->prelude_first = lines[0].get<int>();
  pm->prelude_last = lines[1].get<int>();
}

}  // namespace

const PredictedMotion* Predictions::Find(int line, int col) const {
  for (const PredictedMotion& m : motions) {
    if (m.source.line == line && (m.source.col == col || m.source.col == 0)) return &m;
  }
  return nullptr;
}

const PredictedMotion* Predictions::PreludeOf(int line) const {
  for (const PredictedMotion& m : motions) {
    if (m.prelude_first > 0 && m.prelude_first <= line && line <= m.prelude_last) return &m;
  }
  return nullptr;
}

bool FeatureMatches(const std::string& predicted, const std::string& observed) {
  auto split = [](const std::string& s) {
    std::vector<std::string> parts;
    std::stringstream in(s);
    for (std::string p; std::getline(in, p, '/');) parts.push_back(p);
    return parts;
  };
  const std::vector<std::string> p = split(predicted);
  const std::vector<std::string> o = split(observed);
  if (p.empty() || p.size() > o.size()) return false;
  for (std::size_t i = 0; i < o.size(); ++i) {
    if (i >= p.size()) return false;
    if (p[i] != "*" && p[i] != o[i]) return false;
  }
  return true;
}

namespace {

// docs/predictions.md: {"lama": "predictions", "operations": [{"motions": [...]}]}.
Predictions FromCompileFormat(const json& root, const Reader& r) {
  Predictions out;
  if (root.contains("program") && root.at("program").is_string()) {
    out.program = root.at("program").get<std::string>();
  }
  const json& ops = r.Array(root, "(top)", "operations");
  for (std::size_t i = 0; i < ops.size(); ++i) {
    const std::string opath = "operations[" + std::to_string(i) + "]";
    const json& motions = r.Array(ops[i], opath, "motions");
    for (std::size_t j = 0; j < motions.size(); ++j) {
      const std::string path = opath + ".motions[" + std::to_string(j) + "]";
      const json& m = motions[j];
      PredictedMotion pm;
      pm.source.file = out.program;
      pm.source.line = static_cast<int>(r.Number(m, path, "program_line"));
      pm.source.col = 0;
      if (m.contains("label")) pm.step = r.String(m, path, "label");
      pm.must_contact = r.Bool(m, path, "must_contact", true);
      pm.standing = ReadStanding(m, path, r);
      ReadPrelude(m, path, r, &pm);
      if (m.contains("expected_termination")) {
        // One termination, or alternatives separated by '|' ("POSITION|TIME").
        const std::string t = r.String(m, path, "expected_termination");
        std::size_t from = 0;
        while (from <= t.size()) {
          const std::size_t bar = std::min(t.find('|', from), t.size());
          const std::optional<Termination> term = TerminationFromString(t.substr(from, bar - from));
          if (!term)
            r.Fail(path + ".expected_termination",
                   "expected POSITION, FORCE or TIME (or alternatives joined by '|')");
          pm.expected.push_back(*term);
          from = bar + 1;
        }
      }
      const std::string axis_name = m.contains("axis") ? r.String(m, path, "axis") : "X";
      const json& contacts = r.Array(m, path, "contacts");
      for (std::size_t k = 0; k < contacts.size(); ++k) {
        const std::string cpath = path + ".contacts[" + std::to_string(k) + "]";
        const json& c = contacts[k];
        PredictedContact pc;
        pc.a = r.String(c, cpath, "moving");
        pc.b = r.String(c, cpath, "world");
        const std::optional<Axis> ax = AxisFromString(axis_name);
        if (!ax) r.Fail(path + ".axis", "unknown axis '" + axis_name + "'");
        pc.axis = *ax;
        const json& range = r.Array(c, cpath, "axis_range");
        if (range.size() != 2 || !range[0].is_number() || !range[1].is_number()) {
          r.Fail(cpath + ".axis_range", "expected [min, max]");
        }
        pc.min = range[0].get<double>();
        pc.max = range[1].get<double>();
        if (pc.min > pc.max) std::swap(pc.min, pc.max);
        if (c.contains("role") && c.at("role") != "desired" && c.at("role") != "accidental") {
          r.Fail(cpath + ".role", "expected \"desired\" or \"accidental\"");
        }
        pc.desired = c.contains("role") && c.at("role") == "desired";
        pc.ambiguous = r.Bool(c, cpath, "ambiguous", false);
        pc.unavoidable = r.Bool(c, cpath, "unavoidable", false);
        pc.local_ref = true;
        pm.contacts.push_back(pc);
      }
      out.motions.push_back(std::move(pm));
    }
  }
  return out;
}

}  // namespace

void CheckPredictionsFit(const Predictions& predictions, const std::string& predictions_file,
                         const std::string& program_file, const SceneModel& scene) {
  std::vector<std::string> lines;
  {
    std::ifstream in(program_file);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
  }
  std::vector<std::string> objects = {"HAND", "VISE", "TABLE", "FIXTURE"};
  for (const Part& p : scene.parts) objects.push_back(p.name);
  for (std::size_t i = 0; i < predictions.motions.size(); ++i) {
    const PredictedMotion& m = predictions.motions[i];
    const int line = m.source.line;
    const std::string name =
        "motion " + std::to_string(i + 1) + (m.step.empty() ? "" : " (" + m.step + ")");
    if (line < 1 || line > static_cast<int>(lines.size())) {
      throw InputError(SourceLocation{predictions_file, 0, 0},
                       name + ": line " + std::to_string(line) + " is beyond " + program_file +
                           " (" + std::to_string(lines.size()) +
                           " lines): are these the predictions of another program?");
    }
    const std::string& text = lines[static_cast<std::size_t>(line - 1)];
    std::string upper = text;
    for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    if (upper.find("(MOVE") == std::string::npos && upper.find("(CHANGE") == std::string::npos &&
        upper.find("(SIMULT") == std::string::npos) {
      throw InputError(SourceLocation{predictions_file, 0, 0},
                       name + ": line " + std::to_string(line) + " of " + program_file +
                           " holds no motion (MOVE, CHANGE or SIMULT): '" + text +
                           "'; are these the predictions of another program?");
    }
    for (const PredictedContact& c : m.contacts) {
      for (const std::string& feature : {c.a, c.b}) {
        const std::string object = feature.substr(0, feature.find('/'));
        if (object == "*" || std::find(objects.begin(), objects.end(), object) != objects.end())
          continue;
        std::string known;
        for (const std::string& o : objects) known += (known.empty() ? "" : ", ") + o;
        throw InputError(SourceLocation{predictions_file, 0, 0},
                         name + ": contact feature '" + feature +
                             "' names no object of the world (" + known +
                             ", or *); parts are named as in the scene, not by alias");
      }
    }
  }
}

Predictions PredictionsFromJsonText(const std::string& text, const std::string& file) {
  json root;
  try {
    root = json::parse(text);
  } catch (const json::parse_error& e) {
    const std::size_t byte = e.byte > 0 ? e.byte - 1 : 0;
    throw InputError(LocationOf(file, text, byte),
                     std::string("invalid JSON: ") + e.what() + " (expected a predictions object)");
  }
  const Reader r(file);
  Predictions out;
  if (!root.is_object()) r.Fail("(top)", "expected an object with 'program' and 'motions'");
  if (root.contains("operations")) return FromCompileFormat(root, r);
  out.program = r.String(root, "(top)", "program");
  const json& motions = r.Array(root, "(top)", "motions");
  for (std::size_t i = 0; i < motions.size(); ++i) {
    const std::string path = "motions[" + std::to_string(i) + "]";
    const json& m = motions[i];
    PredictedMotion pm;
    pm.source.file = out.program;
    pm.source.line = static_cast<int>(r.Number(m, path, "line"));
    pm.source.col = static_cast<int>(r.Number(m, path, "col"));
    if (m.contains("step")) pm.step = r.String(m, path, "step");
    pm.standing = ReadStanding(m, path, r);
    ReadPrelude(m, path, r, &pm);
    const json& expected = r.Array(m, path, "expected");
    for (const json& e : expected) {
      const std::optional<Termination> t =
          e.is_string() ? TerminationFromString(e.get<std::string>()) : std::nullopt;
      if (!t) r.Fail(path + ".expected", "expected \"POSITION\", \"FORCE\" or \"TIME\"");
      pm.expected.push_back(*t);
    }
    const json& contacts = r.Array(m, path, "contacts");
    for (std::size_t k = 0; k < contacts.size(); ++k) {
      const std::string cpath = path + ".contacts[" + std::to_string(k) + "]";
      const json& c = contacts[k];
      PredictedContact pc;
      pc.a = r.String(c, cpath, "a");
      pc.b = r.String(c, cpath, "b");
      const std::string axis = r.String(c, cpath, "axis");
      const std::optional<Axis> ax = AxisFromString(axis);
      if (!ax) r.Fail(cpath + ".axis", "unknown axis '" + axis + "' (X, Y, Z, RZ, G, VRY, VG)");
      pc.axis = *ax;
      pc.min = r.Number(c, cpath, "min");
      pc.max = r.Number(c, cpath, "max");
      if (pc.min > pc.max) r.Fail(cpath, "min is larger than max");
      pc.desired = r.Bool(c, cpath, "desired", false);
      pc.ambiguous = r.Bool(c, cpath, "ambiguous", false);
      pc.unavoidable = r.Bool(c, cpath, "unavoidable", false);
      pm.contacts.push_back(pc);
    }
    out.motions.push_back(std::move(pm));
  }
  return out;
}

Predictions LoadPredictions(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(SourceLocation{path}, "cannot open the predictions file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return PredictionsFromJsonText(buffer.str(), path);
}

std::string PredictionsToJsonText(const Predictions& predictions) {
  json motions = json::array();
  for (const PredictedMotion& m : predictions.motions) {
    json expected = json::array();
    for (Termination t : m.expected) expected.push_back(ToString(t));
    json contacts = json::array();
    for (const PredictedContact& c : m.contacts) {
      contacts.push_back({{"a", c.a},
                          {"b", c.b},
                          {"axis", std::string(ToString(c.axis))},
                          {"min", c.min},
                          {"max", c.max},
                          {"desired", c.desired},
                          {"ambiguous", c.ambiguous},
                          {"unavoidable", c.unavoidable}});
    }
    json motion = {{"line", m.source.line},
                   {"col", m.source.col},
                   {"step", m.step},
                   {"expected", expected},
                   {"contacts", contacts}};
    if (!m.standing.empty()) {
      json standing = json::array();
      for (const auto& [a, b] : m.standing) standing.push_back(json::array({a, b}));
      motion["standing"] = standing;
    }
    if (m.prelude_first > 0) motion["prelude_lines"] = {m.prelude_first, m.prelude_last};
    motions.push_back(motion);
  }
  return json{{"program", predictions.program}, {"motions", motions}}.dump(2) + "\n";
}

}  // namespace lama
