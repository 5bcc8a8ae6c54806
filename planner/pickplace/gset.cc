#include "planner/pickplace/gset.h"

#include <fmt/format.h>

#include <cmath>

#include "engine/common/error.h"

namespace lama::pickplace {
namespace {

using spatial::Box2;
using spatial::Box3;
using spatial::BoxSet2;

constexpr double kPi = 3.14159265358979323846;
// A cylinder's axis within this of the horizontal lies on its side (IV.5).
constexpr double kLevelTolerance = 1e-6;
// Strips covering a disc face from inside (LGSET[2]'s finger-tip positions).
constexpr int kDiscStrips = 8;

const char* FaceName(int axis, int sign) {
  static const char* names[3][2] = {{"BACK", "FRONT"}, {"RIGHT", "LEFT"}, {"BOTTOM", "TOP"}};
  return names[axis][sign > 0 ? 1 : 0];
}

Eigen::Matrix3d Columns(const Eigen::Vector3d& x, const Eigen::Vector3d& y,
                        const Eigen::Vector3d& z) {
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = y;
  R.col(2) = z;
  return R;
}

// The finger-tip positions on a disc of radius r (strips inscribed in it).
BoxSet2 DiscStrips(double r) {
  std::vector<Box2> boxes;
  for (int i = 0; i < kDiscStrips; ++i) {
    const double y0 = -r + 2 * r * i / kDiscStrips, y1 = -r + 2 * r * (i + 1) / kDiscStrips;
    const double far = std::max(std::abs(y0), std::abs(y1));
    const double w = std::sqrt(std::max(0.0, r * r - far * far));
    if (w > 0) boxes.emplace_back(Eigen::Vector2d(-w, y0), Eigen::Vector2d(w, y1));
  }
  return BoxSet2::FromBoxes(boxes);
}

// Removes from a linear gset's range the footprints of the part's holes that open onto the faces
// the fingers press on (z = +-half_gap in L): VII.2 item 3.
void RemoveHoleFootprints(const Part& part, Gset* g) {
  const RigidTransform X_LP = g->X_PL.inverse();
  for (const Component& h : part.components) {
    if (!h.primitive.is_hole()) continue;
    const Eigen::Vector3d half = h.primitive.HalfExtents();
    const Box3 box_L = spatial::BoundingBoxInFrame(Box3(-half, half), X_LP * h.X_PC);
    const bool reaches = box_L.hi.z() >= g->half_gap - 1e-9 || box_L.lo.z() <= -g->half_gap + 1e-9;
    if (!reaches) continue;
    const Box2 foot(box_L.lo.head<2>(), box_L.hi.head<2>());
    g->range = g->range.Subtract(foot);
  }
}

// A gset of component `ci` with frame X_CL in the component's frame.
Gset Make(const Part& part, int ci, GsetKind kind, std::string side, const RigidTransform& X_CL,
          double half_gap, BoxSet2 range) {
  const Component& c = part.component(ci);
  Gset g;
  g.component = ci;
  g.component_name = c.name;
  g.kind = kind;
  g.side = std::move(side);
  g.X_PL = c.X_PC * X_CL;
  g.half_gap = half_gap;
  g.range = std::move(range);
  return g;
}

Gset Linear(const Part& part, int ci, GsetKind kind, std::string side, const Eigen::Matrix3d& R_CL,
            double half_gap, BoxSet2 range) {
  Gset g = Make(part, ci, kind, std::move(side), RigidTransform(R_CL, Eigen::Vector3d::Zero()),
                half_gap, std::move(range));
  RemoveHoleFootprints(part, &g);
  return g;
}

Gset Polar(const Part& part, int ci, GsetKind kind, std::string side, const RigidTransform& X_CA,
           double half_gap, const Box2& range) {
  return Make(part, ci, kind, std::move(side), X_CA, half_gap, BoxSet2(range));
}

void CuboidGsets(const Part& part, int ci, std::vector<Gset>* out) {
  const Eigen::Vector3d size = part.component(ci).primitive.size;
  for (int k = 0; k < 3; ++k) {
    const std::string pair = fmt::format("{}/{}", FaceName(k, +1), FaceName(k, -1));
    for (int j = 0; j < 3; ++j) {
      if (j == k) continue;
      const int m = 3 - j - k;
      for (int s : {+1, -1}) {
        const Eigen::Vector3d z = Eigen::Vector3d::Unit(k), y = s * Eigen::Vector3d::Unit(j);
        const Eigen::Vector3d x = y.cross(z);
        const Box2 face(Eigen::Vector2d(-size[m] / 2, -size[j] / 2),
                        Eigen::Vector2d(size[m] / 2, size[j] / 2));
        out->push_back(Linear(part, ci, GsetKind::kLgset,
                              fmt::format("{} from {}", pair, FaceName(j, s)), Columns(x, y, z),
                              size[k] / 2, BoxSet2(face)));
      }
    }
    // PGSET[2] at each corner of the face pair, theta over pi/2 (Fig 4.5): A at the corner, its x
    // and y outward along the edges.
    const int a = (k + 1) % 3, b = (k + 2) % 3;
    for (int sa : {+1, -1}) {
      for (int sb : {+1, -1}) {
        Eigen::Vector3d x = sa * Eigen::Vector3d::Unit(a), y = sb * Eigen::Vector3d::Unit(b);
        Eigen::Vector3d z = x.cross(y);
        Eigen::Vector3d corner = x * size[a] / 2 + y * size[b] / 2;
        const double reach = std::min(size[a], size[b]) / 2;
        out->push_back(Polar(part, ci, GsetKind::kPgset2,
                             fmt::format("{} corner {}-{}", pair, FaceName(a, sa), FaceName(b, sb)),
                             RigidTransform(Columns(x, y, z), corner), size[k] / 2,
                             Box2(Eigen::Vector2d(0, 0), Eigen::Vector2d(kPi / 2, reach))));
      }
    }
  }
}

void CylinderGsets(const Part& part, int ci, const RigidTransform& X_WP, double finger_length,
                   std::vector<Gset>* out) {
  const Component& c = part.component(ci);
  const double r = c.primitive.radius, half = c.primitive.length / 2;
  // PGSET[1] from each end.
  const double z_lo = std::max(-half, half - finger_length);
  out->push_back(Polar(part, ci, GsetKind::kPgset1, "end TOP", RigidTransform(), r,
                       Box2(Eigen::Vector2d(0, z_lo), Eigen::Vector2d(kPi, half))));
  out->push_back(Polar(part, ci, GsetKind::kPgset1, "end BOTTOM",
                       RigidTransform(RotationX(kPi), Eigen::Vector3d::Zero()), r,
                       Box2(Eigen::Vector2d(0, z_lo), Eigen::Vector2d(kPi, half))));
  const Eigen::Matrix3d R_WC = X_WP.rotation() * c.X_PC.rotation();
  const Eigen::Vector3d axis_W = R_WC.col(2);
  if (std::abs(axis_W.z()) < kLevelTolerance) {
    // Lying on its side: the Little Robot's LGSET[2] and LGSET[3] (IV.5), y up.
    Eigen::Vector3d up_C = R_WC.transpose() * Eigen::Vector3d::UnitZ();
    up_C.z() = 0;
    up_C.normalize();
    const Eigen::Vector3d axis_C = Eigen::Vector3d::UnitZ();
    out->push_back(Linear(part, ci, GsetKind::kLgset2, "ends TOP/BOTTOM from above",
                          Columns(up_C.cross(axis_C), up_C, axis_C), half, DiscStrips(r)));
    out->push_back(Linear(part, ci, GsetKind::kLgset3, "side from above",
                          Columns(axis_C, up_C, axis_C.cross(up_C)), r,
                          BoxSet2(Box2(Eigen::Vector2d(-half, -r), Eigen::Vector2d(half, 0)))));
  } else {
    out->push_back(Polar(part, ci, GsetKind::kPgset2, "ends TOP/BOTTOM", RigidTransform(), half,
                         Box2(Eigen::Vector2d(0, 0), Eigen::Vector2d(2 * kPi, r))));
    out->push_back(Polar(part, ci, GsetKind::kPgset3, "side", RigidTransform(), r,
                         Box2(Eigen::Vector2d(0, -half), Eigen::Vector2d(2 * kPi, half))));
  }
}

}  // namespace

std::string_view ToString(GsetKind kind) {
  switch (kind) {
    case GsetKind::kLgset:
      return "LGSET";
    case GsetKind::kLgset2:
      return "LGSET[2]";
    case GsetKind::kLgset3:
      return "LGSET[3]";
    case GsetKind::kPgset1:
      return "PGSET[1]";
    case GsetKind::kPgset2:
      return "PGSET[2]";
    case GsetKind::kPgset3:
      return "PGSET[3]";
  }
  return "?";
}

bool IsLinear(GsetKind kind) {
  return kind == GsetKind::kLgset || kind == GsetKind::kLgset2 || kind == GsetKind::kLgset3;
}

int PreferenceRank(GsetKind kind) {
  switch (kind) {
    case GsetKind::kLgset:
      return 0;
    case GsetKind::kLgset2:
    case GsetKind::kPgset2:
      return 1;
    case GsetKind::kPgset1:
      return 2;
    case GsetKind::kLgset3:
    case GsetKind::kPgset3:
      return 3;
  }
  return 4;
}

std::string Gset::coords() const {
  if (IsLinear(kind)) return "x y";
  return kind == GsetKind::kPgset2 ? "theta r" : "theta z";
}

bool Gset::SameSurface(const Gset& other) const {
  return component == other.component && kind == other.kind && side == other.side &&
         X_PL.IsApprox(other.X_PL, 1e-6);
}

Gset Union(const Gset& a, const Gset& b) {
  LAMA_CHECK(a.SameSurface(b));
  Gset out = a;
  out.range = a.range.Union(b.range);
  return out;
}

Gset Intersection(const Gset& a, const Gset& b) {
  LAMA_CHECK(a.SameSurface(b));
  Gset out = a;
  out.range = a.range.Intersect(b.range);
  return out;
}

Gset Difference(const Gset& a, const Gset& b) {
  LAMA_CHECK(a.SameSurface(b));
  Gset out = a;
  out.range = a.range.Subtract(b.range);
  return out;
}

std::vector<Gset> GsetsOfComponent(const Part& part, int component, const RigidTransform& X_WP,
                                   double finger_length) {
  std::vector<Gset> out;
  const Primitive& p = part.component(component).primitive;
  if (p.type == PrimitiveType::kCuboid) CuboidGsets(part, component, &out);
  if (p.type == PrimitiveType::kCylinder) CylinderGsets(part, component, X_WP, finger_length, &out);
  return out;
}

RigidTransform HandPose(const Gset& g, const RigidTransform& X_WP, const Eigen::Vector2d& u) {
  const RigidTransform X_WL = X_WP * g.X_PL;
  if (IsLinear(g.kind)) {
    // H's x = L's z (closing), H's y = L's x, H's z = L's y (towards the wrist).
    const Eigen::Matrix3d R_LH =
        Columns(Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY());
    return X_WL * RigidTransform(R_LH, Eigen::Vector3d(u.x(), u.y(), 0));
  }
  const double th = u.x();
  const Eigen::Vector3d n(std::cos(th), std::sin(th), 0);
  switch (g.kind) {
    case GsetKind::kPgset1:
      return X_WL * RigidTransform(RotationZ(th), Eigen::Vector3d(0, 0, u.y()));
    case GsetKind::kPgset2: {
      const Eigen::Vector3d x = Eigen::Vector3d::UnitZ();
      // Cylinder: tips at radius r towards n; cuboid corner: r back into the face from the corner.
      const bool corner = g.side.find("corner") != std::string::npos;
      const Eigen::Vector3d tip = corner ? Eigen::Vector3d(-u.y() * n) : Eigen::Vector3d(u.y() * n);
      return X_WL * RigidTransform(Columns(x, n.cross(x), n), tip);
    }
    default: {  // PGSET[3]: tips on the axis, the wrist towards n
      const Eigen::Vector3d x = n.cross(Eigen::Vector3d::UnitZ());
      return X_WL * RigidTransform(Columns(x, n.cross(x), n), Eigen::Vector3d(0, 0, u.y()));
    }
  }
}

double Opening(const Gset& g) { return 2 * g.half_gap; }

}  // namespace lama::pickplace
