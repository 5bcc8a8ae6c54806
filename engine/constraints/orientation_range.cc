#include "engine/constraints/orientation_range.h"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>

#include "engine/common/units.h"

namespace lama::constraints {
namespace {

using spatial::AngleInterval;
using spatial::AngleSet;
using spatial::Box3;
using spatial::Interval;

bool Parallel(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::abs(a.normalized().dot(b.normalized())) > 1 - 1e-12;
}

double First(const AngleSet& s) {
  const std::vector<AngleInterval> arcs = s.Arcs();
  return arcs.empty() ? 0.0 : arcs[0].start;
}

double Clean(double x) { return std::abs(x) < 1e-12 ? 0.0 : x + 0.0; }

std::string Vec(const Eigen::Vector3d& v) {
  return fmt::format("({:.4g}, {:.4g}, {:.4g})", Clean(v.x()), Clean(v.y()), Clean(v.z()));
}

}  // namespace

Eigen::Matrix3d OrientationRange::Rotation(double t, double p) const {
  switch (kind) {
    case Kind::kAny:
      return R_WO0;
    case Kind::kAxis:
      return RotationAbout(axis_W, t) * R_WO0;
    case Kind::kAxisSpin:
      return RotationAbout(axis_W, t) * R_WO0 * RotationAbout(spin_O, p);
  }
  return R_WO0;
}

Eigen::Matrix3d OrientationRange::Representative() const {
  return Rotation(First(theta), First(psi));
}

bool OrientationRange::IsFixed() const {
  if (kind == Kind::kAny) return false;
  if (!theta.SinglePoint()) return false;
  return kind == Kind::kAxis || psi.SinglePoint().has_value();
}

OrientationRange OrientationRange::WithoutTilt() const {
  OrientationRange o = *this;
  o.tilt = 0;
  return o;
}

std::string OrientationRange::ToString(const Eigen::Matrix3d& R_BW, const std::string& base) const {
  std::string out;
  const Eigen::Matrix3d R_BO0 = R_BW * R_WO0;
  switch (kind) {
    case Kind::kAny:
      return "any orientation";
    case Kind::kAxis:
      if (IsFixed()) {
        const Eigen::Vector3d a = AnglesFromRotation(R_BW * Rotation(*theta.SinglePoint()));
        out =
            fmt::format("fixed: angles ({:.4g}, {:.4g}, {:.4g}) deg in {}", Clean(ToDegrees(a.x())),
                        Clean(ToDegrees(a.y())), Clean(ToDegrees(a.z())), base);
      } else {
        const Eigen::Vector3d a = AnglesFromRotation(R_BO0);
        out = fmt::format(
            "nominal angles ({:.4g}, {:.4g}, {:.4g}) deg in {}, turned about {} {} by {}",
            Clean(ToDegrees(a.x())), Clean(ToDegrees(a.y())), Clean(ToDegrees(a.z())), base, base,
            Vec(R_BW * axis_W), theta.ToString());
      }
      break;
    case Kind::kAxisSpin: {
      const Eigen::Vector3d a = AnglesFromRotation(R_BO0);
      out = fmt::format(
          "nominal angles ({:.4g}, {:.4g}, {:.4g}) deg in {}, turned about {} {} by {}, spun about "
          "its own axis {} by {}",
          Clean(ToDegrees(a.x())), Clean(ToDegrees(a.y())), Clean(ToDegrees(a.z())), base, base,
          Vec(R_BW * axis_W), theta.ToString(), Vec(spin_O), psi.ToString());
      break;
    }
  }
  if (tilt > 0) out += fmt::format(", its axis within {:.4g} deg (ALMOST)", ToDegrees(tilt));
  return out;
}

DirectionSet DirectionsOf(const OrientationRange& omega, const Eigen::Vector3d& u) {
  DirectionSet d;
  d.tilt = omega.tilt;
  using K = OrientationRange::Kind;
  if (omega.kind == K::kAny) {
    d.kind = DirectionSet::Kind::kAny;
    return d;
  }
  auto circle = [&](const Eigen::Vector3d& axis, const Eigen::Vector3d& w0,
                    const AngleSet& angles) {
    if (Parallel(axis, w0) || angles.SinglePoint()) {
      d.kind = DirectionSet::Kind::kFixed;
      d.dir_W = RotationAbout(axis, angles.SinglePoint().value_or(0.0)) * w0;
    } else {
      d.kind = DirectionSet::Kind::kCircle;
      d.axis_W = axis;
      d.dir_W = w0;
      d.theta = angles;
    }
  };
  if (omega.kind == K::kAxis) {
    circle(omega.axis_W, omega.R_WO0 * u, omega.theta);
    return d;
  }
  // Turn and spin.
  const bool along_spin = Parallel(u, omega.spin_O);
  const auto t0 = omega.theta.SinglePoint();
  const auto p0 = omega.psi.SinglePoint();
  if (along_spin || p0) {
    const Eigen::Vector3d w0 = omega.R_WO0 * RotationAbout(omega.spin_O, p0.value_or(0.0)) * u;
    circle(omega.axis_W, w0, omega.theta);
  } else if (t0) {
    const Eigen::Matrix3d R = RotationAbout(omega.axis_W, *t0) * omega.R_WO0;
    circle(R * omega.spin_O, R * u, omega.psi);
  } else {
    d.kind = DirectionSet::Kind::kAny;
  }
  return d;
}

Interval AngleTo(const DirectionSet& set, const Eigen::Vector3d& v_raw) {
  const Eigen::Vector3d v = v_raw.normalized();
  auto angle = [](double c) { return std::acos(std::clamp(c, -1.0, 1.0)); };
  Interval out;
  switch (set.kind) {
    case DirectionSet::Kind::kAny:
      return {0.0, kPi};
    case DirectionSet::Kind::kFixed: {
      const double a = angle(set.dir_W.normalized().dot(v));
      out = {a, a};
      break;
    }
    case DirectionSet::Kind::kCircle: {
      const Eigen::Vector3d a = set.axis_W.normalized();
      const Eigen::Vector3d w = set.dir_W.normalized();
      const Eigen::Vector3d w_perp = w - a * a.dot(w);
      const Eigen::Vector3d v_perp = v - a * a.dot(v);
      const double base = a.dot(w) * a.dot(v);
      const double amp = w_perp.norm() * v_perp.norm();
      // cos(angle(theta)) = base + amp * cos(theta - phi)
      const double phi =
          amp > 1e-15 ? std::atan2(a.dot(w_perp.cross(v_perp)), w_perp.dot(v_perp)) : 0.0;
      double lo = 1e9, hi = -1e9;
      auto consider = [&](double t) {
        const double c = base + amp * std::cos(t - phi);
        lo = std::min(lo, c);
        hi = std::max(hi, c);
      };
      for (const AngleInterval& arc : set.theta.Arcs()) {
        consider(arc.start);
        consider(arc.end());
      }
      if (set.theta.Contains(phi, 1e-12)) consider(phi);
      if (set.theta.Contains(phi + kPi, 1e-12)) consider(phi + kPi);
      out = {angle(hi), angle(lo)};
      break;
    }
  }
  return {std::max(0.0, out.lo - set.tilt), std::min(kPi, out.hi + set.tilt)};
}

Box3 ArcBox(const Eigen::Vector3d& a_raw, const Eigen::Vector3d& w, const AngleSet& theta) {
  const Eigen::Vector3d a = a_raw.normalized();
  const Eigen::Vector3d c = a * a.dot(w);
  const Eigen::Vector3d r1 = w - c;
  const Eigen::Vector3d r2 = a.cross(r1);
  Box3 box;
  auto at = [&](double t) {
    box = box.Hull(Eigen::Vector3d(c + std::cos(t) * r1 + std::sin(t) * r2));
  };
  if (theta.IsEmpty()) return box;
  for (const AngleInterval& arc : theta.Arcs()) {
    at(arc.start);
    at(arc.end());
  }
  for (int k = 0; k < 3; ++k) {
    const double t = std::atan2(r2[k], r1[k]);
    for (double s : {t, t + kPi}) {
      if (theta.Contains(s, 1e-12)) at(s);
    }
  }
  return box;
}

Box3 DisplacementBox(const OrientationRange& omega, const Eigen::Vector3d& d,
                     const Eigen::Matrix3d& R_FW) {
  const double len = d.norm();
  Box3 box;
  using K = OrientationRange::Kind;
  if (len < 1e-15) return Box3::Point(Eigen::Vector3d::Zero());
  if (omega.kind == K::kAny)
    return Box3::Around(Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(len));
  const Eigen::Vector3d a_F = R_FW * omega.axis_W;
  if (omega.kind == K::kAxis) {
    box = ArcBox(a_F, R_FW * omega.R_WO0 * d, omega.theta);
  } else {
    // The spin's arc first (in O), then each corner of its box turned about the axis.
    const Box3 spun = ArcBox(R_FW * omega.R_WO0 * omega.spin_O, R_FW * omega.R_WO0 * d, omega.psi);
    for (const Eigen::Vector3d& corner : spatial::Corners(spun))
      box = box.Hull(ArcBox(a_F, corner, omega.theta));
  }
  // A tilt by at most t moves the point by at most |d| t.
  return box.Dilated(len * omega.tilt);
}

}  // namespace lama::constraints
