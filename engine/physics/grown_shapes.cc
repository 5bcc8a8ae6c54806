#include "engine/physics/grown_shapes.h"

namespace lama::physics {

// Compiled with -Wno-maybe-uninitialized (engine/CMakeLists.txt): instantiating btBoxShape's
// inline virtual functions here makes GCC 12 report Bullet's btBoxShape::getPlane, although it is a
// system header.
std::unique_ptr<btCollisionShape> MakeGrownBox(const btVector3& half, double growth) {
  return std::make_unique<GrownAabb<btBoxShape>>(growth, half);
}

}  // namespace lama::physics
