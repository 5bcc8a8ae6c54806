// End-to-end tests of `lama montecarlo` and `lama merge` on the rod-on-pin scenario (issue #10):
// determinism across --jobs, resuming after kill -9, shards run as two local processes and merged,
// studies with arms, and bad input. Trial counts are small (a trial is about 0.35 s of CPU).

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <future>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "montecarlo/trial_store.h"
#include "tests/e2e/cli_runner.h"

namespace lama::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kScenario = "scenarios/rod_on_pin.yaml";
const std::string kForce = "scenarios/programs/rod_on_pin_force.llama";

std::string Out(const std::string& name) {
  const fs::path p = fs::path(LAMA_BINARY_DIR) / "tmp" / ("lama_mc_e2e_" + name);
  fs::remove_all(p);
  return p.string();
}

std::string Read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// summary.json without the figures that depend on the machine's speed.
json Deterministic(const std::string& dir) {
  json s = json::parse(Read(dir + "/summary.json"));
  for (const char* k : {"trials_per_s", "trials_per_s_per_core", "sessions"}) s.erase(k);
  return s;
}

// The base run: 8 trials of the force-feedback program with friction and force noise drawn.
std::vector<std::string> BaseArgs(const std::string& out, int jobs) {
  return {"montecarlo", kScenario,
          "--program",  kForce,
          "--trials",   "8",
          "--seed",     "5",
          "--jobs",     std::to_string(jobs),
          "--out",      out,
          "--vary",     "friction=uniform(0.7, 1.3)",
          "--vary",     "force-noise=normal(0.02, 0.005)"};
}

const std::string& ReferenceRun() {
  static const std::string dir = [] {
    // One per test process: ctest runs these tests in parallel processes.
    const std::string out = Out("reference_" + std::to_string(getpid()));
    const CliResult r = RunLama(BaseArgs(out, 2));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return out;
  }();
  return dir;
}

TEST(MonteCarloCli, WritesTrialsSummaryAndReport) {
  const std::string& dir = ReferenceRun();
  const std::string csv = Read(dir + "/trials.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 9);
  EXPECT_EQ(csv.substr(0, csv.find('\n'))
                .find("trial,arm,cell,replicate,seed,friction,force-noise,"
                      "success,goal_met,failing_statement"),
            0u)
      << csv;
  const json s = json::parse(Read(dir + "/summary.json"));
  EXPECT_EQ(s["trials"], 8);
  EXPECT_TRUE(s["complete"]);
  const double rate = s["success_rate"];
  EXPECT_EQ(rate, s["successes"].get<double>() / 8);
  EXPECT_LE(s["ci95"][0].get<double>(), rate);
  EXPECT_GE(s["ci95"][1].get<double>(), rate);
  // The force-feedback program meets the goal nearly always (19 of seeds 1..20,
  // scripts/rod_on_pin_study.sh).
  EXPECT_GE(s["successes"].get<int>(), 6) << s.dump(2);
  EXPECT_GT(s["trials_per_s"].get<double>(), 0.0);
  EXPECT_TRUE(s["contacts"].contains("precision"));
  EXPECT_EQ(s["arms"][0]["name"], "rod_on_pin_force");
  const std::string html = Read(dir + "/report.html");
  EXPECT_NE(html.find("<svg"), std::string::npos);
  EXPECT_NE(html.find("friction"), std::string::npos);
  EXPECT_TRUE(fs::is_regular_file(dir + "/trials.db"));
}

TEST(MonteCarloCli, SameSeedSameTrialsWhateverTheJobs) {
  const std::string one = Out("jobs1");
  const CliResult r = RunLama(BaseArgs(one, 1));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(Read(one + "/trials.csv"), Read(ReferenceRun() + "/trials.csv"));
  EXPECT_EQ(Deterministic(one), Deterministic(ReferenceRun()));
  // Run again on the finished store: nothing to do, the same files.
  const CliResult again = RunLama(BaseArgs(one, 2));
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.out.find("0 trials run now (8 recorded before)"), std::string::npos) << again.out;
  EXPECT_EQ(Read(one + "/trials.csv"), Read(ReferenceRun() + "/trials.csv"));
}

TEST(MonteCarloCli, KilledRunResumesToTheSameResults) {
  const std::string out = Out("killed");
  const std::vector<std::string> args = BaseArgs(out, 2);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    if (chdir(LAMA_SOURCE_DIR) != 0) _exit(127);
    std::vector<std::string> copy = args;
    std::string bin = LamaBinary();
    std::vector<char*> argv = {bin.data()};
    for (std::string& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (freopen("/dev/null", "w", stderr) == nullptr) _exit(127);
    execv(bin.c_str(), argv.data());
    _exit(127);
  }
  // Kill it (and so its workers) once a few trials are recorded, before all are.
  std::int64_t recorded = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (!fs::is_regular_file(out + "/trials.db")) continue;
    try {
      recorded = montecarlo::TrialStore::OpenExisting(out + "/trials.db").Count();
    } catch (const std::exception&) {
      continue;  // being created
    }
    if (recorded >= 3) break;
  }
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run ended before it was killed";
  ASSERT_GE(recorded, 3);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // the workers die with it
  const std::int64_t kept = montecarlo::TrialStore::OpenExisting(out + "/trials.db").Count();
  EXPECT_GE(kept, 3);
  EXPECT_LT(kept, 8);
  EXPECT_FALSE(fs::exists(out + "/trials.csv"));  // never a partial export
  EXPECT_FALSE(fs::exists(out + "/summary.json"));

  const CliResult r = RunLama(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find(std::to_string(8 - kept) + " trials run now (" + std::to_string(kept) +
                       " recorded before)"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(Read(out + "/trials.csv"), Read(ReferenceRun() + "/trials.csv"));
  EXPECT_EQ(Deterministic(out), Deterministic(ReferenceRun()));
}

TEST(MonteCarloCli, TwoLocalShardsMergeToTheSingleRun) {
  const std::string a = Out("shard0"), b = Out("shard1"), merged = Out("merged");
  auto shard = [](const std::string& out, const std::string& k) {
    std::vector<std::string> args = BaseArgs(out, 1);
    args.insert(args.end(), {"--shard", k + "/2"});
    return RunLama(args);
  };
  // Two processes at once, as two Slurm array tasks or two MPI ranks would run.
  auto first = std::async(std::launch::async, shard, a, "0");
  auto second = std::async(std::launch::async, shard, b, "1");
  const CliResult ra = first.get(), rb = second.get();
  ASSERT_EQ(ra.exit_code, 0) << ra.err;
  ASSERT_EQ(rb.exit_code, 0) << rb.err;
  EXPECT_EQ(json::parse(Read(a + "/summary.json"))["trials"], 4);

  // Incomplete: one shard alone.
  const CliResult partial = RunLama({"merge", a, "--out", merged});
  EXPECT_EQ(partial.exit_code, 2);
  EXPECT_NE(partial.err.find("4 missing"), std::string::npos) << partial.err;
  EXPECT_FALSE(fs::exists(merged + "/trials.csv"));

  const CliResult m = RunLama({"merge", a, b, "--out", merged});
  ASSERT_EQ(m.exit_code, 0) << m.err;
  EXPECT_EQ(Read(merged + "/trials.csv"), Read(ReferenceRun() + "/trials.csv"));
  EXPECT_EQ(Deterministic(merged), Deterministic(ReferenceRun()));
  EXPECT_NE(m.out.find("succeeded"), std::string::npos) << m.out;
  // Merged again into the same directory: the same files.
  ASSERT_EQ(RunLama({"merge", a, b, "--out", merged}).exit_code, 0);
  EXPECT_EQ(Read(merged + "/trials.csv"), Read(ReferenceRun() + "/trials.csv"));
  // Never into one of the shards (its trials would be lost), nor over another run.
  const std::string shard_store = Read(a + "/trials.csv");
  const CliResult into_shard = RunLama({"merge", a, b, "--out", a});
  EXPECT_EQ(into_shard.exit_code, 2);
  EXPECT_NE(into_shard.err.find("is one of the directories being merged"), std::string::npos)
      << into_shard.err;
  EXPECT_EQ(Read(a + "/trials.csv"), shard_store);
  // A whole run given with shards is named as such.
  const CliResult whole = RunLama({"merge", a, ReferenceRun(), "--out", Out("whole")});
  EXPECT_EQ(whole.exit_code, 2);
  EXPECT_NE(whole.err.find("is a whole run, not a shard, but the others are of 2 shards"),
            std::string::npos)
      << whole.err;

  // A shard of another run (other seed) does not merge.
  const std::string other = Out("other");
  std::vector<std::string> args = BaseArgs(other, 1);
  args[5] = "2";  // --trials
  args[7] = "6";  // --seed
  args.insert(args.end(), {"--shard", "1/2"});
  ASSERT_EQ(RunLama(args).exit_code, 0);
  const CliResult mixed = RunLama({"merge", a, other, "--out", Out("mixed")});
  EXPECT_EQ(mixed.exit_code, 2);
  EXPECT_NE(mixed.err.find("different run"), std::string::npos) << mixed.err;
  const std::string other_store = Read(other + "/trials.csv");
  const CliResult over_other = RunLama({"merge", a, b, "--out", other});
  EXPECT_EQ(over_other.exit_code, 2);
  EXPECT_NE(over_other.err.find("holds the trials of another run or shard"), std::string::npos)
      << over_other.err;
  EXPECT_EQ(Read(other + "/trials.csv"), other_store);
}

// A clearance that makes a hole wider than the solid it is cut from is refused (exit 2) as the
// scene loader refuses it, and the refused run leaves no trial store behind: the corrected run in
// the same directory is not taken for "a different run".
TEST(MonteCarloCli, ARefusedRunLeavesNoStore) {
  const std::string out = Out("refused");
  auto run = [&](const std::string& clearance) {
    return RunLama({"montecarlo", kScenario, "--program", kForce, "--trials", "2", "--jobs", "1",
                    "--out", out, "--vary", "clearance=fixed(" + clearance + ")"});
  };
  const CliResult bad = run("0.1");
  EXPECT_EQ(bad.exit_code, 2) << bad.err;
  EXPECT_NE(bad.err.find("is larger than its host PIN-END-CYL"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(out + "/trials.db"));
  const CliResult good = run("0.001");
  EXPECT_EQ(good.exit_code, 0) << good.err;
  EXPECT_TRUE(fs::exists(out + "/trials.csv"));
}

TEST(MonteCarloCli, StudyWithArmsAndGrid) {
  const std::string dir = Out("study");
  const std::string study = dir + "_study.yaml";
  std::ofstream(study) << "lama: study\nname: mini\nscenario: " << LAMA_SOURCE_DIR << "/"
                       << kScenario << "\nseed: 3\ntrials: 3\n"
                       << "grid: {accuracy: [0.005]}\narms:\n"
                       << "  - {name: force, program: " << LAMA_SOURCE_DIR << "/" << kForce
                       << "}\n  - {name: position, program: " << LAMA_SOURCE_DIR
                       << "/scenarios/programs/rod_on_pin_position.llama}\n";
  const CliResult r = RunLama({"montecarlo", "--study", study, "--jobs", "2", "--out", dir});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json s = json::parse(Read(dir + "/summary.json"));
  ASSERT_EQ(s["arms"].size(), 2u);
  EXPECT_EQ(s["arms"][0]["name"], "force");
  EXPECT_EQ(s["arms"][1]["name"], "position");
  EXPECT_EQ(s["arms"][1]["trials"], 3);
  EXPECT_TRUE(s["arms"][1]["ci95"].is_array());
  EXPECT_EQ(s["trials"], 6);
  // Position only fails where force feedback does not (0 of 20 seeds against 19 in issue #9).
  EXPECT_GT(s["arms"][0]["successes"].get<int>(), s["arms"][1]["successes"].get<int>());
  EXPECT_EQ(s["arms"][1]["successes"], 0);
  EXPECT_FALSE(s["failures"].empty());
  EXPECT_NE(r.out.find("arm position"), std::string::npos) << r.out;
  // The arms meet the same errors: replicate r of both arms has the same seed.
  const std::string csv = Read(dir + "/trials.csv");
  std::istringstream lines(csv);
  std::string line;
  std::vector<std::string> seeds;
  std::getline(lines, line);
  while (std::getline(lines, line)) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    for (std::string x; std::getline(ls, x, ',');) f.push_back(x);
    seeds.push_back(f.at(4));
  }
  ASSERT_EQ(seeds.size(), 6u);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(seeds[i], seeds[i + 3]);
}

TEST(MonteCarloCli, WithoutAProgramThePlanIsCompiledOnce) {
  const std::string out = Out("compiled");
  const CliResult r =
      RunLama({"montecarlo", kScenario, "--trials", "4", "--jobs", "2", "--out", out, "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json summary = json::parse(r.out);
  EXPECT_EQ(summary.at("trials").get<int>(), 4);
  EXPECT_GE(summary.at("successes").get<int>(), 2);  // 19 of 20 seeds in docs/run.md
  // One program for every worker: nothing varies the parts.
  int programs = 0;
  for (const auto& e : fs::directory_iterator(fs::path(out) / "compiled"))
    programs += e.path().extension() == ".llama" ? 1 : 0;
  EXPECT_EQ(programs, 1);
}

// A compiled arm's failures are located in its program relative to the run's directory
// (compiled/NAME.llama:LINE:COL), so trials.csv is the same whatever --jobs, --out or the shards,
// and the merged directory holds the program its locations name. The rod is placed 0.01-0.04 in
// off across the pin, beyond what the program allows for, so every trial fails at a check.
TEST(MonteCarloCli, CompiledProgramsAreLocatedRelativeToTheRunDirectory) {
  auto run = [](const std::string& out, int jobs, const std::string& shard) {
    std::vector<std::string> args = {
        "montecarlo", kScenario, "--trials", "4",
        "--seed",     "2",       "--jobs",   std::to_string(jobs),
        "--out",      out,       "--vary",   "offset.PISTON-ROD.y=uniform(0.01, 0.04)"};
    if (!shard.empty()) args.insert(args.end(), {"--shard", shard});
    return RunLama(args);
  };
  const std::string one = Out("located1"), two = Out("located2");
  ASSERT_EQ(run(one, 1, "").exit_code, 0);
  ASSERT_EQ(run(two, 2, "").exit_code, 0);
  const std::string csv = Read(one + "/trials.csv");
  EXPECT_EQ(csv, Read(two + "/trials.csv"));
  const json s = json::parse(Read(one + "/summary.json"));
  ASSERT_FALSE(s["failures"].empty()) << s.dump();
  const std::string location = s["failures"][0]["location"].get<std::string>();
  ASSERT_EQ(location.rfind("compiled/compiled_", 0), 0u) << location;
  EXPECT_EQ(csv.find(one), std::string::npos) << csv;  // no run directory in the CSV
  const std::string file = location.substr(0, location.find(':'));
  EXPECT_TRUE(fs::is_regular_file(fs::path(one) / file)) << file;

  const std::string a = Out("located_s0"), b = Out("located_s1"), merged = Out("located_m");
  ASSERT_EQ(run(a, 1, "0/2").exit_code, 0);
  ASSERT_EQ(run(b, 1, "1/2").exit_code, 0);
  ASSERT_EQ(RunLama({"merge", a, b, "--out", merged}).exit_code, 0);
  EXPECT_EQ(Read(merged + "/trials.csv"), csv);
  EXPECT_TRUE(fs::is_regular_file(fs::path(merged) / file)) << file;
}

TEST(MonteCarloCli, BadInputIsExit2WithAMessage) {
  const std::string out = Out("bad");
  auto run = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = {"montecarlo", kScenario, "--program", kForce,
                                     "--trials",   "1",       "--out",     out};
    args.insert(args.end(), extra.begin(), extra.end());
    return RunLama(args);
  };
  CliResult r = run({"--vary", "stiffness=fixed(1)"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--vary: error: unknown parameter 'stiffness'"), std::string::npos) << r.err;
  r = run({"--vary", "clearance=normal(0.001)"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("normal takes 2 numbers"), std::string::npos) << r.err;
  r = run({"--shard", "2/2"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--shard"), std::string::npos) << r.err;
  // No plan exists (tests/data/assembly: neither part can be held or clamped): exit 3.
  r = RunLama({"montecarlo", "tests/data/assembly/impossible.yaml", "--trials", "1", "--out",
               Out("impossible")});
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("no assembly plan exists"), std::string::npos) << r.err;
  r = RunLama({"montecarlo", kScenario, "--program", "tests/data/bad/nowhere.llama", "--out", out});
  EXPECT_EQ(r.exit_code, 2);
  // A directory holding another run is not overwritten.
  r = RunLama(BaseArgs(ReferenceRun(), 1));
  ASSERT_EQ(r.exit_code, 0);
  std::vector<std::string> changed = BaseArgs(ReferenceRun(), 1);
  changed[5] = "9";  // --trials
  r = RunLama(changed);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("different run"), std::string::npos) << r.err;
  r = RunLama({"merge", Out("nothing"), "--out", Out("nothing_merged")});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no trial store"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace lama::testing
