#include "planner/feedback/compiler.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include "engine/common/error.h"
#include "engine/common/units.h"
#include "planner/feedback/pick_place_steps.h"

namespace lama::feedback {
namespace {

std::string Num(double v) { return fmt::format("{:.4f}", std::abs(v) < 5e-5 ? 0.0 : v); }

std::string_view AxisName(Axis a) { return a == Axis::kRZ ? "R" : ToString(a); }

std::string_view Channel(Axis a) {
  switch (a) {
    case Axis::kX:
      return "XFORCE";
    case Axis::kY:
      return "YFORCE";
    case Axis::kZ:
      return "ZFORCE";
    default:
      return "RFORCE";
  }
}

// The PROG variable holding a stepped motion's threshold when a passed contact raises it.
constexpr std::string_view kStepThreshold = "F";

// The threshold expression: a parameter, as a torque at the arm for rotations.
std::string Threshold(const PlannedMotion& m) {
  if (m.PassesEarlyContacts() && m.step > 0) return std::string(kStepThreshold);
  if (m.guard_force_n > 0) return fmt::format("{:.2f}", m.guard_force_n);
  if (m.axis == Axis::kRZ)
    return fmt::format("(* \"{}\" {} 0.0254)", m.guard_parameter, Num(m.torque_arm_in));
  return fmt::format("\"{}\"", m.guard_parameter);
}

// (CH < thr) in the motion's direction: the hand's push along +axis reads positive.
std::string GuardTest(const PlannedMotion& m, double direction, bool goal) {
  const std::string thr = Threshold(m);
  const std::string_view ch = Channel(m.axis);
  if (goal) {
    return direction >= 0 ? fmt::format("({} > {})", ch, thr)
                          : fmt::format("({} < (- {}))", ch, thr);
  }
  return direction >= 0 ? fmt::format("({} < {})", ch, thr) : fmt::format("({} > (- {}))", ch, thr);
}

std::string ErrorForm(const std::string& what, Axis axis) {
  return fmt::format("(ERROR \"{}: stopped at {}\" (GETMF '{}POS))", what, AxisName(axis),
                     AxisName(axis));
}

nlohmann::json LocJson(const SourceLocation& loc) {
  return {{"file", loc.file}, {"line", loc.line}, {"column", loc.col}};
}

nlohmann::json ContactJson(const PredictedContact& c) {
  return {{"moving", c.moving.ToString()},
          {"world", c.world.ToString()},
          {"axis_range",
           {std::round(c.axis_range.lo * 1e5) / 1e5, std::round(c.axis_range.hi * 1e5) / 1e5}},
          {"role", std::string(ToString(c.role))},
          {"ambiguous", c.ambiguous},
          {"unavoidable", c.unavoidable},
          {"samples_touching", c.samples_touching},
          {"samples", c.samples}};
}

using PairSet = std::set<std::pair<std::string, std::string>>;

// The objects that stand in contact (docs/predictions.md, "standing") in `state`: every two parts
// joined by the fits made so far, the hand and the part it holds, the vise and the part it clamps,
// the table and every part resting on it that the hand does not carry, a fixture and every such
// part its placement's uncertainty lets reach it, the hand and every part of its load that may
// swing onto it. Each pair sorted.
PairSet StandingPairs(const PlanState& state, const HandModel& hand) {
  PairSet pairs;
  auto add = [&](const std::string& a, const std::string& b) { pairs.insert(StandingPair(a, b)); };
  const SceneModel& scene = state.scene;
  for (std::size_t p = 0; p < scene.parts.size(); ++p) {
    for (const int q : state.Joined(static_cast<int>(p)))
      add(scene.parts[p].name, scene.part(q).name);
  }
  if (state.held.part >= 0) add("HAND", scene.part(state.held.part).name);
  if (state.clamped >= 0) add("VISE", scene.part(state.clamped).name);
  for (const int p : PartsOnTable(state, false)) add("TABLE", scene.part(p).name);
  for (const int p : PartsSwingingOntoHand(state, hand)) add("HAND", scene.part(p).name);
  for (const int p : PartsReachingFixtures(state)) add("FIXTURE", scene.part(p).name);
  return pairs;
}

}  // namespace

std::string GenerateMotion(const PlannedMotion& m, int* line, int* motion_line) {
  std::vector<std::string> lines;
  lines.push_back(fmt::format(";; {}  (strategy step {})", m.label, m.strategy_loc.ToString()));
  for (const std::string& why : m.explain) lines.push_back(";;   " + why);
  for (const std::string& b : m.before) lines.push_back(b);
  if (m.expected_termination.empty()) {  // a SETQ
    *motion_line = *line + static_cast<int>(lines.size());
    std::string out;
    for (const std::string& l : lines) out += l + "\n";
    *line += static_cast<int>(lines.size());
    return out;
  }
  const double direction = m.absolute ? m.end - m.start : m.amount;
  const std::string amount = !m.amount_expr.empty() ? m.amount_expr : Num(m.amount);
  const std::string verb = fmt::format("({} {} {} {}", m.absolute ? "MOVE" : "CHANGE",
                                       AxisName(m.axis), m.absolute ? "TO" : "BY", amount);
  std::string force;
  if (m.with) {
    std::vector<std::string> tests = m.servos;
    if (m.guard_parameter != "emergency-stop" && m.must_contact)
      tests.push_back(GuardTest(m, direction, true));
    force = tests.size() == 1 ? tests[0] : "(AND " + fmt::format("{}", fmt::join(tests, " ")) + ")";
    force = " WITH " + force;
  } else if (m.unguarded) {
    force.clear();
  } else if (!m.amount_expr.empty()) {  // direction unknown at compile time: both ways
    force = fmt::format(" WHILE (AND {} {})", GuardTest(m, 1, false), GuardTest(m, -1, false));
  } else if (!m.extra_guards.empty()) {
    force = fmt::format(" WHILE (AND {} {})", fmt::join(m.extra_guards, " "),
                        GuardTest(m, direction, false));
  } else {
    force = " WHILE " + GuardTest(m, direction, false);
  }
  if (m.step > 0 && !m.absolute && m.amount_expr.empty()) {
    // A stepped force move: each step a short profile, until a contact or the end (V.1.1: Inoue's
    // force moves are as slow as their servos).
    const std::string ax(AxisName(m.axis));
    const bool up = m.amount >= 0;
    // The loop stops within a resolution step of the end (a shorter step would not move the
    // axis, and the reading would never get there) and after at most `steps` steps.
    const double resolution = m.resolution > 0 ? m.resolution : 0.001;
    // A contact passed (pass_before) may cost a step short of E: allow for two.
    const bool passing = m.PassesEarlyContacts();
    const int steps =
        static_cast<int>(std::ceil(std::abs(m.amount) / m.step)) + 1 + (passing ? 2 : 0);
    lines.push_back(passing ? "(PROG (N F)" : "(PROG (N)");
    lines.push_back("  (SETQ N 0)");
    if (passing)
      lines.push_back(fmt::format("  (SETQ {} \"{}\")", kStepThreshold, m.guard_parameter));
    lines.push_back(" STEP");
    lines.push_back("  (SETQ N (+ N 1))");
    *motion_line = *line + static_cast<int>(lines.size()) + 1;
    lines.push_back(fmt::format("  (CHANGE {} BY ({} {} (- {} (GETMF '{}POS))){})", ax,
                                up ? "MIN" : "MAX", Num(up ? m.step : -m.step), Num(m.end), ax,
                                force));
    if (passing) {
      lines.push_back(fmt::format("  (COND ((AND (CONTACT?) ({} (GETMF '{}POS) {})) (RETURN T)))",
                                  up ? ">" : "<", ax, Num(*m.pass_before)));
      lines.push_back(fmt::format("  (COND ((CONTACT?) (SETQ {} \"{}\")))", kStepThreshold,
                                  m.pass_guard_parameter));
    } else
      lines.push_back("  (COND ((CONTACT?) (RETURN T)))");
    lines.push_back(fmt::format("  (COND ((AND ({} (GETMF '{}POS) {}) (< N {})) (GO STEP))))",
                                up ? "<" : ">", ax,
                                Num(up ? m.end - resolution : m.end + resolution), steps));
  } else {
    *motion_line = *line + static_cast<int>(lines.size()) + 1;
    lines.push_back(verb + force + ")");
  }

  // The COND (V.3.2): desired contacts, accidental contacts, the default error.
  std::vector<std::string> branches;
  const ErrorQuestion* missed = nullptr;
  std::vector<const ErrorQuestion*> accidental;
  for (const ErrorQuestion& q : m.questions) {
    if (q.kind == "missed-contact")
      missed = &q;
    else
      accidental.push_back(&q);
  }
  spatial::Interval desired;
  for (const PredictedContact& c : m.contacts) {
    if (c.role == ContactRole::kDesired) desired = desired.Hull(c.axis_range);
  }
  const std::string ax(AxisName(m.axis));
  if (!desired.IsEmpty())
    branches.push_back(fmt::format("((CONTACT? {} {} {}))", ax, Num(desired.lo), Num(desired.hi)));
  std::size_t qi = 0;
  bool generic_done = false;
  for (const PredictedContact& c : m.contacts) {
    if (c.role != ContactRole::kAccidental) continue;
    const ErrorQuestion* q = qi < accidental.size() ? accidental[qi++] : nullptr;
    if (q == nullptr) continue;
    if (!desired.IsEmpty() && !c.axis_range.Intersect(desired).IsEmpty()) {
      branches.push_back(
          fmt::format(";; {} at [{}, {}] overlaps the desired contact: ambiguous, "
                      "not testable by position (Fig 5.13)",
                      c.world.ToString(), Num(c.axis_range.lo), Num(c.axis_range.hi)));
      continue;
    }
    const std::string test =
        fmt::format("(CONTACT? {} {} {})", ax, Num(c.axis_range.lo), Num(c.axis_range.hi));
    if (q->decision == ErrorDecision::kIgnore) {
      branches.push_back(fmt::format(";; {}: {} ignored ({})", test, c.world.ToString(), q->rule));
    } else if (q->decision == ErrorDecision::kFatal) {
      branches.push_back(fmt::format(
          "({} {})", test, ErrorForm(m.label + " touched " + c.world.ToString(), m.axis)));
    } else {
      branches.push_back(fmt::format("({} {})", test, q->action));
    }
  }
  // Any other contact: for a motion that should touch nothing, the thesis's (COND ((CONTACT?)
  // (ERROR))); for one that ends on a desired contact, a contact elsewhere.
  for (; qi < accidental.size(); ++qi) {
    const ErrorQuestion* q = accidental[qi];
    if (generic_done) break;
    generic_done = true;
    if (q->decision == ErrorDecision::kIgnore) {
      branches.push_back(fmt::format(";; ((CONTACT?) ...) ignored ({})", q->rule));
    } else if (q->decision == ErrorDecision::kFatal) {
      branches.push_back(
          fmt::format("((CONTACT?) {})", ErrorForm(m.label + " touched something", m.axis)));
    } else {
      branches.push_back(fmt::format("((CONTACT?) {})", q->action));
    }
  }
  if (!desired.IsEmpty() && m.must_contact) {
    // A contact outside the predicted range: not the desired one.
    branches.push_back(fmt::format(
        "((CONTACT?) {})", ErrorForm(m.label + " touched outside the predicted range", m.axis)));
  }
  if (m.must_contact && missed != nullptr) {
    if (missed->decision == ErrorDecision::kFatal) {
      branches.push_back(fmt::format("(T {})", ErrorForm(m.label + ": no contact", m.axis)));
    } else if (missed->decision == ErrorDecision::kCorrect) {
      branches.push_back(fmt::format("(T {})", missed->action));
    } else {
      branches.push_back(fmt::format(";; (T (ERROR)) ignored ({})", missed->rule));
    }
  }
  // Comments cannot end a COND's list on their own line before the closing parenthesis safely:
  // emit them before the COND.
  std::vector<std::string> code, notes;
  for (const std::string& b : branches) (b.rfind(";;", 0) == 0 ? notes : code).push_back(b);
  for (const std::string& n : notes) lines.push_back(n);
  if (!code.empty()) {
    std::string cond = "(COND " + code[0];
    for (std::size_t i = 1; i < code.size(); ++i) cond += "\n      " + code[i];
    cond += ")";
    lines.push_back(cond);
  }
  for (const std::string& a : m.after) lines.push_back(a);
  std::string out;
  for (const std::string& l : lines) out += l + "\n";
  *line += static_cast<int>(std::count(out.begin(), out.end(), '\n'));
  return out;
}

namespace {

// The body of Compile: fills `*out`; the motions of an INSERT that fails are explained in
// `*failing_step`.
void CompileInto(const Scenario& scenario, const StrategyLibrary& library,
                 const ErrorPolicy& policy, const std::string& scenario_name, CompileResult* out,
                 std::vector<std::string>* failing_step) {
  CompileResult& result = *out;
  const std::vector<AssemblyStep>& steps = scenario.plan ? *scenario.plan : scenario.description;
  std::string text = fmt::format(
      ";;; Generated by `lama compile {}` (the feedback planner, thesis V.3): do not edit,\n"
      ";;; regenerate. Each form names the plan step and the strategy step it comes from; the\n"
      ";;; numbers are derived from the geometry, the uncertainty and the robot's parameter "
      "table.\n",
      scenario_name);
  int line = 3;
  nlohmann::json ops = nlohmann::json::array();
  // The plan's state, step by step (pick_place_steps.h).
  PlanState state = InitialPlanState(scenario);
  // The motions' code and their predictions (docs/predictions.md), with the objects that stand
  // in contact throughout them: the state's before the step's motion `switch_label` (the fingers'
  // CLOSE or OPEN, the jaws' CLAMP or OPEN-VISE), the state's after it from the next motion on,
  // and both during it.
  PlanState before = state;
  std::string switch_label;
  auto emit = [&](std::size_t i, const std::vector<PlannedMotion>& planned) {
    nlohmann::json motions = nlohmann::json::array();
    const PairSet pairs_before = StandingPairs(before, scenario.robot.hand);
    const PairSet pairs_after = StandingPairs(state, scenario.robot.hand);
    PairSet pairs_both = pairs_before;  // the motion that changes the state has both
    pairs_both.insert(pairs_after.begin(), pairs_after.end());
    const std::string suffix = "/" + switch_label;
    bool after_switch = false;
    AppendExplanations(planned, &result.explain);
    for (const PlannedMotion& m : planned) {
      const bool is_switch =
          !switch_label.empty() && m.label.size() >= suffix.size() &&
          m.label.compare(m.label.size() - suffix.size(), suffix.size(), suffix) == 0;
      const PairSet& standing = is_switch ? pairs_both : after_switch ? pairs_after : pairs_before;
      if (is_switch) after_switch = true;
      int motion_line = 0;
      const int first_line = line + 1;
      const std::string code = GenerateMotion(m, &line, &motion_line);
      text += code;
      for (const ErrorQuestion& q : m.questions) result.questions.push_back(q);
      if (m.expected_termination.empty()) continue;  // SETQ
      nlohmann::json mj;
      mj["label"] = m.label;
      mj["plan_step"] = {
          {"index", i + 1}, {"form", m.plan_step}, {"location", LocJson(m.plan_loc)}};
      mj["strategy_step"] = LocJson(m.strategy_loc);
      mj["program_line"] = motion_line;
      mj["axis"] = std::string(AxisName(m.axis));
      mj["command"] = m.absolute ? "MOVE" : "CHANGE";
      mj["start"] = std::round(m.start * 1e5) / 1e5;
      mj["end"] = m.amount_expr.empty() ? nlohmann::json(std::round(m.end * 1e5) / 1e5)
                                        : nlohmann::json(m.amount_expr);
      mj["guard"] = {{"kind", m.unguarded ? "NONE"
                              : m.with    ? "WITH"
                                          : "WHILE"},
                     {"parameter", m.unguarded ? "" : m.guard_parameter}};
      if (m.guard_force_n > 0) mj["guard"]["threshold_n"] = std::round(m.guard_force_n * 100) / 100;
      if (m.step > 0) mj["step"] = m.step;  // repeated in steps: judged by its last execution
      mj["expected_termination"] = m.expected_termination;
      mj["must_contact"] = m.must_contact;
      nlohmann::json cs = nlohmann::json::array();
      for (const PredictedContact& c : m.contacts) cs.push_back(ContactJson(c));
      mj["contacts"] = cs;
      PairSet all = standing;
      all.insert(m.standing_also.begin(), m.standing_also.end());
      if (!all.empty()) {
        nlohmann::json pairs = nlohmann::json::array();
        for (const auto& [a, b] : all) pairs.push_back(nlohmann::json::array({a, b}));
        mj["standing"] = pairs;
      }
      // The back-off and the readings before the motion (comments included).
      if (!m.before.empty()) mj["prelude_lines"] = {first_line, motion_line - 1};
      motions.push_back(mj);
    }
    return motions;
  };
  bool table_frame = false;  // LOCAL-REF is T
  auto header = [&](std::size_t i, const AssemblyStep& step, const std::vector<std::string>& notes,
                    const std::string& what) {
    std::string block = fmt::format(
        "\n;;; "
        "---------------------------------------------------------------------------------\n"
        ";;; Plan step {}: {}  ({})\n;;; {}\n",
        i + 1, step.form.ToString(), step.loc.ToString(), what);
    for (const std::string& n : notes) block += ";;; " + n + "\n";
    line += static_cast<int>(std::count(block.begin(), block.end(), '\n'));
    text += block;
  };
  auto table_ref = [&] {
    if (table_frame) return;
    const std::string t = "(SETQ LOCAL-REF (REF (INCH (0. 0. 0.)) (DEGREE (0. 0. 0.)) TABLE))\n";
    text += t;
    ++line;
    table_frame = true;
  };
  auto pick_place = [&](std::size_t i, const AssemblyStep& step, StepPlan sp,
                        const std::string& what) {
    header(i, step, sp.notes, what);
    if (!sp.motions.empty()) table_ref();
    nlohmann::json oj;
    oj["plan_step"] = step.form.ToString();
    oj["strategy"] = step.op;
    if (!sp.info.is_null()) oj["state"] = sp.info;
    oj["motions"] = emit(i, sp.motions);
    ops.push_back(oj);
  };
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const AssemblyStep& step = steps[i];
    const AssemblyStep* next = i + 1 < steps.size() ? &steps[i + 1] : nullptr;
    before = state;
    switch_label.clear();
    if (step.op == "GRASP") {
      StepPlan sp = PlanGraspStep(&state, scenario, step, next, policy);
      switch_label = "CLOSE";
      pick_place(i, step, std::move(sp),
                 "The hand picks the part up (thesis ch. IV: grasp, path).");
      continue;
    }
    if (step.op == "PLACE-IN-VISE") {
      StepPlan sp = PlanPlaceInViseStep(&state, scenario, step, policy);
      switch_label = "CLAMP";
      pick_place(i, step, std::move(sp), "The part is clamped in the vise's jaws.");
      continue;
    }
    if (step.op == "UNGRASP") {
      StepPlan sp = PlanUngraspStep(&state, scenario, step, policy);
      switch_label = "OPEN";
      pick_place(i, step, std::move(sp), "The hand lets go and leaves the part where it is.");
      continue;
    }
    if (step.op == "REMOVE-FROM-VISE") {
      StepPlan sp = PlanRemoveFromViseStep(&state, scenario, step, policy);
      switch_label = "OPEN-VISE";
      pick_place(i, step, std::move(sp), "The jaws open and the hand lifts what they held out.");
      continue;
    }
    if (step.op == "PUSH-INTO") {
      StepPlan sp = PlanPushIntoStep(&state, scenario, step, policy);
      pick_place(i, step, std::move(sp),
                 "The pin is pushed home against the closed vise (Fig 1.3 (d)).");
      continue;
    }
    if (step.op != "INSERT")
      throw std::runtime_error(fmt::format(
          "{}: plan step {} ({}) is not compiled yet: the feedback planner compiles GRASP, "
          "PLACE-IN-VISE, INSERT, UNGRASP, REMOVE-FROM-VISE and PUSH-INTO",
          step.loc.ToString(), i + 1, step.op));
    {
      StepPlan approach = PlanInsertApproach(&state, scenario, step, policy);
      if (!approach.motions.empty()) {
        table_ref();
        approach.notes.insert(approach.notes.begin(),
                              "The transfer to the insertion's start (IV.7).");
        header(i, step, approach.notes, "Approach.");
        nlohmann::json oj;
        oj["plan_step"] = step.form.ToString();
        oj["strategy"] = "APPROACH";
        oj["motions"] = emit(i, approach.motions);
        ops.push_back(oj);
      }
    }
    const Scenario here = ScenarioAt(scenario, state);
    OperationPlan op = PlanPegInHole(here, library, step, step.op, policy, failing_step);
    const InsertSetup& s = op.setup;
    const Eigen::Vector3d o = s.X_WLocal.translation();
    std::string block = fmt::format(
        "\n;;; ---------------------------------------------------------------------------------\n"
        ";;; Plan step {}: {}  ({})\n"
        ";;; Strategy {}: the peg [{} {}] (radius {:.4g}), the hole [{} {}] (radius {:.4g}); the "
        "hand holds {}.\n",
        i + 1, step.form.ToString(), step.loc.ToString(), op.strategy, s.peg.part_name,
        s.peg.component_name, s.peg.radius, s.hole.part_name, s.hole.component_name, s.hole.radius,
        scenario.scene.part(s.held_part).name);
    for (const std::string& p : op.prerequisites) block += ";;; Prerequisite " + p + ".\n";
    block += fmt::format(";;; Uncertainty (V.2.1): {}.\n", s.uncertainty.explanation);
    block += fmt::format(
        ";;; REFERENCE (V.1.2, V.4): x along the fit towards [{}] (T's yaw {:.4g} deg), z T's z; "
        "LOCAL-REF's\n;;; origin puts the hand's readings at the moving center minus the face "
        "center of [{}].\n",
        s.fixed().part_name, ToDegrees(s.yaw) + 0.0, s.fixed().part_name);
    block += fmt::format("(SETQ LOCAL-REF (REF (INCH ({} {} {})) (DEGREE (0. 0. {:.4g})) TABLE))\n",
                         Num(o.x()), Num(o.y()), Num(o.z()), ToDegrees(s.yaw) + 0.0);
    table_frame = false;
    line += static_cast<int>(std::count(block.begin(), block.end(), '\n'));
    text += block;
    nlohmann::json motions = emit(i, op.motions);
    nlohmann::json oj;
    oj["plan_step"] = step.form.ToString();
    oj["strategy"] = op.strategy;
    oj["peg"] = s.peg.part_name + "/" + s.peg.component_name;
    oj["hole"] = s.hole.part_name + "/" + s.hole.component_name;
    oj["held"] = scenario.scene.part(s.held_part).name;
    oj["radial_clearance"] = s.radial_clearance;
    oj["uncertainty"] = {{"lateral", s.uncertainty.lateral},
                         {"vertical", s.uncertainty.vertical},
                         {"angle", s.uncertainty.angle}};
    oj["motions"] = motions;
    ops.push_back(oj);
    AfterInsert(&state, op);
    result.operations.push_back(std::move(op));
  }
  nlohmann::json qs = nlohmann::json::array();
  for (const ErrorQuestion& q : result.questions) {
    qs.push_back({{"motion", q.motion},
                  {"kind", q.kind},
                  {"question", q.question},
                  {"decision", std::string(ToString(q.decision))},
                  {"action", q.action},
                  {"rule", q.rule}});
  }
  result.predictions = {
      {"lama", "predictions"}, {"scenario", scenario_name}, {"operations", ops}, {"questions", qs}};
  result.program = text;
}

}  // namespace

CompileResult Compile(const Scenario& scenario, const StrategyLibrary& library,
                      const ErrorPolicy& policy, const std::string& scenario_name,
                      std::vector<std::string>* explain_so_far) {
  CompileResult result;
  std::vector<std::string> failing_step;  // the failing INSERT's motions' explanations
  try {
    CompileInto(scenario, library, policy, scenario_name, &result, &failing_step);
  } catch (...) {
    if (explain_so_far != nullptr) {
      *explain_so_far = std::move(result.explain);
      explain_so_far->insert(explain_so_far->end(), failing_step.begin(), failing_step.end());
    }
    throw;
  }
  return result;
}

}  // namespace lama::feedback
