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
  const double q2 = unwrap(theta1 - phi, previous[1]);
  const double z = (ip.K - cams.side.K0) * cams.side.pixel_size;
  return Vec3(q1, q2, r.d1 - z);
}

}  // namespace vservo
