#include "planner/feedback/contact_sampling.h"

#include <fmt/format.h>

#include <cmath>
#include <functional>
#include <map>
#include <tuple>

#include "engine/common/error.h"

namespace lama::feedback {
namespace {

using spatial::Interval;
using spatial::SpatialObject;

// The face of a primitive (in C) nearest to p_C: where a contact at p_C is.
std::string NearestFeature(const Primitive& prim, const Eigen::Vector3d& p_C) {
  if (prim.is_cylindrical()) {
    const double d_end = 0.5 * prim.length - std::abs(p_C.z());
    const double d_side = prim.radius - std::hypot(p_C.x(), p_C.y());
    // A hole's material faces inwards: its wall is its SIDE, its ends are its ends.
    // A contact at a rim counts as the end face's, as the simulator's ground truth names it.
    if (d_end <= std::max(std::abs(d_side), 0.25 * prim.radius))
      return p_C.z() >= 0 ? "TOP" : "BOTTOM";
    return "SIDE";
  }
  const Eigen::Vector3d half = 0.5 * prim.size;
  int best = 0;
  double best_d = 1e300;
  for (int k = 0; k < 3; ++k) {
    const double d = half[k] - std::abs(p_C[k]);
    if (d < best_d) best_d = d, best = k;
  }
  static const char* kPlus[] = {"FRONT", "LEFT", "TOP"};
  static const char* kMinus[] = {"BACK", "RIGHT", "BOTTOM"};
  return p_C[best] >= 0 ? kPlus[best] : kMinus[best];
}

// A surface of a part's solid that a contact near p may lie on: the solid's own faces, and the
// walls of its holes (whose material faces into the hole).
struct Surface {
  std::string component;
  std::string feature;
  Eigen::Vector3d n_W;  // the material's outward normal there
  double distance;      // of p from the surface
};

// The surfaces of `prim` (placed at X_WC) passing within `reach` of p_W; `hole`: the primitive is
// a hole, so its material lies outside it.
void AddSurfacesNear(const Primitive& prim, const RigidTransform& X_WC, const std::string& name,
                     bool hole, const Eigen::Vector3d& p_W, double reach,
                     std::vector<Surface>* out) {
  const Eigen::Vector3d p = X_WC.inverse() * p_W;
  const double out_of = hole ? -1.0 : 1.0;  // material normal = out_of x the primitive's own
  const auto add = [&](const char* feature, const Eigen::Vector3d& n_C, double d) {
    if (std::abs(d) <= reach)
      out->push_back({name, feature, X_WC.rotation() * (out_of * n_C), std::abs(d)});
  };
  if (prim.is_cylindrical()) {
    const double rho = std::hypot(p.x(), p.y());
    const double half = 0.5 * prim.length;
    if (rho <= prim.radius + reach) {
      add("TOP", Eigen::Vector3d::UnitZ(), half - p.z());
      add("BOTTOM", -Eigen::Vector3d::UnitZ(), half + p.z());
    }
    if (std::abs(p.z()) <= half + reach && rho > 1e-9) {
      add("SIDE", Eigen::Vector3d(p.x() / rho, p.y() / rho, 0), prim.radius - rho);
    }
    return;
  }
  static const char* kPlus[] = {"FRONT", "LEFT", "TOP"};
  static const char* kMinus[] = {"BACK", "RIGHT", "BOTTOM"};
  const Eigen::Vector3d h = 0.5 * prim.size;
  for (int k = 0; k < 3; ++k) {
    bool within = true;  // p projects onto the face (grown by reach)
    for (int j = 0; j < 3; ++j) {
      if (j != k && std::abs(p[j]) > h[j] + reach) within = false;
    }
    if (!within) continue;
    add(kPlus[k], Eigen::Vector3d::Unit(k), h[k] - p[k]);
    add(kMinus[k], -Eigen::Vector3d::Unit(k), h[k] + p[k]);
  }
}

// The surfaces of a part's solid a contact near p_W lies on, when the other body comes at it
// along `approach_W` (unit): among the solid's faces and its holes' walls within `reach` of p_W
// whose material faces the approach, the nearest - and with it those within kCoincident of it:
// a flat wall made of several hole faces (a piston's cavity: a box between two cylinders, their
// faces flush where the rod's bar meets them), which the simulator reports as one contact each,
// and the solid's own faces along the motion that the wall ends at.
std::vector<std::pair<std::string, std::string>> FacingSurfaces(
    const Part& part, const Component& c, const std::vector<int>& hole_components,
    const RigidTransform& X_WP, const Eigen::Vector3d& p_W, const Eigen::Vector3d& approach_W,
    double reach) {
  constexpr double kCoincident = 0.01;  // in
  std::vector<Surface> near;
  AddSurfacesNear(c.primitive, X_WP * c.X_PC, c.name, false, p_W, reach, &near);
  const std::size_t own = near.size();  // the solid's own faces come first
  for (int h : hole_components) {
    const Component& hc = part.component(h);
    AddSurfacesNear(hc.primitive, X_WP * hc.X_PC, hc.name, true, p_W, reach, &near);
  }
  double best = 1e300;
  for (const Surface& f : near) {
    if (f.n_W.dot(approach_W) < -0.5) best = std::min(best, f.distance);
  }
  std::vector<std::pair<std::string, std::string>> out;
  for (const Surface& f : near) {
    if (f.n_W.dot(approach_W) < -0.5 && f.distance <= best + kCoincident)
      out.emplace_back(f.component, f.feature);
  }
  // A hole's wall ends at the solid's own faces (its mouth): one of them running along the motion
  // within the contact volume meets the wall at an edge the other body may touch (the rod's bar,
  // crossing the cavity's mouth, on the piston's BOTTOM there).
  if (!out.empty()) {
    for (std::size_t i = 0; i < own; ++i) {
      if (std::abs(near[i].n_W.dot(approach_W)) < 0.5)
        out.emplace_back(near[i].component, near[i].feature);
    }
  }
  return out;
}

// The features of solid `s` of `object` (whose part frame is X_WP, when it is a part) at p_W,
// the other body coming at it along approach_W (unit, or zero when unknown) from within `reach`
// of p_W: the first is where the contact is; the others are surfaces flush with it, and the
// solid's faces its wall ends at.
std::vector<FeatureName> FeaturesOf(const SceneModel& scene, const SpatialObject& object, int s,
                                    const RigidTransform& X_WP, int part_index,
                                    const Eigen::Vector3d& p_W, const Eigen::Vector3d& approach_W,
                                    double reach,
                                    const Eigen::Matrix3d& R_WB = Eigen::Matrix3d::Identity()) {
  const spatial::Solid& solid = object.solids[static_cast<std::size_t>(s)];
  FeatureName f;
  if (part_index >= 0 && solid.component >= 0) {
    const Part& part = scene.part(part_index);
    const Component& c = part.component(solid.component);
    f.part = part.name;
    f.component = c.name;
    // A contact on the material around a hole of this component is on the hole's wall.
    std::vector<int> hole_components;
    for (int h : solid.holes) {
      const spatial::Hole& hole = object.holes[static_cast<std::size_t>(h)];
      hole_components.push_back(hole.component);
      const Component& hc = part.component(hole.component);
      const Eigen::Vector3d p_H = (X_WP * hc.X_PC).inverse() * p_W;
      if (hc.primitive.is_cylindrical() &&
          std::hypot(p_H.x(), p_H.y()) < hc.primitive.radius * 1.02 &&
          std::abs(p_H.z()) < 0.5 * hc.primitive.length - 1e-3) {
        f.component = hc.name;
        f.feature = "SIDE";
        return {f};
      }
    }
    // Otherwise: on a solid with holes, the surface that faces the approach (the nearest face of
    // the solid alone can be the wrong one: a contact box's centre 0.03 in into the piston's
    // cavity wall is nearer its outer side and its bottom than the wall's radius test allows).
    if (!hole_components.empty() && approach_W.squaredNorm() > 0.5) {
      const auto facing = FacingSurfaces(part, c, hole_components, X_WP, p_W, approach_W, reach);
      if (!facing.empty()) {
        std::vector<FeatureName> out;
        for (const auto& [component, feature] : facing)
          out.push_back(FeatureName{part.name, component, feature});
        return out;
      }
    }
    f.feature = NearestFeature(c.primitive, (X_WP * c.X_PC).inverse() * p_W);
    return {f};
  }
  // The hand's boxes, the table, the jaws: the face of the solid's box nearest p_W, in the box's
  // own axes R_WB (the hand's, turned about z with it: the simulator names FINGER+'s faces so).
  const std::string& label = solid.label;
  const std::size_t sp = label.find(' ');
  f.part = sp == std::string::npos ? object.name : label.substr(0, sp);
  f.component = sp == std::string::npos ? label : label.substr(sp + 1);
  Eigen::Vector3d lo = R_WB.transpose() * solid.aabb_W.lo, hi = R_WB.transpose() * solid.aabb_W.hi;
  if (!solid.poly_W.vertices().empty()) {
    lo = Eigen::Vector3d::Constant(1e300);
    hi = Eigen::Vector3d::Constant(-1e300);
    for (const Eigen::Vector3d& v : solid.poly_W.vertices()) {
      lo = lo.cwiseMin(R_WB.transpose() * v);
      hi = hi.cwiseMax(R_WB.transpose() * v);
    }
  }
  Primitive box = Primitive::Cuboid(std::abs(hi.x() - lo.x()), std::abs(hi.y() - lo.y()),
                                    std::abs(hi.z() - lo.z()));
  f.feature = NearestFeature(box, R_WB.transpose() * p_W - 0.5 * (lo + hi));
  // The vise's blocks as the simulator names them (VISE/JAW+/...); they turn with the vise, so
  // the face of their box aligned with W is not their own face: any face matches.
  if (f.part.rfind("VISE-", 0) == 0) {
    f.component = f.part.substr(5);
    f.part = "VISE";
    f.feature = "*";
  }
  return {f};
}

// A perturbation of the moving object within the uncertainty range: translated by t_W and turned
// by `angle` about the vertical through p_W.
RigidTransform Perturbation(const Eigen::Vector3d& p_W, const Eigen::Vector3d& t_W, double angle) {
  return RigidTransform(p_W + t_W) * RigidTransform(RotationZ(angle), Eigen::Vector3d::Zero()) *
         RigidTransform(Eigen::Vector3d(-p_W));
}

// One solid of `object` with its holes, as an object of its own.
SpatialObject SingleSolid(const SpatialObject& object, int s) {
  SpatialObject q;
  q.name = object.name;
  spatial::Solid solid = object.solids[static_cast<std::size_t>(s)];
  std::vector<int> holes;
  for (int h : solid.holes) {
    holes.push_back(static_cast<int>(q.holes.size()));
    q.holes.push_back(object.holes[static_cast<std::size_t>(h)]);
  }
  solid.holes = holes;
  q.solids.push_back(std::move(solid));
  return q;
}

bool PairTouches(const spatial::SpatialWorld& world, const SpatialObject& q, int world_object,
                 spatial::IntersectionStats* stats) {
  spatial::IntersectOptions opt;
  opt.stop_at_first = true;
  for (int o = 0; o < static_cast<int>(world.objects().size()); ++o) {
    if (o != world_object) opt.ignore_objects.push_back(o);
  }
  const spatial::IntersectionReport r = spatial::Intersect(world, q, {}, opt);
  *stats += r.stats;
  return !r.empty();
}

// The first parameter in [lo, hi] at which `at(t)` touches, stepping by `step` and bisecting.
std::optional<double> FirstTouch(const std::function<bool(double)>& at, double lo, double hi,
                                 double step, double tol) {
  double prev = lo;
  if (at(lo)) return lo;
  for (double t = lo + step;; t += step) {
    const double tt = std::min(t, hi);
    if (at(tt)) {
      double a = prev, b = tt;
      while (b - a > tol) {
        const double m = 0.5 * (a + b);
        (at(m) ? b : a) = m;
      }
      return b;
    }
    prev = tt;
    if (tt >= hi) return std::nullopt;
  }
}

struct Sample {
  Eigen::Vector3d t_W = Eigen::Vector3d::Zero();
  double angle = 0.0;
};

// The nominal pose and the extremes of the range across the motion.
std::vector<Sample> Samples(const SimWorld& sim, const std::vector<int>& across_R, bool turn) {
  const RelativeUncertainty& u = sim.sampling;
  const Eigen::Matrix3d R = sim.setup.X_WR.rotation();
  std::vector<Sample> out(1);
  for (int k : across_R) {
    const double e = k == 2 ? u.vertical : k == 0 ? u.along_x() : u.lateral;
    if (e <= 0) continue;
    for (double s : {-1.0, 1.0}) out.push_back({s * e * R.col(k), 0.0});
  }
  if (turn && u.angle > 0) {
    for (double s : {-1.0, 1.0}) out.push_back({Eigen::Vector3d::Zero(), s * u.angle});
  }
  return out;
}

struct Accumulated {
  PredictedContact contact;
  int world_object = -1;
  std::vector<double> firsts;  // axis positions of the first touch, one per touching sample
};

using Key = std::tuple<std::string, std::string, int>;  // moving feature, world feature, object

void Finish(std::map<Key, Accumulated>* acc, int samples, double along,
            std::vector<PredictedContact>* out) {
  std::vector<Accumulated*> all;
  for (auto& [key, a] : *acc) {
    double lo = 1e300, hi = -1e300;
    for (double v : a.firsts) lo = std::min(lo, v), hi = std::max(hi, v);
    a.contact.axis_range = Interval(lo, hi).Dilated(along);
    a.contact.samples = samples;
    a.contact.samples_touching = static_cast<int>(a.firsts.size());
    a.contact.unavoidable = a.contact.samples_touching == samples;
    all.push_back(&a);
  }
  for (Accumulated* a : all) {
    for (Accumulated* b : all) {
      if (a->world_object != b->world_object &&
          !a->contact.axis_range.Intersect(b->contact.axis_range).IsEmpty())
        a->contact.ambiguous = true;
    }
  }
  std::stable_sort(all.begin(), all.end(), [](const Accumulated* a, const Accumulated* b) {
    return a->contact.axis_range.lo < b->contact.axis_range.lo;
  });
  for (Accumulated* a : all) out->push_back(a->contact);
}

}  // namespace

SimWorld BuildSimWorld(const Scenario& scenario, const InsertSetup& setup, int mating_sides) {
  SimWorld sim;
  sim.setup = setup;
  sim.sampling = setup.uncertainty;
  // The mating cylinders with more sides: their clearance is far below an octagon's error.
  SceneModel scene = scenario.scene;
  for (const CylinderFeature* f : {&setup.peg, &setup.hole}) {
    Primitive& p = scene.parts[static_cast<std::size_t>(f->part)]
                       .components[static_cast<std::size_t>(f->component)]
                       .primitive;
    p.sides = std::max(p.sides, mating_sides);
  }
  sim.scene = &scenario.scene;
  const spatial::ScenePoses poses = spatial::NominalScenePoses(scene);
  sim.poses = poses;
  spatial::WorldOptions wo;
  wo.exclude_parts.push_back(setup.held_part);
  sim.world = spatial::BuildSceneWorld(scene, poses, wo);
  sim.X_WP_held0 = poses.X_WP[static_cast<std::size_t>(setup.held_part)];
  const SpatialObject hand =
      spatial::HandObject(scenario.robot.hand, poses.X_WH, scene.hand.opening);
  sim.hand_solids = static_cast<int>(hand.solids.size());
  sim.moving0 = spatial::MergeObjects(
      "HAND+" + scene.part(setup.held_part).name, hand,
      spatial::PartObject(scene.part(setup.held_part), sim.X_WP_held0, setup.held_part));
  return sim;
}

MovingPose Translated(const SimWorld& sim, const MovingPose& pose, int axis_R, double distance) {
  const Eigen::Vector3d d_W = sim.setup.X_WR.rotation().col(axis_R) * distance;
  return {RigidTransform(d_W) * pose.X_offset};
}

MovingPose Turned(const SimWorld& sim, const MovingPose& pose, double angle) {
  const Eigen::Vector3d p_W = pose.X_offset * sim.setup.X_WH.translation();
  return {Perturbation(p_W, Eigen::Vector3d::Zero(), angle) * pose.X_offset};
}

bool Touches(const SimWorld& sim, const MovingPose& pose) {
  spatial::IntersectOptions opt;
  opt.stop_at_first = true;
  return !spatial::Intersect(sim.world, sim.moving0.Moved(pose.X_offset), {}, opt).empty();
}

namespace {

// Shared by translations and turns: `motion(t)` moves the object by the motion's parameter t (in
// or rad, >= 0); `history(obj)` is the conservative stage-one history; `point_of` where a contact
// of it is, in W.
std::vector<PredictedContact> History(
    const SimWorld& sim, const MovingPose& pose, const std::vector<Sample>& samples, double length,
    double start, double sign, double along, double step,
    const std::function<RigidTransform(double)>& motion,
    const std::function<spatial::ContactHistory(const SpatialObject&)>& history,
    const std::function<Eigen::Vector3d(const spatial::ContactHistory&,
                                        const spatial::PotentialContact&)>& point_of,
    const std::function<Eigen::Vector3d(const Eigen::Vector3d&)>& direction_at,
    const std::function<double(const spatial::PotentialContact&)>& reach_of,
    spatial::IntersectionStats* stats) {
  const Eigen::Vector3d p_center = pose.X_offset * sim.setup.moving().X_WC.translation();
  std::map<Key, Accumulated> acc;
  for (const Sample& smp : samples) {
    const RigidTransform X = Perturbation(p_center, smp.t_W, smp.angle) * pose.X_offset;
    const SpatialObject obj = sim.moving0.Moved(X);
    const spatial::ContactHistory h = history(obj);
    *stats += h.stats;
    if (h.clear) continue;
    std::map<Key, std::pair<double, PredictedContact>> firsts;  // this sample's first touches
    for (const spatial::PotentialContact& c : h.contacts) {
      if (c.travel.IsEmpty()) continue;
      double t = c.travel.Hull().lo;
      if (t > length) continue;
      const spatial::Solid& ms = obj.solids[static_cast<std::size_t>(c.moving_solid)];
      if (!ms.holes.empty()) {
        const SpatialObject single = SingleSolid(obj, c.moving_solid);
        auto touches = [&](double tt) {
          return PairTouches(sim.world, single.Moved(motion(tt)), c.world.object, stats);
        };
        const std::optional<double> exact =
            FirstTouch(touches, t, std::min(c.travel.Hull().hi, length), step, step / 64);
        if (!exact) continue;  // the hole swallows it: no contact
        t = *exact;
      }
      const Eigen::Vector3d p_W = point_of(h, c);
      const bool held = c.moving_solid >= sim.hand_solids;
      const RigidTransform X_now = motion(t) * X;
      // The moving object's feature by its nearest face (the strategies name the moving part's
      // features, or wildcards, themselves); the world's by the surface that faces the motion.
      PredictedContact pc;
      pc.moving = FeaturesOf(*sim.scene, sim.moving0.Moved(X_now), c.moving_solid,
                             X_now * sim.X_WP_held0, held ? sim.setup.held_part : -1, p_W,
                             Eigen::Vector3d::Zero(), 0.0, (X_now * sim.setup.X_WH).rotation())
                      .front();
      const Eigen::Vector3d v_W = direction_at(p_W);
      const double reach = reach_of(c);
      const SpatialObject& wo = sim.world.object(c.world.object);
      const RigidTransform X_WPw =
          wo.part >= 0 ? sim.poses.X_WP[static_cast<std::size_t>(wo.part)] : RigidTransform();
      // Every surface flush with the one met is met with it (the simulator reports each).
      for (const FeatureName& world :
           FeaturesOf(*sim.scene, wo, c.world.solid, X_WPw, wo.part, p_W, v_W, reach)) {
        pc.world = world;
        pc.role = ContactRole::kAccidental;
        const Key key{pc.moving.ToString(), pc.world.ToString(), c.world.object};
        auto it = firsts.find(key);
        if (it == firsts.end() || t < it->second.first) firsts[key] = {t, pc};
      }
    }
    for (auto& [key, f] : firsts) {
      Accumulated& a = acc[key];
      if (a.firsts.empty()) a.contact = f.second;
      a.world_object = std::get<2>(key);
      a.firsts.push_back(start + sign * f.first);
    }
  }
  std::vector<PredictedContact> out;
  Finish(&acc, static_cast<int>(samples.size()), along, &out);
  return out;
}

}  // namespace

std::vector<PredictedContact> TranslationHistory(const SimWorld& sim, const MovingPose& pose,
                                                 int axis_R, double distance, double start,
                                                 spatial::IntersectionStats* stats) {
  const double sign = distance >= 0 ? 1.0 : -1.0;
  const Eigen::Vector3d u_W = sim.setup.X_WR.rotation().col(axis_R) * sign;
  const double len = std::abs(distance);
  std::vector<int> across;
  for (int k = 0; k < 3; ++k) {
    if (k != axis_R) across.push_back(k);
  }
  const double along = axis_R == 2   ? sim.sampling.vertical
                       : axis_R == 0 ? sim.sampling.along_x()
                                     : sim.sampling.lateral;
  return History(
      sim, pose, Samples(sim, across, true), len, start, sign, along, 0.001,
      [&](double t) { return RigidTransform(Eigen::Vector3d(u_W * t)); },
      [&](const SpatialObject& obj) {
        return spatial::TranslationContacts(sim.world, obj, u_W * len, {}, 1e-5);
      },
      [](const spatial::ContactHistory& h, const spatial::PotentialContact& c) {
        return Eigen::Vector3d(h.X_WP * c.box_P.Center());
      },
      [&](const Eigen::Vector3d&) { return u_W; },
      [](const spatial::PotentialContact& c) {
        // The contact volume's half diagonal: its centre is that far from the surfaces met.
        return std::min(0.1, 0.5 * (c.box_P.hi - c.box_P.lo).norm());
      },
      stats);
}

std::vector<PredictedContact> RotationHistory(const SimWorld& sim, const MovingPose& pose,
                                              double angle, double start,
                                              spatial::IntersectionStats* stats) {
  const double sign = angle >= 0 ? 1.0 : -1.0;
  const Eigen::Vector3d p_axis_W = pose.X_offset * sim.setup.X_WH.translation();
  const RigidTransform X_WA(p_axis_W);
  return History(
      sim, pose, Samples(sim, {0, 1, 2}, false), std::abs(angle), start, sign, sim.sampling.angle,
      0.002, [&](double t) { return Perturbation(p_axis_W, Eigen::Vector3d::Zero(), sign * t); },
      [&](const SpatialObject& obj) {
        return spatial::RotationContacts(sim.world, obj, X_WA, angle, {}, 1e-3);
      },
      [&](const spatial::ContactHistory& h, const spatial::PotentialContact& c) {
        if (c.sections_A.empty()) return Eigen::Vector3d(h.X_WP.translation());
        const spatial::AnnulusSection& s = c.sections_A.front();
        const double th = s.theta.start + 0.5 * s.theta.width;
        const double r = s.r.Center();
        return Eigen::Vector3d(h.X_WP *
                               Eigen::Vector3d(r * std::cos(th), r * std::sin(th), s.z.Center()));
      },
      [&](const Eigen::Vector3d& p_W) {
        // Turning about the vertical through the axis: the point moves along z x r.
        const Eigen::Vector3d v = sign * Eigen::Vector3d::UnitZ().cross(p_W - p_axis_W);
        return v.norm() > 1e-9 ? Eigen::Vector3d(v.normalized()) : Eigen::Vector3d::Zero();
      },
      [](const spatial::PotentialContact&) { return 0.05; }, stats);
}

}  // namespace lama::feedback
