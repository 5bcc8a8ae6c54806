// Benchmarks of the spatial engine (issue #5), on the piston scene of the thesis:
//   - INTERSECTION of the hand swept along a 3 in path against the piston scene (IV.7, V.2.2);
//   - FINDSPACE among 50 obstacles (III.3.2), the thesis's strips and the exact free set;
//   - constraint solving for the piston scene's placements and the pin's PARTLY FITS-IN
//   (III.2-III.5).
// Run: build/release/bench/spatial_bench  (counters report the intersection operations spent).

#include <benchmark/benchmark.h>

#include <random>

#include "engine/constraints/range_solver.h"
#include "engine/model/loader.h"
#include "engine/spatial/contacts.h"
#include "engine/spatial/findspace.h"
#include "engine/spatial/swept_volume.h"

namespace lama {
namespace {

struct PistonWorld {
  SceneModel scene = LoadScene(std::string(LAMA_SOURCE_DIR) + "/scenes/piston_start.yaml");
  RobotModel robot = LoadRobot(std::string(LAMA_SOURCE_DIR) + "/robots/little_robot.yaml");
  spatial::ScenePoses poses = spatial::NominalScenePoses(scene);
  spatial::SpatialWorld world = spatial::BuildSceneWorld(scene, poses);
  // The hand's finger tips 0.05 in above the table at x = -1, on the row of the pin and the piston
  // (y = -1.5), fingers 0.4 apart, moving 3 in along +x: through the pin and into the piston.
  spatial::SpatialObject hand =
      spatial::HandObject(robot.hand, RigidTransform(Eigen::Vector3d(-1.0, -1.5, 0.05)), 0.4);
  Eigen::Vector3d path{3.0, 0.0, 0.0};
};

const PistonWorld& World() {
  static const PistonWorld w;
  return w;
}

void BM_IntersectHandSweptAlong3InPath(benchmark::State& state) {
  const PistonWorld& w = World();
  spatial::IntersectionStats stats;
  std::size_t volumes = 0;
  for (auto _ : state) {
    const spatial::SpatialObject swept = spatial::SweepTranslation(w.hand, w.path);
    const RigidTransform X_WP = spatial::PathFrame(w.hand.Bounds().Center(), w.path);
    const spatial::IntersectionReport r = spatial::Intersect(w.world, swept, X_WP);
    benchmark::DoNotOptimize(r.volumes.data());
    stats += r.stats;
    volumes = r.volumes.size();
  }
  state.counters["volumes"] = static_cast<double>(volumes);
  state.counters["pairs_clipped"] =
      benchmark::Counter(static_cast<double>(stats.pair_tests), benchmark::Counter::kAvgIterations);
  state.counters["world_solids"] = static_cast<double>(w.world.solid_count());
}
BENCHMARK(BM_IntersectHandSweptAlong3InPath)->Unit(benchmark::kMicrosecond);

void BM_ContactHistoryOfTheHandAlong3InPath(benchmark::State& state) {
  // The same motion as a contact history: stage 1, exact sweeps, exact travel of each contact.
  const PistonWorld& w = World();
  std::size_t contacts = 0;
  double first = 0;
  spatial::IntersectionStats stats;
  for (auto _ : state) {
    const spatial::ContactHistory h = spatial::TranslationContacts(w.world, w.hand, w.path);
    contacts = h.contacts.size();
    first = h.FirstContact().value_or(-1);
    stats += h.stats;
  }
  state.counters["contacts"] = static_cast<double>(contacts);
  state.counters["first_contact_in"] = first;
  state.counters["intersection_queries"] =
      benchmark::Counter(static_cast<double>(stats.queries), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_ContactHistoryOfTheHandAlong3InPath)->Unit(benchmark::kMicrosecond);

struct Clutter {
  spatial::Box3 region{{-6, -6, 0}, {6, 6, 3}};
  std::vector<spatial::Box3> boxes;
  std::vector<spatial::Box2> boxes2;
  Clutter() {
    std::mt19937 rng(50);
    std::uniform_real_distribution<double> pos(-6, 6), size(0.2, 1.2), height(0.2, 2.5);
    for (int i = 0; i < 50; ++i) {
      const Eigen::Vector3d lo(pos(rng), pos(rng), 0);
      const Eigen::Vector3d s(size(rng), size(rng), height(rng));
      boxes.push_back({lo, lo + s});
      boxes2.push_back({lo.head<2>(), (lo + s).head<2>()});
    }
  }
};

const Clutter& Obstacles() {
  static const Clutter c;
  return c;
}

void BM_FindSpaceStrips2DWith50Obstacles(benchmark::State& state) {
  const Clutter& c = Obstacles();
  const spatial::Box2 region({-6, -6}, {6, 6});
  std::size_t areas = 0;
  for (auto _ : state) {
    const spatial::FindSpace2DResult r = spatial::FindSpaceStrips2D(region, c.boxes2, {1.0, 0.6});
    areas = r.areas.size();
    benchmark::DoNotOptimize(r.areas.data());
  }
  state.counters["areas"] = static_cast<double>(areas);
}
BENCHMARK(BM_FindSpaceStrips2DWith50Obstacles)->Unit(benchmark::kMicrosecond);

void BM_FindSpaceStrips3DWith50Obstacles(benchmark::State& state) {
  const Clutter& c = Obstacles();
  std::size_t areas = 0;
  for (auto _ : state) {
    const spatial::FindSpace3DResult r =
        spatial::FindSpaceStrips3D(c.region, c.boxes, {1.0, 0.6, 0.8});
    areas = r.areas.size();
    benchmark::DoNotOptimize(r.areas.data());
  }
  state.counters["areas"] = static_cast<double>(areas);
}
BENCHMARK(BM_FindSpaceStrips3DWith50Obstacles)->Unit(benchmark::kMicrosecond);

void BM_FindSpaceExactFreeSetWith50Obstacles(benchmark::State& state) {
  const Clutter& c = Obstacles();
  const spatial::Box3 target = spatial::Box3::Around(Eigen::Vector3d::Zero(), {0.5, 0.3, 0.4});
  std::size_t boxes = 0;
  for (auto _ : state) {
    const spatial::BoxSet3 free = spatial::FreeCenterPositions(c.region, c.boxes, {target});
    boxes = free.size();
    benchmark::DoNotOptimize(boxes);
  }
  state.counters["free_boxes"] = static_cast<double>(boxes);
}
BENCHMARK(BM_FindSpaceExactFreeSetWith50Obstacles)->Unit(benchmark::kMicrosecond);

void BM_ConstraintSolvingPistonScene(benchmark::State& state) {
  // Each part of the piston scene placed by its scene constraints (with no shared volume against
  // the others), and the pin's partial insertion into the piston (Fig 1.8's first INSERT).
  const PistonWorld& w = World();
  struct Problem {
    int part;
    std::vector<std::string> constraints;
  };
  const std::vector<Problem> problems = {
      {w.scene.FindPart("PIN"),
       {"(AGAINST (PISTON-PIN SIDE) (TABLE TOP))", "(FACING+ (PISTON-PIN TOP) (TABLE FRONT))"}},
      {w.scene.FindPart("PISTON"), {"(AGAINST (PISTON BODY TOP) (TABLE TOP))"}},
      {w.scene.FindPart("ROD"),
       {"(AGAINST (ROD PIN-END-CYL SIDE) (TABLE TOP))", "(FACING+ (ROD BAR TOP) UP)"}},
      {w.scene.FindPart("PIN"), {"(PARTLY (FITS-IN [PIN] [PISTON PIN-HOLE]) 0.25)"}},
  };
  std::vector<constraints::ConstraintScene> scenes;
  std::vector<std::vector<sexpr::Node>> forms;
  for (const Problem& p : problems) {
    scenes.push_back(constraints::MakeConstraintScene(w.scene, w.poses, p.part));
    std::vector<sexpr::Node> f;
    for (const std::string& t : p.constraints)
      f.push_back(sexpr::ReadOne(t, sexpr::TextOrigin{"bench", 1, 1, {}}));
    forms.push_back(std::move(f));
  }
  long long queries = 0;
  std::size_t ok = 0;
  for (auto _ : state) {
    ok = 0;
    for (std::size_t i = 0; i < problems.size(); ++i) {
      const constraints::RangeSet r = constraints::SolveRanges(forms[i], scenes[i]);
      ok += r.ok();
      queries += r.stats.queries;
    }
  }
  state.counters["problems_solved"] = static_cast<double>(ok);
  state.counters["intersection_queries"] =
      benchmark::Counter(static_cast<double>(queries), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_ConstraintSolvingPistonScene)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace lama

BENCHMARK_MAIN();
