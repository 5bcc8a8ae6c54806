// lama run SCENARIO [--program FILE] [--predictions FILE] [--seed N] [--out DIR] [--no-noise]
// [--frames] [--video] [--inject FAULT ...]: a regression run on the simulated Little Robot with
// validation of the predicted contacts (issue #9). See cli/run_pipeline.h.
//
// Exit codes: 0 the goal is met, the program finished and validation passed; 1 otherwise
// (including a program ERROR); 2 bad input; 3 no plan (the feedback planner found no program).

#include <fmt/format.h>

#include <filesystem>
#include <iostream>

#include "cli/commands.h"
#include "cli/complete_plan.h"
#include "cli/data_files.h"
#include "cli/exit_codes.h"
#include "cli/output.h"
#include "cli/run_pipeline.h"
#include "cli/validators.h"
#include "engine/common/error.h"
#include "engine/model/loader.h"
#include "engine/spatial/placement_check.h"
#include "planner/feedback/compiler.h"

namespace lama::cli {
namespace {

struct RunCliOptions {
  RunRequest request;
  std::string out = "run_out";
  std::string size = "640x480";
  bool json = false;
  bool no_noise = false;
};

void ParseSize(const std::string& text, RenderRequest* r) {
  const std::size_t x = text.find('x');
  auto number = [&](const std::string& s) {
    std::size_t used = 0;
    int v = 0;
    try {
      v = std::stoi(s, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != s.size()) {
      throw InputError(SourceLocation{"--size"},
                       "expected WIDTHxHEIGHT in pixels, got '" + text + "'");
    }
    return v;
  };
  if (x == std::string::npos) {
    throw InputError(SourceLocation{"--size"},
                     "expected WIDTHxHEIGHT in pixels, got '" + text + "'");
  }
  r->width = number(text.substr(0, x));
  r->height = number(text.substr(x + 1));
}

// The strategy library beside the scenario, else the source tree's.
std::string FindStrategies(const std::string& scenario) {
  return FindBesideScenario(scenario, "strategies", LAMA_DATA_DIR, "the strategy library");
}

// Without --program: the scenario's plan compiled by the feedback planner (lama compile) into
// DIR/program.llama and DIR/predictions.json. Throws InfeasibleError (exit 3) when no program
// exists for the plan.
void CompileInto(RunRequest* req, const std::string& dir) {
  const Scenario scenario = spatial::LoadClearScenario(req->scenario_path);
  // DIR/plan.sexp: the scenario's complete plan (Fig 1.8) when it gives one, else the Assembly
  // Planner's from its description (lama plan; exit 3 when none exists). The program is compiled
  // from it, so its comments name plan.sexp's lines when the planner made it.
  const std::string plan_path = (std::filesystem::path(dir) / "plan.sexp").string();
  const CompletePlan plan = CompleteThePlan(scenario, req->scenario_path, plan_path);
  const std::string& plan_text = plan.text;
  const Scenario& planned_scenario = plan.scenario;
  // Written before the compilation, whose failures are located in it.
  std::filesystem::create_directories(dir);
  WriteFileAtomically(plan_path, plan_text);
  const StrategyLibrary library =
      StrategyLibrary::LoadDirectory(FindStrategies(req->scenario_path));
  const feedback::CompileResult compiled =
      feedback::Compile(planned_scenario, library, feedback::ErrorPolicy{}, req->scenario_path);
  req->program_path = (std::filesystem::path(dir) / "program.llama").string();
  req->predictions_path = (std::filesystem::path(dir) / "predictions.json").string();
  req->plan_text = plan_text;
  WriteFileAtomically(req->program_path, compiled.program);
  WriteFileAtomically(req->predictions_path, compiled.predictions.dump(2) + "\n");
}

int RunRun(RunCliOptions& opt) {
  RunRequest& req = opt.request;
  CheckOutputDirectory("--out", opt.out);
  ParseSize(opt.size, &req.render);
  if (req.program_path.empty()) CompileInto(&req, opt.out);
  req.noise = !opt.no_noise;
  req.render.progress = !opt.json;
  const RunOutcome o = ExecuteRun(req, opt.out);
  WriteRunFiles(req, o, opt.out);
  if (opt.json) {
    std::cout << o.result.dump(2) << "\n";
  } else {
    std::cout << ValidationTable(o);
    const bool finished = o.program.status == llama::RunResult::Status::kFinished;
    std::cout << fmt::format(
        "program {}; goal {}: {}\ncontacts: {} predicted, {} observed, {} matched, {} standing, "
        "{} unexpected, {} missed\nsimulated {:.3f} s in {:.3f} s wall ({:.1f}x); results in "
        "{}/\n",
        finished ? "finished"
                 : "stopped at " + o.program.where.ToString() + ": " + o.program.message,
        o.goal_met ? (*o.goal_met ? "met" : "NOT met") : "unknown", o.goal_explanation,
        o.validation.predicted, o.validation.observed, o.validation.matched, o.validation.standing,
        o.validation.unexpected, o.validation.missed, o.sim_time_s, o.wall_time_s,
        o.wall_time_s > 0 ? o.sim_time_s / o.wall_time_s : 0.0, opt.out);
  }
  return o.exit_code;
}

}  // namespace

void RegisterRun(CLI::App& app, Runner* run) {
  auto opt = std::make_shared<RunCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "run",
      "Run a LLAMA program on the simulated Little Robot, validate the observed contacts against "
      "the planner's predictions and check the goal on the true final poses; write DIR/"
      "program.llama, predictions.json, trace.jsonl, result.json (and frames/, video.mp4). Exit "
      "0: goal met, program finished, validation passed; 1: otherwise; 2: bad input; 3: no plan.");
  cmd->add_option("SCENARIO", opt->request.scenario_path, "scenario YAML file")->required();
  cmd->add_option(
      "--program", opt->request.program_path,
      "the LLAMA program to run (default: the scenario's plan compiled as by lama compile)");
  cmd->add_option("--predictions", opt->request.predictions_path,
                  "predictions.json of the program (docs/predictions.md)");
  cmd->add_option("--seed", opt->request.seed, "seed of every random draw (default 1)")
      ->check(SeedNumber());
  cmd->add_option("--out", opt->out, "output directory (default run_out)");
  cmd->add_flag("--no-noise", opt->no_noise,
                "no positioning error, placement uncertainty or sensor noise");
  cmd->add_option("--inject", opt->request.faults,
                  "a fault invisible to the program: offset:PART=DX,DY,DZ (in), missing:PART, "
                  "grip:FACTOR, friction:FACTOR; repeatable");
  cmd->add_option("--param", opt->request.params, "set a parameter: NAME=VALUE; repeatable");
  cmd->add_flag("--frames", opt->request.render.frames, "write DIR/frames/frame_NNNNN.png");
  cmd->add_flag("--video", opt->request.render.video, "write DIR/video.mp4 (H.264, ffmpeg)");
  CLI::Option* fps =
      cmd->add_option("--fps", opt->request.render.fps, "frames per simulated second (default 25)")
          ->check(FiniteIn(0, 240, true));
  CLI::Option* camera =
      cmd->add_option("--camera", opt->request.render.camera, "overview or closeup (default)");
  CLI::Option* size =
      cmd->add_option("--size", opt->size, "frame size WIDTHxHEIGHT (default 640x480)");
  cmd->add_option("--tolerance", opt->request.contact_tolerance,
                  "in (rad) added to every predicted contact range (default 0.002)")
      ->check(FiniteIn(0, 1));
  cmd->add_flag("--json", opt->json, "print result.json instead of the table");
  cmd->callback([run, opt, fps, camera, size] {
    // A frame option without frames to make would be ignored: say so rather than run without.
    for (const CLI::Option* o : {fps, camera, size}) {
      if (o->count() > 0 && !opt->request.render.frames && !opt->request.render.video) {
        throw CLI::ValidationError(o->get_name(), "makes frames: give --frames or --video too");
      }
    }
    *run = [opt] { return RunRun(*opt); };
  });
}

}  // namespace lama::cli
