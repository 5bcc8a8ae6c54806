// The measurements behind the physics settings (docs/physics.md): for each setting tried, a peg
// offset sideways by a multiple of the radial clearance is moved onto the hole by a guarded move
// (stop at "detect-contact"), then pushed with "inserting-force" until nothing moves. A peg beyond
// the clearance must stay on the rim; one within it must go in. Prints one table per setting.
//
//   build/release/bench/physics_fit_study [step|margin|exact|iterations|inertia|all]

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "engine/model/loader.h"
#include "robots/simulated_little_robot.h"

namespace lama {
namespace {

struct Outcome {
  bool landed = false;             // the guarded move stopped on the rim (not inside)
  double inside_after_push = 0.0;  // how far the peg went into the hole once pushed (in)
  double tilt_rad = 0.0;           // the rod's turn in the fingers after the push
  double steps_per_s = 0.0;
};

Outcome Run(const Scenario& base, const SimulationOptions& options, double offset) {
  Scenario s = base;
  s.scene.hand.position_T.y() += offset;
  SimulationOptions o = options;
  o.noise = false;
  auto r = MakeSimulatedLittleRobot(s, o);
  const int rod = r->scene().FindPart("PISTON-ROD");
  const int pin = r->scene().FindPart("PISTON-PIN");
  const Part& rp = r->scene().part(rod);
  const Part& pp = r->scene().part(pin);
  const int host = rp.FindComponent("PIN-END-CYL");
  const int peg = pp.FindComponent("PIN");
  auto inside = [&] {
    const std::vector<RigidTransform> poses = r->PartPoses();
    const Eigen::Vector3d face =
        poses[rod] * (rp.component(host).X_PC * Eigen::Vector3d(0, 0, -0.08));
    const Eigen::Vector3d tip =
        poses[pin] * (pp.component(peg).X_PC * Eigen::Vector3d(0, 0, 0.275));
    return tip.x() - face.x();
  };
  const auto t0 = std::chrono::steady_clock::now();
  MotionRequest land;
  land.goals.push_back({Axis::kX, r->ReadAxes()[static_cast<std::size_t>(Axis::kX)] - 0.1});
  ForceCondition stop;
  stop.channel = ForceChannel::kX;
  stop.op = ForceCondition::Op::kLess;
  stop.threshold = -*r->model().Parameter("detect-contact");
  land.stop_when = stop;
  const MotionResult a = r->Move(land);
  Outcome out;
  out.landed = a.termination == Termination::kForce && inside() < 0.0005;
  MotionRequest push;
  push.servos.push_back({Axis::kX, -*r->model().Parameter("inserting-force")});
  r->Move(push);
  out.inside_after_push = inside();
  const GripStatus g = r->Grip();
  out.tilt_rad = std::acos(std::clamp(
      ((g.X_HP_at_grip.rotation().transpose() * g.X_HP.rotation()).trace() - 1) / 2, -1.0, 1.0));
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.steps_per_s = static_cast<double>(r->steps()) / wall;
  return out;
}

void PrintTable(const Scenario& s, const std::string& title, const std::vector<std::string>& labels,
                const std::vector<SimulationOptions>& settings) {
  const double c = 0.0005;
  const std::vector<double> multiples = {0.8, 1.05, 1.2, 1.5, 2.0, 3.0};
  std::printf(
      "\n%s: a peg offset by k clearances (0.0005 in); L = landed on the rim, then the "
      "depth it went in under the inserting force (in)\n",
      title.c_str());
  std::printf("%-22s", "");
  for (double k : multiples) std::printf("  k=%-14.2f", k);
  std::printf("  max tilt (rad)  steps/s\n");
  for (std::size_t i = 0; i < settings.size(); ++i) {
    std::printf("%-22s", labels[i].c_str());
    double rate = 0;
    double tilt = 0;
    for (double k : multiples) {
      const Outcome o = Run(s, settings[i], k * c);
      std::printf("  %s %-12.5f", o.landed ? "L" : "-", o.inside_after_push);
      rate += o.steps_per_s / static_cast<double>(multiples.size());
      tilt = std::max(tilt, o.tilt_rad);
    }
    std::printf("  %-14.2e  %.0f\n", tilt, rate);
  }
}

}  // namespace
}  // namespace lama

int main(int argc, char** argv) {
  using namespace lama;
  const std::string which = argc > 1 ? argv[1] : "all";
  const Scenario s = LoadScenario(std::string(LAMA_SOURCE_DIR) + "/scenarios/rod_on_pin.yaml");
  const SimulationOptions d;
  if (which == "all" || which == "step") {
    std::vector<SimulationOptions> v;
    std::vector<std::string> l;
    for (double hz : {500.0, 1000.0, 2000.0, 4000.0}) {
      SimulationOptions w = d;
      w.world.time_step_s = 1.0 / hz;
      v.push_back(w);
      l.push_back("step 1/" + std::to_string(static_cast<int>(hz)) + " s");
    }
    PrintTable(s, "time step", l, v);
  }
  if (which == "all" || which == "margin") {
    std::vector<SimulationOptions> v;
    std::vector<std::string> l;
    for (double m : {1e-6, 1e-5, 5e-5, 1e-4}) {
      SimulationOptions w = d;
      w.world.margin_in = m;
      v.push_back(w);
      char buf[64];
      std::snprintf(buf, sizeof buf, "margin %.0e in", m);
      l.push_back(buf);
    }
    PrintTable(s, "collision margin", l, v);
  }
  if (which == "all" || which == "edge") {
    std::vector<SimulationOptions> v;
    std::vector<std::string> l;
    for (double m : {1e-6, 2e-6, 1e-5}) {
      for (double e : {2e-6, 2e-5}) {
        SimulationOptions w = d;
        w.world.margin_in = m;
        w.world.exact_edge_tolerance_in = e;
        v.push_back(w);
        char buf[64];
        std::snprintf(buf, sizeof buf, "margin %.0e edge %.0e", m, e);
        l.push_back(buf);
      }
    }
    PrintTable(s, "margin and exact-contact edge tolerance", l, v);
  }
  if (which == "all" || which == "exact") {
    SimulationOptions gjk = d;
    gjk.world.exact_pin_in_hole = false;
    PrintTable(s, "pin-in-hole contact", {"exact (default)", "Bullet GJK only"}, {d, gjk});
  }
  if (which == "all" || which == "iterations") {
    std::vector<SimulationOptions> v;
    std::vector<std::string> l;
    for (int it : {10, 20, 30, 60}) {
      SimulationOptions w = d;
      w.world.solver_iterations = it;
      v.push_back(w);
      l.push_back(std::to_string(it) + " iterations");
    }
    PrintTable(s, "solver iterations", l, v);
  }
  if (which == "all" || which == "inertia") {
    SimulationOptions own = d;
    own.scale_held_inertia = false;
    PrintTable(s, "held part's inertia", {"the hand's (default)", "its own (1.6 g)"}, {d, own});
  }
  return 0;
}
