#pragma once
// What the feedback planner predicts of a program (thesis V.2.2, V.3.1-V.3.2; issue #7 writes it,
// issue #9 checks it): for every generated motion, where it is in the program, how it should end,
// and each contact it may make - the two features, the range of the motion's axis over which the
// contact can begin, and whether it is desired or accidental, ambiguous (its range overlaps
// another contact's along the motion, Fig 5.13) or unavoidable.
//
// The file format (predictions.json) is documented in docs/predictions.md. Axis ranges are in
// robot axis coordinates (docs/notation.md: T's x, y, z in inches; rz in radians), so that the
// validation step can compare them with the simulator's ground truth without the program's
// LOCAL-REF.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "engine/model/robot_model.h"
#include "engine/model/scene_model.h"
#include "robots/robot.h"

namespace lama {

struct PredictedContact {
  std::string a;  // "PART/COMPONENT/FEATURE" (COMPONENT or FEATURE may be "*": any)
  std::string b;
  Axis axis = Axis::kX;  // the motion's axis the range is on
  double min = 0.0;      // the range of the axis value at which the contact can begin
  double max = 0.0;
  bool desired = false;  // false: accidental (the program's COND raises ERROR on it)
  bool ambiguous = false;
  bool unavoidable = false;
  // The range is in the motion's LOCAL-REF coordinates (the hand's XPOS, YPOS, ZPOS, RPOS as the
  // program reads them), as `lama compile` writes it, rather than in robot axis coordinates.
  bool local_ref = false;
};

struct PredictedMotion {
  SourceLocation source;  // the generated CHANGE / MOVE / SIMULT form (file, line, col)
  std::string step;       // plan step and strategy step it comes from ("INSERT PIN ROD / LAND")
  // The terminations the planner expects (POSITION when nothing is touched, FORCE when a desired
  // contact ends it; both when a contact is possible but not certain).
  std::vector<Termination> expected;
  std::vector<PredictedContact> contacts;
  // Whether a desired contact must happen; when not (a push that ends by position and may touch
  // on the way), an unobserved desired contact is not missed.
  bool must_contact = true;
  // Pairs of objects (part names, HAND, VISE) that stand in contact throughout the motion - parts
  // fitted together by earlier INSERTs, the hand and the part it grasps or holds, the vise and the
  // part it clamps: any contact between them, anywhere, is expected (a pin rattling in its hole),
  // neither matched against a range nor unexpected.
  std::vector<std::pair<std::string, std::string>> standing;
  // The program lines of the motion's prelude (the back-off and the readings a step makes before
  // its motion, `lama compile`'s "prelude_lines"), 0 0 when none: motions there are not predicted
  // themselves, but the standing pairs hold through them.
  int prelude_first = 0;
  int prelude_last = 0;
  // Whether the objects of features `a` and `b` ("PISTON/BODY/SIDE", "HAND/FINGER+/BACK") are a
  // standing pair, in either order.
  bool Standing(const std::string& a, const std::string& b) const;
};

struct Predictions {
  std::string program;  // the program file the locations refer to
  std::vector<PredictedMotion> motions;

  // The prediction for the motion at `line`:`col` (a prediction with col 0 matches any column),
  // or nullptr.
  const PredictedMotion* Find(int line, int col) const;
  // The motion whose prelude holds `line`, or nullptr.
  const PredictedMotion* PreludeOf(int line) const;
};

// Reads predictions.json - the format of docs/run.md, or that of `lama compile --predictions`
// (docs/predictions.md: "operations" with their motions, ranges in LOCAL-REF coordinates); throws
// InputError naming the file, the line and column of the JSON text and what was expected.
Predictions LoadPredictions(const std::string& path);
// Checks predictions against the program they are for and the scene it runs in, before a run:
// every predicted motion's line of `program_file` holds a motion form (MOVE, CHANGE or SIMULT) -
// predictions written for another program would otherwise be matched by line number to whatever
// statements stand there - and every contact's features begin with an object of the world (a
// scene part by its name, HAND, VISE, TABLE, FIXTURE) or "*" - a misspelt part would only ever be
// missed. Throws InputError at `predictions_file`.
void CheckPredictionsFit(const Predictions& predictions, const std::string& predictions_file,
                         const std::string& program_file, const SceneModel& scene);
Predictions PredictionsFromJsonText(const std::string& text, const std::string& file);
std::string PredictionsToJsonText(const Predictions& predictions);

// Whether an observed feature name ("PISTON-ROD/PIN-END-CYL/BOTTOM") is covered by a predicted one
// ("PISTON-ROD/PIN-END-CYL/BOTTOM", "PISTON-ROD/*/*", "PISTON-ROD/PIN-END-CYL/*").
bool FeatureMatches(const std::string& predicted, const std::string& observed);

}  // namespace lama
