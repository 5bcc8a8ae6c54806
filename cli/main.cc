// lama: the LAMA testbed's command-line program. One program, one subcommand per stage.

#include <CLI/CLI.hpp>
#include <iostream>

#include "cli/commands.h"
#include "cli/exit_codes.h"
#include "engine/common/error.h"
#include "lama_version.h"

int main(int argc, char** argv) {
  using namespace lama::cli;
  CLI::App app{
      "LAMA testbed: Lozano-Perez's 1976 mechanical assembly system (MIT AI-TR-397) with a "
      "physics-backed Little Robot.\n"
      "Exit codes: 0 success, 1 the task ran and failed, 2 bad input, 3 infeasible.",
      "lama"};
  app.set_version_flag("--version", std::string("lama ") + LAMA_VERSION);
  app.require_subcommand(1);
  app.fallthrough(false);
  Runner run;
  RegisterCheck(app, &run);
  RegisterRender(app, &run);
  RegisterExec(app, &run);
  RegisterPhysicsCheck(app, &run);
  RegisterWhere(app, &run);
  RegisterRun(app, &run);
  RegisterGrasps(app, &run);
  RegisterPath(app, &run);
  RegisterCompile(app, &run);
  RegisterMonteCarlo(app, &run);
  RegisterMerge(app, &run);
  RegisterPlan(app, &run);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "lama: error: " << e.what() << "\n"
              << "Run 'lama --help' (or 'lama SUBCOMMAND --help') for usage.\n";
    return kExitBadInput;
  }
  try {
    return run ? run() : kExitBadInput;
  } catch (const lama::InputError& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  } catch (const lama::InfeasibleError& e) {
    std::cerr << "lama: infeasible: " << e.what() << "\n";
    return kExitInfeasible;
  } catch (const lama::InternalError& e) {
    std::cerr << "lama: internal error (a bug in lama, please report it): " << e.what() << "\n";
    return kExitFailed;
  } catch (const std::bad_alloc&) {
    std::cerr << "lama: error: out of memory\n";
    return kExitFailed;
  } catch (const std::exception& e) {
    std::cerr << "lama: error: " << e.what() << "\n";
    return kExitFailed;
  }
}
