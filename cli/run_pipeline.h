#pragma once
// The `lama run` pipeline (issue #9), shared with `lama montecarlo` (issue #10): a LLAMA program
// (with the planner's predictions, when there are some) executed on the simulated Little Robot,
// its trace validated against the predictions, the goal checked on the true final poses, and
// optionally frames and a video rendered offscreen.
//
//   scenario + program.llama [+ predictions.json] + seed [+ faults]
//     -> trace (one record per motion) -> validation -> result (result.json) [+ frames, video]
//
// Faults (InjectFault) are invisible to the program: they change the simulated world only.

#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "engine/model/scenario.h"
#include "llama_runtime/interpreter.h"
#include "llama_runtime/validation.h"
#include "renders/report.h"
#include "robots/simulated_little_robot.h"

namespace lama::cli {

struct RenderRequest {
  bool frames = false;  // DIR/frames/frame_NNNNN.png
  bool video = false;   // DIR/video.mp4 (H.264 through ffmpeg)
  int width = 640;
  int height = 480;
  double fps = 25.0;               // frames per simulated second
  std::string camera = "closeup";  // "overview" or "closeup"
  bool progress = true;            // progress lines on stderr
  // report.html with force plots, the contact timeline and key frames (docs/run.md); written
  // whenever frames or a video are.
  bool report() const { return frames || video; }
};

struct RunRequest {
  std::string scenario_path;
  std::string program_path;
  std::string predictions_path;  // empty: no predictions (every contact is unexpected)
  std::uint64_t seed = 1;
  bool noise = true;
  std::vector<std::string> faults;   // as given to --inject (InjectFault)
  std::vector<std::string> params;   // NAME=VALUE, as --param
  double contact_tolerance = 0.002;  // in/rad added to predicted contact ranges
  // The assembly plan to show in report.html (lama run writes the Assembly Planner's); empty: the
  // scenario's `plan:`, if any.
  std::string plan_text;
  RenderRequest render;
  // For lama montecarlo (issue #10). `scenario`: an already loaded scenario (a trial's true world,
  // perhaps changed from the file's) used instead of loading `scenario_path`, which then only
  // names it in result.json. `configure_simulation`: called on the simulation options after the
  // seed, noise and faults are set.
  std::shared_ptr<const Scenario> scenario;
  std::function<void(SimulationOptions*)> configure_simulation;
};

struct RunOutcome {
  // Exit code of `lama run`: 0 goal met (or no goal), program finished, validation passed; 1
  // otherwise.
  int exit_code = 1;
  llama::RunResult program;
  std::optional<bool> goal_met;
  std::string goal_explanation;
  ValidationReport validation;
  std::vector<llama::MotionRecord> records;
  std::string trace_jsonl;
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  // The simulator's steps and the wall time spent stepping its world, all and the busy ones
  // (PhysicsWorld::Stats), for the benchmarks; none when the run had no simulator.
  long steps = 0;
  double step_wall_s = 0.0;
  long busy_steps = 0;
  double busy_wall_s = 0.0;
  int frames = 0;
  nlohmann::json result;  // result.json
  std::optional<render::ReportData> report;
};

// Applies one fault: "offset:PART=DX,DY,DZ" (in; the true initial pose moved beyond its declared
// uncertainty), "missing:PART", "grip:FACTOR" (grip force times FACTOR), "friction:FACTOR" (every
// friction coefficient times FACTOR). Throws InputError located at --inject for bad text.
void InjectFault(const std::string& fault, SimulationOptions* options);

// Runs everything and returns the outcome; writes nothing except the frames and the video (the
// caller writes the result files, see WriteRunFiles). Throws InputError for bad input (the
// program's check errors are reported through it too, located at FILE:LINE:COL).
RunOutcome ExecuteRun(const RunRequest& request, const std::string& out_dir);

// Writes DIR/program.llama, DIR/predictions.json (when given), DIR/trace.jsonl,
// DIR/result.json and, with frames or video, DIR/report.html with its plots; each whole or not at
// all.
void WriteRunFiles(const RunRequest& request, const RunOutcome& outcome, const std::string& dir);

// The per-motion validation table for the terminal.
std::string ValidationTable(const RunOutcome& outcome);

}  // namespace lama::cli
