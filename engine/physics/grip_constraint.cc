#include "engine/physics/grip_constraint.h"

#include <cmath>

namespace lama::physics {
namespace {

void SetRow(btScalar* row, const btVector3& v) {
  row[0] = v.x();
  row[1] = v.y();
  row[2] = v.z();
}

// The rotation vector (axis times angle) taking frame `a` to frame `b` (b = R a), in world axes.
btVector3 RotationError(const btMatrix3x3& a, const btMatrix3x3& b) {
  btQuaternion q;
  (b * a.transpose()).getRotation(q);
  if (q.w() < 0) q = -q;
  const btVector3 v(q.x(), q.y(), q.z());
  const double s = v.length();
  if (s < 1e-300) return btVector3(0, 0, 0);
  return v * (2.0 * std::atan2(s, q.w()) / s);
}

}  // namespace

GripConstraint::GripConstraint(btRigidBody& holder, btRigidBody& held,
                               const btTransform& frame_in_a, const btTransform& frame_in_b,
                               double force_limit, double torque_limit, double erp)
    : btTypedConstraint(D6_CONSTRAINT_TYPE, holder, held),
      frame_a_(frame_in_a),
      frame_b_(frame_in_b),
      force_limit_(force_limit),
      torque_limit_(torque_limit),
      erp_(erp) {
  setJointFeedback(&feedback_);
  enableFeedback(true);
}

void GripConstraint::getInfo1(btConstraintInfo1* info) {
  info->m_numConstraintRows = 6;
  info->nub = 0;
}

void GripConstraint::getInfo2(btConstraintInfo2* info) {
  const btTransform& XA = m_rbA.getCenterOfMassTransform();
  const btTransform& XB = m_rbB.getCenterOfMassTransform();
  const btTransform TA = XA * frame_a_;
  const btTransform TB = XB * frame_b_;
  const btVector3 pB = TB.getOrigin();
  // Both lever arms to the held body's anchor: the rows act on the relative velocity there.
  const btVector3 rel_a = pB - XA.getOrigin();
  const btVector3 rel_b = pB - XB.getOrigin();
  const btVector3 d = pB - TA.getOrigin();
  const double k = info->fps * erp_;
  const int s = info->rowskip;
  for (int i = 0; i < 3; ++i) {
    const btVector3 ax = TA.getBasis().getColumn(i);
    SetRow(info->m_J1linearAxis + i * s, ax);
    SetRow(info->m_J1angularAxis + i * s, rel_a.cross(ax));
    SetRow(info->m_J2linearAxis + i * s, -ax);
    SetRow(info->m_J2angularAxis + i * s, -rel_b.cross(ax));
    info->m_constraintError[i * s] = k * d.dot(ax);
    if (i > 0) {  // in the plane of the fingers: friction
      info->m_lowerLimit[i * s] = -force_limit_ / info->fps;
      info->m_upperLimit[i * s] = force_limit_ / info->fps;
    }
  }
  const btVector3 err = RotationError(TA.getBasis(), TB.getBasis());
  for (int i = 0; i < 3; ++i) {
    const int row = 3 + i;
    const btVector3 ax = TA.getBasis().getColumn(i);
    SetRow(info->m_J1angularAxis + row * s, ax);
    SetRow(info->m_J2angularAxis + row * s, -ax);
    info->m_constraintError[row * s] = k * err.dot(ax);
    if (i == 0) {  // about the closing direction: friction torque
      info->m_lowerLimit[row * s] = -torque_limit_ / info->fps;
      info->m_upperLimit[row * s] = torque_limit_ / info->fps;
    }
  }
}

bool GripConstraint::AfterStep() {
  const btTransform TA = m_rbA.getCenterOfMassTransform() * frame_a_;
  const btTransform TB = m_rbB.getCenterOfMassTransform() * frame_b_;
  const btMatrix3x3& R = TA.getBasis();
  const btVector3 force_b = feedback_.m_appliedForceBodyB;
  const btVector3 rel_b = TB.getOrigin() - m_rbB.getCenterOfMassPosition();
  // The torque of the angular rows alone: the linear rows' force acts at the anchor.
  const btVector3 torque_b = feedback_.m_appliedTorqueBodyB - rel_b.cross(force_b);
  const btVector3 offset_G = R.transpose() * (TB.getOrigin() - TA.getOrigin());
  btVector3 shift_G(0, 0, 0);
  slipping_ = false;
  for (int i = 1; i <= 2; ++i) {
    if (std::abs(force_b.dot(R.getColumn(i))) >= 0.999 * force_limit_) {
      slipping_ = true;
      shift_G[i] = offset_G[i];
    }
  }
  double turn = 0.0;
  if (std::abs(torque_b.dot(R.getColumn(0))) >= 0.999 * torque_limit_) {
    slipping_ = true;
    turn = RotationError(R, TB.getBasis()).dot(R.getColumn(0));
  }
  if (slipping_) {
    frame_a_.setOrigin(frame_a_.getOrigin() + frame_a_.getBasis() * shift_G);
    frame_a_.setBasis(frame_a_.getBasis() * btMatrix3x3(btQuaternion(btVector3(1, 0, 0), turn)));
    slip_length_ += shift_G.length();
    slip_angle_ += std::abs(turn);
  }
  return slipping_;
}

}  // namespace lama::physics
