#pragma once
// Internal to engine/physics (includes Bullet): a grip, holding a body between two parallel jaws
// (the hand's fingers) with the limits friction sets (thesis V.1.4: "the parallel jaws constrain
// the motion of objects parallel to the grasping surfaces poorly"; Fig 5.9's slippage directions).
//
// Six rows in the grip frame G (x: the closing direction): along x and about y and z the fingers'
// faces hold rigidly; along y and z and about x friction holds, each row's impulse bounded by what
// friction can give in one step (GripLimits). A row at its bound lets the held body slide; after
// the step its anchor is moved to where the body slid to, so the grip holds it there rather than
// pulling it back (Coulomb friction with a static anchor).

#include <btBulletDynamicsCommon.h>

namespace lama::physics {

class GripConstraint : public btTypedConstraint {
 public:
  // frame_in_a / frame_in_b: G in the centre-of-mass frames of the holder (a) and the held body
  // (b). force_limit in Bullet force units, torque_limit in Bullet torque units.
  GripConstraint(btRigidBody& holder, btRigidBody& held, const btTransform& frame_in_a,
                 const btTransform& frame_in_b, double force_limit, double torque_limit,
                 double erp);

  void getInfo1(btConstraintInfo1* info) override;
  void getInfo2(btConstraintInfo2* info) override;
  void setParam(int, btScalar, int) override {}
  btScalar getParam(int, int) const override { return 0; }

  // Call after each step: re-anchors rows that were at their limit; returns true when any was.
  bool AfterStep();
  double slip_length() const { return slip_length_; }  // Bullet length units
  double slip_angle() const { return slip_angle_; }    // rad
  bool slipping() const { return slipping_; }
  const btJointFeedback& feedback() const { return feedback_; }
  btTransform GripFrameInWorld() const { return m_rbA.getCenterOfMassTransform() * frame_a_; }

 private:
  btTransform frame_a_;
  btTransform frame_b_;
  double force_limit_;
  double torque_limit_;
  double erp_;
  double slip_length_ = 0.0;
  double slip_angle_ = 0.0;
  bool slipping_ = false;
  btJointFeedback feedback_;
};

}  // namespace lama::physics
