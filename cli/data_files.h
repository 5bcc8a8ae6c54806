#pragma once
// Where `lama` finds the data files a scenario needs (strategies, operators): beside the scenario
// first, so that a user's copy wins, else in the source tree the program was built from.

#include <filesystem>
#include <string>

#include "engine/common/error.h"

namespace lama::cli {

// `relative` (a file or a directory) beside `scenario`, else under `data_dir`/scenarios/; an
// InputError naming the scenario and `what` when neither exists.
inline std::string FindBesideScenario(const std::string& scenario, const std::string& relative,
                                      const std::string& data_dir, const std::string& what) {
  namespace fs = std::filesystem;
  const fs::path beside = fs::path(scenario).parent_path() / relative;
  if (fs::exists(beside)) return beside.string();
  const fs::path built = fs::path(data_dir) / "scenarios" / relative;
  if (fs::exists(built)) return built.string();
  throw InputError(SourceLocation{scenario, 0, 0}, "cannot find " + what);
}

}  // namespace lama::cli
