// The Assembly Planner (thesis ch. VI): bounded backtracking search over the options of each
// description step, with the prerequisite steps inserted and every requirement of the operator
// file checked against the scene's geometry, masses and the robot's capabilities.

#include "planner/assembly/planner.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <tuple>

#include "engine/common/error.h"
#include "engine/common/text.h"
#include "engine/common/units.h"
#include "engine/spatial/world.h"
#include "planner/pickplace/pickplace.h"

namespace lama::assembly {
namespace {

constexpr double kGravity = 9.81;   // m/s^2
constexpr double kParallel = 1e-3;  // |sin| below which two axes count as parallel

// [PART] or [PART COMPONENT] of a description, resolved.
struct ObjRef {
  int part = -1;
  int comp = 0;
  std::string text;  // as written, e.g. "[PISTON PIN-HOLE]"
  std::string head;  // the part as the description names it ("ROD" for PISTON-ROD)
};

// A fit established by INSERT or PUSH-INTO.
struct Fit {
  int peg = -1;
  int peg_comp = 0;
  int hole_part = -1;
  int hole_comp = -1;
  bool free_along = false;
  bool free_about = false;
  bool partly = false;
  double depth = std::numeric_limits<double>::quiet_NaN();  // PARTLY depth when given (in)
};

// What the planner computes once per part from the scene (VI.3 questions (3), (5), (7)).
struct PartFacts {
  std::string ref;  // "[PISTON]" as the description names the part
  double mass_kg = 0.0;
  Eigen::Vector3d com_P = Eigen::Vector3d::Zero();
  RigidTransform X_WP;  // start pose (nominal)
  bool graspable = false;
  std::string grasp;               // the pick-and-place planner's choice, or why there is none
  double grip_capacity_n = 0.0;    // 2 mu F of the fingers on this part's material
  double vise_capacity_n = 0.0;    // 2 mu F of the jaws
  double needed_protrusion = 0.0;  // the deepest insertion onto it the description asks for (in)
};

struct Step {
  const OperatorSpec* spec = nullptr;
  const AssemblyStep* source = nullptr;
  std::map<std::string, std::vector<ObjRef>> roles;
};

struct State {
  int hand = -1;  // part held
  int vise = -1;  // part clamped directly
  double vise_angle = 0.0;
  std::vector<int> group;  // subassembly id per part
  std::vector<bool> moved;
  std::vector<bool> turned;  // let go free to turn with its center of mass above the pin
  std::vector<Fit> fits;
  std::vector<PlanStep> steps;
  std::vector<int> last_grasp;  // per part: index into steps of its latest GRASP
};

// One way to do a step: an option and, when it names (ONE-OF ROLE), which part.
struct Choice {
  const OperatorOption* option = nullptr;
  int one_of = -1;
  std::string label;
};

// A length for messages: rounding noise shown as 0.
double Clean(double x) { return std::abs(x) < 1e-9 ? 0.0 : x; }

std::string Deg(double rad) { return fmt::format("{:g}", std::round(ToDegrees(rad) * 100) / 100); }

std::string Join(const std::vector<std::string>& v, const std::string& sep) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : sep) + x;
  return s;
}

class Planner {
 public:
  Planner(const Scenario& sc, const OperatorLibrary& ops, const PlanOptions& opt)
      : sc_(sc), scene_(sc.scene), ops_(ops), opt_(opt) {}

  PlanResult Run() {
    ReadDescription();
    ComputeFacts();
    State s;
    const std::size_t n = scene_.parts.size();
    s.group.resize(n);
    for (std::size_t i = 0; i < n; ++i) s.group[i] = static_cast<int>(i);
    s.moved.assign(n, false);
    s.turned.assign(n, false);
    s.last_grasp.assign(n, -1);
    if (scene_.vise) s.vise_angle = scene_.vise->angle;
    // Where the scene starts the parts: one may already be clamped or in the hand (the rod on the
    // pin of V.4 starts so).
    for (const Placement& pl : scene_.placements) {
      if (pl.frame == PlacementFrame::kVise) s.vise = pl.part;
      if (pl.frame == PlacementFrame::kHand) {
        s.hand = pl.part;
        s.moved[static_cast<std::size_t>(pl.part)] = true;
      }
    }
    PlanResult r;
    State done;
    const std::string why = Search(0, s, &done, 0);
    r.feasible = why.empty();
    r.reason = why;
    if (r.feasible) {
      r.steps = done.steps;
      r.vise_angle = done.vise_angle;
    }
    r.tried = tried_;
    r.facts = fact_lines_;
    r.nodes = nodes_;
    return r;
  }

 private:
  // ---- the description ------------------------------------------------------------------

  ObjRef Resolve(const sexpr::Node& n) const {
    if (!n.IsList() || !n.bracket || n.size() == 0 || !n[0].IsSymbol()) {
      throw InputError(n.loc, "expected an object reference [PART] or [PART COMPONENT]");
    }
    ObjRef r;
    r.part = scene_.FindPart(n[0].text);
    if (r.part < 0) throw InputError(n[0].loc, "unknown part " + n[0].spelling);
    if (n.size() > 1) {
      r.comp = scene_.part(r.part).FindComponent(n[1].text);
      if (r.comp < 0) throw InputError(n[1].loc, "unknown component " + n[1].spelling);
    }
    r.text = n.ToString();
    r.head = n[0].text;
    return r;
  }

  std::vector<ObjRef> ResolveList(const sexpr::Node& n) const {
    if (n.IsList() && !n.bracket && n.size() >= 2 && n[0].IsSymbol("AND")) {
      std::vector<ObjRef> out;
      for (std::size_t i = 1; i < n.size(); ++i) out.push_back(Resolve(n[i]));
      return out;
    }
    return {Resolve(n)};
  }

  void ReadDescription() {
    for (const AssemblyStep& a : sc_.description) {
      Step st;
      st.source = &a;
      st.spec = ops_.Find(a.op);
      if (st.spec == nullptr) {
        throw InputError(a.loc,
                         fmt::format("the operator file {} does not describe {}", ops_.file, a.op));
      }
      for (const std::string& role : st.spec->arguments) {
        const sexpr::Node* n = a.Arg(role);
        if (n == nullptr && role == "OBJ1") n = a.Arg("OBJ");  // Fig 1.8's PUSH-INTO OBJ:
        if (n == nullptr) {
          throw InputError(a.loc, fmt::format("{} needs {}: (see {})", a.op, role, ops_.file));
        }
        st.roles[role] = ResolveList(*n);
      }
      if (st.spec->arguments.size() == 2) {
        for (const ObjRef& x : st.roles.at(st.spec->arguments[0]))
          for (const ObjRef& y : st.roles.at(st.spec->arguments[1]))
            if (x.part == y.part) {
              throw InputError(a.loc, fmt::format("{} names {} as both {} and {}", a.op,
                                                  scene_.part(x.part).name, st.spec->arguments[0],
                                                  st.spec->arguments[1]));
            }
      }
      steps_.push_back(std::move(st));
    }
  }

  // ---- facts from the scene -------------------------------------------------------------

  void ComputeFacts() {
    const spatial::ScenePoses poses = spatial::NominalScenePoses(scene_);
    const std::size_t n = scene_.parts.size();
    facts_.resize(n);
    for (const Step& st : steps_) {
      for (const auto& [role_name, refs] : st.roles) {
        for (const ObjRef& r : refs) {
          PartFacts& f = facts_[static_cast<std::size_t>(r.part)];
          if (f.ref.empty()) f.ref = "[" + r.head + "]";
        }
      }
    }
    const double grip = sc_.robot.hand.grip_force_n;
    const double vise_grip = sc_.robot.vise.grip_force_n;
    for (std::size_t i = 0; i < n; ++i) {
      PartFacts& f = facts_[i];
      const Part& p = scene_.parts[i];
      if (f.ref.empty()) f.ref = "[" + p.name + "]";
      const MassProperties m = scene_.PartMass(static_cast<int>(i));
      f.mass_kg = m.mass_kg;
      f.com_P = m.com_P;
      f.X_WP = poses.X_WP[i];
      f.grip_capacity_n = 2 * scene_.Friction(sc_.robot.hand.material, p.material) * grip;
      f.vise_capacity_n =
          scene_.vise ? 2 * scene_.Friction(scene_.vise->material, p.material) * vise_grip : 0.0;
      if (!poses.placed[i]) {
        f.grasp = "it is not placed in the scene";
        continue;
      }
      // VI.3 (5): "which grasp sets are accessible at all", at the part's start pose.
      const pickplace::GraspWorld w =
          pickplace::MakeGraspWorld(scene_, sc_.robot, poses, static_cast<int>(i));
      const std::vector<pickplace::PrunedGset> gsets = pickplace::GraspSets(w, f.X_WP);
      const std::optional<pickplace::GraspChoice> c = pickplace::ChooseGrasp(gsets, w, f.X_WP);
      int accessible = 0;
      for (const pickplace::PrunedGset& g : gsets) accessible += g.accessible ? 1 : 0;
      f.graspable = c.has_value();
      f.grasp =
          c ? fmt::format("{} of {} grasp sets accessible; {}", accessible, gsets.size(), c->why)
            : fmt::format(
                  "no legal grasp ({} of {} grasp sets accessible, none with a "
                  "legal range for the hand's {} in opening)",
                  accessible, gsets.size(), sc_.robot.hand.max_opening);
    }
    // The deepest insertion onto each part the description asks for: what a clamped peg must
    // stick out of the jaws.
    for (const Step& st : steps_) {
      if (st.spec->name != "INSERT" || st.spec->arguments.size() != 2) continue;
      const ObjRef& peg = st.roles.at(st.spec->arguments.front()).front();
      double need = 0.0;
      const Fit partly = Partly(st);
      for (const ObjRef& h : st.roles.at(st.spec->arguments.back())) {
        const int hc = HoleOf(h);
        if (partly.partly) {
          need = std::max(need, std::isnan(partly.depth) ? 0.0 : partly.depth);
        } else if (hc >= 0) {
          need = std::max(need, scene_.part(h.part).component(hc).primitive.length);
        }
      }
      PartFacts& f = facts_[static_cast<std::size_t>(peg.part)];
      f.needed_protrusion = std::max(f.needed_protrusion, need);
    }
    for (std::size_t i = 0; i < n; ++i) {
      const PartFacts& f = facts_[i];
      fact_lines_.push_back(fmt::format(
          "{}: {:.4g} g, weight {:.3g} N; the hand's grip carries {:.3g} N, the vise's {:.3g} N; "
          "grasp at its start pose: {}",
          f.ref, f.mass_kg * 1000, f.mass_kg * kGravity, f.grip_capacity_n, f.vise_capacity_n,
          f.graspable ? f.grasp : "none: " + f.grasp));
    }
  }

  // PARTLY in a step's SUCH-THAT, with its depth when given.
  static Fit Partly(const Step& st) {
    Fit f;
    const sexpr::Node* such = st.source->Arg("SUCH-THAT");
    if (such != nullptr && such->Head() == "PARTLY") {
      f.partly = true;
      for (std::size_t i = 1; i < such->size(); ++i)
        if ((*such)[i].IsNumber()) f.depth = (*such)[i].number;
    }
    return f;
  }

  // The hole component a reference means: itself, or a hole linked to it ([ROD SMALL-END]).
  int HoleOf(const ObjRef& r) const {
    const Part& p = scene_.part(r.part);
    if (p.component(r.comp).primitive.is_hole()) return r.comp;
    for (std::size_t i = 0; i < p.components.size(); ++i) {
      if (p.components[i].primitive.is_hole() && p.components[i].parent == r.comp)
        return static_cast<int>(i);
    }
    return -1;
  }

  // [PISTON PIN-HOLE] for a fit's hole.
  std::string HoleText(const Fit& f) const {
    const std::string& part = Name(f.hole_part);
    return part.substr(0, part.size() - 1) + " " +
           scene_.part(f.hole_part).component(f.hole_comp).name + "]";
  }

  const PartFacts& F(int part) const { return facts_.at(static_cast<std::size_t>(part)); }
  const std::string& Name(int part) const { return F(part).ref; }

  // A component's axis (its z) in W at the part's start orientation. The hand turns only about
  // the vertical, so a carried part keeps this up to a turn about z.
  Eigen::Vector3d AxisW(int part, int comp) const {
    return F(part).X_WP.rotation() * scene_.part(part).component(comp).X_PC.rotation().col(2);
  }

  // ---- state queries ----------------------------------------------------------------------

  static bool SameGroup(const State& s, int a, int b) {
    return a >= 0 && b >= 0 &&
           s.group[static_cast<std::size_t>(a)] == s.group[static_cast<std::size_t>(b)];
  }
  static bool InVise(const State& s, int part) { return SameGroup(s, part, s.vise); }
  std::vector<int> Members(const State& s, int part) const {
    std::vector<int> m;
    for (std::size_t i = 0; i < s.group.size(); ++i)
      if (SameGroup(s, static_cast<int>(i), part)) m.push_back(static_cast<int>(i));
    return m;
  }
  double GroupMass(const State& s, int part) const {
    double m = 0;
    for (int i : Members(s, part)) m += F(i).mass_kg;
    return m;
  }
  std::string GroupText(const State& s, int part) const {
    std::vector<std::string> others;
    for (int i : Members(s, part))
      if (i != part) others.push_back(Name(i));
    return others.empty() ? Name(part) : Name(part) + " (with " + Join(others, ", ") + ")";
  }

  // Whether `part` is fixed by the vise: clamped itself, or fastened to the clamped part by fits
  // that leave nothing free along their axes.
  bool Clamped(const State& s, int part, std::string* why) const {
    if (s.vise == part) return true;
    if (!InVise(s, part)) {
      *why = Name(part) + " is not in the vise";
      return false;
    }
    for (const Fit& f : s.fits) {
      if ((f.peg == part || f.hole_part == part) && f.free_along) {
        *why = fmt::format(
            "{} is not clamped: it is fastened to the clamped {} only by (FITS-IN {} {}), which "
            "leaves it free to slide along the fit's axis, the direction of the insertion "
            "(VI.2: nothing would be holding it)",
            Name(part), Name(s.vise), Name(f.peg), HoleText(f));
        return false;
      }
    }
    return true;
  }

  // ---- requirements -----------------------------------------------------------------------

  // The vise angle (rad) that takes `comp` of `part` as the hand holds it: V's x (along which a
  // clamped part sticks out) must lie along the component's axis; the vise turns only to -90, 0
  // or +90 degrees (VI.2). Empty and *why when none does.
  std::optional<double> ClampAngle(int part, int comp, std::string* why) const {
    const Eigen::Vector3d a = AxisW(part, comp);
    if (std::abs(a.z()) < kParallel) return 0.0;
    // Ry(vry) takes V's x to (cos vry, 0, -sin vry): pointing up at vry = -90 degrees. A part
    // pointing down out of the jaws could not be reached from above.
    if (std::abs(a.z()) > 1 - kParallel) return -kPi / 2;
    *why = fmt::format(
        "{} {}'s axis is {} deg from the horizontal; the vise's jaws take it only "
        "at -90, 0 or +90 degrees and the hand turns only about the vertical",
        Name(part), scene_.part(part).component(comp).name,
        Deg(std::asin(std::min(1.0, std::abs(a.z())))));
    return std::nullopt;
  }

  // Empty when the feedback planner's PLACE-IN-VISE (pick_place_steps.h, VisePose) can clamp
  // part `p`: its longest solid cylinder, lying horizontal as the hand holds it (the vise at 0
  // deg); else why not.
  std::string CheckRoundStock(int p) const {
    int round = -1;
    const Part& part = scene_.part(p);
    for (std::size_t c = 0; c < part.components.size(); ++c) {
      const Primitive& prim = part.components[c].primitive;
      if (prim.type != PrimitiveType::kCylinder) continue;
      if (round < 0 ||
          prim.length > part.components[static_cast<std::size_t>(round)].primitive.length)
        round = static_cast<int>(c);
    }
    if (round < 0) {
      return fmt::format(
          "the vise clamps round stock (the feedback planner's PLACE-IN-VISE): {} has no solid "
          "cylinder",
          Name(p));
    }
    if (std::abs(AxisW(p, round).z()) >= kParallel) {
      return fmt::format(
          "the vise clamps a part's longest solid cylinder lying horizontal (the feedback "
          "planner's PLACE-IN-VISE, the vise at 0 deg): {} {} stands {} deg from the horizontal",
          Name(p), part.component(round).name,
          Deg(std::asin(std::min(1.0, std::abs(AxisW(p, round).z())))));
    }
    return "";
  }

  std::string CheckClampable(const State& s, const ObjRef& x) const {
    if (!scene_.vise) return "the scene has no vise";
    const AxisSpec& vg = sc_.robot.axis(Axis::kVG);
    if (!vg.present) return "the robot's vise has no jaw axis (VG)";
    std::string why;
    if (!ClampAngle(x.part, x.comp, &why)) return why;
    // For a plan to compile (PlanOptions::clamps_as_compiled): what the feedback planner's
    // PLACE-IN-VISE clamps. The search then tries the other options instead of a plan that would
    // not compile.
    if (opt_.clamps_as_compiled) {
      const std::string round_why = CheckRoundStock(x.part);
      if (!round_why.empty()) return round_why;
    }
    // The part's extent along the clamp axis and across the jaws (W, start orientation; the jaws
    // close horizontally across the axis).
    const auto [lo, hi] = scene_.part(x.part).BoundingBox();
    const Eigen::Vector3d a = AxisW(x.part, x.comp);
    Eigen::Vector3d across = Eigen::Vector3d::UnitZ().cross(a);
    const bool vertical = across.norm() < kParallel;
    double length_lo = 1e9, length_hi = -1e9, width_lo[2] = {1e9, 1e9}, width_hi[2] = {-1e9, -1e9};
    const Eigen::Vector3d dirs[2] = {vertical ? Eigen::Vector3d::UnitX() : across.normalized(),
                                     Eigen::Vector3d::UnitY()};
    for (int c = 0; c < 8; ++c) {
      const Eigen::Vector3d p_P((c & 1) ? hi.x() : lo.x(), (c & 2) ? hi.y() : lo.y(),
                                (c & 4) ? hi.z() : lo.z());
      const Eigen::Vector3d p = F(x.part).X_WP.rotation() * p_P;
      length_lo = std::min(length_lo, p.dot(a));
      length_hi = std::max(length_hi, p.dot(a));
      for (int k = 0; k < 2; ++k) {
        width_lo[k] = std::min(width_lo[k], p.dot(dirs[k]));
        width_hi[k] = std::max(width_hi[k], p.dot(dirs[k]));
      }
    }
    // A vertical part can be turned about its axis to offer its narrower side.
    const double width = vertical ? std::min(width_hi[0] - width_lo[0], width_hi[1] - width_lo[1])
                                  : width_hi[0] - width_lo[0];
    if (width > vg.max + 1e-9) {
      return fmt::format("{} is {:.4g} in across the jaws; the vise opens only to {:.4g} in",
                         Name(x.part), width, vg.max);
    }
    const double jaw_depth = scene_.vise->jaw_size.x();
    const double protrusion = (length_hi - length_lo) - jaw_depth;
    const double need = F(x.part).needed_protrusion;
    if (protrusion <= need + 1e-9) {
      return fmt::format(
          "{} is {:.4g} in long: gripped over the jaws' {:.4g} in it sticks out "
          "{:.4g} in, and the description inserts {:.4g} in onto it",
          Name(x.part), length_hi - length_lo, jaw_depth, Clean(protrusion), need);
    }
    const double load = GroupMass(s, x.part) * kGravity + InsertingForce();
    if (F(x.part).vise_capacity_n < load) {
      return fmt::format(
          "the vise's grip on {} ({:.3g} N) does not carry {:.3g} N (its weight "
          "and the inserting force)",
          Name(x.part), F(x.part).vise_capacity_n, load);
    }
    return "";
  }

  double InsertingForce() const { return sc_.robot.Parameter("inserting-force").value_or(0.0); }

  // Whether a part let go stays where it is (VI.3 (7)).
  std::string CheckSupported(const State& s, int x, std::string* how, bool* turns = nullptr) const {
    if (s.vise == x) {
      *how = Name(x) + " stays clamped in the vise";
      return "";
    }
    if (InVise(s, x)) {
      for (const Fit& f : s.fits) {
        if (f.hole_part == x && f.free_about && SameGroup(s, f.peg, s.vise)) {
          // A part free to turn on a pin settles with its center of mass below the pin's axis
          // (Fig 6.2): it stays as placed only if that is where it already is.
          const Component& h = scene_.part(x).component(f.hole_comp);
          const Eigen::Vector3d a_P = h.X_PC.rotation().col(2);
          if (std::abs((F(x).X_WP.rotation() * a_P).z()) > 1 - kParallel) {
            *how = fmt::format("{} rests on the upright {}", Name(x), Name(f.peg));
            return "";
          }
          if (opt_.settle) return SettledOnPin(s, f, x, how, turns);
          Eigen::Vector3d v = F(x).com_P - h.X_PC.translation();
          v -= v.dot(a_P) * a_P;
          const double dz = (F(x).X_WP.rotation() * v).z();
          if (dz < -1e-4) {
            *how = fmt::format(
                "{} hangs on {} with its center of mass {:.3g} in below the pin's "
                "axis: it is stable as placed (Fig 6.2)",
                Name(x), Name(f.peg), -dz);
            return "";
          }
          // Not a fall: it stays on the pin, but turns until it rests, so its orientation is no
          // longer known (VI.2: "we cannot place the piston rod onto the pin").
          if (turns != nullptr) *turns = true;
          *how = fmt::format(
              "{} stays on {} but is free to turn with its center of mass "
              "{:.3g} in {} the pin's axis: let go, it turns until it rests and its "
              "orientation is no longer known (VI.2, Fig 6.2)",
              Name(x), Name(f.peg), std::abs(dz), dz > 0 ? "above" : "on");
          return "";
        }
        if (f.peg == x && SameGroup(s, f.hole_part, s.vise)) {
          const double half = scene_.part(x).component(f.peg_comp).primitive.length / 2;
          if (f.partly && !(f.depth >= half)) {
            return fmt::format(
                "{} is only partly in {} ({}): its center of mass, {:.3g} in from "
                "its end, is outside the hole and it would tip out",
                Name(x), Name(f.hole_part),
                std::isnan(f.depth) ? "depth not given" : fmt::format("{:.3g} in", f.depth), half);
          }
          *how = fmt::format("{} is held in {}'s hole", Name(x), Name(f.hole_part));
          return "";
        }
      }
    }
    if (!s.moved[static_cast<std::size_t>(x)]) {
      *how = Name(x) + " is still where it started";
      return "";
    }
    return "nothing would hold " + Name(x) + " once let go";
  }

  // Fig 6.2 by physics: the part settled on the pin in the Bullet world, put on a little off the
  // orientation it is held in (its declared angular uncertainty) either way.
  std::string SettledOnPin(const State& s, const Fit& f, int x, std::string* how,
                           bool* turns) const {
    const Placement* pl = scene_.PlacementOf(x);
    const double off = std::max(Degrees(1), pl ? pl->uncertainty.angle : 0.0);
    double worst = 0.0;
    for (double roll : {off, -off}) {
      const auto key = std::make_tuple(f.peg, f.hole_part, f.hole_comp, s.vise_angle, roll);
      auto it = settled_.find(key);
      if (it == settled_.end()) {
        it = settled_
                 .emplace(key, opt_.settle(f.peg, f.peg_comp, f.hole_part, f.hole_comp,
                                           s.vise_angle, roll))
                 .first;
      }
      worst = std::max(worst, it->second);
    }
    if (worst < opt_.settle_turn_limit) {
      *how = fmt::format(
          "{} settled on {} in the Bullet world from {} deg either way turns at "
          "most {} deg: it is stable as placed (Fig 6.2, by physics)",
          Name(x), Name(f.peg), Deg(off), Deg(worst));
      return "";
    }
    if (turns != nullptr) *turns = true;
    *how = fmt::format(
        "{} settled on {} in the Bullet world from {} deg off turns {} deg: let "
        "go, its orientation is no longer known (VI.2, Fig 6.2, by physics)",
        Name(x), Name(f.peg), Deg(off), Deg(worst));
    return "";
  }

  // Openings of a part's holes (directions in P) that reach its surface, other than `except`.
  std::vector<std::pair<int, Eigen::Vector3d>> Openings(int part, int except) const {
    std::vector<std::pair<int, Eigen::Vector3d>> out;
    const Part& p = scene_.part(part);
    for (std::size_t i = 0; i < p.components.size(); ++i) {
      const Component& h = p.components[i];
      if (!h.primitive.is_hole() || h.parent < 0 || static_cast<int>(i) == except) continue;
      const Component& host = p.component(h.parent);
      const Eigen::Vector3d z = host.X_PC.rotation().col(2);
      if (std::abs(h.X_PC.rotation().col(2).dot(z)) < 1 - kParallel) continue;
      const double offset = (h.X_PC.translation() - host.X_PC.translation()).dot(z);
      const double hl = h.primitive.HalfExtents().z(), hz = host.primitive.HalfExtents().z();
      if (offset + hl >= hz - 1e-6) out.emplace_back(static_cast<int>(i), z);
      if (offset - hl <= -hz + 1e-6) out.emplace_back(static_cast<int>(i), -z);
    }
    return out;
  }

  // (FACING+ ([PART] TOP) UP|DOWN) for the part's root component as it is, or "".
  std::string Facing(int part) const {
    const Component& c = scene_.part(part).component(0);
    const double z = (F(part).X_WP.rotation() * c.X_PC.rotation().col(2)).z();
    if (std::abs(z) < 1 - kParallel) return "";
    const std::string ref = c.aliases.empty() ? Name(part) : "[" + c.aliases.front() + "]";
    return fmt::format("(FACING+ ({} TOP) {})", ref, z > 0 ? "UP" : "DOWN");
  }

  // VI.2: a part fitted inside another (the pin in the piston) is reached through that part's
  // opening: from above, since the hand comes down onto it, leading with the held part's lowest
  // end. Records the orientations this needs on the GRASPs that set them (Fig 1.8's FACING+).
  std::string CheckPath(State* s, const ObjRef& peg, const ObjRef& hole) const {
    if (s->hand != hole.part) return "";
    for (const Fit& f : s->fits) {
      if (f.peg != peg.part || f.hole_part == hole.part) continue;
      const int r = f.hole_part;
      if (s->turned[static_cast<std::size_t>(r)]) {
        return fmt::format(
            "{} sits in {}, so {} must reach it through {}'s opening, but {} was "
            "let go free to turn on {} and its orientation is not known (VI.2, "
            "Fig 6.2)",
            Name(peg.part), Name(r), Name(hole.part), Name(r), Name(r), Name(peg.part));
      }
      bool up = false;
      std::vector<std::string> faces;
      for (const auto& [comp, d_P] : Openings(r, f.hole_comp)) {
        const double z = (F(r).X_WP.rotation() * d_P).z();
        up = up || z > 1 - kParallel;
        faces.push_back(scene_.part(r).component(comp).name + (z > 1 - kParallel    ? " up"
                                                               : z < -1 + kParallel ? " down"
                                                                                    : " sideways"));
      }
      if (!up) {
        return fmt::format(
            "{} sits in {}, so {} must reach it through an opening of {} from "
            "above, but {} (VI.2: orientations with the cavity facing down give "
            "no path)",
            Name(peg.part), Name(r), Name(hole.part), Name(r),
            faces.empty() ? "it has no opening" : "its openings face " + Join(faces, ", "));
      }
      // The held part leads with the component that takes the pin: its lowest.
      const Part& q = scene_.part(hole.part);
      const int lead =
          q.component(hole.comp).primitive.is_hole() ? q.component(hole.comp).parent : hole.comp;
      const double z_lead =
          (F(hole.part).X_WP.rotation() * q.component(lead).X_PC.translation()).z();
      for (std::size_t i = 0; i < q.components.size(); ++i) {
        if (q.components[i].primitive.is_hole()) continue;
        const double z = (F(hole.part).X_WP.rotation() * q.components[i].X_PC.translation()).z();
        if (z < z_lead - 1e-6) {
          return fmt::format(
              "{} must come down into {} leading with {}, but its {} is lower as "
              "the hand holds it",
              Name(hole.part), Name(r), q.component(lead).name, q.components[i].name);
        }
      }
      for (int part : {r, hole.part}) {
        const int g = s->last_grasp[static_cast<std::size_t>(part)];
        const std::string facing = Facing(part);
        if (g < 0 || facing.empty()) continue;
        PlanStep& grasp = s->steps[static_cast<std::size_t>(g)];
        if (grasp.such_that.empty()) {
          grasp.such_that = facing;
          grasp.why +=
              fmt::format("; kept {}: the hand turns only about the vertical, and {} needs {}",
                          facing, Name(hole.part),
                          part == r ? Name(r) + "'s opening facing up"
                                    : "it to lead with its " + q.component(lead).name);
        }
      }
    }
    return "";
  }

  std::string CheckAlignable(const State& s, const ObjRef& a, const ObjRef& b) const {
    const ObjRef* held = s.hand == a.part ? &a : s.hand == b.part ? &b : nullptr;
    const ObjRef* fixed = held == &a ? &b : &a;
    if (held == nullptr) return "neither part is in the hand";
    const double e_held = std::abs(AxisW(held->part, held->comp).z());
    const double e_fixed = s.vise == fixed->part ? std::abs(std::sin(s.vise_angle))
                                                 : std::abs(AxisW(fixed->part, fixed->comp).z());
    if (std::abs(e_held - e_fixed) < kParallel) return "";
    return fmt::format(
        "the hand turns only about the vertical: {}'s axis is {} deg from the "
        "horizontal as held, {}'s {} deg (vise at {} deg)",
        held->text, Deg(std::asin(std::min(1.0, e_held))), fixed->text,
        Deg(std::asin(std::min(1.0, e_fixed))), Deg(s.vise_angle));
  }

  std::string CheckSturdy(const State& s, int held) const {
    const double load = GroupMass(s, held) * kGravity + InsertingForce();
    if (F(held).grip_capacity_n < load) {
      return fmt::format(
          "the hand's grip on {} ({:.3g} N) does not carry {:.3g} N (the "
          "subassembly's weight and the pushing force)",
          Name(held), F(held).grip_capacity_n, load);
    }
    return "";
  }

  using Bindings = std::map<std::string, std::vector<ObjRef>>;

  std::vector<ObjRef> Bound(const Bindings& b, const RoleRef& r, int one_of) const {
    const std::vector<ObjRef>& all = b.at(r.role);
    if (r.one_of) return {all.at(static_cast<std::size_t>(std::max(0, one_of)))};
    return all;
  }

  std::string Check(const Condition& c, const Bindings& b, int one_of, State* s) const {
    std::vector<std::vector<ObjRef>> args;
    for (const RoleRef& r : c.roles) args.push_back(Bound(b, r, one_of));
    const auto first = [&](std::size_t i) -> const ObjRef& { return args.at(i).front(); };
    if (c.name == "HAND-EMPTY")
      return s->hand < 0 ? "" : "the hand holds " + GroupText(*s, s->hand);
    if (c.name == "VISE-EMPTY")
      return s->vise < 0 ? "" : "the vise holds " + GroupText(*s, s->vise);
    for (std::size_t i = 0; i < args.size(); ++i) {
      for (const ObjRef& x : args[i]) {
        if (c.name == "HELD" && s->hand != x.part) return Name(x.part) + " is not in the hand";
        if (c.name == "IN-VISE" && !InVise(*s, x.part)) return Name(x.part) + " is not in the vise";
        if (c.name == "GRASPABLE") {
          if (!F(x.part).graspable)
            return "the hand cannot hold " + Name(x.part) + ": " + F(x.part).grasp;
          const double w = GroupMass(*s, x.part) * kGravity;
          if (F(x.part).grip_capacity_n < w) {
            return fmt::format("the hand's grip on {} ({:.3g} N) does not carry {:.3g} N",
                               Name(x.part), F(x.part).grip_capacity_n, w);
          }
        }
        if (c.name == "CLAMPABLE") {
          const std::string why = CheckClampable(*s, x);
          if (!why.empty()) return why;
        }
        if (c.name == "SUPPORTED") {
          std::string how;
          const std::string why = CheckSupported(*s, x.part, &how);
          if (!why.empty()) return why;
        }
        if (c.name == "STURDY") {
          const std::string why = CheckSturdy(*s, x.part);
          if (!why.empty()) return why;
        }
      }
    }
    if (c.name == "ALIGNABLE" || c.name == "PATH-THROUGH-OPENING") {
      for (const ObjRef& y : args.at(1)) {
        const std::string why =
            c.name == "ALIGNABLE" ? CheckAlignable(*s, first(0), y) : CheckPath(s, first(0), y);
        if (!why.empty()) return why;
      }
    }
    return "";
  }

  // ---- applying operators -------------------------------------------------------------------

  void Effect(const Condition& c, const Bindings& b, int one_of, State* s,
              const Fit& partly) const {
    const std::vector<ObjRef> x = Bound(b, c.roles.at(0), one_of);
    const int p = x.front().part;
    if (c.name == "HELD") {
      s->hand = p;
      for (int m : Members(*s, p)) s->moved[static_cast<std::size_t>(m)] = true;
    } else if (c.name == "RELEASED") {
      s->hand = -1;
    } else if (c.name == "CLAMPED") {
      std::string why;
      s->vise = p;
      s->vise_angle = ClampAngle(p, x.front().comp, &why).value_or(0.0);
    } else if (c.name == "UNCLAMPED") {
      s->vise = -1;
    } else if (c.name == "FITS-IN") {
      for (const ObjRef& h : Bound(b, c.roles.at(1), one_of)) {
        Fit f = partly;
        f.peg = p;
        f.peg_comp = x.front().comp;
        f.hole_part = h.part;
        f.hole_comp = HoleOf(h);
        f.free_along = c.free_along_axis;
        f.free_about = c.free_about_axis;
        if (f.hole_comp < 0) f.hole_comp = h.comp;
        s->fits.push_back(f);
        const int from = s->group[static_cast<std::size_t>(h.part)];
        const int to = s->group[static_cast<std::size_t>(p)];
        for (int& g : s->group)
          if (g == from) g = to;
      }
    }
  }

  // A setup operator (GRASP, UNGRASP, PLACE-IN-VISE, REMOVE-FROM-VISE) on one part.
  std::string Apply(const std::string& op_name, const ObjRef& x, const std::string& purpose,
                    std::size_t k, State* s) {
    ++nodes_;
    const OperatorSpec& op = ops_.Get(op_name);
    Bindings b{{op.arguments.at(0), {x}}};
    std::string how;
    bool turns = false;
    if (op_name == "UNGRASP") CheckSupported(*s, x.part, &how, &turns);
    for (const Condition& c : op.requires_) {
      const std::string why = Check(c, b, -1, s);
      if (!why.empty())
        return fmt::format("({} OBJ: {}) fails {}: {}", op.name, Name(x.part), c.ToString(), why);
    }
    PlanStep st;
    st.op = op.name;
    st.args = {{"OBJ", Name(x.part)}};
    st.parts = {x.part};
    st.description_step = static_cast<int>(k);
    st.why = purpose;
    if (op_name == "GRASP") st.why += "; " + F(x.part).grasp;
    if (op_name == "UNGRASP" && !how.empty()) st.why += "; " + how;
    if (turns) s->turned[static_cast<std::size_t>(x.part)] = true;
    if (op_name == "GRASP") s->turned[static_cast<std::size_t>(x.part)] = false;
    for (const Condition& c : op.establishes) Effect(c, b, -1, s, Fit{});
    if (op_name == "PLACE-IN-VISE") {
      st.comment = "vise at " + Deg(s->vise_angle) + " deg";
      st.why += fmt::format(
          "; the vise at {} deg lines its jaws up with {} as the hand holds "
          "it (the hand turns only about the vertical)",
          Deg(s->vise_angle), x.text);
    }
    if (op_name == "GRASP")
      s->last_grasp[static_cast<std::size_t>(x.part)] = static_cast<int>(s->steps.size());
    s->steps.push_back(std::move(st));
    return "";
  }

  std::string Hold(const ObjRef& h, const std::string& purpose, std::size_t k, State* s) {
    if (s->hand == h.part) return "";
    if (s->hand >= 0) {
      const int held = s->hand;
      std::string why = Apply("UNGRASP", ObjRef{held, 0, Name(held), ""},
                              "the hand must be free to take " + Name(h.part), k, s);
      if (!why.empty()) return why;
    }
    return Apply("GRASP", h, purpose, k, s);
  }

  std::string Clamp(const ObjRef& c, const std::string& purpose, std::size_t k, State* s) {
    if (s->vise == c.part) return "";
    std::string why;
    if (InVise(*s, c.part) && !Clamped(*s, c.part, &why)) return why;
    if (s->vise >= 0) {
      return fmt::format(
          "{} must be clamped but the vise holds {}, and no operator sets that "
          "down elsewhere",
          Name(c.part), GroupText(*s, s->vise));
    }
    // What the vise and the hand can take, before any step is spent on it.
    const std::string clamp = CheckClampable(*s, c);
    if (!clamp.empty() || !F(c.part).graspable) {
      std::vector<std::string> reasons;
      if (!clamp.empty()) reasons.push_back("the vise cannot take " + Name(c.part) + ": " + clamp);
      if (!F(c.part).graspable) {
        reasons.push_back("the hand cannot hold " + Name(c.part) +
                          " to put it in the vise: " + F(c.part).grasp);
      }
      return Join(reasons, "; and ");
    }
    why = Hold(c, "to put it in the vise: " + purpose, k, s);
    if (!why.empty()) return why;
    why = Apply("PLACE-IN-VISE", c, purpose, k, s);
    if (!why.empty()) return why;
    return Apply("UNGRASP", c, "it stays in the vise; the hand is needed for the next part", k, s);
  }

  std::string Free(const ObjRef& x, std::size_t k, State* s) {
    if (!InVise(*s, x.part)) return "";
    if (s->hand >= 0 && SameGroup(*s, s->hand, x.part)) {
      const int held = s->hand;
      return Apply("REMOVE-FROM-VISE", ObjRef{held, 0, Name(held), ""},
                   fmt::format("step {} needs {} free to move", k + 1, Name(x.part)), k, s);
    }
    return fmt::format("{} is in the vise and the hand holds nothing fastened to it", Name(x.part));
  }

  std::vector<Choice> Choices(const Step& st, const State& s) const {
    static const OperatorOption kOnly{"AS-WRITTEN", {}, {}};
    std::vector<const OperatorOption*> options;
    for (const OperatorOption& o : st.spec->options) options.push_back(&o);
    if (options.empty()) options.push_back(&kOnly);
    std::vector<Choice> out;
    for (const OperatorOption* o : options) {
      std::string one_of_role;
      for (const Condition& c : o->conditions)
        for (const RoleRef& r : c.roles)
          if (r.one_of) one_of_role = r.role;
      if (one_of_role.empty()) {
        out.push_back({o, -1, o->name + Describe(*o, st, -1)});
        continue;
      }
      // Sturdiness (VI.2): hold the part that leaves the least weight hanging on the fits, which
      // are free to turn and slide.
      const std::vector<ObjRef>& cands = st.roles.at(one_of_role);
      std::vector<int> order(cands.size());
      for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
      const auto hanging = [&](int i) {
        const int h = cands[static_cast<std::size_t>(i)].part;
        double m = 0;
        for (int p : Members(s, h)) {
          bool pushed = false;
          for (const ObjRef& r : st.roles.at(st.spec->arguments.front())) pushed |= r.part == p;
          if (p != h && !pushed) m += F(p).mass_kg;
        }
        return m;
      };
      std::stable_sort(order.begin(), order.end(),
                       [&](int a, int b) { return hanging(a) < hanging(b) - 1e-12; });
      for (int i : order) {
        out.push_back({o, i,
                       o->name + Describe(*o, st, i) +
                           fmt::format(" [{:.3g} g would hang on the fits]", hanging(i) * 1000)});
      }
    }
    return out;
  }

  std::string Describe(const OperatorOption& o, const Step& st, int one_of) const {
    std::vector<std::string> parts;
    for (const Condition& c : o.conditions) {
      std::vector<std::string> names;
      for (const ObjRef& x : Bound(st.roles, c.roles.at(0), one_of)) names.push_back(Name(x.part));
      parts.push_back(ToLower(c.name) + " " + Join(names, "+"));
    }
    return parts.empty() ? "" : " (" + Join(parts, ", ") + ")";
  }

  // Establishes the option's prerequisites, checks the operator's requirements, applies it.
  std::string Achieve(std::size_t k, const Step& st, const Choice& ch, State* s) {
    const std::string purpose =
        fmt::format("for step {} ({} {})", k + 1, st.spec->name, ch.option->name);
    for (const char* kind : {"CLAMPED", "HELD", "FREE"}) {
      for (const Condition& c : ch.option->conditions) {
        if (c.name != kind) continue;
        for (const ObjRef& x : Bound(st.roles, c.roles.at(0), ch.one_of)) {
          std::string why;
          if (c.name == "CLAMPED") why = Clamp(x, purpose, k, s);
          if (c.name == "HELD") why = Hold(x, purpose, k, s);
          if (c.name == "FREE") why = Free(x, k, s);
          if (!why.empty()) return why;
        }
      }
    }
    ++nodes_;
    // Every option condition must still hold (a later prerequisite can undo an earlier one).
    for (const Condition& c : ch.option->conditions) {
      for (const ObjRef& x : Bound(st.roles, c.roles.at(0), ch.one_of)) {
        std::string why;
        if (c.name == "CLAMPED" && !Clamped(*s, x.part, &why)) return why;
        if (c.name == "HELD" && s->hand != x.part) return Name(x.part) + " is not in the hand";
        if (c.name == "FREE" && InVise(*s, x.part)) {
          return fmt::format("{} must be free to move but it is fastened to the clamped {}",
                             Name(x.part), Name(s->vise));
        }
      }
    }
    for (const Condition& c : st.spec->requires_) {
      const std::string why = Check(c, st.roles, ch.one_of, s);
      if (!why.empty()) return c.ToString() + " fails: " + why;
    }
    const ObjRef& peg = st.roles.at(st.spec->arguments.front()).front();
    std::vector<std::string> checks;
    if (st.spec->arguments.size() > 1) {
      for (const ObjRef& h : st.roles.at(st.spec->arguments.at(1))) {
        const int hc = HoleOf(h);
        const Primitive& pp = scene_.part(peg.part).component(peg.comp).primitive;
        if (st.spec->clearance && hc >= 0 && pp.is_cylindrical()) {
          const double c = scene_.part(h.part).component(hc).primitive.radius - pp.radius;
          const auto [lo, hi] = *st.spec->clearance;
          if (c < lo || c > hi) {
            return fmt::format(
                "the radial clearance of {} in {} is {:.4g} in, outside the "
                "strategy's {:g}..{:g} in (I.3 (4))",
                peg.text, h.text, c, lo, hi);
          }
          checks.push_back(fmt::format("clearance {:.4g} in", c));
        }
        if (st.spec->tolerates) {
          const auto u = [&](int p) {
            const Placement* pl = scene_.PlacementOf(p);
            return pl ? pl->uncertainty.position_radius : 0.0;
          };
          const double lateral = u(peg.part) + u(h.part) + sc_.robot.axis(Axis::kX).accuracy;
          if (lateral > *st.spec->tolerates) {
            return fmt::format(
                "{} and {} are uncertain by {:.3g} in laterally; {} tolerates "
                "{:.3g} in (I.3 (3))",
                Name(peg.part), Name(h.part), lateral, st.spec->name, *st.spec->tolerates);
          }
          checks.push_back(fmt::format("lateral uncertainty {:.3g} in", lateral));
        }
      }
    }
    const Fit partly = Partly(st);
    for (const Condition& c : st.spec->establishes) Effect(c, st.roles, ch.one_of, s, partly);
    PlanStep out;
    out.op = st.spec->name;
    out.from_description = true;
    out.description_step = static_cast<int>(k);
    const std::vector<ObjRef>& holes = st.roles.at(st.spec->arguments.back());
    if (st.spec->name == "INSERT") {
      out.args = {{"OBJ1", peg.text}};
      if (const sexpr::Node* obj2 = st.source->Arg(st.spec->arguments.back()))
        out.args.emplace_back("OBJ2", obj2->ToString());
      if (const sexpr::Node* such = st.source->Arg("SUCH-THAT")) out.such_that = such->ToString();
    } else {
      // Fig 1.8 writes a push by its pin and the fits it completes.
      out.args = {{"OBJ", peg.text}};
      std::vector<std::string> fits;
      for (const ObjRef& h : holes) fits.push_back("(FITS-IN " + peg.text + " " + h.text + ")");
      out.such_that = fits.size() == 1 ? fits.front() : "(AND " + Join(fits, " ") + ")";
    }
    out.parts.push_back(peg.part);
    for (const ObjRef& h : holes) out.parts.push_back(h.part);
    std::string held = s->hand >= 0 ? Name(s->hand) : "nothing";
    out.why = fmt::format("option {}: the hand holds {}, the vise {} at {} deg{}{}", ch.label, held,
                          s->vise >= 0 ? "clamps " + GroupText(*s, s->vise) : "is empty",
                          Deg(s->vise_angle), checks.empty() ? "" : "; ", Join(checks, ", "));
    if (!failed_before_.empty()) out.why += "; chosen after: " + failed_before_;
    s->steps.push_back(std::move(out));
    return "";
  }

  std::string Search(std::size_t k, const State& s, State* out, int depth) {
    const std::string indent(static_cast<std::size_t>(2 * depth), ' ');
    if (nodes_ > opt_.max_nodes) {
      return fmt::format("the search bound of {} operator applications was reached",
                         opt_.max_nodes);
    }
    if (k == steps_.size()) {
      *out = s;
      if (out->hand >= 0) {
        // Fig 1.8 ends with the hand empty; where the finished subassembly is set down is the
        // pick-and-place planner's business, so this release is not checked for support.
        PlanStep st;
        st.op = "UNGRASP";
        st.args = {{"OBJ", Name(out->hand)}};
        st.parts = {out->hand};
        st.description_step = static_cast<int>(k) - 1;
        st.why = "the plan ends with the hand empty (Fig 1.8)";
        out->steps.push_back(std::move(st));
        out->hand = -1;
      }
      return "";
    }
    const Step& st = steps_[k];
    std::vector<std::string> failures;
    for (const Choice& ch : Choices(st, s)) {
      State t = s;
      failed_before_ = Join(failures, "; ");
      const std::string why = Achieve(k, st, ch, &t);
      tried_.push_back(fmt::format("{}step {} {} option {}: {}", indent, k + 1, st.spec->name,
                                   ch.label, why.empty() ? "prerequisites met" : "fails: " + why));
      if (!why.empty()) {
        failures.push_back(ch.option->name + ": " + why);
        continue;
      }
      State done;
      const std::string later = Search(k + 1, t, &done, depth + 1);
      if (later.empty()) {
        *out = std::move(done);
        return "";
      }
      tried_.push_back(fmt::format("{}  backtrack from step {} {} option {}", indent, k + 1,
                                   st.spec->name, ch.option->name));
      failures.push_back(ch.option->name + ": then " + later);
    }
    return fmt::format("step {} ({} at {}) has no feasible option: {}", k + 1, st.spec->name,
                       st.source->loc.ToString(), Join(failures, "; "));
  }

  const Scenario& sc_;
  const SceneModel& scene_;
  const OperatorLibrary& ops_;
  PlanOptions opt_;
  std::vector<Step> steps_;
  std::vector<PartFacts> facts_;
  std::vector<std::string> fact_lines_;
  std::vector<std::string> tried_;
  std::string failed_before_;
  int nodes_ = 0;
  mutable std::map<std::tuple<int, int, int, double, double>, double> settled_;
};

}  // namespace

PlanResult PlanAssembly(const Scenario& scenario, const OperatorLibrary& ops,
                        const PlanOptions& options) {
  return Planner(scenario, ops, options).Run();
}

namespace {
// (AND a b) laid out as Fig 1.8 does: one conjunct a line, under the first.
std::string Indented(const std::string& such_that, const std::string& pad) {
  const std::string head = "(AND ";
  if (such_that.rfind(head, 0) != 0) return such_that;
  const std::string under(pad.size() + std::string("SUCH-THAT: ").size() + head.size(), ' ');
  std::string out;
  int depth = 0;
  for (std::size_t i = 0; i < such_that.size(); ++i) {
    const char c = such_that[i];
    if (c == '(' || c == '[') ++depth;
    if (c == ')' || c == ']') --depth;
    if (c == ' ' && depth == 1 && i > head.size() - 1) {
      out += "\n" + under;
      continue;
    }
    out += c;
  }
  return out;
}
}  // namespace

std::string FormatPlan(const PlanResult& result) {
  std::string out;
  for (const PlanStep& st : result.steps) {
    const std::string head = "(" + st.op + " ";
    const std::string pad(head.size(), ' ');
    std::string s = head;
    bool first = true;
    for (const auto& [key, value] : st.args) {
      s += (first ? "" : "\n" + pad) + key + ": " + value;
      first = false;
    }
    if (!st.such_that.empty()) s += "\n" + pad + "SUCH-THAT: " + Indented(st.such_that, pad);
    s += ")";
    if (!st.comment.empty()) s += "  ; " + st.comment;
    out += s + "\n";
  }
  return out;
}

nlohmann::json PlanJson(const PlanResult& result) {
  nlohmann::json j;
  j["feasible"] = result.feasible;
  nlohmann::json plan = nlohmann::json::array();
  for (const PlanStep& st : result.steps) {
    nlohmann::json s;
    s["op"] = st.op;
    for (const auto& [key, value] : st.args) {
      s[ToLower(key)] = value;
    }
    s["such_that"] = st.such_that.empty() ? nlohmann::json() : nlohmann::json(st.such_that);
    if (!st.comment.empty()) s["note"] = st.comment;
    s["why"] = st.why;
    plan.push_back(s);
  }
  j["plan"] = plan;
  if (!result.feasible) j["reason"] = result.reason;
  j["nodes"] = result.nodes;
  j["tried"] = result.tried;
  return j;
}

}  // namespace lama::assembly
