#include "engine/geometry/part.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "engine/common/error.h"
#include "engine/common/units.h"

namespace lama {

bool Component::HasName(std::string_view upper_name) const {
  return name == upper_name ||
         std::find(aliases.begin(), aliases.end(), upper_name) != aliases.end();
}

bool Part::HasName(std::string_view upper_name) const {
  return name == upper_name ||
         std::find(aliases.begin(), aliases.end(), upper_name) != aliases.end();
}

int Part::FindComponent(std::string_view upper_name) const {
  for (std::size_t i = 0; i < components.size(); ++i) {
    if (components[i].HasName(upper_name)) return static_cast<int>(i);
  }
  return -1;
}

void Part::UpdatePoses() {
  for (std::size_t i = 0; i < components.size(); ++i) {
    Component& c = components[i];
    if (c.parent < 0) {
      c.X_PC = c.X_parent_C;
    } else {
      LAMA_CHECK_MSG(static_cast<std::size_t>(c.parent) < i, "components must be parent-first");
      c.X_PC = components[static_cast<std::size_t>(c.parent)].X_PC * c.X_parent_C;
    }
  }
}

std::optional<RigidTransform> Part::FeatureFrame(const FeatureRef& ref) const {
  const Component& c = component(ref.component);
  std::optional<Feature> f = GetFeature(c.primitive, ref.kind);
  if (!f) return std::nullopt;
  return c.X_PC * f->X_CF;
}

std::pair<Eigen::Vector3d, Eigen::Vector3d> Part::BoundingBox() const {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300);
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(-1e300);
  for (const Component& c : components) {
    if (c.primitive.is_hole()) continue;
    const Eigen::Vector3d h = c.primitive.HalfExtents();
    // Box of the rotated exact bounding box: |R| h.
    const Eigen::Vector3d extent = c.X_PC.rotation().cwiseAbs() * h;
    lo = lo.cwiseMin(c.X_PC.translation() - extent);
    hi = hi.cwiseMax(c.X_PC.translation() + extent);
  }
  return {lo, hi};
}

MassProperties PrimitiveMass(const Primitive& prim, double density_g_cm3) {
  MassProperties m;
  m.mass_kg = prim.Volume() * kCubicCmPerCubicInch * density_g_cm3 / 1000.0;
  const double M = m.mass_kg;
  if (prim.is_cylindrical()) {
    const double r2 = prim.radius * prim.radius;
    const double l2 = prim.length * prim.length;
    m.inertia_com_P.diagonal() << M * (3 * r2 + l2) / 12, M * (3 * r2 + l2) / 12, M * r2 / 2;
  } else {
    const Eigen::Vector3d s2 = prim.size.cwiseProduct(prim.size);
    m.inertia_com_P.diagonal() << M * (s2.y() + s2.z()) / 12, M * (s2.x() + s2.z()) / 12,
        M * (s2.x() + s2.y()) / 12;
  }
  return m;
}

void AccumulateMass(const MassProperties& piece, const RigidTransform& X_PC, double sign,
                    MassProperties* total) {
  // Inertia about P's origin of each body: R I R^T + m (|c|^2 I - c c^T); combine, then move the
  // total back to its center of mass.
  auto about_origin = [](const MassProperties& m, const Eigen::Matrix3d& R,
                         const Eigen::Vector3d& c) {
    return Eigen::Matrix3d(R * m.inertia_com_P * R.transpose() +
                           m.mass_kg *
                               (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose()));
  };
  const Eigen::Vector3d c_piece = X_PC * piece.com_P;
  const Eigen::Matrix3d I_total_O =
      about_origin(*total, Eigen::Matrix3d::Identity(), total->com_P) +
      sign * about_origin(piece, X_PC.rotation(), c_piece);
  const double mass = total->mass_kg + sign * piece.mass_kg;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  if (mass > 0) com = (total->mass_kg * total->com_P + sign * piece.mass_kg * c_piece) / mass;
  total->mass_kg = mass;
  total->com_P = com;
  total->inertia_com_P =
      I_total_O - mass * (com.squaredNorm() * Eigen::Matrix3d::Identity() - com * com.transpose());
}

namespace {

// The interval of t for which p0 + t dir (in the primitive's frame) is inside the primitive, or
// an empty one (first > second).
std::pair<double, double> LineInterval(const Primitive& prim, const Eigen::Vector3d& p0,
                                       const Eigen::Vector3d& dir) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  constexpr double kTiny = 1e-12;
  const std::pair<double, double> empty(kInf, -kInf);
  double lo = -kInf, hi = kInf;
  const Eigen::Vector3d hx = prim.HalfExtents();
  auto slab = [&](int a) {
    if (std::abs(dir[a]) < kTiny) {
      if (std::abs(p0[a]) > hx[a]) hi = -kInf;
      return;
    }
    double t0 = (-hx[a] - p0[a]) / dir[a], t1 = (hx[a] - p0[a]) / dir[a];
    if (t0 > t1) std::swap(t0, t1);
    lo = std::max(lo, t0);
    hi = std::min(hi, t1);
  };
  if (prim.is_cylindrical()) {
    slab(2);
    // (p0x + t dx)^2 + (p0y + t dy)^2 <= r^2
    const double a = dir.x() * dir.x() + dir.y() * dir.y();
    const double b = 2 * (p0.x() * dir.x() + p0.y() * dir.y());
    const double c = p0.x() * p0.x() + p0.y() * p0.y() - prim.radius * prim.radius;
    if (a < kTiny) {
      if (c > 0) return empty;
    } else {
      const double disc = b * b - 4 * a * c;
      if (disc < 0) return empty;
      const double sq = std::sqrt(disc);
      lo = std::max(lo, (-b - sq) / (2 * a));
      hi = std::min(hi, (-b + sq) / (2 * a));
    }
  } else {
    for (int a = 0; a < 3; ++a) slab(a);
  }
  if (lo > hi) return empty;
  return {lo, hi};
}

}  // namespace

MassProperties HoleOverlapCorrection(const Part& part, int hole, double density_g_cm3,
                                     int cells_per_axis) {
  MassProperties none;
  const Component& h = part.component(hole);
  if (h.parent < 0) return none;
  const Component& host = part.component(h.parent);
  std::vector<const Component*> siblings;  // the host's other holes
  for (std::size_t i = 0; i < part.components.size(); ++i) {
    const Component& c = part.components[i];
    if (static_cast<int>(i) != hole && c.parent == h.parent && c.primitive.is_hole()) {
      siblings.push_back(&c);
    }
  }
  // Bounding boxes in P: a hole whose box corners are all in its (convex) host and whose box meets
  // no sibling's box needs no correction; this skips the grid for every such hole.
  auto box_P = [](const Component& c) {
    const Eigen::Vector3d e = c.primitive.HalfExtents();
    const Eigen::Vector3d extent = c.X_PC.rotation().cwiseAbs() * e;
    return std::make_pair(Eigen::Vector3d(c.X_PC.translation() - extent),
                          Eigen::Vector3d(c.X_PC.translation() + extent));
  };
  const Eigen::Vector3d e = h.primitive.HalfExtents();
  const RigidTransform X_host_hole = host.X_PC.inverse() * h.X_PC;
  bool inside = true;
  for (int k = 0; k < 8 && inside; ++k) {
    const Eigen::Vector3d corner((k & 1) ? e.x() : -e.x(), (k & 2) ? e.y() : -e.y(),
                                 (k & 4) ? e.z() : -e.z());
    inside = host.primitive.ContainsPoint(X_host_hole * corner);
  }
  bool overlaps = false;
  const auto [lo, hi] = box_P(h);
  for (const Component* s : siblings) {
    const auto [slo, shi] = box_P(*s);
    if ((lo.array() <= shi.array()).all() && (slo.array() <= hi.array()).all()) overlaps = true;
  }
  if (inside && !overlaps) return none;

  // Columns along the hole's axis (z of its frame) on a grid over its cross-section: along each
  // the host and the sibling holes are intervals, so the weight 1 - in_host / n (n the number of
  // the host's holes a point is in, this one included) is constant between their ends and is
  // integrated exactly; only the cross-section is sampled (midpoint rule).
  std::vector<const Component*> others = {&host};
  others.insert(others.end(), siblings.begin(), siblings.end());
  std::vector<RigidTransform> X_other_hole;
  for (const Component* o : others) X_other_hole.push_back(o->X_PC.inverse() * h.X_PC);
  // Columns over the hole's cross-section, each standing for the area dA: on a cylinder, rings of
  // equal area cut into equal sectors, whose cells tile the disc exactly (a square grid's cells
  // along the circle would miss or add up to a percent of it: 0.08 g of the piston's 5.9); on a
  // cuboid, a grid of equal rectangles.
  std::vector<Eigen::Vector2d> columns;
  double dA = 0.0;
  if (h.primitive.is_cylindrical()) {
    const int rings = std::max(2, cells_per_axis / 2);
    const int sectors = std::max(8, static_cast<int>(std::ceil(kPi * cells_per_axis / 2)));
    const double R = h.primitive.radius;
    dA = kPi * R * R / (rings * sectors);
    for (int i = 0; i < rings; ++i) {
      const double r = R * std::sqrt((i + 0.5) / rings);
      for (int j = 0; j < sectors; ++j) {
        const double a = (j + 0.5) * 2.0 * kPi / sectors;
        columns.emplace_back(r * std::cos(a), r * std::sin(a));
      }
    }
  } else {
    const double cell = std::sqrt(4.0 * e.x() * e.y()) / std::max(cells_per_axis, 2);
    const int nx = std::max(2, static_cast<int>(std::ceil(2.0 * e.x() / cell)));
    const int ny = std::max(2, static_cast<int>(std::ceil(2.0 * e.y() / cell)));
    dA = (2.0 * e.x() / nx) * (2.0 * e.y() / ny);
    for (int i = 0; i < nx; ++i) {
      for (int j = 0; j < ny; ++j) {
        columns.emplace_back(-e.x() + (i + 0.5) * 2.0 * e.x() / nx,
                             -e.y() + (j + 0.5) * 2.0 * e.y() / ny);
      }
    }
  }
  double w_sum = 0.0;                                // sum of w dz (times dA, the cell's area)
  Eigen::Vector3d first = Eigen::Vector3d::Zero();   // of w x dz, x in the hole's frame
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();  // of w x x^T dz
  std::vector<std::pair<double, double>> in(others.size());
  std::vector<double> cuts;
  for (const Eigen::Vector2d& column : columns) {
    const double x = column.x();
    const double y = column.y();
    cuts = {-e.z(), e.z()};
    for (std::size_t o = 0; o < others.size(); ++o) {
      const Eigen::Vector3d p0 = X_other_hole[o] * Eigen::Vector3d(x, y, 0.0);
      const Eigen::Vector3d dir = X_other_hole[o].rotation().col(2);
      in[o] = LineInterval(others[o]->primitive, p0, dir);
      for (const double t : {in[o].first, in[o].second}) {
        if (t > -e.z() && t < e.z()) cuts.push_back(t);
      }
    }
    std::sort(cuts.begin(), cuts.end());
    for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
      const double t0 = cuts[k], t1 = cuts[k + 1];
      if (t1 <= t0) continue;
      const double mid = 0.5 * (t0 + t1);
      auto in_other = [&](std::size_t o) { return in[o].first <= mid && mid <= in[o].second; };
      int holes = 1;
      for (std::size_t o = 1; o < others.size(); ++o) holes += in_other(o) ? 1 : 0;
      const double w = 1.0 - (in_other(0) ? 1.0 / holes : 0.0);
      if (w == 0.0) continue;
      const double L = t1 - t0, Lz = (t1 * t1 - t0 * t0) / 2,
                   Lzz = (t1 * t1 * t1 - t0 * t0 * t0) / 3;
      w_sum += w * L;
      first += w * Eigen::Vector3d(x * L, y * L, Lz);
      Eigen::Matrix3d m;
      m << x * x * L, x * y * L, x * Lz, x * y * L, y * y * L, y * Lz, x * Lz, y * Lz, Lzz;
      second += w * m;
    }
  }
  if (w_sum == 0.0) return none;
  // The cloud's mass properties in the hole's frame, then placed in P.
  const double kg_per_in3 = kCubicCmPerCubicInch * density_g_cm3 / 1000.0;
  MassProperties m;
  m.mass_kg = w_sum * dA * kg_per_in3;
  m.com_P = first / w_sum;
  const Eigen::Matrix3d cov = second / w_sum - m.com_P * m.com_P.transpose();
  m.inertia_com_P = m.mass_kg * (cov.trace() * Eigen::Matrix3d::Identity() - cov);
  MassProperties placed;
  AccumulateMass(m, h.X_PC, 1, &placed);
  return placed;
}

std::vector<HoleMouth> InnerMouths(const Part& part, int hole) {
  const Component& h = part.component(hole);
  std::vector<HoleMouth> mouths;
  if (h.parent < 0 || h.primitive.type != PrimitiveType::kCylinderHole) return mouths;
  const double half = h.primitive.length / 2;
  std::vector<std::pair<double, double>> spans;
  for (std::size_t i = 0; i < part.components.size(); ++i) {
    const Component& o = part.components[i];
    if (static_cast<int>(i) == hole || o.parent != h.parent || !o.primitive.is_hole()) continue;
    const RigidTransform X_OH = o.X_PC.inverse() * h.X_PC;
    auto [lo, hi] = LineInterval(o.primitive, X_OH.translation(), X_OH.rotation().col(2));
    lo = std::max(lo, -half);
    hi = std::min(hi, half);
    if (hi > lo) spans.emplace_back(lo, hi);
  }
  std::sort(spans.begin(), spans.end());
  std::vector<std::pair<double, double>> merged;
  for (const auto& s : spans) {
    if (!merged.empty() && s.first <= merged.back().second) {
      merged.back().second = std::max(merged.back().second, s.second);
    } else {
      merged.push_back(s);
    }
  }
  constexpr double kTol = 1e-9;
  for (std::size_t k = 0; k < merged.size(); ++k) {
    // The bore on the solid side runs to the hole's end or to the next span.
    const double before = k == 0 ? -half : merged[k - 1].second;
    const double after = k + 1 == merged.size() ? half : merged[k + 1].first;
    if (merged[k].first > -half + kTol)
      mouths.push_back({merged[k].first, 1.0, merged[k].first - before});
    if (merged[k].second < half - kTol)
      mouths.push_back({merged[k].second, -1.0, after - merged[k].second});
  }
  return mouths;
}

std::vector<HoleMouth> ChamferedMouths(const Part& part, int hole) {
  const Primitive& prim = part.component(hole).primitive;
  std::vector<HoleMouth> out;
  if (prim.mouth_chamfer <= 0) return out;
  for (const HoleMouth& m : InnerMouths(part, hole)) {
    bool chosen = prim.mouth_chamfer_at.empty();
    for (double z : prim.mouth_chamfer_at) chosen = chosen || std::abs(z - m.z) <= kMouthMatch;
    if (chosen) out.push_back(m);
  }
  return out;
}

MassProperties MouthChamferMass(const Part& part, int hole, double density_g_cm3) {
  MassProperties total;
  const Component& h = part.component(hole);
  const double c = h.primitive.mouth_chamfer;
  if (c <= 0) return total;
  const double r = h.primitive.radius;
  const double kg_per_in3 = kCubicCmPerCubicInch * density_g_cm3 / 1000.0;
  for (const HoleMouth& m : ChamferedMouths(part, hole)) {
    MassProperties ring;
    ring.mass_kg = kPi * (r * c * c + c * c * c / 3) * kg_per_in3;
    // The ring's centroid, a little into the bore from the mouth.
    ring.com_P = h.X_PC * Eigen::Vector3d(0, 0, m.z - m.open * c / 3);
    AccumulateMass(ring, RigidTransform::Identity(), 1, &total);
  }
  return total;
}

namespace {
std::string FormatG(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v + 0.0);
  return buf;
}
}  // namespace

std::string HoleOutsideHost(const Component& hole, const Component& host) {
  if (host.primitive.is_hole()) {
    return ("hole " + hole.name + " is placed in " + host.name +
            ", which is itself a hole; a hole must be cut from a solid component");
  }
  // The hole in the host's frame.
  const RigidTransform X_host_hole = host.X_PC.inverse() * hole.X_PC;
  const Eigen::Vector3d extent = X_host_hole.rotation().cwiseAbs() * hole.primitive.HalfExtents();
  const Eigen::Vector3d lo = X_host_hole.translation() - extent;
  const Eigen::Vector3d hi = X_host_hole.translation() + extent;
  const Eigen::Vector3d h = host.primitive.HalfExtents();
  constexpr double kTol = 1e-9;
  if (host.primitive.is_cylindrical()) {
    // The hole's cross-section, seen along the host's axis, must stay inside the host's circle
    // except where the hole runs out through the curved side (a through-hole across the axis).
    const Eigen::Vector3d hole_axis_in_host = X_host_hole.rotation().col(2);
    const bool coaxial = std::abs(hole_axis_in_host.z()) > 1 - 1e-9;
    if (coaxial && hole.primitive.is_cylindrical()) {
      const double r_needed =
          std::hypot(X_host_hole.translation().x(), X_host_hole.translation().y()) +
          hole.primitive.radius;
      if (r_needed >= host.primitive.radius - kTol) {
        return ("hole " + hole.name + " (radius " + FormatG(hole.primitive.radius) +
                ") is larger than its host " + host.name + " (radius " +
                FormatG(host.primitive.radius) + ")");
      }
    }
  }
  const char* axes = "xyz";
  int full = 0;
  for (int i = 0; i < 3; ++i) {
    if (lo[i] < -h[i] - kTol || hi[i] > h[i] + kTol) {
      return ("hole " + hole.name + " is larger than its host " + host.name +
              ": along the host's " + axes[i] + " axis it spans [" + FormatG(lo[i]) + ", " +
              FormatG(hi[i]) + "] but the host spans [" + FormatG(-h[i]) + ", " + FormatG(h[i]) +
              "]");
    }
    if (hi[i] - lo[i] >= 2 * h[i] - kTol) ++full;
  }
  if (full >= 2) {
    return ("hole " + hole.name + " is larger than its host " + host.name +
            ": it spans the whole host along two axes and would cut it apart");
  }
  return {};
}

}  // namespace lama
