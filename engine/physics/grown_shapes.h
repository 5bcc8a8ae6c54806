#pragma once
// Internal to engine/physics (includes Bullet): Bullet shapes whose bounding boxes are grown by a
// fixed distance.
//
// Bullet pairs the pieces of two compound bodies only when their boxes overlap, so without the
// growth a contact is first seen once it already penetrates by up to one step's travel - at
// 0.7 in/s more than the overlap of a peg a little beyond the clearance with the hole's rim, which
// then slips in sideways. Grown by the reach of the fastest expected motion
// (WorldSettings::max_speed_in_s), pairs are seen in time to make their contacts ahead; the
// culling (collision_hooks.h) drops the others before the narrow phase.

#include <btBulletDynamicsCommon.h>

#include <memory>
#include <utility>

namespace lama::physics {

template <typename Base>
class GrownAabb : public Base {
 public:
  template <typename... Args>
  explicit GrownAabb(double growth, Args&&... args)
      : Base(std::forward<Args>(args)...), growth_(growth) {}
  void getAabb(const btTransform& t, btVector3& aabb_min, btVector3& aabb_max) const override {
    Base::getAabb(t, aabb_min, aabb_max);
    const btVector3 d(growth_, growth_, growth_);
    aabb_min -= d;
    aabb_max += d;
  }

 private:
  double growth_;
};

// A box of half extents `half` (its margin inside it, so its size is kept).
std::unique_ptr<btCollisionShape> MakeGrownBox(const btVector3& half, double growth);

}  // namespace lama::physics
