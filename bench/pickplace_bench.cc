// The thesis's efficiency claim (IV.1.1): "the grasp set method is likely to be more efficient ...
// A technique that relies on trial and error is likely to perform more intersection operations."
// On the Fig 4.20 scenario (the rod upright on the table), for every accessible gset of the rod:
// - the grasp-set method: pruning (one INTERSECTION of the hand's volumes swept over the gset);
// - generate-and-test: the hand placed at finger-tip positions sampled every 0.01 in (and every
//   5 degrees for PGSET[1]'s angle) over the gset's full range, one INTERSECTION each, a sample
//   legal when only the fingers touch the grasped component.
// Prints both methods' intersection operations, solid pairs clipped and time, their ratios, and
// whether they find the same legal grasps (samples the pruned ranges call legal against the samples
// the test calls legal; samples within 1e-6 in of a range's edge are left out).
//
//   build/release/bench/pickplace_bench [--repeat N]

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <string>

#include "engine/model/loader.h"
#include "planner/pickplace/pickplace.h"

using namespace lama;
using namespace lama::pickplace;

namespace {

constexpr double kPi = 3.14159265358979323846;

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

struct Samples {
  long long total = 0, legal = 0, agree = 0, disagree = 0;
  spatial::IntersectionStats stats;
};

// Whether the sample is within `eps` of a box edge of `set` (ambiguous at the boundary).
bool NearEdge(const spatial::BoxSet2& set, const Eigen::Vector2d& u, double eps) {
  return set.Contains(u, eps) && !set.Contains(u, -eps);
}

Samples GenerateAndTest(const spatial::SpatialWorld& world, int part_object,
                        const RobotModel& robot, const PrunedGset& g, const RigidTransform& X_WP) {
  Samples s;
  const spatial::Box2 b = g.gset.range.Bounds();
  const bool linear = IsLinear(g.gset.kind);
  const double step_x = linear ? 0.01 : 5.0 * kPi / 180, step_y = 0.01;
  const int nx = static_cast<int>(std::floor((b.hi.x() - b.lo.x()) / step_x + 1e-9));
  const int ny = static_cast<int>(std::floor((b.hi.y() - b.lo.y()) / step_y + 1e-9));
  for (int i = 0; i <= nx; ++i) {
    for (int j = 0; j <= ny; ++j) {
      const Eigen::Vector2d u(b.lo.x() + i * step_x, b.lo.y() + j * step_y);
      if (!g.gset.range.Contains(u)) continue;  // off the grasped surface
      const RigidTransform X_WH = HandPose(g.gset, X_WP, u);
      const spatial::SpatialObject hand = spatial::HandObject(robot.hand, X_WH, Opening(g.gset));
      const spatial::IntersectionReport rep = spatial::Intersect(world, hand);
      s.stats += rep.stats;
      bool ok = true;
      for (const spatial::IntersectionVolume& v : rep.volumes) {
        const bool finger = v.query_solid != 0;  // HandObject: WRIST, FINGER+, FINGER-
        const bool grasped = v.world.object == part_object &&
                             world.object(v.world.object)
                                     .solids[static_cast<std::size_t>(v.world.solid)]
                                     .component == g.gset.component;
        if (!(finger && grasped)) ok = false;
      }
      // Reach: the hand's origin within the x, y, z travel.
      const Axis axes[3] = {Axis::kX, Axis::kY, Axis::kZ};
      for (int k = 0; k < 3; ++k) {
        const AxisSpec& a = robot.axis(axes[k]);
        const double p = X_WH.translation()[k];
        if (a.present && (p < a.min - 1e-9 || p > a.max + 1e-9)) ok = false;
      }
      ++s.total;
      s.legal += ok;
      if (NearEdge(g.legal, u, 1e-6)) continue;
      (g.legal.Contains(u) == ok ? s.agree : s.disagree) += 1;
    }
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  int repeat = 5;
  for (int i = 1; i + 1 < argc; ++i)
    if (std::strcmp(argv[i], "--repeat") == 0) repeat = std::max(1, std::atoi(argv[i + 1]));
  const Scenario s = LoadScenario(std::string(LAMA_SOURCE_DIR) + "/scenarios/fig4_20.yaml");
  const spatial::ScenePoses poses = spatial::NominalScenePoses(s.scene);
  const int rod = s.scene.FindPart("PISTON-ROD");
  const GraspWorld w = MakeGraspWorld(s.scene, s.robot, poses, rod);
  const RigidTransform X_WP = poses.X_WP[static_cast<std::size_t>(rod)];

  // Grasp-set method.
  std::vector<PrunedGset> gsets;
  auto t0 = std::chrono::steady_clock::now();
  for (int r = 0; r < repeat; ++r) gsets = GraspSets(w, X_WP);
  const double t_gs = Seconds(t0) / repeat;
  spatial::IntersectionStats gs_stats;
  for (const PrunedGset& g : gsets) gs_stats += g.stats;

  // Generate-and-test over the same accessible gsets.
  const spatial::SpatialWorld world =
      w.world.With(spatial::PartObject(s.scene.part(rod), X_WP, rod));
  const int part_object = world.FindPart(rod);
  Samples total;
  t0 = std::chrono::steady_clock::now();
  fmt::print("{:<14} {:<9} {:<28} {:>7} {:>7} {:>9} {:>7} {:>9}\n", "component", "kind", "side",
             "GS ops", "GT ops", "GT legal", "agree", "disagree");
  for (const PrunedGset& g : gsets) {
    if (!g.accessible) continue;
    const Samples sm = GenerateAndTest(world, part_object, *w.robot, g, X_WP);
    fmt::print("{:<14} {:<9} {:<28} {:>7} {:>7} {:>9} {:>7} {:>9}\n", g.gset.component_name,
               ToString(g.gset.kind), g.gset.side, g.stats.queries, sm.stats.queries, sm.legal,
               sm.agree, sm.disagree);
    total.total += sm.total;
    total.legal += sm.legal;
    total.agree += sm.agree;
    total.disagree += sm.disagree;
    total.stats += sm.stats;
  }
  const double t_gt = Seconds(t0);
  fmt::print("\nFig 4.20, the rod's {} gsets ({} accessible), samples every 0.01 in / 5 deg:\n",
             gsets.size(), std::count_if(gsets.begin(), gsets.end(), [](const PrunedGset& g) {
               return g.accessible;
             }));
  fmt::print(
      "  grasp-set method:  {:>7} intersection operations, {:>8} solid pairs clipped, {:>9.3f} "
      "ms\n",
      gs_stats.queries, gs_stats.pair_tests, 1e3 * t_gs);
  fmt::print(
      "  generate-and-test: {:>7} intersection operations, {:>8} solid pairs clipped, {:>9.3f} "
      "ms\n",
      total.stats.queries, total.stats.pair_tests, 1e3 * t_gt);
  fmt::print(
      "  ratio (generate-and-test / grasp-set): {:.1f}x operations, {:.1f}x pairs, {:.1f}x time\n",
      static_cast<double>(total.stats.queries) / std::max<long long>(1, gs_stats.queries),
      static_cast<double>(total.stats.pair_tests) / std::max<long long>(1, gs_stats.pair_tests),
      t_gt / std::max(1e-12, t_gs));
  fmt::print("  same legal grasps: {} of {} samples agree, {} disagree ({} legal by testing)\n",
             total.agree, total.total, total.disagree, total.legal);
  return total.disagree == 0 ? 0 : 1;
}
