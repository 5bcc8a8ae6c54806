// Unit tests of the Monte-Carlo pieces (issue #10): the Wilson interval, seeds, distributions,
// trial layout, the trial world, study files, the trial store and the exports.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "engine/common/error.h"
#include "engine/constraints/goal.h"
#include "engine/model/loader.h"
#include "montecarlo/export.h"
#include "montecarlo/runner.h"
#include "montecarlo/study.h"
#include "montecarlo/trial_store.h"

namespace lama::montecarlo {
namespace {

namespace fs = std::filesystem;

const std::string kSource = LAMA_SOURCE_DIR;

std::shared_ptr<const Scenario> RodOnPin() {
  static const auto s =
      std::make_shared<const Scenario>(LoadScenario(kSource + "/scenarios/rod_on_pin.yaml"));
  return s;
}

std::string TempDir(const std::string& name) {
  const fs::path p = fs::path(LAMA_BINARY_DIR) / "tmp" / ("lama_mc_unit_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

std::string WriteFile(const std::string& dir, const std::string& name, const std::string& text) {
  const std::string path = (fs::path(dir) / name).string();
  std::ofstream(path) << text;
  return path;
}

TEST(Wilson, KnownIntervals) {
  // Wilson (1927) score interval, z = 1.96: 19/20 -> [0.7639, 0.9911], 0/20 -> [0, 0.1611].
  auto [lo, hi] = WilsonInterval(19, 20);
  EXPECT_NEAR(lo, 0.7639, 1e-4);
  EXPECT_NEAR(hi, 0.9911, 1e-4);
  std::tie(lo, hi) = WilsonInterval(0, 20);
  EXPECT_DOUBLE_EQ(lo, 0.0);
  EXPECT_NEAR(hi, 0.1611, 1e-4);
  std::tie(lo, hi) = WilsonInterval(200, 200);
  EXPECT_NEAR(lo, 0.9812, 1e-4);
  EXPECT_DOUBLE_EQ(hi, 1.0);
  std::tie(lo, hi) = WilsonInterval(0, 0);
  EXPECT_EQ(lo, 0.0);
  EXPECT_EQ(hi, 1.0);
}

TEST(TrialSeed, DeterministicAndDistinct) {
  std::set<std::uint64_t> seen;
  for (std::uint64_t s : {0ull, 1ull, 2ull}) {
    for (int i = 0; i < 1000; ++i) seen.insert(TrialSeed(s, i));
  }
  EXPECT_EQ(seen.size(), 3000u);
  EXPECT_EQ(TrialSeed(7, 3), TrialSeed(7, 3));
  EXPECT_NE(TrialSeed(1, 0), 1u);
}

TEST(Distribution, ParsesAndSamplesWithinTheDomain) {
  const Interval positive{0.0, 1e9, true};
  const SourceLocation where{"--vary"};
  EXPECT_EQ(ParseDistribution("0.005", positive, where).ToString(), "fixed(0.005)");
  EXPECT_EQ(ParseDistribution(" uniform( 0.5 , 1.5 ) ", positive, where).ToString(),
            "uniform(0.5, 1.5)");
  const Distribution n = ParseDistribution("normal(0.001, 0.002)", positive, where);
  EXPECT_EQ(n.kind, Distribution::Kind::kNormal);
  double sum = 0;
  for (int i = 0; i < 2000; ++i) {
    const double v = Sample(n, positive, TrialSeed(1, i), "clearance");
    EXPECT_GT(v, 0.0);  // truncated to the domain
    sum += v;
  }
  EXPECT_GT(sum / 2000, 0.001);  // truncation raises the mean
  const Distribution u = ParseDistribution("uniform(2, 3)", positive, where);
  for (int i = 0; i < 100; ++i) {
    const double v = Sample(u, positive, TrialSeed(1, i), "grip");
    EXPECT_GE(v, 2.0);
    EXPECT_LT(v, 3.0);
  }
  // Independent streams per parameter name, reproducible per seed.
  EXPECT_EQ(Sample(u, positive, 5, "grip"), Sample(u, positive, 5, "grip"));
  EXPECT_NE(Sample(u, positive, 5, "grip"), Sample(u, positive, 5, "friction"));
}

TEST(Distribution, RejectsBadText) {
  const Interval positive{0.0, 1e9, true};
  const SourceLocation where{"--vary"};
  for (const char* bad : {"", "abc", "normal(1)", "uniform(2, 1)", "fixed(-1)", "normal(1, -2)",
                          "gauss(1, 2)", "uniform(0, 1", "fixed(0)", "normal(1, x)"}) {
    EXPECT_THROW(ParseDistribution(bad, positive, where), InputError) << bad;
  }
  try {
    ParseDistribution("uniform(-1, 1)", positive, where);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--vary"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("(0, "), std::string::npos) << e.what();
  }
}

Study TwoArmStudy() {
  Study s;
  s.scenario_path = kSource + "/scenarios/rod_on_pin.yaml";
  s.scenario = RodOnPin();
  s.trials = 3;
  s.seed = 9;
  s.arms = {Arm{"a", "x.llama", ""}, Arm{"b", "y.llama", ""}};
  GridAxis g;
  g.spec = FindParameter("clearance", *s.scenario, {});
  g.values = {0.0005, 0.001};
  s.grid.push_back(g);
  AddVary(&s, "friction=uniform(0.5, 1.5)");
  return s;
}

TEST(Study, TrialLayoutUsesCommonRandomNumbers) {
  const Study s = TwoArmStudy();
  ASSERT_EQ(s.total_trials(), 12);
  EXPECT_TRUE(s.varies_geometry());
  EXPECT_EQ(s.parameter_names(), (std::vector<std::string>{"clearance", "friction"}));
  const TrialSpec t7 = MakeTrial(s, 7);  // cell 1, arm 0, replicate 1
  EXPECT_EQ(t7.cell, 1);
  EXPECT_EQ(t7.arm, 0);
  EXPECT_EQ(t7.replicate, 1);
  EXPECT_EQ(t7.values[0].second, 0.001);
  const TrialSpec t4 = MakeTrial(s, 4);  // cell 0, arm 1, replicate 1: the same draws
  EXPECT_EQ(t4.arm, 1);
  EXPECT_EQ(t4.seed, t7.seed);
  EXPECT_EQ(t4.values[1], t7.values[1]);
  EXPECT_EQ(t4.values[0].second, 0.0005);
  EXPECT_NE(MakeTrial(s, 0).seed, t4.seed);
}

TEST(Study, UnknownOrClashingParametersAreErrors) {
  Study s = TwoArmStudy();
  EXPECT_THROW(AddVary(&s, "clearance=fixed(0.001)"), InputError);  // a grid axis
  EXPECT_THROW(AddVary(&s, "stiffness=fixed(1)"), InputError);
  EXPECT_THROW(AddVary(&s, "offset.NO-SUCH-PART.x=fixed(0.01)"), InputError);
  EXPECT_THROW(AddVary(&s, "friction"), InputError);
  AddVary(&s, "offset.PISTON-ROD.y=normal(0, 0.002)");
  AddVary(&s, "friction=fixed(2)");  // replaces
  EXPECT_EQ(s.vary.size(), 2u);
  EXPECT_EQ(s.vary[0].distribution.ToString(), "fixed(2)");
}

TEST(TrialWorld, ClearanceAccuracyNoiseAndPlacementChangeTheWorldOnly) {
  const auto base = RodOnPin();
  const std::vector<GoalFit> fits = GoalFits(base->goal, base->scene);
  ASSERT_EQ(fits.size(), 1u);
  const auto radius = [&](const Scenario& s, int part, int comp) {
    return s.scene.part(part).component(comp).primitive.radius;
  };
  const double hole = radius(*base, fits[0].hole_part, fits[0].hole_component);
  EXPECT_NEAR(hole - radius(*base, fits[0].peg_part, fits[0].peg_component), 0.0005, 1e-12);
  const TrialWorld w = MakeTrialWorld(base, {{"clearance", 0.002},
                                             {"accuracy", 0.001},
                                             {"force-noise", 0.05},
                                             {"placement", 2.0},
                                             {"friction", 0.5},
                                             {"offset.piston-rod.y", 0.01}});
  ASSERT_NE(w.scenario, base);
  const double peg = radius(*base, fits[0].peg_part, fits[0].peg_component);
  EXPECT_EQ(radius(*w.scenario, fits[0].peg_part, fits[0].peg_component), peg);  // still clamped
  EXPECT_NEAR(radius(*w.scenario, fits[0].hole_part, fits[0].hole_component) - peg, 0.002, 1e-12);
  EXPECT_EQ(w.scenario->robot.axis(Axis::kX).accuracy, 0.001);
  EXPECT_EQ(w.scenario->robot.axis(Axis::kZ).accuracy, 0.001);
  EXPECT_EQ(w.scenario->robot.axis(Axis::kRZ).accuracy, base->robot.axis(Axis::kRZ).accuracy);
  EXPECT_EQ(w.scenario->robot.sensor.force_noise_sigma_n, 0.05);
  EXPECT_EQ(w.scenario->scene.placements[0].uncertainty.position_radius,
            2 * base->scene.placements[0].uncertainty.position_radius);
  // The base is untouched.
  EXPECT_NEAR(hole - radius(*base, fits[0].peg_part, fits[0].peg_component), 0.0005, 1e-12);
  SimulationOptions o;
  w.Configure(&o);
  EXPECT_EQ(o.friction_scale, 0.5);
  ASSERT_EQ(o.part_offsets.size(), 1u);
  EXPECT_EQ(o.part_offsets[0].part, "PISTON-ROD");
  EXPECT_EQ(o.part_offsets[0].offset_T.y(), 0.01);
  // Simulation-only values share the scenario.
  EXPECT_EQ(MakeTrialWorld(base, {{"grip", 0.8}}).scenario, base);
}

TEST(StudyFile, LoadsTheShippedStudy) {
  const Study s = LoadStudy(kSource + "/scenarios/studies/force_vs_position.yaml");
  EXPECT_EQ(s.name, "force-vs-position");
  ASSERT_EQ(s.arms.size(), 2u);
  EXPECT_EQ(s.arms[0].name, "force");
  EXPECT_TRUE(s.arms[0].program_path.empty());  // generated: lama compile, per world
  EXPECT_TRUE(fs::is_regular_file(s.arms[1].program_path));
  EXPECT_EQ(s.grid.size(), 2u);
  EXPECT_EQ(s.total_trials(), s.cells() * 2 * s.trials);
  EXPECT_NE(Fingerprint(s).find("force-vs-position"), std::string::npos);
}

TEST(StudyFile, ErrorsNameTheFileLineAndColumn) {
  const std::string dir = TempDir("study_errors");
  const std::string scenario = kSource + "/scenarios/rod_on_pin.yaml";
  const auto expect_error = [&](const std::string& body, const std::string& where,
                                const std::string& what) {
    const std::string path =
        WriteFile(dir, "s.yaml", "lama: study\nscenario: " + scenario + "\n" + body);
    try {
      LoadStudy(path);
      ADD_FAILURE() << "no error for:\n" << body;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(path + ":" + where), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  expect_error("vary:\n  stiffnes: fixed(1)\n", "4:3", "unknown parameter");
  expect_error("vary:\n  grip: normal(1, x)\n", "4:9", "not a number");
  expect_error("grid:\n  clearance: [0.001, -1]\n", "4:22", "outside");
  expect_error("arms:\n  - {name: a, program: nowhere.llama}\n", "4:24", "no such file");
  expect_error("trials: 0\n", "3:9", "");
  expect_error("colour: red\n", "3:1", "colour");
}

TEST(TrialStore, RecordsResumesAndRefusesAnotherRun) {
  const std::string dir = TempDir("store");
  const std::string path = dir + "/trials.db";
  TrialRecord r;
  r.trial = 3;
  r.arm = "force";
  r.seed = 18446744073709551615ull;
  r.values = {{"friction", 0.1 + 0.2}, {"accuracy", 1.0 / 3}};
  r.goal_met = false;
  r.failing_statement = "(ERROR \"no landing, at all\")";
  r.location = "p.llama:4:1";
  r.termination = "FORCE";
  r.sim_time_s = 1.0 / 7;
  {
    TrialStore store = TrialStore::Open(path, "{\"run\":1}", "");
    store.Insert(r);
    store.Insert(r);  // kept once
    store.AddSession({"", 2, 1, 0.5});
  }
  TrialStore again = TrialStore::Open(path, "{\"run\":1}", "");
  ASSERT_EQ(again.Count(), 1);
  const TrialRecord back = again.Trials().at(0);
  EXPECT_EQ(back.seed, r.seed);
  EXPECT_EQ(back.sim_time_s, r.sim_time_s);  // bit for bit
  ASSERT_EQ(back.values.size(), 2u);
  EXPECT_EQ(back.values[1].first, "friction");
  EXPECT_EQ(back.values[1].second, 0.1 + 0.2);
  EXPECT_EQ(back.goal_met, std::optional<bool>(false));
  EXPECT_EQ(back.failing_statement, r.failing_statement);
  EXPECT_EQ(again.FinishedTrials(), (std::set<std::int64_t>{3}));
  EXPECT_THROW(TrialStore::Open(path, "{\"run\":2}", ""), InputError);
  EXPECT_THROW(TrialStore::Open(path, "{\"run\":1}", "0/2"), InputError);
  EXPECT_THROW(TrialStore::OpenExisting(dir + "/none.db"), InputError);
  WriteFile(dir, "junk.db", "not a database at all, not even close");
  EXPECT_THROW(TrialStore::OpenExisting(dir + "/junk.db"), InputError);
}

TEST(Export, CsvAndSummary) {
  const nlohmann::json study = nlohmann::json::parse(R"j({"name": "t", "scenario": {"file": "s"},
      "seed": "1", "trials": 2, "grid": [{"name": "clearance", "unit": "in", "values": [0.001]}],
      "vary": [["grip", "uniform(0.5, 1)", "x"]],
      "arms": [{"name": "a", "program": "p"}, {"name": "b", "program": "q"}]})j");
  std::vector<TrialRecord> trials(4);
  for (int i = 0; i < 4; ++i) {
    trials[i].trial = i;
    trials[i].arm = i < 2 ? "a" : "b";
    trials[i].replicate = i % 2;
    trials[i].values = {{"grip", 0.5 + i * 0.1}, {"clearance", 0.001}};
    trials[i].success = i != 3;
    trials[i].matched = 1;
    trials[i].observed = 2;
    trials[i].unexpected = i % 2;  // the other observed contact, when not unexpected, stood
  }
  trials[3].failing_statement = "(ERROR \"x, \"\"y\"\"\")";
  trials[3].location = "q:9:3";
  trials[3].missed = 1;
  const std::string csv = TrialsCsv(study, trials);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "trial,arm,cell,replicate,seed,clearance,grip,success,goal_met,failing_statement,"
            "location,termination,predicted,observed,matched,unexpected,missed,sim_time_s,"
            "message");
  EXPECT_NE(csv.find("0,a,0,0,0,0.001,0.5,1,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\"(ERROR \"\"x, \"\"\"\"y\"\"\"\"\"\")\",q:9:3"), std::string::npos) << csv;
  const nlohmann::json s = Summary(study, trials, {{"", 2, 4, 2.0}}, 4);
  EXPECT_EQ(s["trials"], 4);
  EXPECT_EQ(s["successes"], 3);
  EXPECT_EQ(s["success_rate"], 0.75);
  EXPECT_TRUE(s["complete"]);
  EXPECT_EQ(s["failures"].size(), 1u);
  EXPECT_EQ(s["failures"][0]["location"], "q:9:3");
  EXPECT_EQ(s["contacts"]["precision"], 0.75);  // (8 observed - 2 unexpected) / 8
  EXPECT_EQ(s["contacts"]["recall"], 0.8);
  ASSERT_EQ(s["arms"].size(), 2u);
  EXPECT_EQ(s["arms"][1]["name"], "b");
  EXPECT_EQ(s["arms"][1]["success_rate"], 0.5);
  EXPECT_EQ(s["arms"][0]["cells"][0]["values"]["clearance"], 0.001);
  EXPECT_DOUBLE_EQ(s["trials_per_s"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(s["trials_per_s_per_core"].get<double>(), 1.0);
  const std::string html = ReportHtml(study, trials, s);
  EXPECT_NE(html.find("<svg"), std::string::npos);
  EXPECT_NE(html.find("q:9:3"), std::string::npos);
  EXPECT_EQ(html.find("(ERROR \"x"), std::string::npos);  // escaped
}

TEST(Shard, Parses) {
  EXPECT_EQ(ParseShard("1/4").index, 1);
  EXPECT_EQ(ParseShard("1/4").count, 4);
  EXPECT_TRUE(ParseShard("1/4").Has(5));
  EXPECT_FALSE(ParseShard("1/4").Has(6));
  for (const char* bad : {"4/4", "-1/2", "1", "a/b", "1/0", "1/2x"}) {
    EXPECT_THROW(ParseShard(bad), InputError) << bad;
  }
}

}  // namespace
}  // namespace lama::montecarlo
