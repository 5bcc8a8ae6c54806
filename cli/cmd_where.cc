// lama where SCENARIO --part P --constraint C ... [--json]: the ranges of positions and
// orientations where a part satisfies constraints (thesis III.2-III.5), for users writing scenes.

#include <fmt/format.h>

#include <cmath>
#include <iostream>

#include "cli/commands.h"
#include "cli/exit_codes.h"
#include "cli/output.h"
#include "engine/common/error.h"
#include "engine/common/text.h"
#include "engine/common/units.h"
#include "engine/constraints/range_solver.h"
#include "engine/model/loader.h"

namespace lama::cli {
namespace {

struct WhereOptions {
  std::string file;
  std::string part;
  std::vector<std::string> constraints;
  bool json = false;
  bool allow_overlap = false;
  double resolution = 0.01;
};

// Rounding noise (6e-17 for 0) printed as 0.
double Clean(double x) { return std::abs(x) < 1e-12 ? 0.0 : x + 0.0; }

std::string Vec(const Eigen::Vector3d& v) {
  return fmt::format("({:.4g}, {:.4g}, {:.4g})", Clean(v.x()), Clean(v.y()), Clean(v.z()));
}

std::string AxisRange(const spatial::Interval& i, double universe_lo, double universe_hi) {
  if (i.IsPoint()) return fmt::format("= {:.6g}", i.lo + 0.0);
  const bool lo_open = i.lo <= universe_lo + 1e-9, hi_open = i.hi >= universe_hi - 1e-9;
  return fmt::format("[{}{:.6g}, {:.6g}{}]", lo_open ? "(" : "", i.lo + 0.0, i.hi + 0.0,
                     hi_open ? ")" : "");
}

std::string BoxText(const spatial::Box3& b, const spatial::Box3& universe_B) {
  const char* names = "xyz";
  std::string out;
  for (int k = 0; k < 3; ++k) {
    out += fmt::format("{}{} {}", k ? "  " : "", names[k],
                       AxisRange(b.Axis(k), universe_B.lo[k], universe_B.hi[k]));
  }
  return out;
}

nlohmann::json BoxesJson(const spatial::BoxSet3& set) {
  nlohmann::json arr = nlohmann::json::array();
  for (const spatial::Box3& b : set.boxes())
    arr.push_back({{"lo", ToJson(b.lo)}, {"hi", ToJson(b.hi)}});
  return arr;
}

nlohmann::json AnglesJson(const spatial::AngleSet& s) {
  nlohmann::json arr = nlohmann::json::array();
  for (const spatial::AngleInterval& a : s.Arcs())
    arr.push_back({ToDegrees(a.start), ToDegrees(a.end())});
  return arr;
}

// Rows of the AT array the range fixes (III.2.3): the object's axes that every orientation of the
// range maps to the same direction, in B.
std::vector<std::optional<Eigen::Vector3d>> FixedRows(const constraints::PoseRange& r) {
  std::vector<std::optional<Eigen::Vector3d>> rows;
  for (int k = 0; k < 3; ++k) {
    const constraints::DirectionSet d =
        constraints::DirectionsOf(r.orientation.WithoutTilt(), Eigen::Vector3d::Unit(k));
    if (d.kind == constraints::DirectionSet::Kind::kFixed) {
      rows.push_back(r.X_WB.rotation().transpose() * d.dir_W);
    } else {
      rows.emplace_back();
    }
  }
  return rows;
}

nlohmann::json RangeJson(const constraints::PoseRange& r) {
  nlohmann::json j;
  j["constraints"] = r.constraints;
  j["base"] = {{"name", r.base}, {"pose", PoseToJson(r.X_WB)}};
  j["reference_point_O"] = ToJson(r.p_O_ref);
  j["reference"] = r.reference;
  const constraints::OrientationRange& o = r.orientation;
  const Eigen::Matrix3d R_BW = r.X_WB.rotation().transpose();
  nlohmann::json oj;
  oj["kind"] = o.kind == constraints::OrientationRange::Kind::kAny ? "any"
               : o.kind == constraints::OrientationRange::Kind::kAxis
                   ? (o.IsFixed() ? "fixed" : "axis")
                   : "axis-spin";
  oj["nominal_rotation_B"] = RotationToJson(R_BW * o.R_WO0);
  oj["axis_B"] = ToJson(R_BW * o.axis_W);
  oj["theta_deg"] = AnglesJson(o.theta);
  if (o.kind == constraints::OrientationRange::Kind::kAxisSpin) {
    oj["spin_axis_O"] = ToJson(o.spin_O);
    oj["psi_deg"] = AnglesJson(o.psi);
  }
  oj["tilt_deg"] = ToDegrees(o.tilt);
  nlohmann::json rows;
  const char* names[] = {"x", "y", "z"};
  const auto fixed = FixedRows(r);
  for (int k = 0; k < 3; ++k)
    rows[names[k]] = fixed[static_cast<std::size_t>(k)]
                         ? ToJson(*fixed[static_cast<std::size_t>(k)])
                         : nlohmann::json();
  oj["fixed_rows_B"] = rows;
  j["orientation"] = oj;
  j["positions_all"] = BoxesJson(r.all_B);
  j["positions_some"] = BoxesJson(r.some_B);
  if (auto pose = r.SomePose()) j["example_pose_T"] = PoseToJson(*pose);
  j["notes"] = r.notes;
  return j;
}

void PrintRange(const constraints::PoseRange& r, std::size_t index, const spatial::Box3& universe_W,
                const std::string& part) {
  const spatial::Box3 universe_B = spatial::BoundingBoxInFrame(universe_W, r.X_WB.inverse());
  std::cout << fmt::format("range {}: {}\n", index, r.constraints);
  const Eigen::Vector3d a = r.X_WB.angles();
  std::cout << fmt::format("  base frame {}: origin {} in T, angles ({:.4g}, {:.4g}, {:.4g}) deg\n",
                           r.base, Vec(r.X_WB.translation()), ToDegrees(a.x()) + 0.0,
                           ToDegrees(a.y()) + 0.0, ToDegrees(a.z()) + 0.0);
  std::cout << fmt::format("  reference point: {}, {} in {}'s frame\n", r.reference, Vec(r.p_O_ref),
                           part);
  std::cout << "  orientation: " << r.orientation.ToString(r.X_WB.rotation().transpose(), r.base)
            << "\n";
  const auto rows = FixedRows(r);
  std::string fixed;
  const char* names[] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    if (rows[static_cast<std::size_t>(k)])
      fixed += fmt::format("{}{} = {}", fixed.empty() ? "" : ", ", names[k],
                           Vec(*rows[static_cast<std::size_t>(k)]));
  }
  std::cout << "  rows of the AT array fixed (the object's axes in " << r.base
            << "): " << (fixed.empty() ? "none" : fixed) << "\n";
  std::cout << fmt::format("  reference point positions valid for every orientation ({} box{}):\n",
                           r.all_B.size(), r.all_B.size() == 1 ? "" : "es");
  for (const spatial::Box3& b : r.all_B.boxes())
    std::cout << "    " << BoxText(b, universe_B) << "\n";
  std::cout << fmt::format("  positions possible for some orientation ({} box{}):\n",
                           r.some_B.size(), r.some_B.size() == 1 ? "" : "es");
  for (const spatial::Box3& b : r.some_B.boxes())
    std::cout << "    " << BoxText(b, universe_B) << "\n";
  if (auto pose = r.SomePose()) {
    const Eigen::Vector3d pa = pose->angles();
    std::cout << fmt::format(
        "  for example pose: {{position: [{:.6g}, {:.6g}, {:.6g}], angles: [{:.4g} deg, {:.4g} "
        "deg, {:.4g} deg]}} in T\n",
        pose->translation().x() + 0.0, pose->translation().y() + 0.0, pose->translation().z() + 0.0,
        ToDegrees(pa.x()) + 0.0, ToDegrees(pa.y()) + 0.0, ToDegrees(pa.z()) + 0.0);
  }
  for (const std::string& n : r.notes) std::cout << "  note: " << n << "\n";
}

int RunWhere(const WhereOptions& opt) {
  AnyModel model = LoadAny(opt.file);
  const SceneModel* scene = nullptr;
  if (auto* s = std::get_if<SceneModel>(&model)) scene = s;
  if (auto* s = std::get_if<Scenario>(&model)) scene = &s->scene;
  if (scene == nullptr)
    throw InputError({opt.file, 0, 0}, "expected a scene or a scenario, got a robot file");
  const int part = scene->FindPart(ToUpper(opt.part));
  if (part < 0) {
    std::string known;
    for (const Part& p : scene->parts) known += (known.empty() ? "" : ", ") + p.name;
    throw InputError({"--part", 0, 0},
                     "unknown part " + opt.part + " (the scene has " + known + ")");
  }
  const constraints::ConstraintScene cs =
      constraints::MakeConstraintScene(*scene, spatial::NominalScenePoses(*scene), part);
  std::vector<sexpr::Node> forms;
  for (std::size_t i = 0; i < opt.constraints.size(); ++i) {
    sexpr::TextOrigin origin;
    origin.file = fmt::format("--constraint[{}]", i + 1);
    forms.push_back(sexpr::ReadOne(opt.constraints[i], origin));
  }
  constraints::SolveOptions so;
  so.avoid_collisions = !opt.allow_overlap;
  so.cover.resolution = opt.resolution;
  if (!(opt.resolution > 0))
    throw InputError({"--resolution", 0, 0}, "the resolution must be a positive length");
  const constraints::RangeSet result = constraints::SolveRanges(forms, cs, so);
  const spatial::Box3 universe = constraints::DefaultUniverse(*scene);
  const std::string& name = scene->part(part).name;
  if (opt.json) {
    nlohmann::json out;
    out["file"] = opt.file;
    out["part"] = name;
    out["status"] = std::string(ToString(result.status));
    out["message"] = result.message;
    out["where"] = result.where.ToString();
    nlohmann::json ranges = nlohmann::json::array();
    for (const constraints::PoseRange& r : result.ranges) ranges.push_back(RangeJson(r));
    out["ranges"] = ranges;
    out["universe_T"] = {{"lo", ToJson(universe.lo)}, {"hi", ToJson(universe.hi)}};
    out["intersection_stats"] = {{"queries", result.stats.queries},
                                 {"bvh_nodes_visited", result.stats.bvh_nodes_visited},
                                 {"pair_tests", result.stats.pair_tests},
                                 {"volumes_found", result.stats.volumes_found}};
    std::cout << out.dump(2) << "\n";
  } else {
    std::cout << fmt::format("where {} ({}): {}\n", name, opt.file, ToString(result.status));
    if (!result.message.empty()) {
      std::cout << (result.where.line > 0 ? result.where.ToString() + ": " : std::string())
                << result.message << "\n";
    }
    for (std::size_t i = 0; i < result.ranges.size(); ++i)
      PrintRange(result.ranges[i], i + 1, universe, name);
    std::cout << "intersection operations: " << result.stats.ToString() << "\n";
    std::cout << "(ranges in parentheses reach the workspace limit, the table's top area up to "
              << fmt::format("{:.4g}", universe.hi.z()) << " in above it)\n";
  }
  switch (result.status) {
    case constraints::RangeStatus::kOk:
      return kExitOk;
    case constraints::RangeStatus::kEmpty:
      return kExitInfeasible;
    default:
      return kExitFailed;
  }
}

}  // namespace

void RegisterWhere(CLI::App& app, Runner* run) {
  auto opt = std::make_shared<WhereOptions>();
  CLI::App* cmd = app.add_subcommand(
      "where", "Print the ranges of positions and orientations where a part satisfies constraints");
  cmd->footer(
      "CONSTRAINT is an S-expression of thesis III.4-III.5 about the part, e.g.\n"
      "  '(AGAINST ([PISTON] TOP) (TABLE TOP))'      '(AGAINST (PISTON BODY TOP) (TABLE TOP))'\n"
      "  '(PARTLY (FITS-IN [PIN] [PISTON PIN-HOLE]) 0.25)'   '(ALMOST (FACING+ ([ROD] TOP) UP) "
      "(DEGREE 5))'\n"
      "Relations: AGAINST ALIGNED ALIGNED+ ALIGNED- ALIGNED&CENTERED FACING+ FACING- OVERLAPS "
      "CONTACT\n"
      "  FITS-IN LEFT-OF RIGHT-OF ABOVE BELOW IN-FRONT-OF BEHIND (and WEAK-LEFT-OF ... "
      "WEAK-BEHIND)\n"
      "  BETWEEN (three positions), FREE-TO-MOVE / FREE-TO-ROTATE ([PART] X|Y|Z|UP|DOWN [LO HI]);\n"
      "  combined with AND OR NOT; modified by (PARTLY (FITS-IN a b) [MIN [MAX]]) and (ALMOST c "
      "TOL).\n"
      "References: [PART] [PART COMPONENT] [COMPONENT] ([PART] FEATURE) ([PART COMPONENT] "
      "FEATURE)\n"
      "  (PART FEATURE) (PART COMPONENT FEATURE) TABLE (TABLE TOP), fixtures and VISE-JAW+ "
      "VISE-JAW-\n"
      "  VISE-PEDESTAL by name, UP DOWN. Features: TOP BOTTOM FRONT BACK LEFT RIGHT SIDE CENTER.\n"
      "Numbers are inches and radians, or (INCH x) (MM x) (DEGREE x) (RADIAN x).\n"
      "Several --constraint options must all hold. Errors name the option: --constraint[2]:1:10.\n"
      "Exit codes: 0 ranges found, 3 no position satisfies the constraints, 1 unsupported, 2 bad "
      "input.\n"
      "See docs/spatial.md for what each constraint produces and the frames of the ranges.");
  cmd->add_option("SCENARIO", opt->file,
                  "scenario or scene YAML file (the other parts stay where it puts them)")
      ->required();
  cmd->add_option("--part", opt->part, "the part to place (name or alias)")->required();
  cmd->add_option("--constraint", opt->constraints,
                  "a constraint on the part (repeat: all must hold)")
      ->required()
      ->expected(1)
      ->take_all();
  cmd->add_flag("--json", opt->json, "print the ranges as a JSON object");
  cmd->add_flag("--allow-overlap", opt->allow_overlap,
                "do not remove positions where the part would share volume with the scene");
  cmd->add_option(
      "--resolution", opt->resolution,
      "in: the thinnest box used to cover regions not aligned with the base frame (default 0.01)");
  cmd->callback([run, opt] { *run = [opt] { return RunWhere(*opt); }; });
}

}  // namespace lama::cli
