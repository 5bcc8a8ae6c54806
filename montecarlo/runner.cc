#include "montecarlo/runner.h"

#include <fmt/format.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <thread>

#include "cli/run_pipeline.h"
#include "engine/common/error.h"
#include "engine/common/text.h"
#include "llama_runtime/checker.h"
#include "llama_runtime/predictions.h"
#include "montecarlo/export.h"
#include "renders/progress.h"

namespace lama::montecarlo {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

std::string SourceLine(const std::string& path, int line) {
  std::ifstream in(path);
  std::string text;
  for (int i = 1; std::getline(in, text); ++i) {
    if (i == line) {
      text = Trim(text);
      return text.size() > 100 ? text.substr(0, 97) + "..." : text;
    }
  }
  return "";
}

std::string StorePath(const std::string& dir) { return (fs::path(dir) / "trials.db").string(); }

// Each arm's program, asked for once (plan once) or per trial (re-plan, when geometry varies).
class ArmPrograms {
 public:
  ArmPrograms(const Study& study, ProgramSource& source, std::string run_dir)
      : study_(study), source_(source), run_dir_(std::move(run_dir)) {}
  TrialProgram For(int arm, const Scenario& world) {
    const Arm& a = study_.arms[static_cast<std::size_t>(arm)];
    if (study_.varies_geometry()) return source_.Program(a, world, run_dir_);
    auto it = once_.find(arm);
    if (it == once_.end()) it = once_.emplace(arm, source_.Program(a, world, run_dir_)).first;
    return it->second;
  }

 private:
  const Study& study_;
  ProgramSource& source_;
  std::string run_dir_;
  std::map<int, TrialProgram> once_;
};

TrialRecord RunTrialIn(const Study& study, const TrialSpec& spec, const TrialWorld& world,
                       const TrialProgram& program) {
  TrialRecord r;
  r.trial = spec.index;
  r.arm = study.arms[static_cast<std::size_t>(spec.arm)].name;
  r.cell = spec.cell;
  r.replicate = spec.replicate;
  r.seed = spec.seed;
  r.values = spec.values;
  cli::RunRequest req;
  req.scenario_path = study.scenario_path;
  req.program_path = program.program_path;
  req.predictions_path = program.predictions_path;
  req.seed = spec.seed;
  req.noise = true;
  req.render.progress = false;
  req.scenario = world.scenario;
  req.configure_simulation = [&world](SimulationOptions* o) { world.Configure(o); };
  const auto t0 = Clock::now();
  try {
    const cli::RunOutcome o = cli::ExecuteRun(req, "");
    r.success = o.result.value("success", false);
    r.goal_met = o.goal_met;
    if (o.program.status != llama::RunResult::Status::kFinished) {
      r.failing_statement = SourceLine(program.program_path, o.program.where.line);
      SourceLocation where = o.program.where;
      if (!program.location_name.empty() && where.file == program.program_path) {
        where.file = program.location_name;
      }
      r.location = where.ToString();
      r.message = o.program.message;
    } else if (!r.success) {
      r.failing_statement = "(goal)";
      r.location = world.scenario->goal.empty() ? study.scenario_path
                                                : world.scenario->goal.front().loc.ToString();
      r.message = o.goal_explanation;
    }
    if (!o.records.empty()) r.termination = ToString(o.records.back().result.termination);
    r.predicted = o.validation.predicted;
    r.observed = o.validation.observed;
    r.matched = o.validation.matched;
    r.unexpected = o.validation.unexpected;
    r.missed = o.validation.missed;
    r.sim_time_s = o.sim_time_s;
  } catch (const InputError&) {
    throw;  // the study is wrong, not the trial
  } catch (const InfeasibleError&) {
    throw;
  } catch (const std::exception& e) {
    // A bug met by this trial's draws: recorded (and counted as a failure) rather than losing
    // the run; summary.json lists it under failures.
    r.success = false;
    r.failing_statement = "(internal error)";
    r.location = "lama";
    r.message = e.what();
  }
  r.wall_time_s = Seconds(t0);
  return r;
}

// Runs `mine` and records each; the body of a worker process (or of the parent with one job).
void Work(const Study& study, ProgramSource& source, const std::vector<std::int64_t>& mine,
          TrialStore& store, const std::string& run_dir, const std::function<void()>& after) {
  ArmPrograms programs(study, source, run_dir);
  for (std::int64_t index : mine) {
    const TrialSpec spec = MakeTrial(study, index);
    const TrialWorld world = MakeTrialWorld(study.scenario, spec.values);
    store.Insert(RunTrialIn(study, spec, world, programs.For(spec.arm, *world.scenario)));
    if (after) after();
  }
}

// Exit codes of a worker, as lama's.
int WorkerMain(const Study& study, ProgramSource& source, const std::vector<std::int64_t>& mine,
               const RunOptions& options) {
  try {
    TrialStore store =
        TrialStore::Open(StorePath(options.out_dir), Fingerprint(study), options.shard.ToString());
    Work(study, source, mine, store, options.out_dir, nullptr);
    return 0;
  } catch (const InputError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  } catch (const InfeasibleError& e) {
    std::cerr << "lama: infeasible: " << e.what() << "\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "lama: worker error: " << e.what() << "\n";
    return 1;
  }
}

std::string Bar(std::int64_t done, std::int64_t total, double elapsed_s) {
  constexpr int kWidth = 24;
  const int filled = total > 0 ? static_cast<int>(kWidth * done / total) : 0;
  const double rate = elapsed_s > 0 ? done / elapsed_s : 0;
  std::string eta = "-";
  if (rate > 0) {
    const int s = static_cast<int>((total - done) / rate + 0.5);
    eta = fmt::format("{}:{:02d}", s / 60, s % 60);
  }
  return fmt::format("[{}{}] {:.2f} trials/s, ETA {}", std::string(filled, '#'),
                     std::string(kWidth - filled, '.'), rate, eta);
}

// Checks what every trial will need once, before any worker starts: each arm's program (read and
// checked against the robot) and its predictions.
void Preflight(const Study& study, ProgramSource& source, const std::string& run_dir) {
  if (study.arms.empty()) throw InputError(SourceLocation{study.file}, "the study has no arm");
  llama::ParameterTable params = llama::ParameterTable::FromRobot(study.scenario->robot);
  for (const Arm& arm : study.arms) {
    const TrialProgram p = source.Program(arm, *study.scenario, run_dir);
    llama::CheckResult checked =
        llama::ReadAndCheckFile(p.program_path, study.scenario->robot, params);
    if (!checked.ok()) {
      throw InputError(checked.errors.front().where, checked.errors.front().message);
    }
    if (!p.predictions_path.empty()) {
      CheckPredictionsFit(LoadPredictions(p.predictions_path), p.predictions_path, p.program_path,
                          study.scenario->scene);
    }
  }
}

}  // namespace

TrialProgram GivenPrograms::Program(const Arm& arm, const Scenario& scenario,
                                    const std::string& /*run_dir*/) {
  if (arm.program_path.empty()) {
    throw InfeasibleError(fmt::format(
        "{}: arm '{}' has no program: compiling the scenario's plan needs the feedback planner "
        "(lama compile, issue #7); give --program FILE or the arm's program:",
        scenario.file, arm.name));
  }
  return TrialProgram{arm.program_path, arm.predictions_path, ""};
}

TrialRecord RunTrial(const Study& study, const TrialSpec& spec, const TrialProgram& program) {
  const TrialWorld world = MakeTrialWorld(study.scenario, spec.values);
  return RunTrialIn(study, spec, world, program);
}

std::string Shard::ToString() const { return count == 1 ? "" : fmt::format("{}/{}", index, count); }

Shard ParseShard(const std::string& text) {
  const SourceLocation where{"--shard"};
  const std::size_t slash = text.find('/');
  auto number = [&](const std::string& s) {
    std::size_t used = 0;
    long v = -1;
    try {
      v = std::stol(s, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != s.size()) {
      throw InputError(where, "expected K/N (0 <= K < N), got '" + text + "'");
    }
    return v;
  };
  if (slash == std::string::npos) {
    throw InputError(where, "expected K/N (0 <= K < N), got '" + text + "'");
  }
  const long k = number(text.substr(0, slash));
  const long n = number(text.substr(slash + 1));
  if (n < 1 || k < 0 || k >= n || n > 1'000'000) {
    throw InputError(where, "expected K/N with 0 <= K < N, got '" + text + "'");
  }
  return Shard{static_cast<int>(k), static_cast<int>(n)};
}

namespace {
RunReport RunStudyIn(const Study& study, ProgramSource& source, const RunOptions& options);
}  // namespace

// A run refused for bad input before any trial finished leaves no trial store behind (it would
// hold the refused run's fingerprint, and the corrected run would be refused as "a different
// run"); a store that was there before, or holds trials, stays.
RunReport RunStudy(const Study& study, ProgramSource& source, const RunOptions& options) {
  const std::string store = StorePath(options.out_dir);
  const bool fresh = !fs::exists(store);
  try {
    return RunStudyIn(study, source, options);
  } catch (const InputError&) {
    if (fresh && fs::exists(store)) {
      bool empty = false;
      try {
        empty = TrialStore::OpenExisting(store).FinishedTrials().empty();
      } catch (const std::exception&) {
      }
      if (empty) {
        for (const std::string& f : {store, store + "-wal", store + "-shm"}) fs::remove(f);
      }
    }
    throw;
  }
}

namespace {
RunReport RunStudyIn(const Study& study, ProgramSource& source, const RunOptions& options) {
  const auto t0 = Clock::now();
  fs::create_directories(options.out_dir);
  Preflight(study, source, options.out_dir);
  const std::string fingerprint = Fingerprint(study);
  const std::string shard = options.shard.ToString();

  RunReport report;
  std::vector<std::int64_t> pending;
  {
    TrialStore store = TrialStore::Open(StorePath(options.out_dir), fingerprint, shard);
    const std::set<std::int64_t> finished = store.FinishedTrials();
    for (std::int64_t i = 0; i < study.total_trials(); ++i) {
      if (!options.shard.Has(i)) continue;
      ++report.expected;
      if (finished.contains(i)) {
        ++report.already;
      } else {
        pending.push_back(i);
      }
    }
  }
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  report.jobs = static_cast<int>(
      std::min<std::int64_t>(options.jobs > 0 ? options.jobs : cores,
                             std::max<std::int64_t>(1, static_cast<std::int64_t>(pending.size()))));
  std::unique_ptr<render::Progress> progress;
  if (options.progress && !pending.empty()) {
    progress = std::make_unique<render::Progress>(
        std::cerr, render::Progress::IsTerminal(stderr),
        report.already > 0 ? fmt::format("trials (resumed after {})", report.already) : "trials",
        static_cast<int>(pending.size()));
  }
  auto update = [&](std::int64_t done) {
    if (progress) {
      progress->Update(static_cast<int>(done),
                       Bar(done, static_cast<std::int64_t>(pending.size()), Seconds(t0)));
    }
  };

  if (!pending.empty() && report.jobs == 1) {
    TrialStore store = TrialStore::Open(StorePath(options.out_dir), fingerprint, shard);
    std::int64_t done = 0;
    Work(study, source, pending, store, options.out_dir, [&] { update(++done); });
  } else if (!pending.empty()) {
    std::cout.flush();
    std::cerr.flush();
    std::fflush(nullptr);
    const pid_t parent = getpid();
    std::vector<pid_t> workers;
    for (int w = 0; w < report.jobs; ++w) {
      std::vector<std::int64_t> mine;
      for (std::size_t i = static_cast<std::size_t>(w); i < pending.size();
           i += static_cast<std::size_t>(report.jobs)) {
        mine.push_back(pending[i]);
      }
      const pid_t pid = fork();
      if (pid < 0) {
        for (pid_t p : workers) kill(p, SIGKILL);
        throw std::runtime_error("fork failed: cannot start a worker");
      }
      if (pid == 0) {
        // A worker dies with its parent (killed or interrupted), so that a rerun never races an
        // orphan for the same trials.
        prctl(PR_SET_PDEATHSIG, SIGKILL);
        if (getppid() != parent) _exit(1);
        const int rc = WorkerMain(study, source, mine, options);
        std::cerr.flush();
        _exit(rc);
      }
      workers.push_back(pid);
    }
    TrialStore watch = TrialStore::Open(StorePath(options.out_dir), fingerprint, shard);
    int failed_code = 0;
    std::size_t running = workers.size();
    while (running > 0) {
      for (pid_t& pid : workers) {
        if (pid <= 0) continue;
        int status = 0;
        if (waitpid(pid, &status, WNOHANG) != pid) continue;
        pid = 0;
        --running;
        const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        if (code != 0 && failed_code == 0) {
          failed_code = code;
          for (pid_t other : workers) {
            if (other > 0) kill(other, SIGTERM);
          }
        }
      }
      update(watch.Count() - report.already);
      if (running > 0) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    if (failed_code == 2) {
      throw InputError(SourceLocation{options.out_dir}, "a worker stopped on bad input (above)");
    }
    if (failed_code == 3) throw InfeasibleError("a worker found no program (above)");
    if (failed_code != 0) {
      throw std::runtime_error(fmt::format(
          "a worker stopped (code {}); the finished trials are kept in {}: run the same command "
          "again to resume",
          failed_code, StorePath(options.out_dir)));
    }
  }
  TrialStore store = TrialStore::Open(StorePath(options.out_dir), fingerprint, shard);
  report.ran = store.Count() - report.already;
  report.elapsed_s = Seconds(t0);
  if (report.ran > 0)
    store.AddSession(SessionRecord{shard, report.jobs, report.ran, report.elapsed_s});
  if (progress) {
    progress->Finish(fmt::format("{} trials in {:.1f} s with {} job{}", report.ran,
                                 report.elapsed_s, report.jobs, report.jobs == 1 ? "" : "s"));
  }
  report.summary = ExportResults(store, report.expected, options.out_dir);
  report.summary["programs"] = source.Describe();
  return report;
}
}  // namespace

nlohmann::json MergeRuns(const std::vector<std::string>& dirs, const std::string& out_dir) {
  if (dirs.empty()) throw InputError(SourceLocation{"lama merge"}, "no directories to merge");
  std::string fingerprint;
  int count = 0;
  std::set<std::string> shards;
  std::map<std::int64_t, TrialRecord> trials;
  std::vector<SessionRecord> sessions;
  for (const std::string& dir : dirs) {
    const TrialStore store = TrialStore::OpenExisting(StorePath(dir));
    if (fingerprint.empty()) fingerprint = store.fingerprint();
    if (store.fingerprint() != fingerprint) {
      throw InputError(SourceLocation{StorePath(dir)},
                       "is a shard of a different run than " + StorePath(dirs.front()) +
                           " (other scenario, programs, seed, trials or distributions)");
    }
    const Shard shard = store.shard().empty() ? Shard{} : ParseShard(store.shard());
    if (count == 0) count = shard.count;
    if (shard.count != count) {
      const std::string what =
          store.shard().empty() ? "is a whole run, not a shard," : "is shard " + store.shard();
      throw InputError(SourceLocation{StorePath(dir)},
                       fmt::format("{} but the others are of {} shards", what, count));
    }
    if (!shards.insert(store.shard()).second && count > 1) {
      throw InputError(SourceLocation{StorePath(dir)},
                       "shard " + store.shard() + " is given twice");
    }
    for (TrialRecord& r : store.Trials()) trials.emplace(r.trial, std::move(r));
    for (const SessionRecord& s : store.Sessions()) sessions.push_back(s);
  }
  const nlohmann::json study = nlohmann::json::parse(fingerprint);
  std::int64_t cells = 1;
  for (const nlohmann::json& g : study.at("grid")) {
    cells *= static_cast<std::int64_t>(g.at("values").size());
  }
  const std::int64_t total = cells * static_cast<std::int64_t>(study.at("arms").size()) *
                             study.at("trials").get<std::int64_t>();
  std::int64_t missing = 0;
  for (std::int64_t i = 0; i < total; ++i) missing += trials.contains(i) ? 0 : 1;
  if (missing > 0) {
    throw InputError(SourceLocation{StorePath(dirs.front())},
                     fmt::format("the shards hold {} of the run's {} trials ({} missing: a shard "
                                 "is not given or not finished; rerun it to finish it)",
                                 total - missing, total, missing));
  }
  // The output may be a fresh directory or a merge of this same run, never a shard or another
  // run's results: those would be lost.
  const std::string target = StorePath(out_dir);
  std::error_code ec;
  for (const std::string& dir : dirs) {
    if (fs::equivalent(StorePath(dir), target, ec)) {
      throw InputError(SourceLocation{"--out"},
                       "'" + out_dir +
                           "' is one of the directories being "
                           "merged; give a new directory for the merged run");
    }
  }
  if (fs::exists(target)) {
    const TrialStore existing = TrialStore::OpenExisting(target);
    if (existing.fingerprint() != fingerprint || !existing.shard().empty()) {
      throw InputError(SourceLocation{target},
                       "holds the trials of another run or shard; lama merge does not overwrite "
                       "it: give a new directory for the merged run");
    }
  }
  fs::create_directories(out_dir);
  // Written beside the target and renamed into place: whole or not at all.
  const std::string temp = target + ".merging";
  for (const std::string& f : {temp, temp + "-wal", temp + "-shm"}) fs::remove(f);
  {
    TrialStore merged = TrialStore::Open(temp, fingerprint, "");
    std::vector<TrialRecord> all;
    all.reserve(trials.size());
    for (auto& [index, r] : trials) all.push_back(std::move(r));
    merged.InsertAll(all, sessions);
  }
  for (const std::string& f : {target + "-wal", target + "-shm"}) fs::remove(f);
  fs::rename(temp, target);
  // The programs the shards compiled, which their locations name (relative to the directory).
  for (const std::string& d : dirs) {
    const fs::path from = fs::path(d) / kCompiledDir;
    if (!fs::is_directory(from)) continue;
    fs::create_directories(fs::path(out_dir) / kCompiledDir);
    for (const fs::directory_entry& e : fs::directory_iterator(from)) {
      if (!e.is_regular_file()) continue;
      const fs::path to = fs::path(out_dir) / kCompiledDir / e.path().filename();
      if (fs::weakly_canonical(to) == fs::weakly_canonical(e.path())) continue;
      fs::copy_file(e.path(), to, fs::copy_options::overwrite_existing);
    }
  }
  const TrialStore merged = TrialStore::OpenExisting(target);
  nlohmann::json summary = ExportResults(merged, total, out_dir);
  summary["merged"] = static_cast<std::int64_t>(dirs.size());
  return summary;
}

}  // namespace lama::montecarlo
