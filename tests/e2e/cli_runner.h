#pragma once
// Runs the `lama` executable for end-to-end tests and captures its output and exit code.

#include <string>
#include <vector>

namespace lama::testing {

struct CliResult {
  int exit_code = -1;
  std::string out;
  std::string err;
  long max_rss_kb = 0;  // peak resident memory of the child
  double wall_s = 0;    // wall time
};

// Runs `lama` with `args` (each passed as one argument, no shell), from the source directory.
CliResult RunLama(const std::vector<std::string>& args, double timeout_s = 600);
std::string LamaBinary();
std::string SourcePath(const std::string& relative);

}  // namespace lama::testing
