// The packed solver's iterations against Bullet's own: the same bits, step after step.
#include "engine/physics/packed_solver.h"

#include <BulletDynamics/ConstraintSolver/btFixedConstraint.h>
#include <btBulletDynamicsCommon.h>
#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <vector>

namespace lama::physics {
namespace {

// A small world of every kind of row the workcell makes: boxes stacked and leaning on a fixed
// floor (contacts, two friction directions, rolling and spinning friction against the floor), a
// cylinder rolling, a fixed joint (rows solved for 10 iterations only), a body turning about z
// alone (angular factor (0, 0, 1)) and a kinematic body pushing into the stack.
class Cell {
 public:
  explicit Cell(std::unique_ptr<btSequentialImpulseConstraintSolver> solver,
                int solver_mode = SOLVER_USE_WARMSTARTING | SOLVER_USE_2_FRICTION_DIRECTIONS)
      : dispatcher_(&config_),
        solver_(std::move(solver)),
        world_(&dispatcher_, &broadphase_, solver_.get(), &config_) {
    world_.setGravity(btVector3(0, 0, -9.81));
    btContactSolverInfo& si = world_.getSolverInfo();
    si.m_numIterations = 100;
    si.m_leastSquaresResidualThreshold = 1e-12;
    si.m_splitImpulse = 1;
    si.m_splitImpulsePenetrationThreshold = 0.0;
    si.m_solverMode = solver_mode;

    floor_shape_ = std::make_unique<btBoxShape>(btVector3(2, 2, 0.1));
    Add(floor_shape_.get(), 0.0, btVector3(0, 0, -0.1), btQuaternion::getIdentity())
        ->setRollingFriction(0.01);
    bodies_.back()->setSpinningFriction(0.01);
    box_shape_ = std::make_unique<btBoxShape>(btVector3(0.1, 0.1, 0.1));
    cylinder_shape_ = std::make_unique<btCylinderShapeZ>(btVector3(0.05, 0.05, 0.2));
    btRigidBody* lower =
        Add(box_shape_.get(), 1.0, btVector3(0, 0, 0.099), btQuaternion::getIdentity());
    btRigidBody* upper = Add(box_shape_.get(), 1.0, btVector3(0.03, 0.01, 0.3),
                             btQuaternion(btVector3(0, 0, 1), 0.3));
    upper->setAngularFactor(btVector3(0, 0, 1));
    btRigidBody* leaning =
        Add(box_shape_.get(), 0.5, btVector3(0.25, 0, 0.12), btQuaternion(btVector3(0, 1, 0), 0.4));
    btRigidBody* joined =
        Add(box_shape_.get(), 0.7, btVector3(0.25, 0, 0.4), btQuaternion::getIdentity());
    Add(cylinder_shape_.get(), 0.3, btVector3(-0.3, 0, 0.05), btQuaternion(btVector3(1, 0, 0), 1.5))
        ->setLinearVelocity(btVector3(0.2, 0.1, 0));
    for (btRigidBody* b : bodies_) b->setRollingFriction(0.01);
    joint_ = std::make_unique<btFixedConstraint>(
        *leaning, *joined, btTransform::getIdentity(),
        btTransform(btQuaternion::getIdentity(), btVector3(0, 0, -0.28)));
    joint_->setOverrideNumSolverIterations(10);
    world_.addConstraint(joint_.get(), true);
    pusher_ = Add(box_shape_.get(), 0.0, btVector3(-0.25, 0, 0.1), btQuaternion::getIdentity());
    pusher_->setCollisionFlags(pusher_->getCollisionFlags() |
                               btCollisionObject::CF_KINEMATIC_OBJECT);
    pusher_->setActivationState(DISABLE_DEACTIVATION);
    (void)lower;
  }
  Cell(const Cell&) = delete;
  Cell& operator=(const Cell&) = delete;
  ~Cell() {
    world_.removeConstraint(joint_.get());
    for (btRigidBody* b : bodies_) {
      world_.removeRigidBody(b);
      delete b->getMotionState();
      delete b;
    }
  }

  void Step(int i) {
    btTransform X = pusher_->getWorldTransform();
    X.setOrigin(X.getOrigin() + btVector3(2e-4, 0, 0));
    pusher_->getMotionState()->setWorldTransform(X);
    (void)i;
    world_.stepSimulation(1.0 / 1000, 0);
  }

  // Every body's pose and velocities, as bytes.
  std::vector<unsigned char> State() const {
    std::vector<unsigned char> out;
    auto put = [&out](const void* p, std::size_t n) {
      const auto* c = static_cast<const unsigned char*>(p);
      out.insert(out.end(), c, c + n);
    };
    for (const btRigidBody* b : bodies_) {
      const btTransform& X = b->getWorldTransform();
      for (int r = 0; r < 3; ++r) put(&X.getBasis()[r][0], 3 * sizeof(btScalar));
      put(&X.getOrigin()[0], 3 * sizeof(btScalar));
      put(&b->getLinearVelocity()[0], 3 * sizeof(btScalar));
      put(&b->getAngularVelocity()[0], 3 * sizeof(btScalar));
    }
    return out;
  }

  int Contacts() const {
    int n = 0;
    for (int i = 0; i < dispatcher_.getNumManifolds(); ++i)
      n += dispatcher_.getManifoldByIndexInternal(i)->getNumContacts();
    return n;
  }

  btSequentialImpulseConstraintSolver& solver() { return *solver_; }

 private:
  btRigidBody* Add(btCollisionShape* shape, double mass, const btVector3& at,
                   const btQuaternion& q) {
    btVector3 inertia(0, 0, 0);
    if (mass > 0) shape->calculateLocalInertia(mass, inertia);
    auto* motion = new btDefaultMotionState(btTransform(q, at));
    btRigidBody::btRigidBodyConstructionInfo info(mass, motion, shape, inertia);
    info.m_friction = 0.4;
    auto* body = new btRigidBody(info);
    world_.addRigidBody(body);
    bodies_.push_back(body);
    return body;
  }

  btDefaultCollisionConfiguration config_;
  btCollisionDispatcher dispatcher_;
  btDbvtBroadphase broadphase_;
  std::unique_ptr<btSequentialImpulseConstraintSolver> solver_;
  btDiscreteDynamicsWorld world_;
  std::unique_ptr<btBoxShape> floor_shape_;
  std::unique_ptr<btBoxShape> box_shape_;
  std::unique_ptr<btCylinderShapeZ> cylinder_shape_;
  std::unique_ptr<btFixedConstraint> joint_;
  std::vector<btRigidBody*> bodies_;
  btRigidBody* pusher_ = nullptr;
};

TEST(PackedSolverTest, GivesBulletsOwnIterationsBitForBit) {
  Cell bullet(std::make_unique<btSequentialImpulseConstraintSolver>());
  auto packed_solver = std::make_unique<PackedSolver>();
  PackedSolver* packed_ptr = packed_solver.get();
  Cell packed(std::move(packed_solver));
  int most_contacts = 0;
  for (int i = 0; i < 600; ++i) {
    bullet.Step(i);
    packed.Step(i);
    ASSERT_EQ(bullet.State(), packed.State()) << "step " << i;
    most_contacts = std::max(most_contacts, packed.Contacts());
  }
  EXPECT_EQ(packed_ptr->bullet_solves(), 0);
  EXPECT_GT(packed_ptr->packed_solves(), 0);
  EXPECT_GE(most_contacts, 12);  // the stack, the leaning box, the cylinder and the pusher
}

TEST(PackedSolverTest, LeavesOrdersItDoesNotPackToBullet) {
  auto packed_solver = std::make_unique<PackedSolver>();
  PackedSolver* packed_ptr = packed_solver.get();
  Cell packed(std::move(packed_solver), SOLVER_USE_WARMSTARTING | SOLVER_USE_2_FRICTION_DIRECTIONS |
                                            SOLVER_INTERLEAVE_CONTACT_AND_FRICTION_CONSTRAINTS);
  Cell bullet(std::make_unique<btSequentialImpulseConstraintSolver>(),
              SOLVER_USE_WARMSTARTING | SOLVER_USE_2_FRICTION_DIRECTIONS |
                  SOLVER_INTERLEAVE_CONTACT_AND_FRICTION_CONSTRAINTS);
  for (int i = 0; i < 100; ++i) {
    bullet.Step(i);
    packed.Step(i);
  }
  EXPECT_EQ(bullet.State(), packed.State());
  EXPECT_EQ(packed_ptr->packed_solves(), 0);
  EXPECT_GT(packed_ptr->bullet_solves(), 0);
}

}  // namespace
}  // namespace lama::physics
