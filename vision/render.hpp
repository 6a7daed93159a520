#pragma once
// Synthetic camera images of the SCARA arm and the measurement of the marks from their pixels
// (docs/model.md, section 3). The analytic camera model is I = I0 + Q(x/p), J = J0 + Q(y/p),
// K = K0 + Q(z/p2); here the same projection is drawn into 8-bit grey images (OpenCV core +
// imgproc only) and the marks are found again by thresholding and image moments, so that a
// run can be driven by what a real tracker would extract (blur, noise, lens distortion).
//
// Pixel conventions (the analytic model's, without quantisation):
//   overhead: pixel (u, v) (column, row) has its centre at x = (u - I0) p, y = (v - J0) p;
//   side:     row k has its centre at z = (k - K0) p2 (the row index grows with z); the
//             prismatic cylinder is drawn vertically, centred on the image's middle column.
// A perfect extraction therefore returns I = I0 + x/p, J = J0 + y/p, K = K0 + z/p2 un-quantised.

#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <string>

#include "sim/camera.hpp"
#include "sim/kinematics.hpp"
#include "sim/model.hpp"

namespace vservo::vision {

inline constexpr int kMaxImageSide = 16384;  // px, either side of a rendered image

struct RenderConfig {  // every length in metres of object space, unless px
  int overhead_width = 2048, overhead_height = 2048;  // px
  int side_width = 256, side_height = 2048;           // px
  double marker_radius = 0.015;                       // white discs at O1 and O2, m
  double link_width = 0.02;         // links drawn as grey bars base->O1->O2, m (0: none)
  double cylinder_diameter = 0.04;  // side view: the prismatic cylinder, m
  double ring_width = 0.004;        // side view: the ring mark, centred at z(O3), m
  double blur_sigma = 0.0;          // Gaussian blur, px (0: none)
  double pixel_noise = 0.0;         // sigma of additive grey-level noise (0..255 scale)
  // Radial distortion about the image centre ((width-1)/2, (height-1)/2):
  // x_d = x_u (1 + k1 r^2 + k2 r^4), r = |x_u| / f, f = distance / pixel_size in px
  // (distance 1 m overhead, 0.5 m side: docs/model.md, section 3).
  double k1 = 0.0, k2 = 0.0;
};

// Grey levels of the drawing.
inline constexpr double kBackgroundLevel = 0.0;
inline constexpr double kGreyLevel = 100.0;   // links, base, joint caps, cylinder
inline constexpr double kWhiteLevel = 255.0;  // marks

// Camera-to-object distances that give the focal length of the distortion model, m.
inline constexpr double kOverheadDistance = 1.0;
inline constexpr double kSideDistance = 0.5;

// Full 8-bit grey images (CV_8UC1; for video and snapshots): background 0, links, base and
// joint caps grey (100), marks white (255), anti-aliased, with blur, noise and distortion as
// configured. Each joint (base, O1, O2) is drawn as a grey cap of radius marker_radius +
// link_width / 2 under its mark, so a mark is surrounded by grey on every side.
// Throws std::invalid_argument if check(cfg) fails.
cv::Mat render_overhead(const Cameras& cams, const RenderConfig& cfg, const Robot& robot,
                        const JointOrigins& o, std::uint64_t noise_seed);
cv::Mat render_side(const Cameras& cams, const RenderConfig& cfg, const Robot& robot,
                    const JointOrigins& o, std::uint64_t noise_seed);

// The measurement from pixels. With `predicted` (e.g. the previous frame's measurement) only
// windows around the predicted marks are rendered and searched (a tracker's search windows;
// a window grows, up to the whole image, while its mark is missing or touches its border);
// with null the whole images are rendered and searched (O1 is told from O2 by the link that
// joins it to the base axis, else by its distance a1 / p from it). Inside a window: threshold
// midway between grey and white, take the mark's connected component, grow it by the blur's
// reach, and return the centroid of the grey-level weights clamp((g - 100) / 155, 0, 1) over
// it (sub-pixel; linear in the drawn coverage where a mark lies on grey: the discs everywhere,
// the ring along its measured top and bottom edges). Marks are drawn 8x supersampled, so a
// noiseless extraction is within ~0.015 px of the analytic value. The result does not depend
// on the window: windowed and whole-image measurements agree exactly (noise and blur too).
// Throws std::runtime_error naming the mark and where it was looked for when a mark cannot be
// found (or lies partly outside its image); std::invalid_argument for a bad config or a
// non-finite prediction.
ImagePoints measure_rendered(const Cameras& cams, const RenderConfig& cfg, const Robot& robot,
                             const JointOrigins& o, const ImagePoints* predicted,
                             std::uint64_t noise_seed);

// Validates a RenderConfig on its own: "" or a message naming the field
// (e.g. "overhead_width must be > 0", "k1 must be within [-1, 1]").
std::string check(const RenderConfig& cfg);

// Validates it against the cameras and the robot: "" or a message saying what does not fit
// (marks too small in pixels, the arm's reach or the prismatic stroke outside an image).
// Includes check(cfg). (An off-centre base axis, e.g. I0 = J0 = 512 px at p = 1 mm/px, does not fit
// the 0.8 m reach in a 2048 px image; I0 = J0 = 1024 does.)
std::string check(const RenderConfig& cfg, const Cameras& cams, const Robot& robot);

// The engine's PixelMeasurement (sim/camera.hpp) for these cameras, rendering and robot (the
// robot the controller knows: d1 places the cylinder, a1 tells O1 from O2).
std::shared_ptr<const PixelMeasurement> make_pixel_measurement(const Cameras& cams,
                                                               const RenderConfig& cfg,
                                                               const Robot& robot);

}  // namespace vservo::vision
