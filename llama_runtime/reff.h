#pragma once
// Reference frames ("reffs") and LOCAL-REF (thesis Appendix 1).
//
// A reff is a frame related to a base reff by a fixed transform, "usually through several levels
// of indirection" down to TABLE (T, the table frame) or ARM (the hand frame H, "centered between
// the fingers", which moves with the manipulator). (REF displacements angles base) makes a reff
// whose pose in its base is X_base_self (angles in the convention of docs/notation.md); it follows
// its base. (ATTACH F1 F2) re-links F1 to F2 keeping F1's current pose, so that F1 then keeps its
// relation to F2 "independent of what happens to either of them".
//
// Every motion and every position reading is expressed in the reff that is the value of LOCAL-REF
// at that moment. "In our system, the LOCAL-REF can only be composed by translations and rotations
// by angles multiples of pi/2": LocalFrame is LOCAL-REF resolved for one statement, its rotation a
// signed permutation of T's axes.

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>

#include "engine/geometry/rigid_transform.h"
#include "llama_runtime/value.h"
#include "robots/robot.h"

namespace lama::llama {

struct Reff {
  enum class Kind { kTable, kArm, kDefined };
  Kind kind = Kind::kDefined;
  std::string name;            // "TABLE", "ARM", or where it was made ("prog.llama:3:9")
  std::shared_ptr<Reff> base;  // kDefined: the reff it is related to
  RigidTransform X_base_self;  // kDefined: its pose in the base
};

// The two global reffs. They are never modified (ATTACH refuses them), so every program shares
// them.
const std::shared_ptr<Reff>& TableReff();
const std::shared_ptr<Reff>& ArmReff();

// The pose in its base of the reff (REF first second base): `first` and `second` are lists of
// three numbers, one the displacements and the other the angles. A list built by INCH or MM is
// the displacements, one built by DEGREE or RADIAN the angles; when neither says, REF takes the
// displacements first (Appendix 1's example (REF (INCH (0.5 0.0 0.5)) (DEGREE (0. 0. 90.)) TABLE))
// and REFF the angles first (its text: "takes a list of angles, a list of displacements and a
// reff"). Returns an error message, or an empty string and sets *X_base_self.
std::string RefTransform(const Value& first, const Value& second, bool reff_order,
                         RigidTransform* X_base_self);

// The hand frame H in T from axis readings: origin (x, y, z), rotated by rz about T's z.
RigidTransform HandPose(const AxisValues& axes);

// The pose of `r` in T with the arm (hand frame H) at X_TH.
RigidTransform PoseInTable(const Reff& r, const RigidTransform& X_TH);

// Whether `r` is `other` or is related to it through its chain of bases.
bool DependsOn(const Reff& r, const Reff& other);

// ATTACH: re-links `r` to `to`, keeping r's pose in T. Returns an error message (ATTACH of TABLE
// or ARM, or a cycle) or an empty string.
std::string Attach(Reff& r, const std::shared_ptr<Reff>& to, const RigidTransform& X_TH);

// LOCAL-REF resolved for one statement. Local axis k (0 = x, 1 = y, 2 = z) is T's axis
// `t_axis(k)` times `t_sign(k)`; the origin is `origin()` in T.
class LocalFrame {
 public:
  // Nothing when the rotation of X_TL is not a signed permutation within `tolerance` (each entry
  // within tolerance of 0 or +-1).
  static std::optional<LocalFrame> From(const RigidTransform& X_TL, double tolerance = 1e-6);
  static LocalFrame Table() { return *From(RigidTransform()); }

  int t_axis(int k) const { return t_axis_[k]; }
  int t_sign(int k) const { return t_sign_[k]; }
  // The local axis parallel to T's axis j.
  int local_of(int j) const { return local_of_[j]; }
  const Eigen::Vector3d& origin() const { return origin_; }
  const Eigen::Matrix3d& rotation() const { return R_; }

  // The angle, about local axis k, of a body that turns about T's axis t_axis(k) by q from its
  // zero: theta = angle_offset(k) + t_sign(k) * q. It is measured from local axis k+1 towards
  // k+2 (right-handed about k) to the body's reference direction: the hand's x axis (rotations
  // about T's z) or the vise's z axis (rotations about T's y).
  double angle_offset(int k) const { return angle_offset_[k]; }

  // "(+X +Y +Z)" style description of the local axes in T, for traces and messages.
  std::string AxesString() const;

 private:
  Eigen::Matrix3d R_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  int t_axis_[3] = {0, 1, 2};
  int t_sign_[3] = {1, 1, 1};
  int local_of_[3] = {0, 1, 2};
  double angle_offset_[3] = {0, 0, 0};
};

}  // namespace lama::llama
