#pragma once
// Facts about LLAMA's axes and force options shared by the checker and the motion resolution.

#include <optional>
#include <vector>

#include "engine/model/robot_model.h"
#include "llama_runtime/program.h"
#include "robots/robot.h"

namespace lama::llama {

inline bool IsTranslation(Axis a) { return a == Axis::kX || a == Axis::kY || a == Axis::kZ; }
inline bool IsHandRotation(Axis a) { return a == Axis::kRX || a == Axis::kRY || a == Axis::kRZ; }
inline bool IsViseRotation(Axis a) { return a == Axis::kVRX || a == Axis::kVRY || a == Axis::kVRZ; }

// The LOCAL-REF axis (0 x, 1 y, 2 z) a frame-relative axis moves along or turns about.
inline int LocalIndex(Axis a) {
  switch (a) {
    case Axis::kX:
    case Axis::kRX:
    case Axis::kVRX:
      return 0;
    case Axis::kY:
    case Axis::kRY:
    case Axis::kVRY:
      return 1;
    default:
      return 2;
  }
}

// The force channel of a motion's own axis (XFORCE for X, ..., RFORCE for the hand's rotation),
// the one a WITH goal tests; nothing for the grips and the vise.
inline std::optional<ForceChannel> OwnChannel(Axis a) {
  if (IsTranslation(a)) return static_cast<ForceChannel>(LocalIndex(a));
  if (IsHandRotation(a)) return ForceChannel::kR;
  return std::nullopt;
}

// The tests of a force option that is a test or a (nested) AND of them; any other node (OR,
// NOT) is listed as it is.
inline void FlattenAnd(const ForceTest& t, std::vector<const ForceTest*>* out) {
  if (t.kind == ForceCondition::Kind::kAnd) {
    for (const ForceTest& c : t.children) FlattenAnd(c, out);
  } else {
    out->push_back(&t);
  }
}

}  // namespace lama::llama
