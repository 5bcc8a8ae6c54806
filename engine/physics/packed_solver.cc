#include "engine/physics/packed_solver.h"

#include <BulletDynamics/ConstraintSolver/btTypedConstraint.h>
#include <BulletDynamics/Dynamics/btRigidBody.h>

#include <cstddef>

namespace lama::physics {
namespace {

using V3 = PackedSolver::V3;
using Row = PackedSolver::Row;
using Body = PackedSolver::Body;

V3 ToV3(const btVector3& v) { return {v.x(), v.y(), v.z()}; }
// Only the three components Bullet's arithmetic touches: the fourth keeps its value.
void Store(const V3& v, btVector3* to) {
  to->setX(v.x);
  to->setY(v.y);
  to->setZ(v.z);
}

// Bullet's scalar row solvers (btSequentialImpulseConstraintSolver.cpp, 3.24), over packed rows
// and bodies. Every expression is Bullet's, in its order: btVector3's dot is
// (x x' + y y') + z z', and a body takes an impulse as
//   d_lin += (lin * impulse) * lin_factor,  d_ang += ang * (impulse * ang_factor),
// with lin the row's normal times the body's inverse mass (made once here, the same product).
// Where a body's factors are all exactly 1, the products with them are left out: x * 1 is x, bit
// for bit.

[[gnu::always_inline]] inline btScalar Dot(const V3& a, const V3& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}

[[gnu::always_inline]] inline void Add(V3& d, const V3& lin, const V3& ang, V3& d_ang,
                                       btScalar impulse, const Body& body) {
  if (body.unit_factors) {
    d.x += lin.x * impulse;
    d.y += lin.y * impulse;
    d.z += lin.z * impulse;
    d_ang.x += ang.x * impulse;
    d_ang.y += ang.y * impulse;
    d_ang.z += ang.z * impulse;
  } else {
    d.x += lin.x * impulse * body.lin_factor.x;
    d.y += lin.y * impulse * body.lin_factor.y;
    d.z += lin.z * impulse * body.lin_factor.z;
    d_ang.x += ang.x * (impulse * body.ang_factor.x);
    d_ang.y += ang.y * (impulse * body.ang_factor.y);
    d_ang.z += ang.z * (impulse * body.ang_factor.z);
  }
}

[[gnu::always_inline]] inline void Apply(const Row& r, Body& a, Body& b, btScalar impulse) {
  if (a.moves) Add(a.d_lin, r.lin_a, r.ang_a, a.d_ang, impulse, a);
  if (b.moves) Add(b.d_lin, r.lin_b, r.ang_b, b.d_ang, impulse, b);
}

[[gnu::always_inline]] inline btScalar Impulse(const Row& r, const Body& a, const Body& b) {
  btScalar delta = r.rhs - r.applied * r.cfm;
  const btScalar v1 = Dot(r.n1, a.d_lin) + Dot(r.r1xn, a.d_ang);
  const btScalar v2 = Dot(r.n2, b.d_lin) + Dot(r.r2xn, b.d_ang);
  delta -= v1 * r.jac_inv;
  delta -= v2 * r.jac_inv;
  return delta;
}

// gResolveSingleConstraintRowGeneric_scalar_reference (kUpper) and
// gResolveSingleConstraintRowLowerLimit_scalar_reference.
template <bool kUpper>
[[gnu::always_inline]] inline btScalar SolveRow(Row& r, Body& a, Body& b) {
  btScalar delta = Impulse(r, a, b);
  const btScalar sum = r.applied + delta;
  if (sum < r.lower) {
    delta = r.lower - r.applied;
    r.applied = r.lower;
  } else if (kUpper && sum > r.upper) {
    delta = r.upper - r.applied;
    r.applied = r.upper;
  } else {
    r.applied = sum;
  }
  Apply(r, a, b, delta);
  return delta * r.residual_scale;
}

// gResolveSplitPenetrationImpulse_scalar_reference.
[[gnu::always_inline]] inline btScalar SolvePenetration(Row& r, Body& a, Body& b) {
  btScalar delta = 0.0;
  if (r.rhs_penetration != 0.0) {
    delta = r.rhs_penetration - r.applied_push * r.cfm;
    const btScalar v1 = Dot(r.n1, a.push) + Dot(r.r1xn, a.turn);
    const btScalar v2 = Dot(r.n2, b.push) + Dot(r.r2xn, b.turn);
    delta -= v1 * r.jac_inv;
    delta -= v2 * r.jac_inv;
    const btScalar sum = r.applied_push + delta;
    if (sum < r.lower) {
      delta = r.lower - r.applied_push;
      r.applied_push = r.lower;
    } else {
      r.applied_push = sum;
    }
    if (a.moves) Add(a.push, r.lin_a, r.ang_a, a.turn, delta, a);
    if (b.moves) Add(b.push, r.lin_b, r.ang_b, b.turn, delta, b);
  }
  return delta * r.residual_scale;
}

}  // namespace

bool PackedSolver::Packable(btTypedConstraint** constraints, int num_constraints,
                            const btContactSolverInfo& info) {
  // The row solvers below are 3.24's; another Bullet's iterations are its own.
  if (BT_BULLET_VERSION != 324) return false;
  if ((info.m_solverMode &
       (SOLVER_RANDMIZE_ORDER | SOLVER_INTERLEAVE_CONTACT_AND_FRICTION_CONSTRAINTS)) != 0)
    return false;
  if (m_resolveSingleConstraintRowGeneric != getScalarConstraintRowSolverGeneric() ||
      m_resolveSingleConstraintRowLowerLimit != getScalarConstraintRowSolverLowerLimit())
    return false;
  // Bullet's iterations call each enabled constraint's solveConstraintObsolete, which only the
  // cone twist has, after finding its bodies' solver bodies (made now if they were not yet).
  for (int i = 0; i < num_constraints; ++i) {
    btTypedConstraint* c = constraints[i];
    if (!c->isEnabled()) continue;
    if (c->getConstraintType() == CONETWIST_CONSTRAINT_TYPE) return false;
    for (const btRigidBody* rb : {&c->getRigidBodyA(), &c->getRigidBodyB()}) {
      if (rb->getCompanionId() >= 0) continue;
      if (rb->getInvMass() != 0 || rb->isKinematicObject() || m_fixedBodyId < 0) return false;
    }
  }
  return true;
}

void PackedSolver::PackRows(const btConstraintArray& pool, const btAlignedObjectArray<int>* order,
                            std::vector<Row>* rows) const {
  const int n = pool.size();
  rows->resize(static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j) {
    const btSolverConstraint& c = pool[order != nullptr ? (*order)[j] : j];
    const btSolverBody& a = m_tmpSolverBodyPool[c.m_solverBodyIdA];
    const btSolverBody& b = m_tmpSolverBodyPool[c.m_solverBodyIdB];
    Row& r = (*rows)[static_cast<std::size_t>(j)];
    r.n1 = ToV3(c.m_contactNormal1);
    r.r1xn = ToV3(c.m_relpos1CrossNormal);
    r.n2 = ToV3(c.m_contactNormal2);
    r.r2xn = ToV3(c.m_relpos2CrossNormal);
    r.lin_a = ToV3(c.m_contactNormal1 * a.internalGetInvMass());
    r.ang_a = ToV3(c.m_angularComponentA);
    r.lin_b = ToV3(c.m_contactNormal2 * b.internalGetInvMass());
    r.ang_b = ToV3(c.m_angularComponentB);
    r.rhs = c.m_rhs;
    r.cfm = c.m_cfm;
    r.jac_inv = c.m_jacDiagABInv;
    r.residual_scale = 1. / c.m_jacDiagABInv;
    r.lower = c.m_lowerLimit;
    r.upper = c.m_upperLimit;
    r.applied = c.m_appliedImpulse;
    r.rhs_penetration = c.m_rhsPenetration;
    r.applied_push = c.m_appliedPushImpulse;
    r.friction = c.m_friction;
    r.a = c.m_solverBodyIdA;
    r.b = c.m_solverBodyIdB;
    r.normal = c.m_frictionIndex;
    r.iterations = c.m_overrideNumSolverIterations;
  }
}

void PackedSolver::UnpackRows(const std::vector<Row>& rows, const btAlignedObjectArray<int>* order,
                              btConstraintArray* pool) {
  for (std::size_t j = 0; j < rows.size(); ++j) {
    const int i = static_cast<int>(j);
    btSolverConstraint& c = (*pool)[order != nullptr ? (*order)[i] : i];
    const Row& r = rows[j];
    c.m_appliedImpulse = r.applied;
    c.m_appliedPushImpulse = r.applied_push;
    c.m_lowerLimit = r.lower;
    c.m_upperLimit = r.upper;
  }
}

void PackedSolver::Pack() {
  const int n = m_tmpSolverBodyPool.size();
  bodies_.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    btSolverBody& s = m_tmpSolverBodyPool[i];
    Body& b = bodies_[static_cast<std::size_t>(i)];
    b.d_lin = ToV3(s.internalGetDeltaLinearVelocity());
    b.d_ang = ToV3(s.internalGetDeltaAngularVelocity());
    b.push = ToV3(s.internalGetPushVelocity());
    b.turn = ToV3(s.internalGetTurnVelocity());
    b.lin_factor = ToV3(s.m_linearFactor);
    b.ang_factor = ToV3(s.m_angularFactor);
    b.moves = s.m_originalBody != nullptr;
    const btVector3 one(1, 1, 1);
    b.unit_factors = s.m_linearFactor == one && s.m_angularFactor == one;
  }
  PackRows(m_tmpSolverNonContactConstraintPool, &m_orderNonContactConstraintPool, &joints_);
  PackRows(m_tmpSolverContactConstraintPool, &m_orderTmpConstraintPool, &contacts_);
  PackRows(m_tmpSolverContactFrictionConstraintPool, &m_orderFrictionConstraintPool, &frictions_);
  PackRows(m_tmpSolverContactRollingFrictionConstraintPool, nullptr, &rolling_);
  // A friction row names its contact row by its place in the pool; the packed rows are in the
  // order's sequence.
  std::vector<int> packed_at(contacts_.size());
  for (int j = 0; j < m_orderTmpConstraintPool.size() && j < static_cast<int>(contacts_.size());
       ++j)
    packed_at[static_cast<std::size_t>(m_orderTmpConstraintPool[j])] = j;
  for (Row& f : frictions_) f.normal = packed_at[static_cast<std::size_t>(f.normal)];
  for (Row& f : rolling_) f.normal = packed_at[static_cast<std::size_t>(f.normal)];
}

void PackedSolver::Unpack() {
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    btSolverBody& s = m_tmpSolverBodyPool[static_cast<int>(i)];
    const Body& b = bodies_[i];
    Store(b.d_lin, &s.internalGetDeltaLinearVelocity());
    Store(b.d_ang, &s.internalGetDeltaAngularVelocity());
    Store(b.push, &s.internalGetPushVelocity());
    Store(b.turn, &s.internalGetTurnVelocity());
  }
  UnpackRows(joints_, &m_orderNonContactConstraintPool, &m_tmpSolverNonContactConstraintPool);
  UnpackRows(contacts_, &m_orderTmpConstraintPool, &m_tmpSolverContactConstraintPool);
  UnpackRows(frictions_, &m_orderFrictionConstraintPool, &m_tmpSolverContactFrictionConstraintPool);
  UnpackRows(rolling_, nullptr, &m_tmpSolverContactRollingFrictionConstraintPool);
}

btScalar PackedSolver::SplitImpulseIteration() {
  btScalar residual2 = 0.0;
  Body* bodies = bodies_.data();
  for (Row& r : contacts_) {
    const btScalar residual = SolvePenetration(r, bodies[r.a], bodies[r.b]);
    residual2 = btMax(residual2, residual * residual);
  }
  return residual2;
}

btScalar PackedSolver::VelocityIteration(int iteration, const btContactSolverInfo& info) {
  btScalar residual2 = 0.0;
  Body* bodies = bodies_.data();
  for (Row& r : joints_) {
    if (iteration < r.iterations) {
      const btScalar residual = SolveRow<true>(r, bodies[r.a], bodies[r.b]);
      residual2 = btMax(residual2, residual * residual);
    }
  }
  if (iteration < info.m_numIterations) {
    for (Row& r : contacts_) {
      const btScalar residual = SolveRow<false>(r, bodies[r.a], bodies[r.b]);
      residual2 = btMax(residual2, residual * residual);
    }
    for (Row& r : frictions_) {
      const btScalar total = contacts_[static_cast<std::size_t>(r.normal)].applied;
      if (total > btScalar(0)) {
        r.lower = -(r.friction * total);
        r.upper = r.friction * total;
        const btScalar residual = SolveRow<true>(r, bodies[r.a], bodies[r.b]);
        residual2 = btMax(residual2, residual * residual);
      }
    }
    for (Row& r : rolling_) {
      const btScalar total = contacts_[static_cast<std::size_t>(r.normal)].applied;
      if (total > btScalar(0)) {
        btScalar magnitude = r.friction * total;
        if (magnitude > r.friction) magnitude = r.friction;
        r.lower = -magnitude;
        r.upper = magnitude;
        const btScalar residual = SolveRow<true>(r, bodies[r.a], bodies[r.b]);
        residual2 = btMax(residual2, residual * residual);
      }
    }
  }
  return residual2;
}

void PackedSolver::Iterate(btCollisionObject** bodies, int num_bodies, int num_manifolds,
                           const btContactSolverInfo& info) {
  // solveGroupCacheFriendlySplitImpulseIterations.
  if (info.m_splitImpulse) {
    for (int iteration = 0; iteration < info.m_numIterations; ++iteration) {
      const btScalar residual2 = SplitImpulseIteration();
      if (residual2 <= info.m_leastSquaresResidualThreshold ||
          iteration >= info.m_numIterations - 1)
        break;
    }
  }
  const int max_iterations = m_maxOverrideNumSolverIterations > info.m_numIterations
                                 ? m_maxOverrideNumSolverIterations
                                 : info.m_numIterations;
  for (int iteration = 0; iteration < max_iterations; ++iteration) {
    m_leastSquaresResidual = VelocityIteration(iteration, info);
    if (m_leastSquaresResidual <= info.m_leastSquaresResidualThreshold ||
        iteration >= max_iterations - 1) {
      m_analyticsData.m_numSolverCalls++;
      m_analyticsData.m_numIterationsUsed = iteration + 1;
      m_analyticsData.m_islandId = -2;
      if (num_bodies > 0) m_analyticsData.m_islandId = bodies[0]->getCompanionId();
      m_analyticsData.m_numBodies = num_bodies;
      m_analyticsData.m_numContactManifolds = num_manifolds;
      m_analyticsData.m_remainingLeastSquaresResidual = m_leastSquaresResidual;
      break;
    }
  }
}

btScalar PackedSolver::solveGroupCacheFriendlyIterations(
    btCollisionObject** bodies, int num_bodies, btPersistentManifold** manifolds, int num_manifolds,
    btTypedConstraint** constraints, int num_constraints, const btContactSolverInfo& info,
    btIDebugDraw* debug_drawer) {
  if (!Packable(constraints, num_constraints, info)) {
    ++bullet_solves_;
    return btSequentialImpulseConstraintSolver::solveGroupCacheFriendlyIterations(
        bodies, num_bodies, manifolds, num_manifolds, constraints, num_constraints, info,
        debug_drawer);
  }
  ++packed_solves_;
  Pack();
  Iterate(bodies, num_bodies, num_manifolds, info);
  Unpack();
  return 0.0;
}

}  // namespace lama::physics
