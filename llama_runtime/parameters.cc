#include "llama_runtime/parameters.h"

#include <charconv>
#include <cmath>
#include <cstdlib>

#include "engine/common/error.h"
#include "engine/common/text.h"
#include "engine/common/units.h"

namespace lama::llama {

ParameterTable ParameterTable::FromRobot(const RobotModel& robot) {
  ParameterTable t;
  const std::string origin = robot.file.empty() ? "the robot file" : robot.file;
  for (const auto& [name, value] : robot.parameters) t.Set(name, value, origin);
  return t;
}

void ParameterTable::Set(std::string_view name, double value, std::string origin) {
  entries_[ToLower(name)] = Entry{value, std::move(origin)};
}

void ParameterTable::SetFromAssignment(std::string_view assignment, const SourceLocation& where) {
  const std::size_t eq = assignment.find('=');
  const std::string name = eq == std::string_view::npos ? "" : Trim(assignment.substr(0, eq));
  if (eq == std::string_view::npos || name.empty()) {
    throw InputError(where, "expected NAME=VALUE, got '" + std::string(assignment) + "'");
  }
  std::string text = Trim(assignment.substr(eq + 1));
  double scale = 1.0;
  for (const auto& [suffix, factor] : {std::pair<std::string_view, double>{"mm", 1.0 / kMmPerInch},
                                       {"in", 1.0},
                                       {"deg", kPi / 180.0},
                                       {"rad", 1.0}}) {
    if (text.size() > suffix.size() && text.ends_with(suffix)) {
      text = Trim(text.substr(0, text.size() - suffix.size()));
      scale = factor;
      break;
    }
  }
  char* end = nullptr;
  const double value = text.empty() ? std::nan("") : std::strtod(text.c_str(), &end);
  if (text.empty() || end == nullptr || *end != '\0' || !std::isfinite(value)) {
    throw InputError(where, "parameter " + name +
                                ": expected a number (optionally with mm, in, "
                                "deg or rad), got '" +
                                std::string(assignment.substr(eq + 1)) + "'");
  }
  Set(name, value * scale, where.file.empty() ? "--param" : where.file);
}

std::optional<double> ParameterTable::Find(std::string_view name) const {
  auto it = entries_.find(ToLower(name));
  if (it == entries_.end()) return std::nullopt;
  return it->second.value;
}

std::string ParameterTable::OriginOf(std::string_view name) const {
  auto it = entries_.find(ToLower(name));
  return it == entries_.end() ? std::string() : it->second.origin;
}

std::vector<std::string> ParameterTable::Names() const {
  std::vector<std::string> out;
  for (const auto& [name, entry] : entries_) out.push_back(name);
  return out;
}

std::string ParameterTable::NamesList() const {
  std::string out;
  for (const auto& [name, entry] : entries_) {
    if (!out.empty()) out += ", ";
    out += "\"" + name + "\"";
  }
  return out.empty() ? "(none)" : out;
}

}  // namespace lama::llama
