#include "llama_runtime/reff.h"

#include <cmath>

namespace lama::llama {

const std::shared_ptr<Reff>& TableReff() {
  static const std::shared_ptr<Reff> table = [] {
    auto r = std::make_shared<Reff>();
    r->kind = Reff::Kind::kTable;
    r->name = "TABLE";
    return r;
  }();
  return table;
}

const std::shared_ptr<Reff>& ArmReff() {
  static const std::shared_ptr<Reff> arm = [] {
    auto r = std::make_shared<Reff>();
    r->kind = Reff::Kind::kArm;
    r->name = "ARM";
    return r;
  }();
  return arm;
}

namespace {

std::string ThreeNumbers(const Value& v, const char* what, Eigen::Vector3d* out) {
  if (v.kind != ValueKind::kList || v.items().size() != 3) {
    return std::string("the ") + what + " must be a list of three numbers, got " + v.ToString();
  }
  for (int i = 0; i < 3; ++i) {
    const Value& x = v.items()[static_cast<std::size_t>(i)];
    if (!x.is_number()) {
      return std::string("the ") + what + " must be a list of three numbers, got " + v.ToString();
    }
    (*out)[i] = x.number;
  }
  return {};
}

}  // namespace

std::string RefTransform(const Value& first, const Value& second, bool reff_order,
                         RigidTransform* X_base_self) {
  const VectorUnit u1 = first.kind == ValueKind::kList ? first.unit : VectorUnit::kNone;
  const VectorUnit u2 = second.kind == ValueKind::kList ? second.unit : VectorUnit::kNone;
  if (u1 != VectorUnit::kNone && u1 == u2) {
    return u1 == VectorUnit::kLength
               ? "both lists are displacements (INCH or MM): one must be the angles"
               : "both lists are angles (DEGREE or RADIAN): one must be the displacements";
  }
  bool first_is_angles = reff_order;
  if (u1 == VectorUnit::kAngle || u2 == VectorUnit::kLength) first_is_angles = true;
  if (u1 == VectorUnit::kLength || u2 == VectorUnit::kAngle) first_is_angles = false;
  const Value& angles = first_is_angles ? first : second;
  const Value& offsets = first_is_angles ? second : first;
  Eigen::Vector3d a, p;
  if (std::string e = ThreeNumbers(angles, "angle list", &a); !e.empty()) return e;
  if (std::string e = ThreeNumbers(offsets, "displacement list", &p); !e.empty()) return e;
  *X_base_self = RigidTransform::FromAnglesOffset(a, p);
  return {};
}

RigidTransform HandPose(const AxisValues& axes) {
  const auto at = [&](Axis a) { return axes[static_cast<std::size_t>(a)]; };
  return RigidTransform(RotationZ(at(Axis::kRZ)),
                        Eigen::Vector3d(at(Axis::kX), at(Axis::kY), at(Axis::kZ)));
}

RigidTransform PoseInTable(const Reff& r, const RigidTransform& X_TH) {
  switch (r.kind) {
    case Reff::Kind::kTable:
      return RigidTransform();
    case Reff::Kind::kArm:
      return X_TH;
    case Reff::Kind::kDefined:
      break;
  }
  // Walk the chain iteratively: chains can be long and ATTACH keeps them acyclic.
  RigidTransform X = r.X_base_self;
  const Reff* b = r.base.get();
  while (b != nullptr && b->kind == Reff::Kind::kDefined) {
    X = b->X_base_self * X;
    b = b->base.get();
  }
  if (b != nullptr && b->kind == Reff::Kind::kArm) X = X_TH * X;
  return X;
}

bool DependsOn(const Reff& r, const Reff& other) {
  for (const Reff* b = &r; b != nullptr; b = b->base.get()) {
    if (b == &other) return true;
  }
  return false;
}

std::string Attach(Reff& r, const std::shared_ptr<Reff>& to, const RigidTransform& X_TH) {
  if (r.kind != Reff::Kind::kDefined) {
    return "cannot ATTACH " + r.name + ": TABLE and ARM are fixed global reffs";
  }
  if (DependsOn(*to, r)) {
    return "cannot ATTACH " + r.name + " to " + to->name + ": " + to->name +
           " is related to it (the reffs would form a cycle)";
  }
  const RigidTransform X_T_r = PoseInTable(r, X_TH);
  const RigidTransform X_T_to = PoseInTable(*to, X_TH);
  r.X_base_self = X_T_to.inverse() * X_T_r;
  r.base = to;
  return {};
}

std::optional<LocalFrame> LocalFrame::From(const RigidTransform& X_TL, double tolerance) {
  LocalFrame f;
  const Eigen::Matrix3d& R = X_TL.rotation();
  bool used[3] = {false, false, false};
  for (int k = 0; k < 3; ++k) {
    int found = -1;
    for (int j = 0; j < 3; ++j) {
      const double v = R(j, k);
      if (std::abs(std::abs(v) - 1.0) <= tolerance) {
        if (found >= 0) return std::nullopt;
        found = j;
      } else if (std::abs(v) > tolerance) {
        return std::nullopt;
      }
    }
    if (found < 0 || used[found]) return std::nullopt;
    used[found] = true;
    f.t_axis_[k] = found;
    f.t_sign_[k] = R(found, k) > 0 ? 1 : -1;
    f.local_of_[found] = k;
  }
  f.R_.setZero();
  for (int k = 0; k < 3; ++k) f.R_(f.t_axis_[k], k) = f.t_sign_[k];
  f.origin_ = X_TL.translation();
  // Reference directions: the hand's x axis for turns about T's z, the vise's z axis for turns
  // about T's y; for T's x (no such body on the Little Robot) T's y, by the same cyclic rule.
  for (int k = 0; k < 3; ++k) {
    const int j = f.t_axis_[k];
    Eigen::Vector3d ref_T = Eigen::Vector3d::Zero();
    ref_T[(j + 1) % 3] = 1.0;
    const Eigen::Vector3d w_L = f.R_.transpose() * ref_T;
    f.angle_offset_[k] = std::atan2(w_L[(k + 2) % 3], w_L[(k + 1) % 3]);
  }
  return f;
}

std::string LocalFrame::AxesString() const {
  static const char* kNames = "XYZ";
  std::string out = "(";
  for (int k = 0; k < 3; ++k) {
    if (k > 0) out += " ";
    out += t_sign_[k] > 0 ? "+" : "-";
    out += kNames[t_axis_[k]];
  }
  return out + ")";
}

}  // namespace lama::llama
