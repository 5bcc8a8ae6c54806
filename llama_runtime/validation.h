#pragma once
// Validation (issue #9, thesis V.2.2 and Fig 5.13): the contacts the simulator saw during each
// motion, compared with what the planner predicted for it.
//
// An observed contact is *matched* when a prediction of the same motion names the same pair of
// features (in either order) and the axis value at which it began lies in the predicted range
// (widened by `tolerance`); *standing* when it is between two objects the prediction says stand in
// contact throughout the motion (parts fitted together, the hand and what it holds, the vise and
// what it clamps); *unexpected* otherwise. A predicted desired contact that nothing matched is
// *missed*. (The simulator does not report the grip itself - the fingers on the part
// they hold - as a contact; robots/simulated_little_robot.h.)

#include <string>
#include <vector>

#include "llama_runtime/predictions.h"
#include "llama_runtime/trace.h"

namespace lama {

struct ContactVerdict {
  std::string a, b;       // as observed (or as predicted, for a missed one)
  double axis_value = 0;  // where it began on the predicted motion's axis (observed ones)
  int prediction = -1;    // index into PredictedMotion::contacts, -1 for unexpected
  bool desired = false;   // of the matched or missed prediction
};

struct MotionValidation {
  int index = 0;  // 1-based, in execution order
  SourceLocation source;
  std::string statement;
  bool predicted = false;  // the planner predicted this motion
  // Not predicted, but in the prelude of the predicted motion at this program line (0: none).
  int prelude_of_line = 0;
  std::vector<Termination> expected;
  Termination observed = Termination::kPosition;
  bool termination_ok = true;  // observed among expected (true when nothing was expected)
  // standing: observed between a standing pair of the prediction (PredictedMotion::standing) and
  // matched by none of its contacts.
  std::vector<ContactVerdict> matched, standing, unexpected, missed;
};

struct ValidationReport {
  std::vector<MotionValidation> motions;
  int predicted = 0;  // predicted contacts of the executed motions
  int observed = 0;
  int matched = 0;
  int standing = 0;
  int unexpected = 0;
  int missed = 0;
  // No missed desired contact and every termination as expected. (Unexpected contacts are
  // listed, not failures: an accidental contact the program caught ends it with ERROR anyway.)
  bool passed() const;
};

// `tolerance`: in and rad, added to both ends of every predicted range.
ValidationReport Validate(const Predictions& predictions,
                          const std::vector<llama::MotionRecord>& records, double tolerance);

}  // namespace lama
