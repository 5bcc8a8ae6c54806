#include "cli/run_pipeline.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#include "cli/output.h"
#include "engine/common/error.h"
#include "engine/common/text.h"
#include "engine/constraints/goal.h"
#include "engine/model/loader.h"
#include "engine/spatial/placement_check.h"
#include "llama_runtime/checker.h"
#include "llama_runtime/trace.h"
#include "renders/frame_recorder.h"
#include "renders/frame_sink.h"
#include "renders/png_io.h"
#include "renders/progress.h"
#include "renders/renderer.h"
#include "renders/video_writer.h"

namespace lama::cli {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

const SourceLocation kInject{"--inject"};

double ParseFactor(const std::string& text, const std::string& fault) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !std::isfinite(v) || v < 0.0) {
    throw InputError(kInject,
                     "'" + fault + "': expected a factor >= 0 after ':', got '" + text + "'");
  }
  return v;
}

// Forwards everything to the simulated robot and remembers the motion being executed, for the
// frames' statement overlay.
class StatementTracker : public Robot {
 public:
  explicit StatementTracker(Robot& inner) : inner_(inner) {}
  const RobotModel& model() const override { return inner_.model(); }
  MotionResult Move(const MotionRequest& request) override {
    current_ = request.source;
    MotionResult r = inner_.Move(request);
    current_ = SourceLocation{};
    return r;
  }
  AxisValues ReadAxes() const override { return inner_.ReadAxes(); }
  ForceReading ReadForces() override { return inner_.ReadForces(); }
  double TimeSeconds() const override { return inner_.TimeSeconds(); }
  const GroundTruth* ground_truth() const override { return inner_.ground_truth(); }
  const SourceLocation& current() const { return current_; }

 private:
  Robot& inner_;
  SourceLocation current_;
};

// Keeps every record (for validation) and the JSON lines (for trace.jsonl).
class CollectingSink : public llama::TraceSink {
 public:
  explicit CollectingSink(const RobotModel& robot) : lines_(robot) {}
  // Called at the end of every motion with its index (for key frames).
  std::function<void(int)> on_motion_end;
  void OnMotion(const llama::MotionRecord& r) override {
    records_.push_back(r);
    lines_.OnMotion(r);
    if (on_motion_end) on_motion_end(r.index);
  }
  std::vector<llama::MotionRecord>& records() { return records_; }
  const std::string& text() const { return lines_.text(); }

 private:
  std::vector<llama::MotionRecord> records_;
  llama::JsonLinesTrace lines_;
};

std::vector<std::string> ReadLines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

// Keeps the latest frame, to save as the key frame of a motion when it ends.
class LastFrame : public render::FrameSink {
 public:
  void Write(const render::Image& frame, int /*index*/, double /*time_s*/) override {
    last_ = frame;
    has_ = true;
  }
  bool has() const { return has_; }
  const render::Image& image() const { return last_; }

 private:
  render::Image last_;
  bool has_ = false;
};

// The frames of a run: snapshots from the simulator, the statement running, observed contacts;
// with them the wrist readings for the report's force plot.
class FrameProducer {
 public:
  FrameProducer(const Scenario& scenario, const RenderRequest& request, const std::string& out_dir,
                std::vector<std::string> program_lines)
      : scenario_(scenario), lines_(std::move(program_lines)) {
    render::RenderOptions ro;
    ro.width = request.width;
    ro.height = request.height;
    if (const std::string bad = render::Validate(ro); !bad.empty()) {
      throw InputError(SourceLocation{"--size"}, bad);
    }
    const std::optional<render::CameraKind> kind = render::CameraKindFromString(request.camera);
    if (!kind) {
      throw InputError(SourceLocation{"--camera"},
                       "unknown camera '" + request.camera + "' (overview or closeup)");
    }
    camera_ = *kind == render::CameraKind::kOverview ? render::CameraOptions::Overview()
                                                     : render::CameraOptions::Closeup();
    renderer_ = std::make_unique<render::Renderer>(scenario.scene, &scenario.robot, ro);
    recorder_ = std::make_unique<render::FrameRecorder>(*renderer_, camera_, request.fps);
    if (request.frames) {
      pngs_ = std::make_unique<render::PngSequenceWriter>((fs::path(out_dir) / "frames").string());
      recorder_->AddSink(pngs_.get());
    }
    if (request.video) {
      video_ = std::make_unique<render::VideoWriter>((fs::path(out_dir) / "video.mp4").string(),
                                                     request.width, request.height, request.fps);
      recorder_->AddSink(video_.get());
    }
    recorder_->AddSink(&last_frame_);
    if (request.progress) {
      progress_ = std::make_unique<render::Progress>(
          std::cerr, render::Progress::IsTerminal(stderr), "frames");
      recorder_->SetProgress(progress_.get());
    }
  }

  void set_tracker(const StatementTracker* tracker) { tracker_ = tracker; }

  void Offer(const WorldSnapshot& w) {
    forces_.push_back(
        render::ForceSample{w.time_s, w.reading.x, w.reading.y, w.reading.z, w.reading.r});
    // The close-up follows where something happens: a contact between moving things (not a part
    // resting on the table or a fixture, or riding with what carries it); a second after the last
    // one, the finger tips.
    bool seen = false;
    for (const ContactRecord& c : w.contacts) {
      auto fixed = [](const std::string& n) {
        return n.rfind("TABLE", 0) == 0 || n.rfind("FIXTURE", 0) == 0;
      };
      if (c.riding || fixed(c.a) || fixed(c.b)) continue;
      focus_ = c.point_T;
      focus_time_s_ = w.time_s;
      seen = true;
      break;
    }
    if (!seen && (!focus_ || w.time_s - focus_time_s_ > 1.0)) {
      focus_ = Eigen::Vector3d(w.true_axes[static_cast<std::size_t>(Axis::kX)],
                               w.true_axes[static_cast<std::size_t>(Axis::kY)],
                               w.true_axes[static_cast<std::size_t>(Axis::kZ)]);
    }
    if (!recorder_->WantsFrame(w.time_s)) return;
    last_ = ToRender(w);
    recorder_->Offer(last_);
  }

  // Saves the latest frame as DIR/keyframes/motion_NNN.png; returns its path relative to DIR,
  // or "" when no frame has been rendered yet.
  std::string SaveKeyFrame(const std::string& out_dir, int motion) {
    if (!last_frame_.has()) return "";
    const std::string rel = fmt::format("keyframes/motion_{:03d}.png", motion);
    fs::create_directories(fs::path(out_dir) / "keyframes");
    render::WritePng((fs::path(out_dir) / rel).string(), last_frame_.image());
    return rel;
  }

  const std::vector<render::ForceSample>& forces() const { return forces_; }

  int Finish() {
    recorder_->Finish(&last_);
    if (progress_) {
      progress_->Finish(fmt::format("{} frames ({:.2f} s of simulated time)", recorder_->frames(),
                                    recorder_->duration_s()));
    }
    return recorder_->frames();
  }

 private:
  render::RenderSnapshot ToRender(const WorldSnapshot& w) const {
    render::RenderSnapshot r;
    r.time_s = w.time_s;
    r.parts.assign(scenario_.scene.parts.size(), render::PartState{RigidTransform(), false});
    for (const BodyPose& b : w.bodies) {
      if (b.kind != BodyPose::Kind::kPart || b.part < 0) continue;
      r.parts[static_cast<std::size_t>(b.part)] = render::PartState{b.X_TB, true};
    }
    r.axes = w.true_axes;
    r.forces = w.reading;
    if (tracker_ != nullptr && tracker_->current().line > 0 &&
        tracker_->current().line <= static_cast<int>(lines_.size())) {
      r.statement =
          fmt::format("{}: {}", tracker_->current().line,
                      Trim(lines_[static_cast<std::size_t>(tracker_->current().line - 1)]));
    }
    for (const ContactRecord& c : w.contacts) {
      r.contacts.push_back(
          render::ContactMarker{c.point_T, render::ContactMarker::Kind::kObserved});
    }
    r.focus_T = focus_;
    return r;
  }

  const Scenario& scenario_;
  std::vector<std::string> lines_;
  render::CameraOptions camera_;
  std::unique_ptr<render::Renderer> renderer_;
  std::unique_ptr<render::FrameRecorder> recorder_;
  std::unique_ptr<render::PngSequenceWriter> pngs_;
  std::unique_ptr<render::VideoWriter> video_;
  std::unique_ptr<render::Progress> progress_;
  LastFrame last_frame_;
  std::vector<render::ForceSample> forces_;
  const StatementTracker* tracker_ = nullptr;
  std::optional<Eigen::Vector3d> focus_;
  double focus_time_s_ = -1e300;
  render::RenderSnapshot last_;
};

json TerminationsJson(const std::vector<Termination>& ts) {
  json a = json::array();
  for (Termination t : ts) a.push_back(ToString(t));
  return a;
}

json VerdictsJson(const std::vector<ContactVerdict>& vs) {
  json a = json::array();
  for (const ContactVerdict& v : vs) {
    a.push_back({{"a", v.a}, {"b", v.b}, {"desired", v.desired}, {"prediction", v.prediction}});
  }
  return a;
}

json ResultJson(const RunRequest& req, const RunOutcome& o, const Predictions& predictions) {
  json r;
  const bool finished = o.program.status == llama::RunResult::Status::kFinished;
  r["success"] = finished && o.goal_met.value_or(true);
  r["goal_met"] = o.goal_met ? json(*o.goal_met) : json();
  r["goal"] = o.goal_explanation;
  r["validation_passed"] = o.validation.passed();
  r["seed"] = req.seed;
  r["noise"] = req.noise;
  r["faults"] = req.faults;
  r["scenario"] = req.scenario_path;
  r["program"] = req.program_path;
  r["predictions"] = req.predictions_path.empty() ? json() : json(req.predictions_path);
  if (finished) {
    r["error"] = json();
  } else {
    r["error"] = {
        {"message", o.program.message},
        {"file", o.program.where.file},
        {"line", o.program.where.line},
        {"col", o.program.where.col},
        {"kind", o.program.status == llama::RunResult::Status::kRaised ? "raised" : "fault"}};
  }
  r["contacts"] = {{"predicted", o.validation.predicted},   {"observed", o.validation.observed},
                   {"matched", o.validation.matched},       {"standing", o.validation.standing},
                   {"unexpected", o.validation.unexpected}, {"missed", o.validation.missed}};
  r["sim_time_s"] = o.sim_time_s;
  r["wall_time_s"] = o.wall_time_s;
  r["frames"] = o.frames;
  json motions = json::array();
  for (const MotionValidation& m : o.validation.motions) {
    json predicted;
    if (const PredictedMotion* pm = predictions.Find(m.source.line, m.source.col)) {
      json contacts = json::array();
      for (const PredictedContact& c : pm->contacts) {
        contacts.push_back({{"a", c.a},
                            {"b", c.b},
                            {"axis", std::string(ToString(c.axis))},
                            {"min", c.min},
                            {"max", c.max},
                            {"desired", c.desired}});
      }
      json standing = json::array();
      for (const auto& [a, b] : pm->standing) standing.push_back(json::array({a, b}));
      predicted = {{"step", pm->step},
                   {"termination", TerminationsJson(pm->expected)},
                   {"contacts", contacts},
                   {"standing", standing}};
    }
    json observed_contacts = json::array();
    for (const ContactVerdict& v : m.matched) observed_contacts.push_back({{"a", v.a}, {"b", v.b}});
    for (const ContactVerdict& v : m.standing)
      observed_contacts.push_back({{"a", v.a}, {"b", v.b}});
    for (const ContactVerdict& v : m.unexpected) {
      observed_contacts.push_back({{"a", v.a}, {"b", v.b}});
    }
    motions.push_back(
        {{"index", m.index},
         {"line", m.source.line},
         {"col", m.source.col},
         {"statement", m.statement},
         {"predicted", predicted},
         {"prelude_of", m.prelude_of_line > 0 ? json(m.prelude_of_line) : json(nullptr)},
         {"observed", {{"termination", ToString(m.observed)}, {"contacts", observed_contacts}}},
         {"termination_ok", m.termination_ok},
         {"matched", VerdictsJson(m.matched)},
         {"standing", VerdictsJson(m.standing)},
         {"unexpected", VerdictsJson(m.unexpected)},
         {"missed", VerdictsJson(m.missed)}});
  }
  r["motions"] = motions;
  return r;
}

std::string JoinTerminations(const std::vector<Termination>& ts) {
  std::string s;
  for (Termination t : ts) s += (s.empty() ? "" : "|") + std::string(ToString(t));
  return s;
}

render::ReportData MakeReport(const RunRequest& req, const Scenario& scenario, const RunOutcome& o,
                              const Predictions& predictions,
                              const std::map<int, std::string>& keyframes,
                              const std::vector<render::ForceSample>& forces) {
  render::ReportData d;
  d.title = fmt::format("lama run: {} (seed {})", scenario.name, req.seed);
  const bool finished = o.program.status == llama::RunResult::Status::kFinished;
  d.success = o.exit_code == 0;
  d.summary = {
      {"scenario", req.scenario_path},
      {"program", req.program_path},
      {"predictions", req.predictions_path.empty() ? "none" : req.predictions_path},
      {"seed", std::to_string(req.seed)},
      {"noise", req.noise ? "on" : "off"},
      {"faults", req.faults.empty() ? "none" : fmt::format("{}", fmt::join(req.faults, ", "))},
      {"program outcome",
       finished ? "finished"
                : "stopped at " + o.program.where.ToString() + ": " + o.program.message},
      {"goal", (o.goal_met ? (*o.goal_met ? "met: " : "NOT met: ") : "") + o.goal_explanation},
      {"validation",
       fmt::format("{}: {} predicted, {} observed, {} matched, {} standing, {} unexpected, {} "
                   "missed",
                   o.validation.passed() ? "passed" : "FAILED", o.validation.predicted,
                   o.validation.observed, o.validation.matched, o.validation.standing,
                   o.validation.unexpected, o.validation.missed)},
      {"time", fmt::format("{:.3f} s simulated in {:.3f} s wall", o.sim_time_s, o.wall_time_s)},
  };
  if (!req.plan_text.empty()) {
    d.plan = req.plan_text;
  } else if (scenario.plan) {
    for (const AssemblyStep& step : *scenario.plan) d.plan += step.form.ToString() + "\n";
  }
  d.program = ReadLines(req.program_path);
  if (o.program.status == llama::RunResult::Status::kRaised) {
    d.error_line = o.program.where.line;
    d.error_message = o.program.message;
  }
  for (std::size_t i = 0; i < o.records.size() && i < o.validation.motions.size(); ++i) {
    const llama::MotionRecord& rec = o.records[i];
    const MotionValidation& mv = o.validation.motions[i];
    render::ReportMotion m;
    m.index = rec.index;
    m.line = rec.source.line;
    m.col = rec.source.col;
    m.start_s = rec.result.start_time_s;
    m.end_s = rec.result.end_time_s;
    m.statement = rec.statement;
    if (const PredictedMotion* pm = predictions.Find(rec.source.line, rec.source.col)) {
      m.step = pm->step;
      m.expected = JoinTerminations(pm->expected);
      if (m.expected.empty()) m.expected = "any";
    }
    m.observed = ToString(mv.observed);
    m.termination_ok = mv.termination_ok;
    auto first_time = [&](const std::string& a, const std::string& b) {
      for (const ObservedContact& c : rec.contacts) {
        if (c.a == a && c.b == b) return c.first_time_s;
      }
      return m.end_s;
    };
    for (const ContactVerdict& v : mv.matched) {
      m.contacts.push_back({v.a, v.b, first_time(v.a, v.b), "matched"});
    }
    for (const ContactVerdict& v : mv.standing) {
      m.contacts.push_back({v.a, v.b, first_time(v.a, v.b), "standing"});
    }
    for (const ContactVerdict& v : mv.unexpected) {
      m.contacts.push_back({v.a, v.b, first_time(v.a, v.b), "unexpected"});
    }
    for (const ContactVerdict& v : mv.missed) m.contacts.push_back({v.a, v.b, m.end_s, "missed"});
    if (auto it = keyframes.find(rec.index); it != keyframes.end()) m.keyframe = it->second;
    d.motions.push_back(std::move(m));
  }
  d.forces = forces;
  if (req.render.video) d.video = "video.mp4";
  return d;
}

}  // namespace

void InjectFault(const std::string& fault, SimulationOptions* options) {
  const std::size_t colon = fault.find(':');
  if (colon == std::string::npos) {
    throw InputError(kInject, "'" + fault +
                                  "': expected KIND:ARGUMENT with KIND offset, missing, grip or "
                                  "friction");
  }
  const std::string kind = ToLower(fault.substr(0, colon));
  const std::string arg = fault.substr(colon + 1);
  if (kind == "offset") {
    const std::size_t eq = arg.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw InputError(kInject, "'" + fault + "': expected offset:PART=DX,DY,DZ (inches)");
    }
    PartOffsetFault f;
    f.part = ToUpper(arg.substr(0, eq));
    std::stringstream in(arg.substr(eq + 1));
    std::vector<double> v;
    for (std::string item; std::getline(in, item, ',');) {
      std::size_t used = 0;
      double d = 0.0;
      try {
        d = std::stod(item, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != item.size() || !std::isfinite(d)) {
        throw InputError(kInject, "'" + fault + "': '" + item + "' is not a number (inches)");
      }
      v.push_back(d);
    }
    if (v.size() != 3) {
      throw InputError(kInject, "'" + fault + "': expected three offsets DX,DY,DZ (inches)");
    }
    f.offset_T = Eigen::Vector3d(v[0], v[1], v[2]);
    options->part_offsets.push_back(f);
  } else if (kind == "missing") {
    if (arg.empty()) throw InputError(kInject, "'" + fault + "': expected missing:PART");
    options->missing_parts.push_back(ToUpper(arg));
  } else if (kind == "grip") {
    options->grip_scale = ParseFactor(arg, fault);
  } else if (kind == "friction") {
    options->friction_scale = ParseFactor(arg, fault);
  } else {
    throw InputError(
        kInject, "'" + fault + "': unknown fault '" + kind + "' (offset, missing, grip, friction)");
  }
}

RunOutcome ExecuteRun(const RunRequest& req, const std::string& out_dir) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::shared_ptr<const Scenario> loaded =
      req.scenario
          ? req.scenario
          : std::make_shared<const Scenario>(spatial::LoadClearScenario(req.scenario_path));
  const Scenario& scenario = *loaded;
  llama::ParameterTable params = llama::ParameterTable::FromRobot(scenario.robot);
  for (const std::string& p : req.params) params.SetFromAssignment(p, SourceLocation{"--param"});

  SimulationOptions sim;
  sim.seed = req.seed;
  sim.noise = req.noise;
  for (const std::string& f : req.faults) InjectFault(f, &sim);
  if (req.configure_simulation) req.configure_simulation(&sim);

  Predictions predictions;
  if (!req.predictions_path.empty()) predictions = LoadPredictions(req.predictions_path);

  llama::CheckResult checked = llama::ReadAndCheckFile(req.program_path, scenario.robot, params);
  if (!checked.ok()) {
    const llama::Diagnostic& d = checked.errors.front();
    for (std::size_t i = 1; i < checked.errors.size(); ++i) {
      std::cerr << checked.errors[i].ToString() << "\n";
    }
    throw InputError(d.where, d.message);
  }
  if (!req.predictions_path.empty()) {
    CheckPredictionsFit(predictions, req.predictions_path, req.program_path, scenario.scene);
  }

  std::unique_ptr<FrameProducer> frames;
  const bool rendering = req.render.frames || req.render.video;
  if (rendering) {
    fs::create_directories(out_dir);
    frames =
        std::make_unique<FrameProducer>(scenario, req.render, out_dir, ReadLines(req.program_path));
    // Every frame's step, and at least 200 wrist samples a second for the force plot.
    const double dt = sim.world.time_step_s;
    const int per_frame = static_cast<int>(std::floor(1.0 / (req.render.fps * dt)));
    const int per_sample = static_cast<int>(std::floor(1.0 / (200.0 * dt)));
    sim.snapshot_every_steps = std::max(1, std::min(per_frame, per_sample));
    FrameProducer* f = frames.get();
    sim.on_snapshot = [f](const WorldSnapshot& w) { f->Offer(w); };
  }

  std::unique_ptr<SimulatedLittleRobot> robot = MakeSimulatedLittleRobot(scenario, sim);
  StatementTracker tracked(*robot);
  if (frames) frames->set_tracker(&tracked);
  CollectingSink sink(scenario.robot);
  std::map<int, std::string> keyframes;
  if (frames) {
    FrameProducer* f = frames.get();
    sink.on_motion_end = [f, &keyframes, &out_dir](int index) {
      keyframes[index] = f->SaveKeyFrame(out_dir, index);
    };
  }

  RunOutcome o;
  o.program = llama::RunProgram(*checked.program, tracked, params, &sink);
  o.sim_time_s = robot->TimeSeconds();
  {
    const physics::PhysicsWorld::Stats st = robot->world().stats();
    o.steps = st.steps;
    o.step_wall_s = st.step_wall_s;
    o.busy_steps = st.busy_steps;
    o.busy_wall_s = st.busy_wall_s;
  }
  if (frames) o.frames = frames->Finish();
  if (!scenario.goal.empty()) {
    const GoalResult goal = EvaluateGoals(scenario.goal, scenario.scene, robot->PartPoses());
    o.goal_met = goal.met;
    o.goal_explanation = goal.explanation;
  } else {
    o.goal_explanation = "the scenario has no goal";
  }
  o.validation = Validate(predictions, sink.records(), req.contact_tolerance);
  o.records = std::move(sink.records());
  o.trace_jsonl = sink.text();
  o.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const bool finished = o.program.status == llama::RunResult::Status::kFinished;
  // Without a goal in the scenario there is nothing to meet: the program and the validation decide.
  o.exit_code = finished && o.goal_met.value_or(true) && o.validation.passed() ? 0 : 1;
  o.result = ResultJson(req, o, predictions);
  if (frames) o.report = MakeReport(req, scenario, o, predictions, keyframes, frames->forces());
  return o;
}

void WriteRunFiles(const RunRequest& req, const RunOutcome& o, const std::string& dir) {
  fs::create_directories(dir);
  auto copy = [&](const std::string& from, const char* name) {
    std::ifstream in(from, std::ios::binary);
    std::stringstream buffer;
    buffer << in.rdbuf();
    WriteFileAtomically((fs::path(dir) / name).string(), buffer.str());
  };
  copy(req.program_path, "program.llama");
  if (!req.predictions_path.empty()) copy(req.predictions_path, "predictions.json");
  WriteFileAtomically((fs::path(dir) / "trace.jsonl").string(), o.trace_jsonl);
  WriteFileAtomically((fs::path(dir) / "result.json").string(), o.result.dump(2) + "\n");
  if (o.report) render::WriteReport(*o.report, dir);
}

std::string ValidationTable(const RunOutcome& o) {
  std::string out =
      fmt::format("{:>3}  {:<9} {:<16} {:>7} {:>8} {:>10} {:>7}  {}\n", "#", "line:col",
                  "termination", "matched", "standing", "unexpected", "missed", "statement");
  for (const MotionValidation& m : o.validation.motions) {
    std::string term = ToString(m.observed);
    if (m.predicted && !m.termination_ok) {
      std::string want;
      for (Termination t : m.expected) want += (want.empty() ? "" : "|") + std::string(ToString(t));
      term += " (want " + want + ")";
    }
    std::string statement =
        m.statement.size() > 60 ? m.statement.substr(0, 57) + "..." : m.statement;
    const std::string tag = m.predicted ? ""
                            : m.prelude_of_line > 0
                                ? fmt::format("(prelude of {}) ", m.prelude_of_line)
                                : "(unpredicted) ";
    out += fmt::format("{:>3}  {:<9} {:<16} {:>7} {:>8} {:>10} {:>7}  {}{}\n", m.index,
                       fmt::format("{}:{}", m.source.line, m.source.col), term, m.matched.size(),
                       m.standing.size(), m.unexpected.size(), m.missed.size(), tag, statement);
    for (const ContactVerdict& v : m.unexpected) {
      out += fmt::format("       unexpected: {} - {}\n", v.a, v.b);
    }
    for (const ContactVerdict& v : m.missed) {
      out += fmt::format("       missed:     {} - {}\n", v.a, v.b);
    }
  }
  return out;
}

}  // namespace lama::cli
