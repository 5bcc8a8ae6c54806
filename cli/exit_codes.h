#pragma once
// Exit codes of every `lama` subcommand.
namespace lama::cli {
inline constexpr int kExitOk = 0;          // success
inline constexpr int kExitFailed = 1;      // the task ran and failed (program ERROR, goal not met)
inline constexpr int kExitBadInput = 2;    // usage, unreadable file, invalid YAML/LLAMA, bad values
inline constexpr int kExitInfeasible = 3;  // no plan / no placement exists
}  // namespace lama::cli
