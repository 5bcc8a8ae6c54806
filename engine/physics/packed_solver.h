#pragma once

#include <BulletDynamics/ConstraintSolver/btSequentialImpulseConstraintSolver.h>

#include <vector>

namespace lama::physics {

// Bullet's sequential impulse solver with its iterations run over a packed copy of its rows and
// bodies: the same arithmetic in the same order, so the same bits, without a call through a
// function pointer per row, the rows' index arrays, or the products of each row's normal with the
// inverse masses made again at every visit (they do not change while the solver iterates).
//
// It takes the iterations over only where they are Bullet's plain case: Bullet 3.24, whose row
// solvers these copy, with its scalar row solvers (double precision has no others), the rows in
// their given order, friction solved after the contacts, and no cone-twist constraint (the only
// one with the obsolete solve the iterations call). Otherwise Bullet's own iterations run.
class PackedSolver : public btSequentialImpulseConstraintSolver {
 public:
  // A vector as Bullet's solver uses it: three doubles (btVector3 carries a fourth).
  struct V3 {
    btScalar x, y, z;
  };
  struct Row {
    V3 n1, r1xn, n2, r2xn;  // the row's Jacobian on bodies A and B
    V3 lin_a, ang_a;        // body A's velocity change per unit impulse
    V3 lin_b, ang_b;
    btScalar rhs, cfm, jac_inv, residual_scale;  // residual_scale: 1 / jac_inv
    btScalar lower, upper, applied;
    btScalar rhs_penetration, applied_push;
    btScalar friction;
    int a, b;         // packed bodies
    int normal = -1;  // friction rows: their contact row
    int iterations;   // joint rows: solved while iteration < this
  };
  struct Body {
    V3 d_lin, d_ang, push, turn;
    V3 lin_factor, ang_factor;
    bool moves;         // Bullet's solver body has an original body (the fixed body has none)
    bool unit_factors;  // its linear and angular factors are all exactly 1
  };

  // How many solves ran packed, and how many were left to Bullet (for tests).
  int packed_solves() const { return packed_solves_; }
  int bullet_solves() const { return bullet_solves_; }

 protected:
  btScalar solveGroupCacheFriendlyIterations(btCollisionObject** bodies, int num_bodies,
                                             btPersistentManifold** manifolds, int num_manifolds,
                                             btTypedConstraint** constraints, int num_constraints,
                                             const btContactSolverInfo& info,
                                             btIDebugDraw* debug_drawer) override;

 private:
  bool Packable(btTypedConstraint** constraints, int num_constraints,
                const btContactSolverInfo& info);
  void Pack();
  void Unpack();
  void PackRows(const btConstraintArray& pool, const btAlignedObjectArray<int>* order,
                std::vector<Row>* rows) const;
  static void UnpackRows(const std::vector<Row>& rows, const btAlignedObjectArray<int>* order,
                         btConstraintArray* pool);
  btScalar SplitImpulseIteration();
  btScalar VelocityIteration(int iteration, const btContactSolverInfo& info);
  void Iterate(btCollisionObject** bodies, int num_bodies, int num_manifolds,
               const btContactSolverInfo& info);

  std::vector<Body> bodies_;
  std::vector<Row> joints_, contacts_, frictions_, rolling_;
  int packed_solves_ = 0;
  int bullet_solves_ = 0;
};

}  // namespace lama::physics
