#include "sim/measurement.hpp"

#include <cmath>
#include <numbers>

namespace vservo {

double unwrap(double angle, double near) {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  return angle + two_pi * std::nearbyint((near - angle) / two_pi);
}

Vec3 joints_from_image(const Robot& r, const Cameras& cams, const ImagePoints& ip,
                       const Vec3& previous) {
  const OverheadCamera& c1 = cams.overhead;
  const double theta1 = std::atan2(ip.J1 - c1.J0, ip.I1 - c1.I0);
  const double phi = std::atan2(ip.J2 - ip.J1, ip.I2 - ip.I1);
  const double q1 = unwrap(theta1, previous[0]);
  double q2 = 0.0;
  if (cams.joint2 == Joint2From::directions) {
    q2 = unwrap(theta1 - phi, previous[1]);
  } else {
    const double x = (ip.I2 - c1.I0) * c1.pixel_size, y = (ip.J2 - c1.J0) * c1.pixel_size;
    const double c2 = (x * x + y * y - r.a1 * r.a1 - r.a2 * r.a2) / (2.0 * r.a1 * r.a2);
    q2 = std::acos(c2 > 1.0 ? 1.0 : (c2 < -1.0 ? -1.0 : c2));
  }
  const double z = (ip.K - cams.side.K0) * cams.side.pixel_size;
  return Vec3(q1, q2, r.d1 - z);
}

}  // namespace vservo
