#pragma once
// Running a Monte-Carlo study (issue #10): every trial is one `lama run` (cli/run_pipeline.h) in
// the trial's world (varied_parameter.h) with the trial's seed, recorded in the trial store as it
// finishes; the results are exported from the store at the end (export.h).
//
// Parallelism is across trials, in worker processes rather than threads: Bullet keeps contact
// settings in process-wide globals (gContactBreakingThreshold, which engine/physics sets before
// every step from the world's fastest body), so two worlds stepping at once in one process would
// race on it and the results would depend on the timing. Each worker is a fork()ed copy that runs
// its share of the pending trials and writes each one to the store; the parent shows progress.
//
// The plan seam: a ProgramSource gives each arm's program. When nothing varies the geometry it is
// asked once per arm (plan and compile once); when a trial's parts differ (clearance) it is asked
// for every trial with that trial's world (re-plan per trial). GivenPrograms is the arms' program
// files; `lama montecarlo` (cli/cmd_montecarlo.cc) compiles the plan for an arm without one.

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "montecarlo/study.h"
#include "montecarlo/trial_store.h"

namespace lama::montecarlo {

// What one trial executes.
struct TrialProgram {
  std::string program_path;
  std::string predictions_path;  // empty: none
  // How the program's file is named in the trials' locations (trials.csv, summary.json): a
  // program the source wrote in the run's directory by its path relative to it, so that the
  // locations are the same whatever --jobs, --out or the shards. Empty: program_path.
  std::string location_name;
};

// Where a ProgramSource writes the programs it makes, relative to the run's directory (DIR):
// `lama merge` copies it from every shard, so the locations resolve in the merged directory too.
inline constexpr const char* kCompiledDir = "compiled";

class ProgramSource {
 public:
  virtual ~ProgramSource() = default;
  // The program of `arm` for the world `scenario`. Files the source writes go to
  // `run_dir`/kCompiledDir, named by their contents: workers asking for the same program at once
  // write the same bytes (each whole, by rename). Throws InputError / InfeasibleError.
  virtual TrialProgram Program(const Arm& arm, const Scenario& scenario,
                               const std::string& run_dir) = 0;
  // For summaries: "given programs", "lama compile", ...
  virtual std::string Describe() const = 0;
};

// Each arm's own program file. An arm without one needs the planner: InfeasibleError (exit 3).
class GivenPrograms : public ProgramSource {
 public:
  TrialProgram Program(const Arm& arm, const Scenario& scenario,
                       const std::string& run_dir) override;
  std::string Describe() const override { return "the arms' program files"; }
};

// Runs one trial (in the calling process).
TrialRecord RunTrial(const Study& study, const TrialSpec& spec, const TrialProgram& program);

struct Shard {
  int index = 0;  // K, 0-based
  int count = 1;  // N
  bool Has(std::int64_t trial) const { return trial % count == index; }
  std::string ToString() const;  // "K/N", or "" for 1 shard
};
// Parses "K/N" (0 <= K < N); InputError at --shard otherwise.
Shard ParseShard(const std::string& text);

struct RunOptions {
  std::string out_dir = "montecarlo_out";
  int jobs = 0;  // worker processes; 0: every core
  Shard shard;
  bool progress = true;  // on stderr: a bar on a terminal, plain lines otherwise
};

struct RunReport {
  std::int64_t expected = 0;  // trials of the shard
  std::int64_t already = 0;   // recorded before this invocation (a resumed run)
  std::int64_t ran = 0;       // run now
  int jobs = 0;
  double elapsed_s = 0.0;
  nlohmann::json summary;
};

// Runs the shard's pending trials, then writes DIR/trials.csv, summary.json and report.html.
// Throws InputError (bad study, a store of another run in DIR), InfeasibleError (no program).
RunReport RunStudy(const Study& study, ProgramSource& programs, const RunOptions& options);

// lama merge: the shards' stores (DIR/trials.db of each) combined into OUT/trials.db and exported
// as a single run would be; their compiled programs (DIR/compiled/) are copied to OUT/compiled/.
// InputError when the stores are of different runs, overlap in shard, or leave trials out.
nlohmann::json MergeRuns(const std::vector<std::string>& dirs, const std::string& out_dir);

}  // namespace lama::montecarlo
