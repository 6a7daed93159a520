#pragma once
// Scaled orthographic projection plus digitisation (docs/model.md, section 3; thesis eqs 4.16-4.22):
//   I = I0 + Q(x / p),  J = J0 + Q(y / p)   overhead camera, p = object-space pixel size
//   K = K0 + Q(z / p2)                      side camera

#include <cstdint>
#include <stdexcept>

#include "sim/kinematics.hpp"

namespace vservo {

// Digital image coordinates of the three marks, px (integers + the camera centre).
struct ImagePoints {
  double I1 = 0, J1 = 0;  // O1, overhead camera
  double I2 = 0, J2 = 0;  // O2, overhead camera
  double K = 0;           // ring mark (z of O3), side camera
  bool operator==(const ImagePoints&) const = default;
};

// A camera measurement from pixels, implemented outside the engine (vision/): it renders what
// the cameras see of the true joint origins and extracts the marks' image coordinates.
// The modelled system cannot go on (a mark lost from the image, an unreachable pose): the run
// stops with this reason and keeps what it has logged.
struct ModelFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct PixelMeasurement {
  virtual ~PixelMeasurement() = default;
  // (true origins, the last frame's marks or null, a per-frame noise seed) => marks, px
  virtual ImagePoints measure(const JointOrigins& origins, const ImagePoints* last,
                              std::uint64_t frame_seed) const = 0;
};

// analog coordinate in pixels => integer pixel (nearest: ties away from zero)
double quantise(double pixels, Rounding rounding);

// joint origins (m, B) => digital image coordinates (px); `noise` (px, optional) is added to
// the analog coordinates before digitisation
ImagePoints project(const Cameras& cams, const JointOrigins& o, const ImagePoints* noise = nullptr);

}  // namespace vservo
