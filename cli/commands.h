#pragma once
// Subcommands of `lama`. Each Register* adds its subcommand to the app; when the user picks it,
// CLI11 calls back and the command's runner is stored in *run, which main() calls after parsing.

#include <CLI/CLI.hpp>
#include <functional>

namespace lama::cli {

using Runner = std::function<int()>;

void RegisterCheck(CLI::App& app, Runner* run);
void RegisterRender(CLI::App& app, Runner* run);
void RegisterExec(CLI::App& app, Runner* run);
void RegisterPhysicsCheck(CLI::App& app, Runner* run);
void RegisterWhere(CLI::App& app, Runner* run);
void RegisterRun(CLI::App& app, Runner* run);
void RegisterGrasps(CLI::App& app, Runner* run);
void RegisterPath(CLI::App& app, Runner* run);
void RegisterCompile(CLI::App& app, Runner* run);
void RegisterMonteCarlo(CLI::App& app, Runner* run);
void RegisterMerge(CLI::App& app, Runner* run);
void RegisterPlan(CLI::App& app, Runner* run);

}  // namespace lama::cli
