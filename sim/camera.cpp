#include "sim/camera.hpp"

#include <cmath>

namespace vservo {

double quantise(double pixels, Rounding rounding) {
  // Truncation through an integer is exact for any image size and avoids a libm call. Past
  // 2^62 px (a diverging arm) a double is already whole, and the cast would overflow.
  constexpr double kWhole = 4.6e18;
  if (!(std::abs(pixels) < kWhole)) return pixels;
  const double t = static_cast<double>(static_cast<long long>(pixels));
  if (rounding == Rounding::floor) return t > pixels ? t - 1.0 : t;
  const double frac = pixels - t;
  return frac >= 0.5 ? t + 1.0 : (frac <= -0.5 ? t - 1.0 : t);
}

ImagePoints project(const Cameras& cams, const JointOrigins& o, const ImagePoints* noise) {
  const OverheadCamera& c1 = cams.overhead;
  const SideCamera& c2 = cams.side;
  const double inv_p = 1.0 / c1.pixel_size;
  static const ImagePoints kNone{};
  const ImagePoints& n = noise ? *noise : kNone;
  ImagePoints ip;
  ip.I1 = c1.I0 + quantise(o.O1.x() * inv_p + n.I1, c1.rounding);
  ip.J1 = c1.J0 + quantise(o.O1.y() * inv_p + n.J1, c1.rounding);
  ip.I2 = c1.I0 + quantise(o.O2.x() * inv_p + n.I2, c1.rounding);
  ip.J2 = c1.J0 + quantise(o.O2.y() * inv_p + n.J2, c1.rounding);
  ip.K = c2.K0 + quantise(o.O3.z() / c2.pixel_size + n.K, c2.rounding);
  return ip;
}

}  // namespace vservo
