#pragma once
// Pinhole camera with Brown-Conrady lens distortion (OpenCV's model), digitised through
// quantise() (docs/cameras.md). Camera frame: z forward along the optical axis, x right, y down
// (OpenCV / ViSP). Pixel coordinates: (u, v) = (column, row), origin at the top-left corner of
// the top-left pixel, so pixel (i, j) covers [i, i+1) x [j, j+1) and the image is
// [0, width) x [0, height).

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sim/camera.hpp"
#include "sim/robot/robot.hpp"

namespace vservo {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix23d = Eigen::Matrix<double, 2, 3>;
using Matrix26d = Eigen::Matrix<double, 2, 6>;

struct PinholeIntrinsics {
  double fx = 800.0, fy = 800.0;  // focal lengths, px
  double cx = 320.0, cy = 240.0;  // principal point, px
  double skew = 0.0;              // px: u = fx x + skew y + cx
  int width = 640, height = 480;  // px
  double k1 = 0.0, k2 = 0.0, k3 = 0.0;  // radial (of r^2, r^4, r^6; r normalised)
  double p1 = 0.0, p2 = 0.0;            // tangential
};

struct PinholeCamera {
  PinholeIntrinsics k;
  Pose world_T_camera = Pose::Identity();  // x_world = world_T_camera * x_camera, m
  double near = 1e-3;                      // m: a point at depth Z <= near is behind
  Rounding rounding = Rounding::nearest;   // digitisation, when `digitise`
  bool digitise = false;                   // false: analog (sub-pixel) coordinates
};

enum class Visibility {
  seen,
  behind,      // depth <= near (for a line: no part of it in front of the camera)
  outside,     // the pixel is outside [0, width) x [0, height) (a line: misses the image)
  degenerate,  // lines only: the line passes through the optical centre, its image a point
};

struct ImagePoint {
  Eigen::Vector2d px = Eigen::Vector2d::Zero();  // (u, v), px; meaningless when behind
  double depth = 0.0;                            // Z in the camera frame, m
  bool visible = false;
  Visibility why = Visibility::behind;
};

// camera-frame point (m) => normalised image point (X/Z, Y/Z); Z must be non-zero
Eigen::Vector2d normalised(const Eigen::Vector3d& p_camera);

// undistorted normalised point => distorted normalised point (OpenCV's formula):
//   r^2 = x^2 + y^2, radial = 1 + k1 r^2 + k2 r^4 + k3 r^6
//   x_d = x radial + 2 p1 x y + p2 (r^2 + 2 x^2),  y_d = y radial + p1 (r^2 + 2 y^2) + 2 p2 x y
Eigen::Vector2d distort(const PinholeIntrinsics& k, const Eigen::Vector2d& x);
// d x_d / d x (2 x 2)
Eigen::Matrix2d distortion_jacobian(const PinholeIntrinsics& k, const Eigen::Vector2d& x);

// The radius (normalised) below which the radial map r -> r (1 + k1 r^2 + k2 r^4 + k3 r^6) has
// a slope of at least 1/2 at every r: the documented domain of undistort() (infinity if the
// slope never falls that low). docs/cameras.md.
double undistortion_radius(const PinholeIntrinsics& k);
// distorted normalised point => undistorted: Newton's method on distort(x) = x_d from x = x_d,
// with halved steps while the residual does not decrease. Within the domain (|x| below
// undistortion_radius, |p1|, |p2| <= 0.01) it converges to 1e-12.
Eigen::Vector2d undistort(const PinholeIntrinsics& k, const Eigen::Vector2d& x_d);

// distorted normalised point => pixel (u, v), and back (affine; no distortion involved)
Eigen::Vector2d pixel_from_normalised(const PinholeIntrinsics& k, const Eigen::Vector2d& x_d);
Eigen::Vector2d normalised_from_pixel(const PinholeIntrinsics& k, const Eigen::Vector2d& px);

// world point (m) => camera-frame point (m)
Eigen::Vector3d to_camera(const PinholeCamera& cam, const Eigen::Vector3d& p_world);

// (intrinsics, near plane) camera-frame point => analog pixel, depth and whether it is seen
ImagePoint project_analog(const PinholeIntrinsics& k, double near, const Eigen::Vector3d& p_camera);

// world point => pixel, depth and whether it is seen (visibility on the analog pixel; the
// pixel is then digitised when cam.digitise)
ImagePoint project(const PinholeCamera& cam, const Eigen::Vector3d& p_world);

// d (u, v) / d p_camera of the analog distorted pixel (2 x 3, px/m)
Matrix23d pixel_jacobian(const PinholeIntrinsics& k, const Eigen::Vector3d& p_camera);

// [w]x: [w]x p = w x p
Eigen::Matrix3d cross_matrix(const Eigen::Vector3d& w);

// Interaction matrix of a normalised point (x, y) at depth Z for the camera twist (v, w) in the
// camera frame, d(x, y)/dt = L (v, w) (Chaumette & Hutchinson 2006, eq. 11)
Matrix26d interaction_matrix(double x, double y, double Z);

// d (u, v) / d (v, w) of a fixed world point's distorted pixel for the camera twist (v, w) in
// the camera frame (px per m, px per rad)
Matrix26d pixel_twist_jacobian(const PinholeIntrinsics& k, const Eigen::Vector3d& p_camera);

// A calibration error: the true camera is the nominal one with these offsets.
struct CameraOffsets {
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;                // px
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();       // m, nominal camera frame
  Eigen::Vector3d rotation = Eigen::Vector3d::Zero();          // rotation vector, rad, same
};
// true world_T_camera = nominal world_T_camera * (translation, exp(rotation))
PinholeCamera with_offsets(const PinholeCamera& nominal, const CameraOffsets& d);

struct StereoRig {
  PinholeCamera left, right;
};
// Two cameras at -b/2 and +b/2 along the rig's x axis, each turned towards the other by
// `vergence` (rad) about its y axis. Rig frame: camera axes, midpoint of the baseline at its
// origin, and world_T_target's origin at `distance` (m) along its z; the rig's axes are the
// target frame's. The optical axes cross at b / (2 tan vergence) from the midpoint:
// fixation_vergence(b, distance) makes them cross at the target.
StereoRig stereo_rig(double baseline, double vergence, double distance, const PinholeIntrinsics& k,
                     const Pose& world_T_target = Pose::Identity());
double fixation_vergence(double baseline, double distance);
// A baseline error as a stereo calibration has it (the right camera given relative to the
// left): the right camera moved by `delta` (m) along the line from the left camera's centre.
StereoRig with_baseline_offset(const StereoRig& nominal, double delta);

}  // namespace vservo
