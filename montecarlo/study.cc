#include "montecarlo/study.h"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "engine/common/error.h"
#include "engine/common/text.h"
#include "engine/model/loader.h"
#include "engine/model/yaml_io.h"
#include "engine/spatial/placement_check.h"

namespace lama::montecarlo {
namespace {

namespace fs = std::filesystem;

// FNV-1a of a file's bytes, as hex ("missing" when it cannot be read).
std::string HashFile(const std::string& path) {
  if (path.empty()) return "";
  std::ifstream in(path, std::ios::binary);
  if (!in) return "missing";
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::uint64_t h = 0xCBF29CE484222325ull;
  for (char c : buffer.str()) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001B3ull;
  }
  return fmt::format("{:016x}", h);
}

}  // namespace

int Study::cells() const {
  int n = 1;
  for (const GridAxis& g : grid) n *= static_cast<int>(g.values.size());
  return n;
}

std::int64_t Study::total_trials() const {
  return static_cast<std::int64_t>(cells()) * static_cast<std::int64_t>(arms.size()) * trials;
}

bool Study::varies_geometry() const {
  for (const VariedParameter& v : vary) {
    if (v.spec.geometry) return true;
  }
  for (const GridAxis& g : grid) {
    if (g.spec.geometry && g.values.size() > 1) return true;
  }
  return false;
}

std::vector<std::string> Study::parameter_names() const {
  std::vector<std::string> names;
  for (const GridAxis& g : grid) names.push_back(g.spec.name);
  for (const VariedParameter& v : vary) names.push_back(v.spec.name);
  return names;
}

TrialSpec MakeTrial(const Study& study, std::int64_t index) {
  TrialSpec t;
  t.index = index;
  t.replicate = static_cast<int>(index % study.trials);
  const std::int64_t group = index / study.trials;
  t.arm = static_cast<int>(group % static_cast<std::int64_t>(study.arms.size()));
  t.cell = static_cast<int>(group / static_cast<std::int64_t>(study.arms.size()));
  t.seed = TrialSeed(study.seed, t.replicate);
  // The cell's grid values, the first axis varying slowest.
  int rest = t.cell;
  std::vector<double> grid_values(study.grid.size());
  for (std::size_t i = study.grid.size(); i-- > 0;) {
    const int n = static_cast<int>(study.grid[i].values.size());
    grid_values[i] = study.grid[i].values[static_cast<std::size_t>(rest % n)];
    rest /= n;
  }
  for (std::size_t i = 0; i < study.grid.size(); ++i) {
    t.values.emplace_back(study.grid[i].spec.name, grid_values[i]);
  }
  for (const VariedParameter& v : study.vary) {
    t.values.emplace_back(v.spec.name, Sample(v.distribution, v.spec.domain, t.seed, v.spec.name));
  }
  return t;
}

void AddVary(Study* study, const std::string& assignment) {
  const SourceLocation where{"--vary"};
  const std::size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw InputError(where, "expected NAME=DISTRIBUTION, got '" + assignment + "'");
  }
  VariedParameter v;
  v.spec = FindParameter(assignment.substr(0, eq), *study->scenario, where);
  v.distribution = ParseDistribution(assignment.substr(eq + 1), v.spec.domain, where);
  v.loc = where;
  for (const GridAxis& g : study->grid) {
    if (g.spec.name == v.spec.name) {
      throw InputError(
          where, v.spec.name + " is already a grid axis of the study (" + g.loc.ToString() + ")");
    }
  }
  for (VariedParameter& existing : study->vary) {
    if (existing.spec.name == v.spec.name) {
      existing = v;
      return;
    }
  }
  study->vary.push_back(v);
}

Study LoadStudy(const std::string& path) {
  const yaml::Document doc = yaml::LoadFile(path);
  const YAML::Node& root = doc.root;
  if (!root.IsMap()) doc.Fail(root, "expected a study (a map with 'lama: study')");
  yaml::CheckKeys(doc, root, "study",
                  {"lama", "name", "scenario", "seed", "trials", "vary", "grid", "arms"});
  if (yaml::GetString(doc, yaml::Required(doc, root, "lama", "study"), "lama") != "study") {
    doc.Fail(root["lama"], "expected 'lama: study'");
  }
  Study s;
  s.file = path;
  s.name = yaml::Optional(root, "name") ? yaml::GetString(doc, root["name"], "name")
                                        : fs::path(path).stem().string();
  s.scenario_path =
      doc.Resolve(yaml::GetString(doc, yaml::Required(doc, root, "scenario", "study"), "scenario"))
          .lexically_normal()
          .string();
  s.scenario = std::make_shared<const Scenario>(spatial::LoadClearScenario(s.scenario_path));
  if (const YAML::Node n = yaml::Optional(root, "seed")) {
    const double seed = yaml::GetNumber(doc, n, "seed");
    if (seed < 0 || seed != std::floor(seed) || seed > 9.0e15) {
      doc.Fail(n, "seed: expected a whole number >= 0");
    }
    s.seed = static_cast<std::uint64_t>(seed);
  }
  if (const YAML::Node n = yaml::Optional(root, "trials")) {
    s.trials = yaml::GetInt(doc, n, "trials", 1, 100'000'000);
  }
  if (const YAML::Node grid = yaml::Optional(root, "grid")) {
    if (!grid.IsMap()) doc.Fail(grid, "grid: expected a map of parameter: [values]");
    for (const auto& kv : grid) {
      GridAxis g;
      g.loc = doc.Where(kv.first);
      g.spec = FindParameter(kv.first.as<std::string>(), *s.scenario, g.loc);
      if (!kv.second.IsSequence() || kv.second.size() == 0) {
        doc.Fail(kv.second, "grid: " + g.spec.name + ": expected a list of values" +
                                (kv.second.IsSequence() ? ", at least one" : ""));
      }
      for (const YAML::Node& v : kv.second) {
        const double value = yaml::GetNumber(doc, v, g.spec.name);
        if (!g.spec.domain.Contains(value)) {
          doc.Fail(
              v, fmt::format("grid: {}: {} is outside the parameter's domain", g.spec.name, value));
        }
        g.values.push_back(value);
      }
      for (const GridAxis& other : s.grid) {
        if (other.spec.name == g.spec.name) doc.Fail(kv.first, "grid: " + g.spec.name + " twice");
      }
      s.grid.push_back(g);
    }
  }
  if (const YAML::Node vary = yaml::Optional(root, "vary")) {
    if (!vary.IsMap()) doc.Fail(vary, "vary: expected a map of parameter: distribution");
    for (const auto& kv : vary) {
      VariedParameter v;
      v.loc = doc.Where(kv.second);
      v.spec = FindParameter(kv.first.as<std::string>(), *s.scenario, doc.Where(kv.first));
      v.distribution =
          ParseDistribution(yaml::GetString(doc, kv.second, v.spec.name), v.spec.domain, v.loc);
      for (const GridAxis& g : s.grid) {
        if (g.spec.name == v.spec.name) doc.Fail(kv.first, v.spec.name + " is also a grid axis");
      }
      for (const VariedParameter& other : s.vary) {
        if (other.spec.name == v.spec.name) doc.Fail(kv.first, "vary: " + v.spec.name + " twice");
      }
      s.vary.push_back(v);
    }
  }
  if (const YAML::Node arms = yaml::Optional(root, "arms")) {
    if (!arms.IsSequence() || arms.size() == 0) {
      doc.Fail(arms, std::string("arms: expected a list of arms") +
                         (arms.IsSequence() ? ", at least one" : ""));
    }
    for (const YAML::Node& a : arms) {
      yaml::CheckKeys(doc, a, "arm", {"name", "program", "predictions"});
      Arm arm;
      arm.name = yaml::GetString(doc, yaml::Required(doc, a, "name", "arm"), "name");
      if (const YAML::Node p = yaml::Optional(a, "program")) {
        arm.program_path = doc.Resolve(yaml::GetString(doc, p, "program")).lexically_normal();
        if (!fs::is_regular_file(arm.program_path)) {
          doc.Fail(p, "program: no such file " + arm.program_path);
        }
      }
      if (const YAML::Node p = yaml::Optional(a, "predictions")) {
        arm.predictions_path =
            doc.Resolve(yaml::GetString(doc, p, "predictions")).lexically_normal();
        if (!fs::is_regular_file(arm.predictions_path)) {
          doc.Fail(p, "predictions: no such file " + arm.predictions_path);
        }
      }
      for (const Arm& other : s.arms) {
        if (other.name == arm.name) doc.Fail(a["name"], "arms: two arms named " + arm.name);
      }
      s.arms.push_back(arm);
    }
  }
  return s;
}

std::string Fingerprint(const Study& s) {
  nlohmann::json j;
  j["name"] = s.name;
  j["scenario"] = {{"file", s.scenario_path},
                   {"hash", HashFile(s.scenario_path)},
                   {"scene", HashFile(s.scenario ? s.scenario->scene_file : "")},
                   {"robot", HashFile(s.scenario ? s.scenario->robot_file : "")}};
  j["seed"] = std::to_string(s.seed);
  j["trials"] = s.trials;
  nlohmann::json vary = nlohmann::json::array();
  for (const VariedParameter& v : s.vary)
    vary.push_back({v.spec.name, v.distribution.ToString(), v.spec.unit});
  j["vary"] = vary;
  nlohmann::json grid = nlohmann::json::array();
  for (const GridAxis& g : s.grid)
    grid.push_back({{"name", g.spec.name}, {"unit", g.spec.unit}, {"values", g.values}});
  j["grid"] = grid;
  nlohmann::json arms = nlohmann::json::array();
  for (const Arm& a : s.arms) {
    arms.push_back({{"name", a.name},
                    {"program", a.program_path},
                    {"program_hash", HashFile(a.program_path)},
                    {"predictions", a.predictions_path},
                    {"predictions_hash", HashFile(a.predictions_path)}});
  }
  j["arms"] = arms;
  return j.dump();
}

}  // namespace lama::montecarlo
