#include "planner/feedback/peg_in_hole_planner.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

#include "engine/common/error.h"
#include "engine/common/text.h"
#include "engine/common/units.h"
#include "engine/spatial/box.h"
#include "planner/feedback/contact_sampling.h"

namespace lama::feedback {
namespace {

using spatial::Interval;

// A constant amount written in a strategy: a number or (RADIAN x) (DEGREE x) (INCH x) (MM x).
double EvalAmount(const sexpr::Node& n) {
  if (n.IsNumber()) return n.number;
  if (n.IsList() && n.size() == 2 && n[0].IsSymbol() && n[1].IsNumber()) {
    const std::string& h = n[0].text;
    if (h == "RADIAN" || h == "RADIANS" || h == "INCH" || h == "INCHES") return n[1].number;
    if (h == "DEGREE" || h == "DEGREES") return Degrees(n[1].number);
    if (h == "MM") return n[1].number / 25.4;
  }
  throw InputError(n.loc, "the feedback planner needs a constant amount here, got " + n.ToString());
}

std::string Num(double v) { return fmt::format("{:.4f}", std::abs(v) < 5e-5 ? 0.0 : v); }

// The constraint heads of a SUCH-THAT, AND flattened.
void Heads(const sexpr::Node& c, std::vector<const sexpr::Node*>* out) {
  if (c.IsList() && c.Head() == "AND") {
    for (std::size_t i = 1; i < c.size(); ++i) Heads(c[i], out);
  } else {
    out->push_back(&c);
  }
}

const sexpr::Node* FindConstraint(const StrategyStep& step, std::string_view head) {
  if (!step.such_that) return nullptr;
  std::vector<const sexpr::Node*> all;
  Heads(*step.such_that, &all);
  for (const sexpr::Node* c : all) {
    if (c->IsList() && c->Head() == head) return c;
  }
  return nullptr;
}

// The argument (PEG or HOLE) a feature expression (ARG FEATURE) or ARG names.
std::string ArgOf(const sexpr::Node& n) {
  if (n.IsSymbol()) return n.text;
  if (n.IsList() && n.size() >= 1 && n[0].IsSymbol()) return n[0].text;
  return "";
}

struct Relation {
  int axis = -1;    // R axis
  double side = 0;  // the moving center must end on this side (+1 / -1) of the fixed one's
};

// LEFT-OF / RIGHT-OF / ABOVE / BELOW between the two centers, as a side for the moving object.
std::optional<Relation> CenterRelation(const StrategyStep& step, bool hole_moves) {
  static const std::pair<const char*, std::pair<int, double>> kRel[] = {
      {"LEFT-OF", {1, 1.0}}, {"RIGHT-OF", {1, -1.0}}, {"ABOVE", {2, 1.0}}, {"BELOW", {2, -1.0}}};
  for (const auto& [name, ax] : kRel) {
    const sexpr::Node* c = FindConstraint(step, name);
    if (c == nullptr || c->size() != 3) continue;
    const std::string first = ArgOf((*c)[1]);
    const bool first_moves = (first == "HOLE") == hole_moves;
    return Relation{ax.first, first_moves ? ax.second : -ax.second};
  }
  return std::nullopt;
}

Axis AxisOfR(int k) { return k == 0 ? Axis::kX : k == 1 ? Axis::kY : Axis::kZ; }

// While it lives, the contact simulation samples the nominal pose alone (no lateral, vertical,
// angular or approach uncertainty); the sampling is restored when it goes.
class NominalSampling {
 public:
  explicit NominalSampling(SimWorld* sim) : sim_(sim), saved_(sim->sampling) {
    sim_->sampling.lateral = sim_->sampling.vertical = sim_->sampling.angle = 0.0;
    sim_->sampling.approach = 0.0;
  }
  ~NominalSampling() { sim_->sampling = saved_; }
  NominalSampling(const NominalSampling&) = delete;
  NominalSampling& operator=(const NominalSampling&) = delete;

 private:
  SimWorld* sim_;
  RelativeUncertainty saved_;
};

class Planner {
 public:
  Planner(const Scenario& scenario, const StrategyLibrary& library, const AssemblyStep& step,
          const ErrorPolicy& policy, OperationPlan* out)
      : scenario_(scenario), library_(library), step_(step), policy_(policy), out_(out) {}

  void Run(const std::string& strategy) {
    const sexpr::Node* obj1 = step_.Arg("OBJ1");
    const sexpr::Node* obj2 = step_.Arg("OBJ2");
    if (obj1 == nullptr || obj2 == nullptr)
      throw InputError(step_.loc, step_.op + " needs OBJ1: (the peg) and OBJ2: (the hole)");
    out_->plan_step = step_.form.ToString();
    out_->plan_loc = step_.loc;
    out_->strategy = strategy;
    setup_ = ResolveInsert(scenario_, *obj1, *obj2);
    out_->setup = setup_;
    const std::vector<ExpandedStep> steps = library_.Expand(strategy, {*obj1, *obj2});
    CheckPrerequisites(steps);
    sim_ = BuildSimWorld(scenario_, setup_);
    pos_ = setup_.p_R_start;
    r_ = setup_.r_start;
    steps_ = &steps;
    for (std::size_t i = 0; i < steps.size(); ++i) {
      const ExpandedStep* next = i + 1 < steps.size() ? &steps[i + 1] : nullptr;
      step_index_ = i;
      PlanStep(steps[i], next);
    }
    steps_ = nullptr;
  }

 private:
  const CylinderFeature& Moving() const { return setup_.moving(); }
  const CylinderFeature& Fixed() const { return setup_.fixed(); }
  double Lateral() const { return setup_.uncertainty.lateral; }
  double Along(int k) const { return k == 2 ? setup_.uncertainty.vertical : Lateral(); }

  // The moving feature's center and its mating mouth, in R, at the current pose.
  Eigen::Vector3d CenterR() const {
    return setup_.X_WR.inverse() * (pose_.X_offset * Moving().X_WC.translation());
  }
  Eigen::Vector3d MouthR() const {
    const Eigen::Vector3d axis_W =
        pose_.X_offset.rotation() * Moving().X_WC.rotation().col(2) * setup_.moving_end;
    return CenterR() + setup_.X_WR.rotation().transpose() * axis_W * (0.5 * Moving().length);
  }

  void CheckPrerequisites(const std::vector<ExpandedStep>& steps) {
    const double c = setup_.radial_clearance;
    const std::string fits = fmt::format("(FITS-IN [{}] [{} {}])", setup_.peg.part_name,
                                         setup_.hole.part_name, setup_.hole.component_name);
    if (c <= 0)
      throw InfeasibleError(fmt::format(
          "{}: prerequisite {} fails: the peg's radius {:.4g} in is not smaller than the hole's "
          "{:.4g} in (radial clearance {:.4g} in)",
          step_.loc.ToString(), fits, setup_.peg.radius, setup_.hole.radius, c));
    out_->prerequisites.push_back(
        fmt::format("{} holds: radial clearance {:.4g} in = {:.4g} - {:.4g}", fits, c,
                    setup_.hole.radius, setup_.peg.radius));
    std::vector<const Strategy*> seen;
    for (const ExpandedStep& e : steps) {
      for (const std::string& name : e.path) {
        const Strategy* s = library_.Find(name);
        if (s == nullptr || std::find(seen.begin(), seen.end(), s) != seen.end()) continue;
        seen.push_back(s);
        for (const sexpr::Node& p : s->prereqs) CheckPrereq(*s, p, c);
      }
    }
  }

  void CheckPrereq(const Strategy& s, const sexpr::Node& p, double clearance) {
    if (p.IsList() && p.size() == 3 && p[0].IsSymbol("CLEARANCE") && p[1].IsSymbol() &&
        p[2].IsNumber()) {
      const std::string& op = p[1].text;
      const double v = p[2].number;
      const bool ok = op == "<" ? clearance < v : op == ">" ? clearance > v : false;
      if (op != "<" && op != ">")
        throw InputError(p[1].loc, "CLEARANCE prerequisites compare with < or >");
      if (!ok)
        throw InfeasibleError(fmt::format(
            "{}: prerequisite {} of {} fails: the radial clearance of [{}] in [{} {}] is {:.4g} in",
            p.loc.ToString(), p.ToString(), s.name, setup_.peg.part_name, setup_.hole.part_name,
            setup_.hole.component_name, clearance));
      out_->prerequisites.push_back(
          fmt::format("{} of {} holds: clearance {:.4g} in", p.ToString(), s.name, clearance));
      return;
    }
    throw InputError(p.loc, "the feedback planner cannot test the prerequisite " + p.ToString());
  }

  PlannedMotion NewMotion(const ExpandedStep& e, Axis axis) {
    PlannedMotion m;
    m.label = e.Label();
    m.plan_step = out_->plan_step;
    m.plan_loc = step_.loc;
    m.strategy_loc = e.step->loc;
    m.axis = axis;
    m.start = axis == Axis::kRZ ? r_ : pos_[axis == Axis::kX ? 0 : axis == Axis::kY ? 1 : 2];
    // From the landing on, the hole's part rides on the peg's: their contacts are the insertion's
    // own, allowed in every later motion (those a motion predicts are still matched first).
    if (landed_) m.standing_also.push_back(StandingPair(Moving().part_name, Fixed().part_name));
    return m;
  }

  // Questions for the contacts and the guard (V.3.2): detect-contact where anything may touch.
  void Classify(PlannedMotion* m, bool any_contact_expected) {
    m->guard_parameter = any_contact_expected ? "detect-contact" : "emergency-stop";
    for (const PredictedContact& c : m->contacts) {
      if (c.role != ContactRole::kAccidental) continue;
      ErrorQuestion q;
      q.motion = m->label;
      q.kind = "accidental-contact";
      q.question = fmt::format(
          "{} may touch {} with {} at {} in [{}, {}]{}{}: ignore it, treat it as fatal, or correct "
          "it?",
          m->label, c.world.ToString(), c.moving.ToString(), ToString(m->axis),
          Num(c.axis_range.lo), Num(c.axis_range.hi),
          c.unavoidable ? " (from every pose of the range)" : "",
          c.ambiguous ? " (ambiguous: its range overlaps another contact's)" : "");
      policy_.Decide(&q, c.world.part);
      m->questions.push_back(q);
    }
    if (m->contacts.empty() || !any_contact_expected)
      m->questions.push_back(policy_.TouchNothing(m->label));
    if (m->must_contact) {
      ErrorQuestion q;
      q.motion = m->label;
      q.kind = "missed-contact";
      q.question = fmt::format("{} may end without its desired contact: ignore, fatal, or correct?",
                               m->label);
      policy_.Decide(&q, "");
      m->questions.push_back(q);
    }
  }

  // How far the side of the cylinder the moving hole is cut across bulges out past the hole's rim
  // (in): 0 when the mouth is flat (a hole along its host's axis, a host that is no cylinder, a
  // peg).
  double MouthBulge() const {
    if (!setup_.hole_in_hand) return 0.0;
    const Part& part = scenario_.scene.part(setup_.held_part);
    const Component& c = part.component(Moving().component);
    if (c.parent < 0) return 0.0;
    const Component& hc = part.component(c.parent);
    const Primitive& host = hc.primitive;
    if (!host.is_cylindrical()) return 0.0;
    const RigidTransform X_WHost = Moving().X_WC * c.X_PC.inverse() * hc.X_PC;
    if (std::abs(Moving().X_WC.rotation().col(2).dot(X_WHost.rotation().col(2))) > 0.5) return 0.0;
    const double r = std::min(Moving().radius, host.radius);
    return host.radius - std::sqrt(host.radius * host.radius - r * r);
  }

  // The R axis of the first edge scan (a CONTACT motion along z with a center relation) among the
  // steps after this one, before any turn back; -1 if none.
  int EdgeScanAxisAhead() const {
    if (steps_ == nullptr) return -1;
    for (std::size_t i = step_index_ + 1; i < steps_->size(); ++i) {
      const StrategyStep& s = *(*steps_)[i].step;
      if (s.kind != StrategyStep::Kind::kMotion || s.motions.size() != 1) continue;
      const MotionSpec& spec = s.motions[0];
      if (spec.axis == Axis::kRZ && spec.guard == ForceGuard::kWith) return -1;
      if (spec.axis == Axis::kZ && FindConstraint(s, "CONTACT") &&
          CenterRelation(s, setup_.hole_in_hand))
        return 2;
    }
    return -1;
  }

  // From the nominal pose shifted by `d` along R's axis k: land along x, back off as PlanEdge does,
  // and scan both ways along `edge_axis`: does each scan meet the fixed part's side?
  bool EdgesMeet(int k, double d, int edge_axis) {
    const NominalSampling nominal(&sim_);
    MovingPose p = Translated(sim_, pose_, k, d);
    const double search_x = std::abs(CenterR().x()) + Moving().length;
    bool ok = true;
    std::vector<PredictedContact> landing =
        TranslationHistory(sim_, p, 0, search_x, 0.0, &out_->stats);
    const Interval hit = MarkDesired(&landing);
    if (hit.IsEmpty()) {
      ok = false;
    } else {
      const double res = scenario_.robot.axis(Axis::kX).resolution;
      p = Translated(sim_, p, 0, hit.lo - 2.5 * res);
      const double search = Moving().radius + setup_.uncertainty.vertical;
      for (double sign : {1.0, -1.0}) {
        std::vector<PredictedContact> scan =
            TranslationHistory(sim_, p, edge_axis, sign * search, 0.0, &out_->stats);
        if (MarkDesired(&scan).IsEmpty()) ok = false;
      }
    }
    return ok;
  }

  double TorqueArm() const {
    // The guard torque acts at the moving part's farthest point from the hand's axis near the fit:
    // the component the hole is cut in (or the peg itself).
    const Part& part = scenario_.scene.part(setup_.held_part);
    const Component& c = part.component(Moving().component);
    const Component& host = c.parent >= 0 ? part.component(c.parent) : c;
    const Primitive& p = host.primitive;
    const double r = p.is_cylindrical() ? p.radius : 0.5 * p.size.head<2>().norm();
    const double half = p.is_cylindrical() ? 0.5 * p.length : 0.5 * p.size.z();
    return std::hypot(r, half);
  }

  void PlanStep(const ExpandedStep& e, const ExpandedStep* next) {
    const StrategyStep& s = *e.step;
    const std::string& strategy = e.strategy->name;
    if (s.kind == StrategyStep::Kind::kSetq) {
      PlannedMotion m = NewMotion(e, Axis::kZ);
      m.label = e.Label();
      m.before.push_back(fmt::format("(SETQ {} {})", s.variable, s.value->ToString()));
      m.expected_termination = "";
      m.explain.push_back(fmt::format("{}: remember the reading for later steps", s.variable));
      out_->motions.push_back(std::move(m));
      return;
    }
    if (s.kind != StrategyStep::Kind::kMotion || s.motions.size() != 1)
      throw InputError(s.loc, "the feedback planner instantiates single-axis motions only (V.3)");
    const MotionSpec& spec = s.motions[0];
    if (spec.axis == Axis::kRZ && spec.amount && spec.guard != ForceGuard::kWith)
      return PlanRotate(e, spec);
    if (auto rel = CenterRelation(s, setup_.hole_in_hand);
        rel && !FindConstraint(s, "CONTACT") && !spec.amount)
      return PlanShift(e, spec, *rel, next);
    if (spec.axis == Axis::kX && FindConstraint(s, "CONTACT") && !spec.amount)
      return PlanLanding(e);
    if (spec.axis == Axis::kZ && FindConstraint(s, "CONTACT")) {
      if (auto rel = CenterRelation(s, setup_.hole_in_hand)) return PlanEdge(e, *rel);
    }
    if (spec.axis == Axis::kZ && FindConstraint(s, "BETWEEN")) return PlanCenter(e, s);
    if (spec.axis == Axis::kY && FindConstraint(s, "CONTACT")) return PlanSideContact(e);
    if (spec.axis == Axis::kRZ && spec.guard == ForceGuard::kWith) return PlanTurnBack(e, spec);
    if (spec.axis == Axis::kX && FindConstraint(s, "FITS-IN")) return PlanPush(e, spec);
    throw InputError(s.loc, fmt::format("the feedback planner does not know how to simulate {}'s "
                                        "step {} (axis {}, SUCH-THAT {})",
                                        strategy, s.name, ToString(spec.axis),
                                        s.such_that ? s.such_that->ToString() : "none"));
  }

  void PlanRotate(const ExpandedStep& e, const MotionSpec& spec) {
    const double angle = EvalAmount(*spec.amount);
    PlannedMotion m = NewMotion(e, Axis::kRZ);
    m.amount = angle;
    m.end = r_ + angle;
    m.contacts = RotationHistory(sim_, pose_, angle, r_, &out_->stats);
    m.torque_arm_in = TorqueArm();
    m.expected_termination = "POSITION";
    Classify(&m, !m.contacts.empty());
    const double max_entry = std::acos(std::min(1.0, Fixed().radius / Moving().radius));
    m.explain.push_back(fmt::format(
        "turn {} rad as the strategy says (ALMOST ALIGNED- within it); the steepest tilt at which "
        "the peg can still enter the hole is acos({:.4g}/{:.4g}) = {:.4g} rad: {}",
        Num(angle), std::min(Fixed().radius, Moving().radius), Moving().radius, max_entry,
        std::abs(angle) > max_entry
            ? "the turn is beyond it, so the tilted peg cannot go into the hole: its tip meets "
              "the rim"
            : "the turn is within it, so the tilted peg's tip can go into the mouth"));
    m.explain.push_back(
        m.contacts.empty()
            ? fmt::format("contact history: nothing can be touched over the turn from any pose of "
                          "the range ({}), so the guard is \"emergency-stop\" (V.3.2), as a torque "
                          "at {:.4g} in from the axis",
                          setup_.uncertainty.explanation, m.torque_arm_in)
            : fmt::format("contact history: {} possible contact(s), so the guard is "
                          "\"detect-contact\" (V.3.2), as a torque at {:.4g} in from the axis",
                          m.contacts.size(), m.torque_arm_in));
    pose_ = Turned(sim_, pose_, angle);
    r_ += angle;
    out_->motions.push_back(std::move(m));
  }

  void PlanShift(const ExpandedStep& e, const MotionSpec& spec, const Relation& rel,
                 const ExpandedStep* next) {
    const int k = rel.axis;
    if (AxisOfR(k) != spec.axis)
      throw InputError(spec.loc, "the step's relation is along another axis than its motion");
    const double E = Along(k);
    const Eigen::Vector3d c = CenterR(), mouth = MouthR();
    // (1) the relation: the moving center ends on rel.side of the fixed one's (at 0), by E.
    Interval legal = rel.side < 0 ? Interval(-1e3, -E - c[k]) : Interval(E - c[k], 1e3);
    std::string why2 = "no later CONTACT";
    // (2) the next step's CONTACT: the mouth must overlap the fixed face across axis k (V.4 (2)).
    if (next != nullptr && FindConstraint(*next->step, "CONTACT")) {
      const double tilt = std::abs(r_ - setup_.r_start);
      const double w = Fixed().radius + Moving().radius * std::cos(tilt);
      legal = legal.Intersect(Interval(-w - mouth[k] + E, w - mouth[k] - E));
      why2 = fmt::format(
          "{}'s CONTACT needs the mouth (now at {}) within {:.4f} = {:.4g} + {:.4g} "
          "cos({:.4g}) of the face's center, less {:.4g}",
          next->step->name, Num(mouth[k]), w, Fixed().radius, Moving().radius, tilt, E);
    }
    if (legal.IsEmpty())
      throw InfeasibleError(fmt::format(
          "{}: {} has no legal displacement: {} and {} do not overlap under an uncertainty of "
          "{:.4g} in",
          e.step->loc.ToString(), e.Label(), e.step->such_that->ToString(), why2, E));
    // (3) accidental contacts (V.2): the shift stops short of the first point, over the whole
    // range of poses, where it may touch anything (the wall of the piston's cavity beside the
    // pin's tip), when a legal shift is left; otherwise the contact stays a predicted error.
    {
      const double reach = 2 * (Fixed().radius + Moving().radius) + E;
      const double far = rel.side < 0 ? std::max(legal.lo, -reach) : std::min(legal.hi, reach);
      const double start = NewMotion(e, spec.axis).start;
      const std::vector<PredictedContact> ahead =
          TranslationHistory(sim_, pose_, k, far, start, &out_->stats);
      Interval clear = legal;
      std::string nearest;
      for (const PredictedContact& hit : ahead) {
        const double first = (rel.side < 0 ? hit.axis_range.hi : hit.axis_range.lo) - start;
        const Interval before = rel.side < 0 ? Interval(first, 1e3) : Interval(-1e3, first);
        if (before.Intersect(clear) != clear) nearest = hit.world.ToString();
        clear = clear.Intersect(before);
      }
      if (!nearest.empty()) {
        if (!clear.IsEmpty()) {
          why2 += fmt::format("; to stay clear of {}, which a longer shift may touch, [{}, {}]",
                              nearest, Num(clear.lo), Num(clear.hi));
          legal = clear;
        } else {
          why2 += fmt::format("; no legal shift stays clear of {}, so touching it is an error",
                              nearest);
        }
      }
    }
    // The midpoint leaves the most margin to both bounds (V.4), unless a later step rules it out
    // (V.3.1's backward relaxation): the edge scans after the landing need the peg's tip inside the
    // rim, and (found by sampling the range) do not get it from every legal shift. On a mouth cut
    // in a curved side (the piston's pin-hole across its body) the landing sits on the bulge, and
    // the farther out the steeper: there the shift is the one nearest the axis from which the scans
    // still meet the peg with the lateral uncertainty to spare.
    double d = legal.Center();
    std::string why3;
    const int edge_axis = EdgeScanAxisAhead();
    // A flat mouth whose midpoint lets the scans meet needs no search (the common case: the rod).
    if (edge_axis >= 0 && (MouthBulge() > 0 || !EdgesMeet(k, d, edge_axis))) {
      const int n = 40;
      Interval ok;
      for (int i = 0; i <= n; ++i) {
        const double di = legal.lo + (legal.hi - legal.lo) * i / n;
        if (EdgesMeet(k, di, edge_axis)) ok = ok.Hull(Interval(di, di));
      }
      if (ok.IsEmpty())
        throw InfeasibleError(fmt::format(
            "{}: {}: from no legal displacement in [{}, {}] does the peg's tip land inside the rim "
            "of [{} {}], so the edge scans that follow would meet nothing",
            e.step->loc.ToString(), e.Label(), Num(legal.lo), Num(legal.hi), Moving().part_name,
            Moving().component_name));
      const double bulge = MouthBulge();
      if (bulge > 0) {
        // The bound of `ok` nearest the axis (the moving center at 0 after c[k] + d = 0).
        const bool lo_nearer = std::abs(c[k] + ok.lo) < std::abs(c[k] + ok.hi);
        const double inward = lo_nearer ? ok.lo + E : ok.hi - E;
        d = ok.Contains(inward) ? inward : ok.Center();
        why3 = fmt::format(
            "the mouth is cut in a curved side that bulges {:.4g} in past its rim, so of the "
            "shifts in [{}, {}] from which both edge scans meet the peg, the one {:.4g} (the "
            "lateral uncertainty) in from the end nearest the axis,",
            bulge, Num(ok.lo), Num(ok.hi), E);
      } else if (!ok.Contains(d)) {
        why3 = fmt::format(
            "from the midpoint {} the edge scans would meet nothing, so the midpoint of the "
            "shifts in [{}, {}] from which both do,",
            Num(d), Num(ok.lo), Num(ok.hi));
        d = ok.Center();
      }
    }
    PlannedMotion m = NewMotion(e, spec.axis);
    m.amount = d;
    m.end = m.start + d;
    m.contacts = TranslationHistory(sim_, pose_, k, d, m.start, &out_->stats);
    m.expected_termination = "POSITION";
    Classify(&m, !m.contacts.empty());
    m.explain.push_back(fmt::format(
        "legal displacements [{}, {}]: {} puts the moving center on the {} side of 0 "
        "by {:.4g}; {}; "
        "{} {} is chosen{}, putting the center at {}",
        Num(legal.lo), Num(legal.hi), e.step->such_that->ToString(), rel.side < 0 ? "-" : "+", E,
        why2, why3.empty() ? std::string("the midpoint") : why3, Num(d),
        why3.empty() ? " (V.4)" : "", Num(c[k] + d)));
    m.explain.push_back(m.contacts.empty()
                            ? "contact history: nothing can be touched, guard \"emergency-stop\""
                            : fmt::format("contact history: {} possible contact(s), guard "
                                          "\"detect-contact\"",
                                          m.contacts.size()));
    pose_ = Translated(sim_, pose_, k, d);
    pos_[k] += d;
    out_->motions.push_back(std::move(m));
  }

  // Splits contacts into desired (with the fixed part) and accidental; returns the hull of the
  // desired ranges.
  // `moving_feature`, when given, restricts the desired ones to that feature of the moving
  // component (CONTACT PEG (HOLE SIDE)).
  Interval MarkDesired(std::vector<PredictedContact>* contacts,
                       std::string_view moving_feature = {}) const {
    Interval hull;
    // Desired: the fixed part against the moving feature (the hole's component or the one it is
    // cut in; the peg itself) - not, say, the rod's bar coming down on the pin.
    const Part& held = scenario_.scene.part(setup_.held_part);
    const Component& mc = held.component(Moving().component);
    const std::string host = mc.parent >= 0 ? held.component(mc.parent).name : mc.name;
    for (PredictedContact& c : *contacts) {
      if (c.world.part == Fixed().part_name &&
          (c.moving.component == mc.name || c.moving.component == host) &&
          (moving_feature.empty() || c.moving.feature == moving_feature)) {
        c.role = ContactRole::kDesired;
        hull = hull.Hull(c.axis_range);
      }
    }
    return hull;
  }

  // Where a motion along R's axis k first meets the fixed part from the nominal pose alone (the
  // uncertainty range shrunk to nothing).
  double NominalContact(int k, double sign, double search) {
    const NominalSampling nominal(&sim_);
    const double start = pos_[k];
    std::vector<PredictedContact> all =
        TranslationHistory(sim_, pose_, k, sign * search, start, &out_->stats);
    const Interval hull = MarkDesired(&all);
    if (hull.IsEmpty()) return start + sign * search;
    return sign > 0 ? hull.lo : hull.hi;
  }

  // A motion along R's axis k that must end on a contact with the fixed part: its distance goes
  // past the last possible desired contact (V.3.2, V.4).
  PlannedMotion GuardedToContact(const ExpandedStep& e, int k, double sign, double search,
                                 Interval* desired, std::string_view moving_feature = {}) {
    PlannedMotion m = NewMotion(e, AxisOfR(k));
    std::vector<PredictedContact> all =
        TranslationHistory(sim_, pose_, k, sign * search, m.start, &out_->stats);
    *desired = MarkDesired(&all, moving_feature);
    if (desired->IsEmpty())
      throw InfeasibleError(fmt::format("{}: {} never meets [{}] within {:.4g} in",
                                        e.step->loc.ToString(), e.Label(), Fixed().part_name,
                                        search));
    // From some poses of the range the desired contact does not happen within the search: its
    // latest point is then the search's end, and the motion goes all the way (V.4).
    bool some_miss = false;
    for (const PredictedContact& c : all) {
      if (c.role == ContactRole::kDesired && c.samples_touching < c.samples) some_miss = true;
    }
    if (some_miss) {
      double far = m.start + sign * search;
      // ... but not into an accidental contact beyond the desired one's first point (the rod's
      // bar coming down on the pin's face): the motion stops short of it.
      const double first = sign > 0 ? desired->lo : desired->hi;
      for (const PredictedContact& c : all) {
        if (c.role == ContactRole::kDesired) continue;
        const double near = sign > 0 ? c.axis_range.lo : c.axis_range.hi;
        if (sign * (near - first) > 0 && sign * (far - near) > 0) far = near;
      }
      *desired = desired->Hull(Interval(far, far));
      for (PredictedContact& c : all) {
        if (c.role == ContactRole::kDesired) c.axis_range = c.axis_range.Hull(Interval(far, far));
      }
    }
    const double end = sign > 0 ? desired->hi : desired->lo;
    for (PredictedContact& c : all) {
      const bool reachable = sign > 0 ? c.axis_range.lo < end : c.axis_range.hi > end;
      if (reachable) m.contacts.push_back(c);
    }
    // An accidental contact whose range overlaps the desired one cannot be told from it by the
    // axis reading (V.2.2 (4), Fig 5.13), even on the same object (the rod's bar on the pin's face
    // against its small end's rim).
    for (PredictedContact& c : m.contacts) {
      if (c.role == ContactRole::kAccidental && !c.axis_range.Intersect(*desired).IsEmpty())
        c.ambiguous = true;
    }
    m.amount = end - m.start;
    m.end = end;
    m.must_contact = true;
    m.expected_termination = "FORCE";
    Classify(&m, true);
    return m;
  }

  void PlanLanding(const ExpandedStep& e) {
    const double search = std::abs(CenterR().x()) + Moving().length;
    Interval desired;
    PlannedMotion m = GuardedToContact(e, 0, 1.0, search, &desired);
    // The step's constraint names the contact: (CONTACT (PEG FRONT) (HOLE FRONT)), the fixed
    // cylinder's end face that faces the approach, even where the mouth first meets its edge.
    const bool top_faces = Fixed().X_WC.rotation().col(2).dot(setup_.approach_W) < 0;
    // A mouth cut in a curved side: the peg's face meets that side or the hole's rim, and which of
    // the two first is a matter of hundredths of an inch: the moving part's SIDE, either component.
    const bool curved = MouthBulge() > 0;
    for (PredictedContact& c : m.contacts) {
      if (c.role != ContactRole::kDesired) continue;
      if (c.world.component == Fixed().component_name)
        c.world.feature = top_faces ? "TOP" : "BOTTOM";
      if (curved) c.moving = FeatureName{Moving().part_name, "*", "SIDE"};
    }
    bool ambiguous = false;
    for (const PredictedContact& c : m.contacts) ambiguous |= c.ambiguous;
    m.explain.push_back(fmt::format(
        "contact history along x from {} over {:.4g} in: the desired contact with [{}] may begin "
        "anywhere in [{}, {}] (over {} poses of the range, widened by {:.4g} along the motion)",
        Num(m.start), search, Fixed().part_name, Num(desired.lo), Num(desired.hi),
        m.contacts.empty() ? 0 : m.contacts.front().samples, Lateral()));
    m.explain.push_back(fmt::format(
        "distance {} goes past the last possible contact with [{}] (V.4, Fig 5.13){}",
        Num(m.amount), Fixed().part_name,
        ambiguous ? "; the contacts are ambiguous, so the test only makes sure one happened" : ""));
    // The later steps start where the landing really stops from the nominal pose (not the middle
    // of the widened range): the edge scans depend on how deep the peg's edge sits in the mouth.
    const double landed = NominalContact(0, 1.0, search);
    pose_ = Translated(sim_, pose_, 0, landed - pos_.x());
    pos_.x() = landed;
    landed_x_ = pos_.x();
    landed_range_ = Interval(landed, landed);
    if (MouthBulge() > 0) {
      // On a curved mouth the depth the landing stops at depends on where on the bulge it lands:
      // from the poses at the corners of the lateral and vertical range it ranges over this.
      const NominalSampling nominal(&sim_);
      for (double dy : {-Lateral(), Lateral()}) {
        for (double dz : {-setup_.uncertainty.vertical, setup_.uncertainty.vertical}) {
          MovingPose p = Translated(sim_, Translated(sim_, pose_, 1, dy), 2, dz);
          p = Translated(sim_, p, 0, -(landed - m.start));
          std::vector<PredictedContact> h =
              TranslationHistory(sim_, p, 0, search, m.start, &out_->stats);
          const Interval hit = MarkDesired(&h);
          if (!hit.IsEmpty()) landed_range_ = landed_range_.Hull(Interval(hit.lo, hit.lo));
        }
      }
    }
    // The landing measured where the face is along x, to the x axis's resolution (V.2.1: a
    // contact reduces the uncertainty along its normal); across it nothing changed.
    sim_.sampling.approach = scenario_.robot.axis(Axis::kX).resolution;
    landed_ = true;
    out_->motions.push_back(std::move(m));
  }

  void PlanEdge(const ExpandedStep& e, const Relation& rel) {
    const double resolution = scenario_.robot.axis(Axis::kX).resolution;
    if (!backed_off_) {
      // The landing leaves the rim pressed on the face; two resolution steps back free it, so the
      // scans start clear (and come back with the landing force afterwards). The readings are
      // rounded to the resolution, so the back-off made may be half a step more: the scans are
      // simulated from there (the farther back, the farther out the rim meets the face again).
      backoff_ = 2 * resolution;
      backoff_sim_ = backoff_ + 0.5 * resolution;
      pose_ = Translated(sim_, pose_, 0, -backoff_sim_);
      pos_.x() -= backoff_;
      backed_off_ = true;
      z0_ = pos_.z();
    }
    const double search = Moving().radius + setup_.uncertainty.vertical;
    Interval desired;
    PlannedMotion m = GuardedToContact(e, 2, rel.side, search, &desired);
    // The rim is an edge, where the face around the hole (or, on a curved mouth, the bulging side)
    // meets the hole, and it meets the peg's tip edge: which faces name the contact is not
    // determined (the rod's annulus on the pin's end is seen as its hole's side on the pin's side
    // too, in 2 of 30 runs of the piston assembly).
    for (PredictedContact& c : m.contacts) {
      if (c.role != ContactRole::kDesired) continue;
      c.moving = FeatureName{Moving().part_name, "*", "*"};
      c.world.feature = "*";
    }
    m.with = false;
    // The rim comes back onto the face mostly head on: the reaction is along the approach (x),
    // so XFORCE guards as well as the scan's own axis, both at the edge-finding force.
    m.guard_parameter = "edge-finding-force";
    m.extra_guards.push_back("(XFORCE < \"edge-finding-force\")");
    if (e.step->name == "EDGE+" || edges_ == 0) {
      m.before.push_back(fmt::format("(CHANGE X BY {})", Num(-backoff_)));
      m.before.push_back("(SETQ Z0 (GETMF ZPOS))");
    } else {
      m.before.push_back("(MOVE Z TO Z0)");
    }
    ++edges_;
    m.explain.push_back(fmt::format(
        "back off {:.4g} in (two resolution steps) so the rim is free; scan z {} by up to the "
        "hole's radius {:.4g} + {:.4g}: the desired contact with [{}]'s side may begin in [{}, {}]",
        backoff_, rel.side > 0 ? "up" : "down", Moving().radius, setup_.uncertainty.vertical,
        Fixed().part_name, Num(desired.lo), Num(desired.hi)));
    m.explain.push_back(
        "the rim meets the face head on, so XFORCE guards too, both at \"edge-finding-force\"");
    out_->motions.push_back(std::move(m));
  }

  void PlanCenter(const ExpandedStep& e, const StrategyStep& s) {
    const sexpr::Node* between = FindConstraint(s, "BETWEEN");
    if (between->size() != 4)
      throw InputError(between->loc, "BETWEEN takes a feature and two positions");
    PlannedMotion m = NewMotion(e, Axis::kZ);
    m.absolute = true;
    m.amount_expr =
        fmt::format("(//$ (+$ {} {}) 2.0)", (*between)[2].ToString(), (*between)[3].ToString());
    m.amount = z0_;
    m.end = z0_;
    m.guard_parameter = "emergency-stop";
    m.expected_termination = "POSITION";
    m.explain.push_back(
        "the two edges are symmetric about the center of the fit, so their mid-point is its "
        "center whatever height the landing happened at; the hole is clear of the face (backed "
        "off), so nothing is touched: \"emergency-stop\" both ways");
    Classify(&m, false);
    out_->motions.push_back(std::move(m));
  }

  void PlanSideContact(const ExpandedStep& e) {
    const double c = CenterR().y();
    const double sign = c < 0 ? 1.0 : -1.0;
    const double search = std::abs(c) + Lateral();
    // The rim rides on the peg's face with the landing force while the hole slides across, so the
    // motion is a compliant one, which the swept-volume simulation (rigid motions) cannot follow:
    // the wall is placed by the geometry of the two cylinders instead. With the hole tilted by t,
    // its center x before the face (the landing's reading), its far wall meets the peg's edge when
    // the center is (R_hole + x sin t) / cos t - r_peg from the peg's axis, towards the side the
    // shift put it on.
    const double tilt = std::abs(r_ - setup_.r_start);
    const double x = landed_x_;
    auto wall_at = [&](double xc) {
      return sign * ((Moving().radius + xc * std::sin(tilt)) / std::cos(tilt) -
                     std::min(Fixed().radius, Moving().radius));
    };
    const double wall = wall_at(x);
    // On a curved mouth the landing's depth is only known to a range (PlanLanding): the wall moves
    // with it.
    const Interval walls =
        Interval(wall, wall)
            .Hull(Interval(wall_at(landed_range_.lo), wall_at(landed_range_.lo)))
            .Hull(Interval(wall_at(landed_range_.hi), wall_at(landed_range_.hi)));
    // The peg's axis is known to the lateral uncertainty E (and its end to the swing of the fixed
    // part's angle); the rim riding up the edge (a wedge) pushes the hole on by up to E more
    // before the force shows (x gives way only as fast as its servo): the contact range is the
    // wall - (E + swing) .. + (2E + swing), and the motion may go that far past it. Before that
    // the far wall cannot be met: what stops a step there is the peg's end catching in the mouth
    // as it drops in (squeezed between the hole's sides across the slide, seed 9 of the piston
    // assembly: 0.3-0.5 N again at each retry), and the slide steps on past it, guarded by the
    // force MATE presses the wall with next ("maintain-contact"), which the wall reaches (it
    // stops the slide) and the catch does not.
    const double E = Lateral();
    PlannedMotion m = NewMotion(e, Axis::kY);
    PredictedContact pc;
    pc.moving = FeatureName{Moving().part_name, Moving().component_name, "SIDE"};
    pc.world = FeatureName{Fixed().part_name, Fixed().component_name, "SIDE"};
    const double sw = setup_.uncertainty.fixed_swing;
    pc.axis_range = sign > 0 ? Interval(walls.lo - E - sw, walls.hi + 2 * E + sw)
                             : Interval(walls.lo - 2 * E - sw, walls.hi + E + sw);
    pc.role = ContactRole::kDesired;
    pc.unavoidable = true;
    m.contacts.push_back(pc);
    m.end = sign > 0 ? pc.axis_range.hi : pc.axis_range.lo;
    m.amount = m.end - m.start;
    m.must_contact = true;
    m.expected_termination = "FORCE";
    Classify(&m, true);
    m.with = true;
    m.guard_parameter = "contact-force";
    m.servos.push_back("(XFORCE = \"landing-force\")");
    // Sliding sideways x gives way only as fast as its force servo: the move is made in steps of
    // the lateral uncertainty; and z complies (the CENTER is only as good as the edges, more than
    // the clearance; once the peg is in the mouth its sides center the hole).
    m.servos.push_back("(ZFORCE = 0.)");
    m.step = E;
    m.resolution = scenario_.robot.axis(Axis::kY).resolution;
    m.before.push_back(
        fmt::format("(CHANGE X BY {} WITH (XFORCE = \"landing-force\"))", Num(backoff_ + E)));
    side_sign_ = sign;
    side_contact_ = out_->motions.size();
    side_pass_before_ = sign > 0 ? pc.axis_range.lo : pc.axis_range.hi;
    m.explain.push_back(fmt::format(
        "back onto the face with the landing force, which stays on (Fig 5.2's FX=); move y {} "
        "towards the axis of the fit (up to {:.4g} in), in steps of E = {:.4g} with z complying",
        sign > 0 ? "+" : "-", search, E));
    m.explain.push_back(fmt::format(
        "tilted by {:.4g} rad with its center {:.4g} before the face, the hole's far wall meets "
        "[{}]'s edge at y = ({:.4g} + x sin t) / cos t - {:.4g} = {}{}; the contact may begin "
        "from E{} before it to 2E{} after it, [{}, {}], and the motion goes to {}",
        tilt, -x, Fixed().part_name, Moving().radius, std::min(Fixed().radius, Moving().radius),
        Num(wall),
        walls.hi - walls.lo > 1e-9
            ? fmt::format(" (over [{}, {}]: on the curved mouth the landing stops with its center "
                          "anywhere in [{}, {}] before the face)",
                          Num(walls.lo), Num(walls.hi), Num(-landed_range_.hi),
                          Num(-landed_range_.lo))
            : std::string(),
        sw > 0 ? fmt::format(" + the swing {:.4g} of [{}]'s end over its placement's angle", sw,
                             Fixed().part_name)
               : std::string(),
        sw > 0 ? std::string(" + the swing") : std::string(), Num(pc.axis_range.lo),
        Num(pc.axis_range.hi), Num(m.end)));
    pos_.x() += backoff_;
    pose_ = Translated(sim_, pose_, 0, backoff_sim_);
    out_->motions.push_back(std::move(m));
  }

  void PlanTurnBack(const ExpandedStep& e, const MotionSpec& spec) {
    PlannedMotion m = NewMotion(e, Axis::kRZ);
    m.amount = setup_.r_start - r_;
    m.end = setup_.r_start;
    m.with = true;
    if (spec.force) {
      std::vector<const sexpr::Node*> tests;
      Heads(*spec.force, &tests);
      for (const sexpr::Node* t : tests) {
        std::string text = t->ToString();
        if (t->size() == 3 && (*t)[0].IsSymbol("YFORCE") && (*t)[2].IsString() &&
            side_contact_ < out_->motions.size()) {
          // The side contact's steps on past a catch are guarded by the force this turn keeps.
          PlannedMotion& side = out_->motions[side_contact_];
          side.pass_before = side_pass_before_;
          side.pass_guard_parameter = ToLower((*t)[2].text);
          side.explain.push_back(fmt::format(
              "a step stopped before {} cannot be the far wall (the peg's end catches in the "
              "mouth as it drops in, squeezed across the slide): the slide steps on, guarded by "
              "\"{}\", the force the turn back keeps, which the wall reaches and the catch does "
              "not",
              Num(side_pass_before_), side.pass_guard_parameter));
        }
        if (t->size() == 3 && (*t)[0].IsSymbol("YFORCE") && (*t)[2].IsString() && side_sign_ < 0)
          text = fmt::format("(YFORCE = (- \"{}\"))", ToLower((*t)[2].text));
        else if (t->size() == 3 && (*t)[2].IsString())
          text = fmt::format("({} = \"{}\")", (*t)[0].text, ToLower((*t)[2].text));
        m.servos.push_back(text);
      }
    }
    m.servos.push_back("(XFORCE = \"landing-force\")");
    m.expected_termination = "POSITION";
    m.explain.push_back(fmt::format(
        "turn back by {} rad to the starting angle with the strategy's servos and the landing "
        "force kept (Fig 5.2's MATE-H): the hole swings onto the peg; stopping on a contact means "
        "it jammed",
        Num(m.amount)));
    Classify(&m, false);
    r_ = setup_.r_start;
    // Mated: the moving center on the fit's axis, aligned, at the landing depth.
    pose_ = MovingPose{};
    pose_ = Translated(sim_, pose_, 0, pos_.x() - setup_.p_R_start.x());
    pos_ = Eigen::Vector3d(pos_.x(), 0, 0);
    pos_.y() = setup_.p_R_start.y();
    pos_.z() = setup_.p_R_start.z();
    // Then the hole is on the peg: its center reads on the fit's axis within where that axis may
    // be (E, and the swing of the fixed part's end), the clearance and two resolution steps. A
    // hole turned back beside the peg (the slide stopped short of the wall, or friction dragged
    // it across) is caught here, before the push slides it off.
    {
      const AxisSpec& y = scenario_.robot.axis(Axis::kY);
      const double tol =
          Lateral() + setup_.uncertainty.fixed_swing + setup_.radial_clearance + 2 * y.resolution;
      m.after.push_back(
          fmt::format("(COND ((> (ABS (- (GETMF 'YPOS) {})) {}) (ERROR \"{}: the hole is not on "
                      "the peg: stopped at Y\" "
                      "(GETMF 'YPOS))))",
                      Num(pos_.y()), Num(tol), m.label));
      m.explain.push_back(fmt::format(
          "then the hole is on the peg: y reads {} within {:.4g} = E {:.4g}{} + clearance {:.4g} "
          "+ 2 x resolution, or it is an ERROR",
          Num(pos_.y()), tol, Lateral(),
          setup_.uncertainty.fixed_swing > 0
              ? fmt::format(" + the swing {:.4g}", setup_.uncertainty.fixed_swing)
              : std::string(),
          setup_.radial_clearance));
    }
    // On the peg: across the fit only the clearance is left, in angle what the RFORCE servo
    // complies with; along it the positioning accuracy stays.
    sim_.sampling.lateral = setup_.radial_clearance * 0.5;
    sim_.sampling.vertical = setup_.radial_clearance * 0.5;
    sim_.sampling.angle = 0.0;
    mated_ = true;
    out_->motions.push_back(std::move(m));
  }

  // A push to its end (m.end) WITH the strategy's force servos and the inserting force.
  static void PushWith(const MotionSpec& spec, PlannedMotion* m) {
    m->absolute = true;
    m->amount = m->end;
    m->with = true;
    m->guard_parameter = "inserting-force";
    if (spec.force) {
      std::vector<const sexpr::Node*> tests;
      Heads(*spec.force, &tests);
      for (const sexpr::Node* t : tests) m->servos.push_back(t->ToString());
    }
  }

  // (PARTLY (FITS-IN OBJ1 OBJ2) DEPTH) in the plan step's SUCH-THAT: the depth (in) the peg goes
  // into the hole (thesis Fig 1.8's 0.25), or nothing. A PARTLY without a depth, or with one
  // that is not a positive number, is bad input at its place in the plan (the Assembly Planner
  // gives every PARTLY of a description its depth).
  std::optional<double> PartlyDepth() const {
    const sexpr::Node* n = PartlyDepthNode();
    if (n == nullptr) return std::nullopt;
    return n->number;
  }

  const sexpr::Node* PartlyDepthNode() const {
    const sexpr::Node* st = step_.Arg("SUCH-THAT");
    if (st == nullptr) return nullptr;
    std::vector<const sexpr::Node*> forms;
    if (st->Head() == "AND") {
      for (std::size_t i = 1; i < st->size(); ++i) forms.push_back(&(*st)[i]);
    } else {
      forms.push_back(st);
    }
    for (const sexpr::Node* f : forms) {
      if (f->Head() != "PARTLY" || f->size() < 2) continue;
      if (f->size() < 3)
        throw InputError(f->loc,
                         fmt::format("{} gives no depth: the feedback planner needs (PARTLY "
                                     "(FITS-IN ...) DEPTH), DEPTH in inches",
                                     f->ToString()));
      if (!(*f)[2].IsNumber() || (*f)[2].number <= 0)
        throw InputError((*f)[2].loc, "PARTLY: expected a positive depth in inches");
      return &(*f)[2];
    }
    return nullptr;
  }

  // A partial insertion: the push goes until the moving cylinder's leading mouth is `depth` past
  // the fixed one's face - its center at depth - half - and must meet nothing on the way.
  void PlanPartlyPush(const ExpandedStep& e, const MotionSpec& spec, PlannedMotion* mp,
                      std::vector<PredictedContact> all, double half, double depth) {
    PlannedMotion& m = *mp;
    const double overlap_max = std::min(Fixed().length, Moving().length);
    if (depth > overlap_max)
      throw InputError(PartlyDepthNode()->loc,
                       fmt::format("(PARTLY ... {:.4g}) cannot hold: [{} {}] is {:.4g} in long and "
                                   "[{} {}] {:.4g} in",
                                   depth, Fixed().part_name, Fixed().component_name, Fixed().length,
                                   Moving().part_name, Moving().component_name, Moving().length));
    const double E = mated_ ? scenario_.robot.axis(Axis::kX).accuracy : Lateral();
    const double x_end = depth - half;
    for (PredictedContact& c : all) c.axis_range = c.axis_range.Dilated(E - sim_.sampling.lateral);
    if (!all.empty() && all.front().axis_range.lo <= x_end + E)
      throw InfeasibleError(fmt::format(
          "{}: {} meets {} at x in [{}, {}], before the partial depth {:.4g} (center at {})",
          e.step->loc.ToString(), e.Label(), all.front().world.ToString(),
          Num(all.front().axis_range.lo), Num(all.front().axis_range.hi), depth, Num(x_end)));
    m.end = x_end;
    m.expected_termination = "POSITION";
    m.explain.push_back(fmt::format(
        "PARTLY {:.4g}: the push goes to {} (the leading mouth {:.4g} past the face: center = "
        "depth - half the length {:.4g}); nothing is met before {}",
        depth, Num(x_end), depth, half,
        all.empty() ? std::string("the end") : Num(all.front().axis_range.lo)));
    PushWith(spec, &m);
    const double jam_depth = 2 * setup_.radial_clearance / std::max(setup_.uncertainty.angle, 1e-9);
    if (jam_depth < depth) m.servos.push_back("(RFORCE = 0.)");
    // The hole slides along the peg, touching its side all the way (that is the fit, not an
    // accident): the test is where the push ended. Short of the depth by more than x's accuracy
    // and resolution, it stuck.
    const double tol =
        scenario_.robot.axis(Axis::kX).accuracy + 2 * scenario_.robot.axis(Axis::kX).resolution;
    m.expected_termination = "POSITION|TIME";
    m.after.push_back(fmt::format(
        "(COND ((< (GETMF 'XPOS) {}) (ERROR \"{}: stuck short of the depth\" (GETMF 'XPOS))))",
        Num(x_end - tol), m.label));
    m.explain.push_back(fmt::format(
        "it may end by TIME against the fit's friction; the reading must be within {:.4g} of {} "
        "(x accuracy + 2 x resolution)",
        tol, Num(x_end)));
    m.guard_parameter = "inserting-force";
    pos_.x() = m.end;
    out_->motions.push_back(std::move(m));
    PlanOnPegProbes(e);
  }

  // After a partial push the hand's reading cannot tell whether the hole went onto the peg or the
  // part slipped in the fingers while the hand went on. On the peg, the hole cannot move sideways
  // by more than the clearance: probe +y then -y with the contact threshold; each must stop on the
  // peg within the clearance + y's accuracy + two resolution steps of the fit's axis (reading 0),
  // else the part is not on the peg (an ERROR).
  void PlanOnPegProbes(const ExpandedStep& e) {
    const AxisSpec& ay = scenario_.robot.axis(Axis::kY);
    // A fixed part turned within its placement's angle (a pin clamped askew) lets its end give by
    // the swing that turn allows, and it may sit that far off the nominal axis.
    const double sw = setup_.uncertainty.fixed_swing;
    const double tol = setup_.radial_clearance + ay.accuracy + 2 * ay.resolution + sw;
    const double travel = Lateral() + tol;
    double y = pos_.y();
    for (const double sign : {1.0, -1.0}) {
      PlannedMotion m = NewMotion(e, Axis::kY);
      m.label += sign > 0 ? "/ON-PEG+" : "/ON-PEG-";
      m.start = y;
      PredictedContact pc;
      // Askew on the peg by the swing or the hand's turn, the hole bears on it at its two ends,
      // where its side meets the part's other faces (a piston's pin-hole: the body's side, the
      // cavity's): any face of the holed part against the peg's side.
      pc.moving = FeatureName{Moving().part_name, "*", "*"};
      pc.world = FeatureName{Fixed().part_name, Fixed().component_name, "SIDE"};
      pc.axis_range = Interval(-tol, tol);
      pc.role = ContactRole::kDesired;
      pc.unavoidable = true;
      m.contacts.push_back(pc);
      m.amount = sign * (travel + (sign < 0 ? tol : 0.0));
      m.end = m.start + m.amount;
      m.must_contact = true;
      m.expected_termination = "FORCE";
      Classify(&m, true);
      m.explain.push_back(fmt::format(
          "is the hole on the peg? move y {} by up to {:.4g} (the lateral uncertainty + {:.4g}{}): "
          "on it, the peg stops the hole within {:.4g} = clearance {:.4g} + y accuracy {:.4g} + 2 "
          "x resolution{} of the fit's axis; a contact elsewhere, or none, means the part slipped "
          "or missed",
          sign > 0 ? "+" : "-", std::abs(m.amount), tol, sign > 0 ? "" : ", twice: back across",
          tol, setup_.radial_clearance, ay.accuracy,
          sw > 0 ? fmt::format(" + the swing {:.4g} of [{}]'s end over its placement's angle", sw,
                               Fixed().part_name)
                 : std::string()));
      y = sign * tol;
      out_->motions.push_back(std::move(m));
    }
    pos_.y() = -tol;
  }

  void PlanPush(const ExpandedStep& e, const MotionSpec& spec) {
    PlannedMotion m = NewMotion(e, Axis::kX);
    const double search = Fixed().length + Moving().length;
    std::vector<PredictedContact> all =
        TranslationHistory(sim_, pose_, 0, search, m.start, &out_->stats);
    // FITS-IN: the whole moving cylinder on the fixed one, from the face at x = 0 to its length.
    const double half = 0.5 * Moving().length;
    const Interval fits(half, Fixed().length - half);
    const std::optional<double> partly = PartlyDepth();
    if (partly) {
      PlanPartlyPush(e, spec, &m, all, half, *partly);
      return;
    }
    if (fits.IsEmpty())
      throw InfeasibleError(
          fmt::format("{}: (FITS-IN PEG HOLE) cannot hold: [{}] is {:.4g} in "
                      "long and [{} {}] {:.4g} in",
                      e.step->loc.ToString(), Fixed().part_name, Fixed().length, Moving().part_name,
                      Moving().component_name, Moving().length));
    // How far off its simulated range each contact may be met, in readings (the push is a MOVE X
    // TO, its CONTACT? range in LOCAL-REF): before mating the lateral uncertainty; once mated, the
    // x axis's accuracy, plus where the held part sits in the hand along the fit (the landing
    // measured it against the fixed part only), plus for a contact with the fixed part where that
    // sits in its holder.
    const RelativeUncertainty& u = setup_.uncertainty;
    const double accuracy = scenario_.robot.axis(Axis::kX).accuracy;
    // A part hanging on the clamped peg is turned on it by the clearance (TiltOnClampedPin), about
    // a level line across the peg: its faces stand off their nominal place along the fit by up to
    // the turn times their height above or below the peg's axis (its bounding box's).
    // Once per part: every contact with it asks.
    std::map<std::string, double> swings;
    const auto swing = [&](const std::string& part_name) {
      const auto [it, fresh] = swings.try_emplace(part_name, 0.0);
      if (!fresh) return it->second;
      const int part = scenario_.scene.FindPart(part_name);
      if (part < 0 || part_name == Fixed().part_name) return 0.0;
      const std::optional<HangingTilt> tilt = TiltOnClampedPin(scenario_.scene, part);
      if (!tilt) return 0.0;
      double height = 0.0;
      for (const spatial::SpatialObject& o : sim_.world.objects()) {
        if (o.part != part) continue;
        for (const Eigen::Vector3d& p : spatial::Corners(o.Bounds()))
          height = std::max(height, std::abs(p.z() - Fixed().X_WC.translation().z()));
      }
      it->second = tilt->angle * height;
      return it->second;
    };
    // A third part (neither the held nor the fixed one: the piston the rod is pushed against) is
    // where its own placement puts it, along the fit: the landing measured only the two parts
    // against each other.
    const spatial::ScenePoses poses = spatial::NominalScenePoses(scenario_.scene);
    const auto placed = [&](const std::string& part_name) {
      if (part_name == Fixed().part_name || part_name == Moving().part_name) return 0.0;
      const int part = scenario_.scene.FindPart(part_name);
      const Placement* pl = part < 0 ? nullptr : scenario_.scene.PlacementOf(part);
      return pl == nullptr ? 0.0 : PlacementToward(scenario_.scene, poses, *pl, setup_.approach_W);
    };
    const auto slack = [&](const PredictedContact& c) {
      if (!mated_) return Lateral();
      return accuracy + u.moving_along + (c.world.part == Fixed().part_name ? u.fixed_along : 0.0) +
             placed(c.world.part) + swing(c.world.part);
    };
    for (PredictedContact& c : all)
      c.axis_range = c.axis_range.Dilated(slack(c) - sim_.sampling.lateral);
    if (!all.empty()) {
      const PredictedContact& stop = all.front();
      const double E = slack(stop);
      // A stop on a part that only hangs on the fixed peg gives way before the guard's force
      // (below): the push then ends by position, so FITS-IN is asked of its end, not of
      // where the hanging part's turn on the peg and its placement let the stop be met first.
      const int other = scenario_.scene.FindPart(stop.world.part);
      const std::optional<SlidingResistance> slides = HangingResistance(scenario_, other, Fixed());
      const double guard = scenario_.robot.Parameter("inserting-force").value_or(0.0);
      const bool gives_way = slides && slides->force_n < guard;
      // What the range allows for where it hangs: its turn on the peg and its placement along the
      // fit.
      const double hanging = gives_way ? swing(stop.world.part) + placed(stop.world.part) : 0.0;
      if (!fits.Contains(stop.axis_range.lo + hanging) ||
          !fits.Contains(stop.axis_range.hi - hanging))
        throw InfeasibleError(fmt::format(
            "{}: {}: {} meets {} at x in [{}, {}], where (FITS-IN PEG HOLE) needs the center in "
            "[{}, {}]",
            e.step->loc.ToString(), e.Label(), stop.moving.ToString(), stop.world.ToString(),
            Num(stop.axis_range.lo), Num(stop.axis_range.hi), Num(fits.lo), Num(fits.hi)));
      for (const PredictedContact& c : all) {
        if (c.axis_range.lo <= stop.axis_range.hi) m.contacts.push_back(c);
      }
      for (PredictedContact& c : m.contacts) c.role = ContactRole::kDesired;  // the end stop
      m.end = stop.axis_range.hi + E;
      // The surfaces met together (a wall of flush hole faces, and the face at its mouth).
      std::string met;
      for (const PredictedContact& c : m.contacts) {
        if (c.moving.ToString() == stop.moving.ToString() &&
            c.axis_range.lo == stop.axis_range.lo && c.axis_range.hi == stop.axis_range.hi)
          met += (met.empty() ? "" : ", ") + c.world.ToString();
      }
      // What the contact's range allows for, once mated.
      const std::string allowed =
          mated_
              ? fmt::format(
                    " (x accuracy {:.4g} + [{}] in the hand along the fit {:.4g}{}{})", accuracy,
                    Moving().part_name, u.moving_along,
                    stop.world.part == Fixed().part_name
                        ? fmt::format(" + [{}] in its holder {:.4g}", Fixed().part_name,
                                      u.fixed_along)
                        : std::string(),
                    std::string(placed(stop.world.part) > 0
                                    ? fmt::format(" + [{}]'s placement along the fit {:.4g}",
                                                  stop.world.part, placed(stop.world.part))
                                    : std::string()) +
                        (swing(stop.world.part) > 0
                             ? fmt::format(" + [{}]'s turn hanging on [{}] {:.4g}", stop.world.part,
                                           Fixed().part_name, swings.at(stop.world.part))
                             : std::string()))
              : std::string();
      if (!gives_way)
        m.explain.push_back(fmt::format(
            "the push ends when {} meets {} at x in [{}, {}], where FITS-IN holds (center in [{}, "
            "{}]): that contact is the goal; the motion may go {:.4g} past it{}",
            stop.moving.ToString(), met, Num(stop.axis_range.lo), Num(stop.axis_range.hi),
            Num(fits.lo), Num(fits.hi), E, allowed));
      m.must_contact = true;
      m.expected_termination = "FORCE";
      // A stop on a part that only hangs on the fixed peg gives way before the guard's force:
      // the push then ends by position, where FITS-IN holds whether it touched or not.
      if (gives_way) {
        // It goes as far as for the hand's nominal hold: where the held part sits in the hand
        // only moves where it touches, either way; farther, it would push the hanging part on.
        // (Its turn on the peg and its placement, in the range, are not room to push it farther.)
        if (mated_) m.end = stop.axis_range.hi - hanging - u.moving_along + accuracy;
        m.explain.push_back(fmt::format(
            "the push is towards {} meeting {} at x in [{}, {}], its range widened by {:.4g}{}, "
            "where FITS-IN holds (center in [{}, {}])",
            stop.moving.ToString(), met, Num(std::min(stop.axis_range.lo, m.end)), Num(m.end), E,
            allowed, Num(fits.lo), Num(fits.hi)));
        if (!fits.Contains(m.end))
          throw InfeasibleError(fmt::format(
              "{}: {}: {}, less than the inserting force {:.3g} N, and the push's end {} is "
              "outside FITS-IN's [{}, {}]",
              e.step->loc.ToString(), e.Label(), slides->explanation, guard, Num(m.end),
              Num(fits.lo), Num(fits.hi)));
        m.must_contact = false;
        // Pushed ahead (the fit's friction drags it before the stop meets it, or the stop turns
        // it as it presses), that part meets the stop later than it stands: its contacts may
        // begin anywhere up to the push's end.
        // (None begins after it ends: the hanging part's turn widened the range past the end.)
        for (PredictedContact& c : m.contacts) {
          if (c.role != ContactRole::kDesired) continue;
          c.axis_range = c.axis_range.Hull(Interval(m.end, m.end));
          c.axis_range.hi = m.end;
        }
        // ... or, where that part holds after all (its static friction on the peg, seen once in
        // 200 piston trials: the rod stalled 0.004 in short, pressing it with 4 N), by TIME on it,
        // inside FITS-IN too; stalled before that contact can begin, it jammed.
        m.expected_termination = "POSITION|TIME";
        const double res = scenario_.robot.axis(Axis::kX).resolution;
        // (Nor short of where FITS-IN holds, which the hanging part's turn may put the contact
        // before.)
        const double short_of = std::max(stop.axis_range.lo - 2 * res, fits.lo);
        m.after.push_back(fmt::format(
            "(COND ((< (GETMF 'XPOS) {}) (ERROR \"{}: stuck short of the fit\" (GETMF 'XPOS))))",
            Num(short_of), e.Label()));
        m.explain.push_back(fmt::format(
            "{}, less than the inserting force {:.3g} N: {} may push it along, so the push ends "
            "by position at {} (FITS-IN holds there), touching or not (where it touches, from "
            "the contact's range to the end), or by TIME on it where it holds; a reading short "
            "of {} (the contact's range less two resolution steps, or FITS-IN's start) means it "
            "jammed",
            slides->explanation, guard, stop.moving.ToString(), Num(m.end), Num(short_of)));
      }
    } else {
      // Where the moving part ends on the fixed one: off by both parts' places in their holders.
      m.end = fits.lo + (mated_ ? accuracy + u.moving_along + u.fixed_along : Lateral());
      m.expected_termination = "POSITION";
      m.explain.push_back(
          fmt::format("nothing stops the push: it goes to {} where FITS-IN holds", Num(m.end)));
    }
    PushWith(spec, &m);
    // A hole tilted by the angular uncertainty meets the peg at two points 2c / angle deep; if
    // that is short of the hole's length, the rotation must comply too.
    const double jam_depth = 2 * setup_.radial_clearance / std::max(setup_.uncertainty.angle, 1e-9);
    if (jam_depth < Moving().length) {
      m.servos.push_back("(RFORCE = 0.)");
      m.explain.push_back(fmt::format(
          "tilted by the angular uncertainty {:.4g} rad the hole meets the peg at two points "
          "2 x {:.4g} / {:.4g} = {:.4g} in deep, short of its {:.4g} in: RFORCE complies too",
          setup_.uncertainty.angle, setup_.radial_clearance, setup_.uncertainty.angle, jam_depth,
          Moving().length));
    }
    Classify(&m, true);
    m.guard_parameter = "inserting-force";  // the push's goal force (V.5.3)
    pos_.x() = m.end;
    out_->motions.push_back(std::move(m));
  }

  const Scenario& scenario_;
  const StrategyLibrary& library_;
  const AssemblyStep& step_;
  const ErrorPolicy& policy_;
  OperationPlan* out_;
  const std::vector<ExpandedStep>* steps_ = nullptr;
  std::size_t step_index_ = 0;
  InsertSetup setup_;
  SimWorld sim_;
  MovingPose pose_;
  Eigen::Vector3d pos_ = Eigen::Vector3d::Zero();  // hand readings in LOCAL-REF (nominal)
  double r_ = 0.0;
  double landed_x_ = 0.0;
  Interval landed_range_;  // the landing's depth over the range of poses (a curved mouth)
  bool backed_off_ = false;
  double backoff_ = 0.0;
  double backoff_sim_ = 0.0;
  double z0_ = 0.0;
  int edges_ = 0;
  double side_sign_ = 1.0;
  // The side contact motion (index into out_->motions; none yet: npos) and the reading before
  // which its contact cannot be the far wall.
  std::size_t side_contact_ = static_cast<std::size_t>(-1);
  bool landed_ = false;  // the landing is planned: the two parts touch from here on
  double side_pass_before_ = 0.0;
  bool mated_ = false;
};

}  // namespace

OperationPlan PlanPegInHole(const Scenario& scenario, const StrategyLibrary& library,
                            const AssemblyStep& step, const std::string& strategy,
                            const ErrorPolicy& policy, std::vector<std::string>* explain_so_far) {
  OperationPlan plan;
  try {
    Planner(scenario, library, step, policy, &plan).Run(strategy);
  } catch (...) {
    if (explain_so_far != nullptr) AppendExplanations(plan.motions, explain_so_far);
    throw;
  }
  return plan;
}

void AppendExplanations(const std::vector<PlannedMotion>& motions, std::vector<std::string>* out) {
  for (const PlannedMotion& m : motions) {
    for (const std::string& why : m.explain) out->push_back(m.label + ": " + why);
  }
}

}  // namespace lama::feedback
