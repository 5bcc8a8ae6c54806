#include "engine/physics/physics_world.h"

#include <BulletCollision/CollisionDispatch/btCollisionObjectWrapper.h>
#include <BulletCollision/CollisionDispatch/btSimulationIslandManager.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkEpaPenetrationDepthSolver.h>
#include <BulletDynamics/ConstraintSolver/btFixedConstraint.h>
#include <btBulletDynamicsCommon.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>

#include "engine/common/error.h"
#include "engine/physics/bullet_convert.h"
#include "engine/physics/chamfered_cylinder_shape.h"
#include "engine/physics/collision_hooks.h"
#include "engine/physics/compound_pair_collision.h"
#include "engine/physics/convex_polyhedron.h"
#include "engine/physics/cylinder_face_collision.h"
#include "engine/physics/grip_constraint.h"
#include "engine/physics/grown_shapes.h"
#include "engine/physics/packed_solver.h"
#include "engine/physics/shape_tag.h"

namespace lama::physics {
namespace {

constexpr double kInch = kUnitsPerInch;

struct Body {
  std::string name;
  int part = -1;
  BodyKind kind = BodyKind::kStatic;
  std::unique_ptr<btCompoundShape> compound;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;  // one per compound child
  std::vector<std::unique_ptr<ShapeTag>> tags;            // one per compound child
  ShapeTag body_tag;                                      // the compound's own
  std::vector<CollisionPiece> pieces;                     // parts: one per child
  std::vector<BoxSpec> boxes;                             // box bodies: one per child
  std::unique_ptr<btRigidBody> rb;
  btTransform X_RB = btTransform::getIdentity();  // centre-of-mass frame B in R (Bullet units)
  // Pose()'s last answer and the world transform it was made from. The robot asks for its hand's
  // pose several times a step; it is made again only when the body has moved (== on the transform
  // is exact, and X_RB does not change).
  mutable btTransform pose_from;
  mutable RigidTransform pose;
  mutable bool pose_known = false;
  double radius = 0.0;         // bounding sphere about B (Bullet units)
  double mass = 0.0;           // true mass (kg)
  btVector3 inertia{0, 0, 0};  // true principal inertia (kg mm^2)
  double inertia_scale = 1.0;
  bool gravity = true;
  bool may_sleep = true;
  int grips = 0;  // grips holding it (the fingers, as a joint)
  // Where a free part has stayed since `rest_since` (negative: not watched), for
  // WorldSettings::rest_distance_in.
  btTransform rest_anchor = btTransform::getIdentity();
  double rest_since = -1.0;
  double moved_at = 0.0;  // kinematic bodies: when last moved
  // Riding with a carried part (WorldSettings::ride_with_carrier): the carrier's body, the joint
  // that holds this part to it, and the contacts it had there when the ride began. While riding
  // it does not collide with the carrier, the carrier's other riders or the hand holding it.
  int riding_on = -1;
  int riders = 0;  // parts riding on this one
  // The body gripping the carrier when the ride began (the hand): the rider does not collide with
  // it either while it rides, and its contacts with it are the ride's too.
  int ride_holder = -1;
  std::unique_ptr<btFixedConstraint> ride;
  btJointFeedback ride_feedback;  // the joint's force on this part, last step
  int ride_awake_steps = 0;       // steps it has been awake in a row since its ride began
  // The joint's pull on it (ShakenLoose) over the last WorldSettings::shake_window_s, a ring.
  std::vector<btVector3> pulls;
  std::size_t pull_next = 0;
  std::size_t pull_count = 0;
  std::vector<Contact> ride_contacts;
  btTransform ride_start = btTransform::getIdentity();  // its pose when they were taken
  // Where the part has stayed relative to `ride_carrier` since `ride_since` (negative: not
  // watched).
  int ride_carrier = -1;
  btTransform ride_anchor = btTransform::getIdentity();
  double ride_since = -1.0;
};

// Bullet scales the rotation of the split impulse (the pass that pushes penetrating bodies apart
// without adding energy) by one global factor; this solver scales it per body, by `turn_scale`
// (WorldSettings::split_impulse_turn_erp and held_split_impulse_turn_erp say why).
class TurnScaledSolver : public PackedSolver {
 public:
  std::function<double(const btRigidBody&)> turn_scale;

 protected:
  btScalar solveGroupCacheFriendlyFinish(btCollisionObject** bodies, int num_bodies,
                                         const btContactSolverInfo& info) override {
    if (turn_scale) {
      for (int i = 0; i < m_tmpSolverBodyPool.size(); ++i) {
        btSolverBody& sb = m_tmpSolverBodyPool[i];
        if (sb.m_originalBody != nullptr) sb.m_turnVelocity *= turn_scale(*sb.m_originalBody);
      }
    }
    return btSequentialImpulseConstraintSolver::solveGroupCacheFriendlyFinish(bodies, num_bodies,
                                                                              info);
  }
};

// Whether a pair of bodies whose bounding boxes overlap (a broadphase pair) puts them in one
// simulation island. Bullet joins every such pair, and an island with one awake body in it wakes
// all: the hand, which never sleeps (it is driven), woke every part it came near - the rod
// standing in its stand was solved at 40 us a step while the fingers came down around it, not
// touching it. A pair with a body that never sleeps (DISABLE_DEACTIVATION) joins only once it has
// a contact point: within the contact threshold plus what the two can close in a step and a half
// (ReachDistance), so that the part is awake before it is touched.
bool IslandsJoin(const btBroadphasePair& pair) {
  const auto* o0 = static_cast<const btCollisionObject*>(pair.m_pProxy0->m_clientObject);
  const auto* o1 = static_cast<const btCollisionObject*>(pair.m_pProxy1->m_clientObject);
  if (o0 == nullptr || o1 == nullptr || !o0->mergesSimulationIslands() ||
      !o1->mergesSimulationIslands())
    return false;
  if (o0->getActivationState() != DISABLE_DEACTIVATION &&
      o1->getActivationState() != DISABLE_DEACTIVATION)
    return true;
  if (pair.m_algorithm == nullptr) return false;
  // Asked for every pair of the hand, twice a step: the array keeps its storage.
  thread_local btManifoldArray manifolds;
  manifolds.resize(0);
  pair.m_algorithm->getAllContactManifolds(manifolds);
  for (int i = 0; i < manifolds.size(); ++i) {
    if (manifolds[i]->getNumContacts() > 0) return true;
  }
  return false;
}

// Bullet's island manager with its islands made by IslandsJoin.
class ContactIslandManager : public btSimulationIslandManager {
 public:
  void updateActivationState(btCollisionWorld* world, btDispatcher* /*dispatcher*/) override {
    // As btSimulationIslandManager's: an island tag for each body that moves.
    int index = 0;
    btCollisionObjectArray& objects = world->getCollisionObjectArray();
    for (int i = 0; i < objects.size(); ++i) {
      btCollisionObject* o = objects[i];
      if (!o->isStaticOrKinematicObject()) o->setIslandTag(index++);
      o->setCompanionId(-1);
      o->setHitFraction(1.0);
    }
    initUnionFind(index);
    btOverlappingPairCache* pairs = world->getPairCache();
    const btBroadphasePair* pair = pairs->getOverlappingPairArrayPtr();
    for (int i = 0; i < pairs->getNumOverlappingPairs(); ++i, ++pair) {
      if (!IslandsJoin(*pair)) continue;
      getUnionFind().unite(
          static_cast<const btCollisionObject*>(pair->m_pProxy0->m_clientObject)->getIslandTag(),
          static_cast<const btCollisionObject*>(pair->m_pProxy1->m_clientObject)->getIslandTag());
    }
  }
};

// btDiscreteDynamicsWorld with the ContactIslandManager.
class DynamicsWorld : public btDiscreteDynamicsWorld {
 public:
  DynamicsWorld(btDispatcher* dispatcher, btBroadphaseInterface* broadphase,
                btConstraintSolver* solver, btCollisionConfiguration* config)
      : btDiscreteDynamicsWorld(dispatcher, broadphase, solver, config) {
    // The base made its own (btAlignedAlloc'd, placement new): freed as its destructor would.
    if (m_ownsIslandManager) {
      m_islandManager->~btSimulationIslandManager();
      btAlignedFree(m_islandManager);
    }
    m_islandManager = &islands_;
    m_ownsIslandManager = false;
  }
  DynamicsWorld(const DynamicsWorld&) = delete;
  DynamicsWorld& operator=(const DynamicsWorld&) = delete;
  ~DynamicsWorld() override = default;

 private:
  ContactIslandManager islands_;
};

struct Joint {
  std::unique_ptr<GripConstraint> grip;
  BodyId holder = -1;
  BodyId held = -1;
};

// A principal frame for a part's inertia (kg in^2 in P): rotation whose columns are the principal
// axes (identity when the tensor is already diagonal) and the principal moments.
void PrincipalAxes(const Eigen::Matrix3d& I, Eigen::Matrix3d* R, Eigen::Vector3d* moments) {
  const double diag = I.diagonal().cwiseAbs().maxCoeff();
  const double off = std::max({std::abs(I(0, 1)), std::abs(I(0, 2)), std::abs(I(1, 2))});
  if (off <= 1e-9 * diag) {
    *R = Eigen::Matrix3d::Identity();
    *moments = I.diagonal();
    return;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(I);
  *R = es.eigenvectors();
  if (R->determinant() < 0) R->col(2) *= -1;
  *moments = es.eigenvalues();
}

// Union-find: the root of i's set in `parent`, halving the path on the way.
int FindRoot(std::vector<int>* parent, int i) {
  std::vector<int>& p = *parent;
  while (p[static_cast<std::size_t>(i)] != i) {
    p[static_cast<std::size_t>(i)] = p[static_cast<std::size_t>(p[static_cast<std::size_t>(i)])];
    i = p[static_cast<std::size_t>(i)];
  }
  return i;
}

}  // namespace

struct PhysicsWorld::Impl {
  Impl(const SceneModel& s, const WorldSettings& ws, double mu_scale)
      : scene(s),
        settings(ws),
        config(PoolSizes()),
        dispatcher(&config),
        world(&dispatcher, &broadphase, &solver, &config),
        cylinder_hull(&pd_solver, false),
        hull_cylinder(&pd_solver, true),
        compound_pair(ws.pair_list_skin_in * kInch) {
    cs.cull_distance = ws.contact_threshold_in * kInch;
    cs.exact_threshold = ws.exact_contact_threshold_in * kInch;
    cs.exact_enabled = ws.exact_pin_in_hole;
    cs.exact_edge_tolerance = ws.exact_edge_tolerance_in * kInch;
    cs.time_step = ws.time_step_s;
    cs.remember_culling = ws.remember_culling;
    InstallCollisionHooks(ws.contact_threshold_in * kInch, ws.sleep_after_s);
    // Absolute contact threshold: Bullet's default scales it with each shape's size, which for a
    // rod 1.2 in long would be 30 times the clearance.
    dispatcher.setDispatcherFlags(0);
    dispatcher.registerCollisionCreateFunc(CYLINDER_SHAPE_PROXYTYPE, CONVEX_HULL_SHAPE_PROXYTYPE,
                                           &cylinder_hull);
    dispatcher.registerCollisionCreateFunc(CONVEX_HULL_SHAPE_PROXYTYPE, CYLINDER_SHAPE_PROXYTYPE,
                                           &hull_cylinder);
    // Chamfered cylinders (the only custom convex shape) get the same exact pin-in-hole contact.
    dispatcher.registerCollisionCreateFunc(CUSTOM_CONVEX_SHAPE_TYPE, CONVEX_HULL_SHAPE_PROXYTYPE,
                                           &cylinder_hull);
    dispatcher.registerCollisionCreateFunc(CONVEX_HULL_SHAPE_PROXYTYPE, CUSTOM_CONVEX_SHAPE_TYPE,
                                           &hull_cylinder);
    if (ws.pair_list_skin_in > 0) {
      dispatcher.registerCollisionCreateFunc(COMPOUND_SHAPE_PROXYTYPE, COMPOUND_SHAPE_PROXYTYPE,
                                             &compound_pair);
    }
    world.setGravity(btVector3(0, 0, -ws.gravity_in_s2 * kInch));
    world.getDispatchInfo().m_deterministicOverlappingPairs = true;
    btContactSolverInfo& si = world.getSolverInfo();
    si.m_numIterations = ws.solver_iterations;
    // Bullet's residual is the largest squared change of a row's velocity in an iteration.
    si.m_leastSquaresResidualThreshold =
        ws.solver_converged_in_s * kInch * ws.solver_converged_in_s * kInch;
    si.m_splitImpulse = 1;
    si.m_splitImpulsePenetrationThreshold = 0.0;  // always correct penetration without energy
    si.m_erp2 = ws.contact_erp;
    // The split impulse's rotation, per body (world_settings.h): Bullet's global factor stays 1.
    si.m_splitImpulseTurnErp = 1.0;
    solver.turn_scale = [this](const btRigidBody& rb) {
      const int id = rb.getUserIndex();
      const bool held = id >= 0 && id < static_cast<int>(bodies.size()) &&
                        bodies[static_cast<std::size_t>(id)]->grips > 0;
      return held ? settings.held_split_impulse_turn_erp : settings.split_impulse_turn_erp;
    };
    si.m_solverMode = SOLVER_USE_WARMSTARTING | SOLVER_USE_2_FRICTION_DIRECTIONS;
    for (const Material& m : scene.materials) MaterialIndex(m.name);
    friction_scale = mu_scale;
    RebuildFriction();
  }

  // Bullet's default pools (4096 manifolds and algorithms) are touched whole when a world is made;
  // the workcell needs far fewer, and Bullet allocates beyond the pools when it must.
  static btDefaultCollisionConstructionInfo PoolSizes() {
    btDefaultCollisionConstructionInfo info;
    info.m_defaultMaxPersistentManifoldPoolSize = 512;
    info.m_defaultMaxCollisionAlgorithmPoolSize = 1024;
    return info;
  }

  ~Impl() {
    for (Joint& j : joints) {
      if (j.grip) world.removeConstraint(j.grip.get());
    }
    for (auto& b : bodies) {
      if (b->ride) world.removeConstraint(b->ride.get());
    }
    for (auto& b : bodies) world.removeRigidBody(b->rb.get());
  }

  int MaterialIndex(const std::string& name) {
    if (name.empty()) return -1;
    for (std::size_t i = 0; i < friction.materials.size(); ++i) {
      if (friction.materials[i] == name) return static_cast<int>(i);
    }
    friction.materials.push_back(name);
    RebuildFriction();
    return static_cast<int>(friction.materials.size()) - 1;
  }

  void RebuildFriction() {
    const std::size_t n = friction.materials.size();
    friction.mu.assign(n * n, 0.0);
    least_friction = n > 0 ? std::numeric_limits<double>::infinity() : 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < n; ++j) {
        friction.mu[i * n + j] =
            friction_scale * scene.Friction(friction.materials[i], friction.materials[j]);
        least_friction = std::min(least_friction, friction.mu[i * n + j]);
      }
    }
  }

  Body& body(BodyId id) {
    LAMA_CHECK(id >= 0 && id < static_cast<int>(bodies.size()));
    return *bodies[static_cast<std::size_t>(id)];
  }
  const Body& body(BodyId id) const {
    LAMA_CHECK(id >= 0 && id < static_cast<int>(bodies.size()));
    return *bodies[static_cast<std::size_t>(id)];
  }

  // Tags a child shape and adds it to the body's compound.
  void AddChild(Body& b, std::unique_ptr<btCollisionShape> shape, const btTransform& X_BS,
                int component, int material, const CollisionPiece* piece,
                std::vector<btVector3> normals, std::vector<double> offsets) {
    auto tag = std::make_unique<ShapeTag>();
    tag->X_BS = X_BS;
    tag->body = static_cast<int>(bodies.size()) - 1;
    tag->child = b.compound->getNumChildShapes();
    tag->component = component;
    tag->material = material;
    tag->piece = piece;
    tag->plane_normals = std::move(normals);
    tag->plane_offsets = std::move(offsets);
    for (const btVector3& n : tag->plane_normals)
      tag->plane_normal_length = std::max(tag->plane_normal_length, n.length());
    tag->friction = &friction;
    tag->settings = &cs;
    shape->setUserPointer(tag.get());
    shape->setUserIndex(tag->child);
    b.compound->addChildShape(X_BS, shape.get());
    b.shapes.push_back(std::move(shape));
    b.tags.push_back(std::move(tag));
  }

  double Growth() const {
    return (settings.contact_threshold_in + 3.0 * settings.max_speed_in_s * settings.time_step_s) *
           kInch;
  }

  std::unique_ptr<btCollisionShape> MakeBox(const Eigen::Vector3d& half_in,
                                            std::vector<btVector3>* n, std::vector<double>* d) {
    auto box = MakeGrownBox(ToBtPoint(half_in), Growth());
    box->setMargin(settings.margin_in * kInch);  // inside the box: its size is kept
    for (int a = 0; a < 3; ++a) {
      for (double s : {1.0, -1.0}) {
        btVector3 v(0, 0, 0);
        v[a] = s;
        n->push_back(v);
        d->push_back(half_in[a] * kInch);
      }
    }
    return box;
  }

  // Creates the rigid body for a body whose compound is complete.
  void Finish(Body& b, const btTransform& X_TB, double mass, const btVector3& inertia) {
    btVector3 center;
    btScalar radius = 0;
    b.compound->getBoundingSphere(center, radius);
    b.radius = center.length() + radius;
    b.body_tag.body = static_cast<int>(bodies.size()) - 1;
    b.body_tag.friction = &friction;
    b.body_tag.settings = &cs;
    b.compound->setUserPointer(&b.body_tag);
    for (auto& t : b.tags) t->body_radius = b.radius;
    b.body_tag.body_radius = b.radius;
    const double m = b.kind == BodyKind::kDynamic ? mass : 0.0;
    btRigidBody::btRigidBodyConstructionInfo info(m, nullptr, b.compound.get(),
                                                  m > 0 ? inertia : btVector3(0, 0, 0));
    info.m_startWorldTransform = X_TB;
    info.m_friction = 0.3;  // replaced per contact by the material table
    info.m_restitution = 0.0;
    b.rb = std::make_unique<btRigidBody>(info);
    b.rb->setUserIndex(static_cast<int>(bodies.size()) - 1);
    int flags = b.rb->getCollisionFlags() | btCollisionObject::CF_CUSTOM_MATERIAL_CALLBACK;
    if (b.kind == BodyKind::kKinematic) flags |= btCollisionObject::CF_KINEMATIC_OBJECT;
    if (b.kind == BodyKind::kStatic) flags |= btCollisionObject::CF_STATIC_OBJECT;
    b.rb->setCollisionFlags(flags);
    b.rb->setFlags(b.rb->getFlags() | BT_DISABLE_WORLD_GRAVITY);
    b.rb->setSleepingThresholds(settings.sleep_speed_in_s * kInch, settings.sleep_turn_rad_s);
    SetActivation(b);
    b.mass = mass;
    b.inertia = inertia;
    for (auto& t : b.tags) t->object = b.rb.get();
    b.body_tag.object = b.rb.get();
    world.addRigidBody(b.rb.get());
    ApplyGravity(b);
  }

  // Parts may sleep, and so may kinematic bodies (a clamped part, the jaws, the hand) when they
  // have not moved for sleep_after_s: Bullet wakes every dynamic body touching an awake kinematic
  // one each step, so nothing resting on them could sleep otherwise. Moving one wakes it and its
  // neighbours (SetPose, SetBoxPose). Dynamic box bodies never sleep. Static bodies (the table,
  // the pedestal, fixtures) are put to sleep, as Bullet's addRigidBody would: Bullet tests a pair
  // each step unless both are asleep, and the rod lying on the table cost 7.5 us a step.
  void SetActivation(Body& b) {
    if ((b.part >= 0 && b.kind == BodyKind::kDynamic && b.may_sleep) ||
        b.kind == BodyKind::kKinematic) {
      b.rb->forceActivationState(ACTIVE_TAG);
      b.rb->activate(true);
    } else if (b.kind == BodyKind::kStatic) {
      b.rb->forceActivationState(ISLAND_SLEEPING);
    } else {
      b.rb->forceActivationState(DISABLE_DEACTIVATION);
    }
  }

  // Wakes the dynamic bodies touching `b` (Bullet does not wake what rests on a moving kinematic
  // body).
  void WakeNeighbours(const Body& b) {
    // ... and its riders (WorldSettings::ride_with_carrier), which follow it by their joints.
    for (const auto& r : bodies) {
      if (r->riding_on == b.rb->getUserIndex()) r->rb->activate(true);
    }
    for (int i = 0; i < dispatcher.getNumManifolds(); ++i) {
      const btPersistentManifold* m = dispatcher.getManifoldByIndexInternal(i);
      if (m->getNumContacts() == 0) continue;
      const btCollisionObject* other = nullptr;
      if (m->getBody0() == b.rb.get()) other = m->getBody1();
      if (m->getBody1() == b.rb.get()) other = m->getBody0();
      if (other != nullptr && !other->isStaticOrKinematicObject())
        const_cast<btCollisionObject*>(other)->activate(true);
    }
  }

  void ApplyGravity(Body& b) {
    const double g = settings.gravity_in_s2 * kInch;
    // The weight stays the true weight whatever the inertia scale.
    b.rb->setGravity(b.gravity && b.kind == BodyKind::kDynamic
                         ? btVector3(0, 0, -g / b.inertia_scale)
                         : btVector3(0, 0, 0));
  }

  void ApplyMass(Body& b) {
    if (b.kind == BodyKind::kDynamic) {
      b.rb->setMassProps(b.mass * b.inertia_scale, b.inertia * b.inertia_scale);
    } else {
      b.rb->setMassProps(0.0, btVector3(0, 0, 0));
    }
    b.rb->updateInertiaTensor();
    ApplyGravity(b);
  }

  // Drops the broadphase pair of two bodies, with its manifolds, so that contacts made before a
  // filter change do not linger.
  void DropPair(Body& a, Body& b) {
    btBroadphaseProxy* pa = a.rb->getBroadphaseHandle();
    btBroadphaseProxy* pb = b.rb->getBroadphaseHandle();
    if (pa != nullptr && pb != nullptr)
      world.getPairCache()->removeOverlappingPair(pa, pb, &dispatcher);
  }

  // `n_W`: the contact's normal pointing out of this body.
  SurfaceId Surface(int body_id, int child, const btVector3& p_W, const btVector3& n_W) const {
    SurfaceId s;
    s.body = body_id;
    const Body& b = body(body_id);
    if (child < 0 || child >= static_cast<int>(b.tags.size())) child = 0;
    const btTransform X_WS =
        b.rb->getWorldTransform() * b.tags[static_cast<std::size_t>(child)]->X_BS;
    const Eigen::Vector3d p_S = FromBtPoint(X_WS.invXform(p_W));
    const Eigen::Vector3d n_S = FromBtDirection(X_WS.getBasis().transpose() * n_W);
    if (b.part >= 0) {
      const CollisionPiece& piece = b.pieces[static_cast<std::size_t>(child)];
      const PieceFeature f = ClassifyPoint(scene.part(b.part), piece, p_S, n_S);
      s.component = f.component;
      s.feature = f.feature;
    } else {
      s.component = child;
      s.feature = ClassifyBoxPoint(b.boxes[static_cast<std::size_t>(child)].size / 2, p_S, n_S);
    }
    return s;
  }

  // A free part that has stayed within rest_distance_in and rest_turn_rad of one pose for
  // sleep_after_s is put to sleep, however fast the solver still rocks it there
  // (WorldSettings::rest_distance_in says why). Bullet wakes it as soon as anything awake touches
  // it, and WakeNeighbours when a kinematic body it touches moves.
  static void Sleep(btRigidBody* rb) {
    rb->setActivationState(ISLAND_SLEEPING);
    rb->setLinearVelocity(btVector3(0, 0, 0));
    rb->setAngularVelocity(btVector3(0, 0, 0));
  }

  // What a tagged shape's body can move in a step: from step_travel, made at the start of Step(),
  // for the world's bodies.
  double Travel(const ShapeTag* t, double dt) const {
    const int i = t->object->getUserIndex();
    if (i >= 0 && i < static_cast<int>(step_travel.size()) &&
        bodies[static_cast<std::size_t>(i)]->rb.get() == t->object)
      return step_travel[static_cast<std::size_t>(i)];
    return StepTravel(t->object, t->body_radius, dt);
  }

  // The rest rule (WorldSettings::rest_distance_in): a free part that has stayed near one pose for
  // sleep_after_s may sleep - but only with its whole island. Bullet makes islands of the bodies
  // whose bounding boxes overlap (the broadphase's pairs; IslandsJoin), and wakes a sleeping body
  // at the next step if anything in its island is awake. So a part that has rested keeps waiting,
  // its window open, and the island is put to sleep when every dynamic body in it has rested. (Put
  // to sleep one by one, a rod hanging on a pin inside a piston, and the piston, each rested every
  // 0.25 s a few steps apart and were woken each time by the other: they never slept.)
  void PutRestingPartsToSleep() {
    const double reach = settings.rest_distance_in * kInch;
    // Reused from step to step (this runs after every step).
    std::vector<int>& group = rest_group;
    std::vector<char>& rested = rest_done;
    group.resize(bodies.size());
    for (std::size_t i = 0; i < bodies.size(); ++i) group[i] = static_cast<int>(i);
    rested.assign(bodies.size(), 0);
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      Body& b = *bodies[i];
      btRigidBody* rb = b.rb.get();
      if (b.kind == BodyKind::kKinematic) {
        if (rb->getActivationState() != ISLAND_SLEEPING &&
            time - b.moved_at >= settings.sleep_after_s)
          Sleep(rb);
        continue;
      }
      if (b.kind != BodyKind::kDynamic) continue;
      if (rb->getActivationState() == ISLAND_SLEEPING) {
        b.rest_since = -1.0;
        rested[i] = 1;
        continue;
      }
      if (b.part < 0 || !b.may_sleep || b.grips > 0 || b.riding_on >= 0) {
        b.rest_since = -1.0;
        continue;
      }
      const btTransform& X = rb->getWorldTransform();
      // The shortest angle: q and -q are one rotation, and getAngle() gives 2 pi - a for -q.
      const btQuaternion turn = b.rest_anchor.getRotation().inverse() * X.getRotation();
      if (b.rest_since < 0 || (X.getOrigin() - b.rest_anchor.getOrigin()).length() > reach ||
          turn.getAngleShortestPath() > settings.rest_turn_rad) {
        b.rest_anchor = X;
        b.rest_since = time;
      } else if (time - b.rest_since >= settings.sleep_after_s) {
        rested[i] = 1;
      }
    }
    const auto find = [&group](int i) { return FindRoot(&group, i); };
    btOverlappingPairCache* pairs = world.getPairCache();
    const btBroadphasePair* pair = pairs->getOverlappingPairArrayPtr();
    for (int i = 0; i < pairs->getNumOverlappingPairs(); ++i, ++pair) {
      if (!IslandsJoin(*pair)) continue;  // as the islands are made
      const auto* o0 = static_cast<const btCollisionObject*>(pair->m_pProxy0->m_clientObject);
      const auto* o1 = static_cast<const btCollisionObject*>(pair->m_pProxy1->m_clientObject);
      group[static_cast<std::size_t>(find(o0->getUserIndex()))] = find(o1->getUserIndex());
    }
    std::vector<char>& group_rested = rest_group_done;
    group_rested.assign(bodies.size(), 1);
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      if (bodies[i]->kind == BodyKind::kDynamic && !rested[i])
        group_rested[static_cast<std::size_t>(find(static_cast<int>(i)))] = 0;
    }
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      Body& b = *bodies[i];
      if (b.kind != BodyKind::kDynamic || !rested[i] ||
          b.rb->getActivationState() == ISLAND_SLEEPING ||
          !group_rested[static_cast<std::size_t>(find(static_cast<int>(i)))])
        continue;
      Sleep(b.rb.get());
      b.rest_since = -1.0;
    }
  }

  // Riding (WorldSettings::ride_with_carrier). A body's carrier if it rides, else itself.
  int RideRoot(int id) const {
    const int c = body(id).riding_on;
    return c >= 0 ? c : id;
  }

  // The groups that move as one: a rider is in its carrier's, and so is the body gripping the
  // carrier (a rod hanging from a carried piston may lean on the hand).
  void FindRideGroups(std::vector<int>* group) const {
    group->resize(bodies.size());
    for (std::size_t i = 0; i < bodies.size(); ++i) (*group)[i] = RideRoot(static_cast<int>(i));
    for (const Joint& j : joints) {
      if (j.grip) (*group)[static_cast<std::size_t>(j.holder)] = j.held;
    }
  }

  void SetRideCollisions(int a, int b, bool enabled) {
    Body& ba = body(a);
    Body& bb = body(b);
    ba.rb->setIgnoreCollisionCheck(bb.rb.get(), !enabled);
    bb.rb->setIgnoreCollisionCheck(ba.rb.get(), !enabled);
    if (!enabled) {
      DropPair(ba, bb);
      return;
    }
    // The broadphase does not report a pair it already knew again: give it back the pair, which
    // it drops at its next clean-up if the boxes do not overlap.
    btBroadphaseProxy* pa = ba.rb->getBroadphaseHandle();
    btBroadphaseProxy* pb = bb.rb->getBroadphaseHandle();
    if (pa != nullptr && pb != nullptr &&
        TestAabbAgainstAabb2(pa->m_aabbMin, pa->m_aabbMax, pb->m_aabbMin, pb->m_aabbMax))
      world.getPairCache()->addOverlappingPair(pa, pb);
  }

  // A part held in the hand or clamped in the vise (kinematic) may carry parts that rest on it.
  bool MayCarry(int id) const {
    const Body& c = body(id);
    return c.part >= 0 &&
           ((c.kind == BodyKind::kDynamic && c.grips > 0) || c.kind == BodyKind::kKinematic);
  }

  // The riders of `carrier`.
  std::vector<int> RidersOf(int carrier) const {
    std::vector<int> out;
    for (std::size_t i = 0; i < bodies.size(); ++i) {
      if (bodies[i]->riding_on == carrier) out.push_back(static_cast<int>(i));
    }
    return out;
  }

  void StartRide(int p, int carrier) {
    Body& b = body(p);
    Body& c = body(carrier);
    const std::vector<int> others = RidersOf(carrier);
    b.ride = std::make_unique<btFixedConstraint>(
        *c.rb, *b.rb, c.rb->getWorldTransform().inverseTimes(b.rb->getWorldTransform()),
        btTransform::getIdentity());
    for (int axis = 0; axis < 6; ++axis)
      b.ride->setParam(BT_CONSTRAINT_STOP_ERP, settings.joint_erp, axis);
    // It moves as its carrier does from now on (what is left of its rocking there, which the
    // rest rule allows, is the solver's, not the part's).
    b.rb->setLinearVelocity(c.rb->getVelocityInLocalPoint(b.rb->getCenterOfMassPosition() -
                                                          c.rb->getCenterOfMassPosition()));
    b.rb->setAngularVelocity(c.rb->getAngularVelocity());
    b.ride->setOverrideNumSolverIterations(settings.ride_solver_iterations);
    b.ride->enableFeedback(true);
    b.ride_feedback = btJointFeedback();
    b.ride_feedback.m_appliedForceBodyB = -b.rb->getGravity() / b.rb->getInvMass();  // its weight
    b.ride->setJointFeedback(&b.ride_feedback);
    world.addConstraint(b.ride.get(), false);
    b.riding_on = carrier;
    ++c.riders;
    b.ride_since = -1.0;
    b.ride_awake_steps = 0;
    SetRideCollisions(p, carrier, false);
    for (int o : others) SetRideCollisions(p, o, false);
    // ... nor with the hand holding the carrier, which moves with them: a rod riding on the pin in
    // a carried piston leans on a finger, and solving that one point cost a carry step 16 us, as
    // much as the rest of it.
    b.ride_holder = -1;
    for (const Joint& j : joints) {
      if (j.grip && j.held == carrier) b.ride_holder = j.holder;
    }
    if (b.ride_holder >= 0) SetRideCollisions(p, b.ride_holder, false);
    // The contacts it leaves behind (with the carrier, its other riders and the hand) are where
    // it rests, for whoever asks what touched at the start of a motion.
    b.ride_contacts.clear();
    b.ride_start = b.rb->getWorldTransform();
    const auto left = [&](int other) {
      return other == carrier || other == b.ride_holder ||
             std::find(others.begin(), others.end(), other) != others.end();
    };
    auto kept = std::remove_if(contacts.begin(), contacts.end(), [&](const Contact& k) {
      const bool gone = (k.a.body == p && left(k.b.body)) || (k.b.body == p && left(k.a.body));
      if (gone) b.ride_contacts.push_back(k);
      return gone;
    });
    contacts.erase(kept, contacts.end());
  }

  // Ends every ride on `carrier`: its riders collide again with it and with each other.
  void EndRides(int carrier) {
    if (body(carrier).riders == 0) return;
    const std::vector<int> riders = RidersOf(carrier);
    body(carrier).riders = 0;
    for (int p : riders) {
      Body& b = body(p);
      world.removeConstraint(b.ride.get());
      b.ride.reset();
      b.riding_on = -1;
      b.ride_contacts.clear();
      b.ride_since = -1.0;
      b.rb->activate(true);
    }
    for (std::size_t i = 0; i < riders.size(); ++i) {
      SetRideCollisions(riders[i], carrier, true);
      for (std::size_t k = i + 1; k < riders.size(); ++k)
        SetRideCollisions(riders[i], riders[k], true);
      Body& b = body(riders[i]);
      if (b.ride_holder >= 0) SetRideCollisions(riders[i], b.ride_holder, true);
      b.ride_holder = -1;
    }
  }

  // The rides whose carrier `holder` grips end (its fingers moved: what rests on them may not).
  void EndRidesHeldBy(int holder) {
    for (const Joint& j : joints) {
      if (j.grip && j.holder == holder) EndRidesOf(j.held);
    }
  }

  // Whether the joint holding a rider to its carrier pulls it, on average over the last
  // shake_window_s, harder than the least friction coefficient of the scene times its weight,
  // beyond what its weight and `load` ask of it: the force (last step) of the free parts resting
  // on it that wait to ride on the same carrier. Called once a step for each rider.
  bool ShakenLoose(Body& b, const btVector3& load) {
    // Asleep or just woken, its joint has not been solved (Bullet reports no force then).
    if (b.riding_on < 0 || b.ride_awake_steps < 2) {
      b.pull_count = 0;
      return false;
    }
    const btRigidBody& rb = *b.rb;
    const btVector3 weight = rb.getGravity() / rb.getInvMass();  // the true weight
    const std::size_t window = static_cast<std::size_t>(
        std::max(1L, std::lround(settings.shake_window_s / settings.time_step_s)));
    if (b.pulls.size() != window) {
      b.pulls.assign(window, btVector3(0, 0, 0));
      b.pull_count = 0;
    }
    if (b.pull_count == 0) b.pull_next = 0;
    b.pulls[b.pull_next] = b.ride_feedback.m_appliedForceBodyB + weight + load;
    b.pull_next = (b.pull_next + 1) % window;
    b.pull_count = std::min(b.pull_count + 1, window);
    btVector3 sum(0, 0, 0);
    for (std::size_t k = 0; k < b.pull_count; ++k) sum += b.pulls[k];
    return sum.length() > least_friction * weight.length() * static_cast<double>(b.pull_count);
  }

  // The group of `id`, if it rides or carries, stops riding (the world changed around it).
  void EndRidesOf(int id) { EndRides(RideRoot(id)); }

  // A free part that touches only a held or clamped part (or what rides on it, or the hand
  // holding it) and has stayed within rest_distance_in and rest_turn_rad of one pose relative to
  // it for sleep_after_s rides with it, joined rigidly, until anything of the group touches
  // something else or the world changes around it (WorldSettings::ride_with_carrier).
  void UpdateRides() {
    const std::size_t n = bodies.size();
    std::vector<int>& group = ride_group;
    std::vector<char>& outside = ride_outside;  // touches something outside its group
    std::vector<int>& only = ride_only;         // the one group it touches (-1: none, -2: several)
    FindRideGroups(&group);
    outside.assign(n, 0);
    only.assign(n, -1);
    const int nm = dispatcher.getNumManifolds();
    auto touching = [&](auto&& visit) {
      for (int k = 0; k < nm; ++k) {
        const btPersistentManifold* m = dispatcher.getManifoldByIndexInternal(k);
        if (m->getNumContacts() == 0) continue;
        const int i = m->getBody0()->getUserIndex();
        const int j = m->getBody1()->getUserIndex();
        if (i >= 0 && j >= 0) visit(i, j);
      }
    };
    // A free part that touches one group only, itself or with the free parts it touches, may
    // join it: its touch is not from outside.
    auto may_join = [&](int id) {
      const Body& b = body(id);
      return b.part >= 0 && b.kind == BodyKind::kDynamic && b.grips == 0 && b.may_sleep &&
             group[static_cast<std::size_t>(id)] == id && b.riders == 0;
    };
    std::vector<int>& cluster = ride_cluster;
    cluster.resize(n);
    for (std::size_t i = 0; i < n; ++i) cluster[i] = static_cast<int>(i);
    const auto find = [&cluster](int i) { return FindRoot(&cluster, i); };
    touching([&](int i, int j) {
      if (may_join(i) && may_join(j)) cluster[static_cast<std::size_t>(find(i))] = find(j);
    });
    touching([&](int i, int j) {
      const int ci = find(i);
      const int cj = find(j);
      if (ci == cj) return;
      for (auto [c, g] : {std::pair{ci, group[static_cast<std::size_t>(j)]},
                          std::pair{cj, group[static_cast<std::size_t>(i)]}}) {
        int& o = only[static_cast<std::size_t>(c)];
        o = o == -1 || o == g ? g : -2;
      }
    });
    for (std::size_t i = 0; i < n; ++i) {
      if (may_join(static_cast<int>(i)))
        only[i] = only[static_cast<std::size_t>(find(static_cast<int>(i)))];
    }
    touching([&](int i, int j) {
      const int gi = group[static_cast<std::size_t>(i)];
      const int gj = group[static_cast<std::size_t>(j)];
      if (gi == gj || find(i) == find(j)) return;
      if (may_join(j) && only[static_cast<std::size_t>(j)] == gi) return;
      if (may_join(i) && only[static_cast<std::size_t>(i)] == gj) return;
      outside[static_cast<std::size_t>(i)] = outside[static_cast<std::size_t>(j)] = 1;
    });
    // A group that touches anything outside stops riding, and so does one whose carrier
    // accelerates a rider harder than the least friction in the scene could (the joint's force on
    // it, less its weight and the weight of the parts waiting on it, beyond mu times its weight):
    // friction might no longer hold it there. A rod hanging on a riding pin loads the pin's joint
    // with the rod's weight (1.1 times the pin's) until it rides too; that is no shaking.
    std::vector<btVector3>& load = ride_load;
    load.assign(n, btVector3(0, 0, 0));
    for (int k = 0; k < nm; ++k) {
      const btPersistentManifold* m = dispatcher.getManifoldByIndexInternal(k);
      const int i = m->getBody0()->getUserIndex();
      const int j = m->getBody1()->getUserIndex();
      if (m->getNumContacts() == 0 || i < 0 || j < 0) continue;
      const auto waits_on = [&](int p, int r) {  // p is free and waits to ride where r rides
        return body(r).riding_on >= 0 && may_join(p) &&
               only[static_cast<std::size_t>(p)] == group[static_cast<std::size_t>(r)];
      };
      const bool on_i = waits_on(j, i);
      const bool on_j = waits_on(i, j);
      if (!on_i && !on_j) continue;
      btVector3 on_0(0, 0, 0);  // the impulse on body 0
      for (int c = 0; c < m->getNumContacts(); ++c) {
        const btManifoldPoint& cp = m->getContactPoint(c);
        on_0 += cp.m_normalWorldOnB * cp.getAppliedImpulse() +
                cp.m_lateralFrictionDir1 * cp.m_appliedImpulseLateral1 +
                cp.m_lateralFrictionDir2 * cp.m_appliedImpulseLateral2;
      }
      const btVector3 force = on_0 / settings.time_step_s;
      if (on_i) load[static_cast<std::size_t>(i)] += force;
      if (on_j) load[static_cast<std::size_t>(j)] -= force;
    }
    std::vector<char>& group_out = ride_group_outside;
    group_out.assign(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
      Body& b = *bodies[i];
      b.ride_awake_steps = b.rb->isActive() ? b.ride_awake_steps + 1 : 0;
      if (outside[i] || ShakenLoose(b, load[i])) group_out[static_cast<std::size_t>(group[i])] = 1;
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (group_out[i] && bodies[i]->riders > 0) EndRides(static_cast<int>(i));
    }
    const double reach = settings.rest_distance_in * kInch;
    for (std::size_t i = 0; i < n; ++i) {
      Body& b = *bodies[i];
      const int c = only[i];
      const bool candidate = c >= 0 && may_join(static_cast<int>(i)) && !outside[i] &&
                             !group_out[static_cast<std::size_t>(c)] && MayCarry(c);
      if (!candidate) {
        b.ride_since = -1.0;
        continue;
      }
      const btTransform X_CP =
          body(c).rb->getWorldTransform().inverseTimes(b.rb->getWorldTransform());
      const btQuaternion turn = b.ride_anchor.getRotation().inverse() * X_CP.getRotation();
      if (b.ride_since < 0 || b.ride_carrier != c ||
          (X_CP.getOrigin() - b.ride_anchor.getOrigin()).length() > reach ||
          turn.getAngleShortestPath() > settings.rest_turn_rad) {
        b.ride_anchor = X_CP;
        b.ride_carrier = c;
        b.ride_since = time;
      } else if (time - b.ride_since >= settings.sleep_after_s) {
        StartRide(static_cast<int>(i), c);
      }
    }
  }

  // CollectContacts's memo of the names of the points of the manifold at each index of the
  // dispatcher's array: what Surface reads (the bodies, their poses and layouts, each point's
  // pieces, places and normal) and what it gave. Naming is a pure function of these, so a point
  // whose inputs are bit-identical to the last step's keeps its names: the points between two
  // sleeping bodies do not change, and naming them again every step was a third of a step while
  // the hand moved alone.
  struct NamedPoint {
    bool named = false;
    int index0 = 0;
    int index1 = 0;
    btVector3 p0, p1, n;
    SurfaceId a, b;
  };
  struct NamedManifold {
    int id0 = -1;
    int id1 = -1;
    int layout0 = 0;
    int layout1 = 0;
    btTransform X0, X1;
    std::vector<NamedPoint> points;
  };

  void CollectContacts() {
    contacts.clear();
    const int n = dispatcher.getNumManifolds();
    if (static_cast<int>(named.size()) < n) named.resize(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
      const btPersistentManifold* m = dispatcher.getManifoldByIndexInternal(i);
      const btCollisionObject* o0 = m->getBody0();
      const btCollisionObject* o1 = m->getBody1();
      const int id0 = o0->getUserIndex();
      const int id1 = o1->getUserIndex();
      const int layout0 = o0->getCollisionShape()->getUserIndex2();
      const int layout1 = o1->getCollisionShape()->getUserIndex2();
      NamedManifold& memo = named[static_cast<std::size_t>(i)];
      const bool same_bodies = memo.id0 == id0 && memo.id1 == id1 && memo.layout0 == layout0 &&
                               memo.layout1 == layout1 && memo.X0 == o0->getWorldTransform() &&
                               memo.X1 == o1->getWorldTransform();
      if (!same_bodies) {
        memo.id0 = id0;
        memo.id1 = id1;
        memo.layout0 = layout0;
        memo.layout1 = layout1;
        memo.X0 = o0->getWorldTransform();
        memo.X1 = o1->getWorldTransform();
      }
      if (memo.points.size() < static_cast<std::size_t>(m->getNumContacts()))
        memo.points.resize(static_cast<std::size_t>(m->getNumContacts()));
      for (int j = 0; j < m->getNumContacts(); ++j) {
        const btManifoldPoint& cp = m->getContactPoint(j);
        if (cp.getDistance() > m->getContactProcessingThreshold()) continue;  // not solved
        NamedPoint& np = memo.points[static_cast<std::size_t>(j)];
        const btVector3& p0 = cp.getPositionWorldOnA();
        const btVector3& p1 = cp.getPositionWorldOnB();
        const btVector3& normal = cp.m_normalWorldOnB;
        if (!(same_bodies && np.named && np.index0 == cp.m_index0 && np.index1 == cp.m_index1 &&
              np.p0 == p0 && np.p1 == p1 && np.n == normal)) {
          np.named = true;
          np.index0 = cp.m_index0;
          np.index1 = cp.m_index1;
          np.p0 = p0;
          np.p1 = p1;
          np.n = normal;
          np.a = Surface(id0, cp.m_index0, p0, -normal);
          np.b = Surface(id1, cp.m_index1, p1, normal);
        }
        Contact c;
        c.a = np.a;
        c.b = np.b;
        c.point_T = FromBtPoint(p1);
        c.normal_T = FromBtDirection(normal);
        c.distance_in = cp.getDistance() / kInch;
        c.normal_impulse_ns = cp.getAppliedImpulse() * kNewtonsPerUnitForce;
        const btVector3 imp = normal * cp.getAppliedImpulse() +
                              cp.m_lateralFrictionDir1 * cp.m_appliedImpulseLateral1 +
                              cp.m_lateralFrictionDir2 * cp.m_appliedImpulseLateral2;
        c.impulse_on_a_ns = FromBtDirection(imp) * kNewtonsPerUnitForce;
        contacts.push_back(c);
      }
    }
  }

  const SceneModel& scene;
  WorldSettings settings;
  std::vector<double> step_travel;       // Step(): what each body can move in this step
  std::vector<int> rest_group;           // PutRestingPartsToSleep's scratch: each body's island
  std::vector<char> rest_done;           // ... whether the body has rested
  std::vector<char> rest_group_done;     // ... whether every body of the island has
  std::vector<int> ride_group;           // UpdateRides's scratch
  std::vector<char> ride_outside;        // ...
  std::vector<int> ride_cluster;         // ...
  std::vector<int> ride_only;            // ...
  std::vector<char> ride_group_outside;  // ...
  std::vector<btVector3> ride_load;      // ...
  CollisionSettings cs;
  FrictionTable friction;
  double least_friction = 0.0;  // the least coefficient of the table: riders are held by it
  double friction_scale = 1.0;
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher;
  btDbvtBroadphase broadphase;
  TurnScaledSolver solver;
  DynamicsWorld world;
  btGjkEpaPenetrationDepthSolver pd_solver;
  CylinderFaceAlgorithm::CreateFunc cylinder_hull;
  CylinderFaceAlgorithm::CreateFunc hull_cylinder;
  CompoundPairAlgorithm::CreateFunc compound_pair;
  std::vector<std::unique_ptr<Body>> bodies;
  std::vector<Joint> joints;
  std::vector<Contact> contacts;
  std::vector<NamedManifold> named;  // CollectContacts's memo
  double time = 0.0;
  long steps = 0;
  double step_wall_s = 0.0;  // Stats
  long busy_steps = 0;
  double busy_wall_s = 0.0;
};

PhysicsWorld::PhysicsWorld(const SceneModel& scene, const WorldSettings& settings,
                           double friction_scale)
    : impl_(std::make_unique<Impl>(scene, settings, friction_scale)) {}

PhysicsWorld::~PhysicsWorld() = default;

const WorldSettings& PhysicsWorld::settings() const { return impl_->settings; }
double PhysicsWorld::time_s() const { return impl_->time; }
long PhysicsWorld::step_count() const { return impl_->steps; }
int PhysicsWorld::body_count() const { return static_cast<int>(impl_->bodies.size()); }
const std::string& PhysicsWorld::body_name(BodyId body) const { return impl_->body(body).name; }
int PhysicsWorld::part_of(BodyId body) const { return impl_->body(body).part; }
BodyKind PhysicsWorld::kind(BodyId body) const { return impl_->body(body).kind; }
int PhysicsWorld::piece_count(BodyId body) const {
  return impl_->body(body).compound->getNumChildShapes();
}
double PhysicsWorld::mass_kg(BodyId body) const { return impl_->body(body).mass; }

BodyId PhysicsWorld::AddPart(int part_index, const RigidTransform& X_TP,
                             const PartBodyOptions& options) {
  Impl& w = *impl_;
  const Part& part = w.scene.part(part_index);
  auto owned = std::make_unique<Body>();
  Body& b = *owned;
  w.bodies.push_back(std::move(owned));
  b.name = part.name;
  b.part = part_index;
  b.kind = BodyKind::kDynamic;

  DecompositionOptions dec;
  dec.sides = ChooseSides(w.scene, part, options.clearance_fraction, options.outer_corner_gap);
  std::vector<CollisionPiece> pieces = DecomposePart(part, dec);

  const MassProperties mp = w.scene.PartMass(part_index);
  Eigen::Matrix3d R_PB;
  Eigen::Vector3d moments;
  PrincipalAxes(mp.inertia_com_P, &R_PB, &moments);
  const RigidTransform X_PB(R_PB, mp.com_P);
  const RigidTransform X_BP = X_PB.inverse();
  b.X_RB = ToBt(X_PB);
  b.compound = std::make_unique<btCompoundShape>(true, static_cast<int>(pieces.size()));
  b.pieces.reserve(pieces.size());
  const double margin = w.settings.margin_in;
  for (CollisionPiece& piece : pieces) {
    const Component& comp = part.component(piece.component);
    const int material = w.MaterialIndex(part.MaterialOf(comp));
    const btTransform X_BC = ToBt(X_BP * piece.X_PC);
    std::vector<btVector3> normals;
    std::vector<double> offsets;
    std::unique_ptr<btCollisionShape> shape;
    if (piece.shape == PieceShape::kBox) {
      shape = w.MakeBox(piece.half_extents, &normals, &offsets);
    } else if (piece.shape == PieceShape::kCylinder && piece.chamfer > 0) {
      shape = std::make_unique<GrownAabb<ChamferedCylinderShapeZ>>(
          w.Growth(), piece.radius * kInch, piece.half_length * kInch, piece.chamfer * kInch,
          margin * kInch);
    } else if (piece.shape == PieceShape::kCylinder) {
      auto cyl = std::make_unique<GrownAabb<btCylinderShapeZ>>(
          w.Growth(),
          btVector3(piece.radius * kInch, piece.radius * kInch, piece.half_length * kInch));
      cyl->setMargin(margin * kInch);  // inside the cylinder: its size is kept
      shape = std::move(cyl);
    } else {
      // Bullet grows a hull by its margin: shrink the piece by it first.
      std::vector<HalfSpace> planes;
      Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
      Eigen::Vector3d hi = -lo;
      for (const Eigen::Vector3d& v : piece.vertices_C) {
        lo = lo.cwiseMin(v);
        hi = hi.cwiseMax(v);
      }
      for (const PieceFace& f : piece.faces) {
        planes.push_back(HalfSpace{f.normal_C, f.offset - margin, -1});
      }
      // Culling planes: the hole faces first, which alone separate the piece from a pin inside
      // the hole; then the outer surfaces.
      for (int pass = 0; pass < 2; ++pass) {
        for (const PieceFace& f : piece.faces) {
          if ((f.origin.kind == FaceOrigin::Kind::kHole) != (pass == 0)) continue;
          normals.push_back(ToBtDirection(f.normal_C));
          offsets.push_back(f.offset * kInch);
        }
      }
      const ConvexPolyhedron shrunk = FromHalfSpaces(planes, lo - Eigen::Vector3d::Constant(1),
                                                     hi + Eigen::Vector3d::Constant(1));
      if (shrunk.empty() || shrunk.Volume() <= 1e-15) continue;  // thinner than two margins
      auto hull = std::make_unique<GrownAabb<btConvexHullShape>>(w.Growth());
      for (const Eigen::Vector3d& v : shrunk.Vertices()) hull->addPoint(ToBtPoint(v), false);
      hull->setMargin(margin * kInch);
      hull->recalcLocalAabb();
      shape = std::move(hull);
    }
    b.pieces.push_back(piece);
    w.AddChild(b, std::move(shape), X_BC, piece.component, material, nullptr, std::move(normals),
               std::move(offsets));
  }
  // The pieces vector no longer grows: point the tags at their pieces.
  for (std::size_t i = 0; i < b.tags.size(); ++i) {
    b.tags[i]->piece = &b.pieces[i];
    b.tags[i]->hole_faces = MakeHoleFaces(b.pieces[i]);
  }
  const btVector3 inertia(moments.x() * kInch * kInch, moments.y() * kInch * kInch,
                          moments.z() * kInch * kInch);
  w.Finish(b, ToBt(X_TP * X_PB), mp.mass_kg, inertia);
  return static_cast<BodyId>(w.bodies.size()) - 1;
}

BodyId PhysicsWorld::AddBoxes(const BoxBodySpec& spec) {
  Impl& w = *impl_;
  LAMA_CHECK(!spec.boxes.empty());
  auto owned = std::make_unique<Body>();
  Body& b = *owned;
  w.bodies.push_back(std::move(owned));
  b.name = spec.name;
  b.kind = spec.kind;
  b.boxes = spec.boxes;
  const RigidTransform X_RB(spec.com_R);
  b.X_RB = ToBt(X_RB);
  b.compound = std::make_unique<btCompoundShape>(true, static_cast<int>(spec.boxes.size()));
  for (std::size_t i = 0; i < spec.boxes.size(); ++i) {
    const BoxSpec& box = spec.boxes[i];
    std::vector<btVector3> normals;
    std::vector<double> offsets;
    auto shape = w.MakeBox(box.size / 2, &normals, &offsets);
    w.AddChild(b, std::move(shape), ToBt(X_RB.inverse() * box.X_RB), static_cast<int>(i),
               w.MaterialIndex(box.material), nullptr, std::move(normals), std::move(offsets));
  }
  const btVector3 inertia(spec.inertia_kg_in2.x() * kInch * kInch,
                          spec.inertia_kg_in2.y() * kInch * kInch,
                          spec.inertia_kg_in2.z() * kInch * kInch);
  w.Finish(b, ToBt(spec.X_TR * X_RB), spec.mass_kg, inertia);
  return static_cast<BodyId>(w.bodies.size()) - 1;
}

RigidTransform PhysicsWorld::Pose(BodyId id) const {
  const Body& b = impl_->body(id);
  const btTransform& X_TB = b.rb->getWorldTransform();
  if (!b.pose_known || !(b.pose_from == X_TB)) {
    b.pose = FromBt(X_TB * b.X_RB.inverse());
    b.pose_from = X_TB;
    b.pose_known = true;
  }
  return b.pose;
}

Eigen::Vector3d PhysicsWorld::Velocity(BodyId id) const {
  const Body& b = impl_->body(id);
  const btVector3 origin_R = (b.rb->getWorldTransform() * b.X_RB.inverse()).getOrigin();
  return FromBtPoint(b.rb->getVelocityInLocalPoint(origin_R - b.rb->getCenterOfMassPosition()));
}

Eigen::Vector3d PhysicsWorld::AngularVelocity(BodyId id) const {
  return FromBtDirection(impl_->body(id).rb->getAngularVelocity());
}

void PhysicsWorld::SetPose(BodyId id, const RigidTransform& X_TR) {
  Body& b = impl_->body(id);
  if (b.kind != BodyKind::kKinematic) impl_->EndRidesOf(id);
  const btTransform X_TB = ToBt(X_TR) * b.X_RB;
  if (b.kind == BodyKind::kKinematic && !(X_TB == b.rb->getWorldTransform())) {
    b.rb->activate(true);
    b.moved_at = impl_->time;
    impl_->WakeNeighbours(b);
  }
  b.rb->setWorldTransform(X_TB);
  if (b.kind == BodyKind::kDynamic) b.rb->activate(true);
  if (b.kind != BodyKind::kKinematic) {
    b.rb->setInterpolationWorldTransform(X_TB);
    b.rb->setLinearVelocity(btVector3(0, 0, 0));
    b.rb->setAngularVelocity(btVector3(0, 0, 0));
    impl_->world.updateSingleAabb(b.rb.get());
  }
}

void PhysicsWorld::SetKind(BodyId id, BodyKind kind) {
  Impl& w = *impl_;
  Body& b = w.body(id);
  if (b.kind == kind) return;
  LAMA_CHECK(b.kind != BodyKind::kStatic && kind != BodyKind::kStatic);
  w.EndRidesOf(id);
  w.world.removeRigidBody(b.rb.get());
  b.kind = kind;
  int flags = b.rb->getCollisionFlags() & ~btCollisionObject::CF_KINEMATIC_OBJECT;
  if (kind == BodyKind::kKinematic) flags |= btCollisionObject::CF_KINEMATIC_OBJECT;
  b.rb->setCollisionFlags(flags);
  b.rb->setLinearVelocity(btVector3(0, 0, 0));
  b.rb->setAngularVelocity(btVector3(0, 0, 0));
  b.rb->setInterpolationWorldTransform(b.rb->getWorldTransform());
  w.ApplyMass(b);
  w.world.addRigidBody(b.rb.get());
  b.moved_at = w.time;
  w.SetActivation(b);
  w.ApplyGravity(b);
  w.WakeNeighbours(b);
}

void PhysicsWorld::SetInertiaScale(BodyId id, double scale) {
  LAMA_CHECK(scale > 0);
  Body& b = impl_->body(id);
  b.inertia_scale = scale;
  impl_->ApplyMass(b);
}

void PhysicsWorld::SetGravityEnabled(BodyId id, bool enabled) {
  Body& b = impl_->body(id);
  b.gravity = enabled;
  impl_->ApplyGravity(b);
}

void PhysicsWorld::SetSleepAllowed(BodyId id, bool allowed) {
  Body& b = impl_->body(id);
  b.may_sleep = allowed;
  impl_->SetActivation(b);
}

bool PhysicsWorld::asleep(BodyId id) const {
  return impl_->body(id).rb->getActivationState() == ISLAND_SLEEPING;
}

void PhysicsWorld::SetRotationAxes(BodyId id, bool x, bool y, bool z) {
  impl_->body(id).rb->setAngularFactor(btVector3(x ? 1 : 0, y ? 1 : 0, z ? 1 : 0));
}

void PhysicsWorld::SetBoxPose(BodyId id, int box, const RigidTransform& X_RB) {
  Body& b = impl_->body(id);
  LAMA_CHECK(b.part < 0 && box >= 0 && box < static_cast<int>(b.boxes.size()));
  const btTransform X_BS = b.X_RB.inverse() * ToBt(X_RB);
  b.boxes[static_cast<std::size_t>(box)].X_RB = X_RB;
  b.tags[static_cast<std::size_t>(box)]->X_BS = X_BS;
  b.compound->updateChildTransform(box, X_BS, true);
  // Bullet's revision counts added and removed children only: the pair lists of this body
  // (compound_pair_collision.h) are made again when this one changes.
  b.compound->setUserIndex2(b.compound->getUserIndex2() + 1);
  impl_->world.updateSingleAabb(b.rb.get());
  b.rb->activate(true);
  b.moved_at = impl_->time;
  impl_->EndRidesHeldBy(id);
  impl_->WakeNeighbours(b);
}

void PhysicsWorld::SetCollisionEnabled(BodyId a, BodyId b, bool enabled) {
  Body& ba = impl_->body(a);
  Body& bb = impl_->body(b);
  ba.rb->setIgnoreCollisionCheck(bb.rb.get(), !enabled);
  bb.rb->setIgnoreCollisionCheck(ba.rb.get(), !enabled);
  if (!enabled) impl_->DropPair(ba, bb);
}

void PhysicsWorld::SetBoxCollisionEnabled(BodyId body, int box, BodyId other, bool enabled) {
  Body& b = impl_->body(body);
  LAMA_CHECK(b.part < 0 && box >= 0 && box < static_cast<int>(b.tags.size()));
  b.tags[static_cast<std::size_t>(box)]->ignore_body = enabled ? -1 : other;
  // Rebuilt at the next step without the contacts the filter now drops.
  impl_->DropPair(b, impl_->body(other));
}

// A force on a part that rides or carries ends its group's rides: only weight and the grip are
// carried rigidly.
void PhysicsWorld::ApplyForce(BodyId id, const Eigen::Vector3d& force_n) {
  if (impl_->body(id).part >= 0) impl_->EndRidesOf(id);
  impl_->body(id).rb->applyCentralForce(ToBtDirection(force_n / kNewtonsPerUnitForce));
}

void PhysicsWorld::ApplyTorque(BodyId id, const Eigen::Vector3d& torque_nm) {
  if (impl_->body(id).part >= 0) impl_->EndRidesOf(id);
  impl_->body(id).rb->applyTorque(ToBtDirection(torque_nm / kNmPerUnitTorque));
}

JointId PhysicsWorld::AddGrip(BodyId holder, BodyId held, const RigidTransform& X_TG,
                              const GripLimits& limits) {
  Impl& w = *impl_;
  Body& a = w.body(holder);
  Body& b = w.body(held);
  const btTransform G = ToBt(X_TG);
  w.EndRidesOf(held);
  Joint j;
  j.holder = holder;
  j.held = held;
  j.grip = std::make_unique<GripConstraint>(
      *a.rb, *b.rb, a.rb->getWorldTransform().inverseTimes(G),
      b.rb->getWorldTransform().inverseTimes(G), limits.force_n / kNewtonsPerUnitForce,
      limits.torque_nm / kNmPerUnitTorque, w.settings.joint_erp);
  // Collisions between the two stay as they are: the caller decides (the fingers holding a part do
  // not collide with it; the wrist does).
  w.world.addConstraint(j.grip.get(), false);
  ++b.grips;
  w.joints.push_back(std::move(j));
  return static_cast<JointId>(w.joints.size()) - 1;
}

void PhysicsWorld::RemoveJoint(JointId joint) {
  Impl& w = *impl_;
  LAMA_CHECK(joint >= 0 && joint < static_cast<int>(w.joints.size()));
  Joint& j = w.joints[static_cast<std::size_t>(joint)];
  if (!j.grip) return;
  w.EndRidesOf(j.held);
  w.world.removeConstraint(j.grip.get());
  j.grip.reset();
  --w.body(j.held).grips;
}

GripState PhysicsWorld::Grip(JointId joint) const {
  const Impl& w = *impl_;
  LAMA_CHECK(joint >= 0 && joint < static_cast<int>(w.joints.size()));
  const Joint& j = w.joints[static_cast<std::size_t>(joint)];
  GripState s;
  if (!j.grip) return s;
  s.slip_in = j.grip->slip_length() / kInch;
  s.slip_rad = j.grip->slip_angle();
  s.slipping = j.grip->slipping();
  s.force_on_held_T =
      FromBtDirection(j.grip->feedback().m_appliedForceBodyB) * kNewtonsPerUnitForce;
  return s;
}

void PhysicsWorld::Step() {
  Impl& w = *impl_;
  const auto started = std::chrono::steady_clock::now();
  // Contacts are made and kept within the pair's reach (ReachDistance): the threshold plus what the
  // two bodies can close in a step and a half; they are solved within the solver distance plus
  // twice that closing, so that an approaching contact is solved before it is reached while
  // resting ones stay few. New manifolds take the globals and the bodies' values at creation,
  // which are set for the fastest body; existing ones are set per pair.
  const double dt = w.settings.time_step_s;
  const double base = w.settings.solver_contact_distance_in * kInch;
  double fastest = 0.0;
  std::vector<double>& travel = w.step_travel;  // per body, for the manifolds below
  travel.resize(w.bodies.size());
  for (std::size_t i = 0; i < w.bodies.size(); ++i) {
    travel[i] = StepTravel(w.bodies[i]->rb.get(), w.bodies[i]->radius, dt);
    fastest = std::max(fastest, travel[i]);
  }
  gContactBreakingThreshold = w.cs.cull_distance + 3.0 * fastest;
  for (auto& b : w.bodies) b->rb->setContactProcessingThreshold(base + 4.0 * fastest);
  for (int i = 0; i < w.dispatcher.getNumManifolds(); ++i) {
    btPersistentManifold* m = w.dispatcher.getManifoldByIndexInternal(i);
    const ShapeTag* t0 = TagOf(m->getBody0()->getCollisionShape());
    const ShapeTag* t1 = TagOf(m->getBody1()->getCollisionShape());
    if (t0 == nullptr || t1 == nullptr) continue;
    const double travel0 = w.Travel(t0, dt);
    const double travel1 = w.Travel(t1, dt);
    m->setContactProcessingThreshold(base + 2.0 * (travel0 + travel1));
    m->setContactBreakingThreshold(ReachDistance(w.cs, travel0, travel1));
  }
  w.world.stepSimulation(w.settings.time_step_s, 0, w.settings.time_step_s);
  for (Joint& j : w.joints) {
    if (j.grip) j.grip->AfterStep();
  }
  w.time += w.settings.time_step_s;
  w.PutRestingPartsToSleep();
  w.CollectContacts();
  if (w.settings.ride_with_carrier) w.UpdateRides();
  ++w.steps;
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  w.step_wall_s += wall;
  if (w.dispatcher.getNumManifolds() > kBusyManifolds) {
    ++w.busy_steps;
    w.busy_wall_s += wall;
  }
}

PhysicsWorld::Stats PhysicsWorld::stats() const {
  Stats s;
  s.manifolds = impl_->dispatcher.getNumManifolds();
  s.points = static_cast<int>(impl_->contacts.size());
  s.exact_pairs = impl_->cs.exact_pairs;
  s.gjk_pairs = impl_->cs.gjk_pairs;
  s.separated_pairs = impl_->cs.separated_pairs;
  s.piece_pairs = impl_->cs.piece_pairs;
  s.pair_lists = impl_->cs.pair_lists;
  s.culling_remembered = impl_->cs.culling_remembered;
  s.steps = impl_->steps;
  s.step_wall_s = impl_->step_wall_s;
  s.busy_steps = impl_->busy_steps;
  s.busy_wall_s = impl_->busy_wall_s;
  for (const auto& b : impl_->bodies) s.riding += b->riding_on >= 0 ? 1 : 0;
  for (auto& b : impl_->bodies)
    if (b->rb->isActive() && !b->rb->isStaticObject()) ++s.awake;
  return s;
}

const std::vector<Contact>& PhysicsWorld::contacts() const { return impl_->contacts; }

std::vector<Contact> PhysicsWorld::riding_contacts() const {
  std::vector<Contact> out;
  for (const auto& b : impl_->bodies) {
    if (b->ride_contacts.empty()) continue;
    // The rider and what it rests on have moved as one since: so have the contacts.
    const btTransform moved = b->rb->getWorldTransform() * b->ride_start.inverse();
    for (Contact c : b->ride_contacts) {
      c.point_T = FromBtPoint(moved * ToBtPoint(c.point_T));
      c.normal_T = FromBtDirection(moved.getBasis() * ToBtDirection(c.normal_T));
      c.impulse_on_a_ns = FromBtDirection(moved.getBasis() * ToBtDirection(c.impulse_on_a_ns));
      out.push_back(c);
    }
  }
  return out;
}

bool PhysicsWorld::riding(BodyId id) const { return impl_->body(id).riding_on >= 0; }

std::vector<Contact> PhysicsWorld::ContactsBetween(BodyId a, BodyId b) const {
  struct Callback : btCollisionWorld::ContactResultCallback {
    const Impl* w = nullptr;
    std::vector<Contact> out;
    btScalar addSingleResult(btManifoldPoint& cp, const btCollisionObjectWrapper* w0, int, int i0,
                             const btCollisionObjectWrapper* w1, int, int i1) override {
      Contact c;
      c.a = w->Surface(w0->getCollisionObject()->getUserIndex(), i0, cp.getPositionWorldOnA(),
                       -cp.m_normalWorldOnB);
      c.b = w->Surface(w1->getCollisionObject()->getUserIndex(), i1, cp.getPositionWorldOnB(),
                       cp.m_normalWorldOnB);
      c.point_T = FromBtPoint(cp.getPositionWorldOnB());
      c.normal_T = FromBtDirection(cp.m_normalWorldOnB);
      c.distance_in = cp.getDistance() / kInch;
      out.push_back(c);
      return 0;
    }
  } cb;
  cb.w = impl_.get();
  cb.m_closestDistanceThreshold = impl_->settings.contact_threshold_in * kInch;
  impl_->world.contactPairTest(impl_->body(a).rb.get(), impl_->body(b).rb.get(), cb);
  return cb.out;
}

std::string PhysicsWorld::SurfaceName(const SurfaceId& s) const {
  const Body& b = impl_->body(s.body);
  if (b.part >= 0) {
    const Part& part = impl_->scene.part(b.part);
    return part.name + "/" + part.component(s.component).name + "/" +
           std::string(ToString(s.feature));
  }
  const std::string& box = b.boxes[static_cast<std::size_t>(s.component)].name;
  if (box == b.name) return b.name + "/" + std::string(ToString(s.feature));
  return b.name + "/" + box + "/" + std::string(ToString(s.feature));
}

}  // namespace lama::physics
