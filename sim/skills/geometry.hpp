#pragma once
// What the three primitives share (not part of the interface): a scene point's image in both
// cameras, the Jacobian of its stereo image, the perpendicular projector of a line, the
// singular-set messages.

#include <Eigen/Geometry>

#include <cstdio>
#include <string>

#include "sim/skills/skill.hpp"

namespace vservo::skills::detail {

using Mat43 = Eigen::Matrix<double, 4, 3>;

inline Vec3 homogeneous(const Vec2& x) { return {x.x(), x.y(), 1.0}; }

// d(x0, y0, x1, y1)/dX of a world point's two images, at the estimate X (4 x 3)
inline Mat43 stereo_jacobian(const StereoRig2& rig, const Vec3& X) {
  Mat43 J;
  J << projection_jacobian(rig.cam[0], X), projection_jacobian(rig.cam[1], X);
  return J;
}

// I - d d^T for the unit direction d: the part of a vector perpendicular to the line
inline Mat3 perpendicular(const Vec3& d) { return Mat3::Identity() - d * d.transpose(); }

inline double degrees(double rad) { return rad * 57.29577951308232; }

// "" or "point S is on the baseline (its rays meet at 0.12 deg)"
inline std::string baseline_check(const StereoView& v, int p, double min_angle,
                                  std::span<const std::string> names) {
  const double a = v.ray_angle[static_cast<std::size_t>(p)];
  if (a >= min_angle) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3g", degrees(a));
  return "point " + names[static_cast<std::size_t>(p)] + " is on the camera baseline (its rays meet at " + buf +
         " deg)";
}

// "" or "line A-B lies in an epipolar plane (0.5 deg from it)"
inline std::string epipolar_check(const StereoView& v, const Operand& line, double min_angle,
                                  std::span<const std::string> names) {
  const Vec3& A = v.X[static_cast<std::size_t>(line.a)];
  const Vec3& B = v.X[static_cast<std::size_t>(line.b)];
  const double a = epipolar_angle(*v.rig, A, B - A);
  if (a >= min_angle) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3g", degrees(a));
  return "line " + names[static_cast<std::size_t>(line.a)] + "-" + names[static_cast<std::size_t>(line.b)] +
         " lies in an epipolar plane (" + buf + " deg from it)";
}

inline std::string first_of(std::initializer_list<std::string> reasons) {
  for (const std::string& r : reasons)
    if (!r.empty()) return r;
  return "";
}

}  // namespace vservo::skills::detail
