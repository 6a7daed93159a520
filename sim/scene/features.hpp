#pragma once
// Marks and targets in 3-D, and what a pinhole camera sees of them (docs/cameras.md).
// Each is given in the frame it is attached to (a robot frame, or the world); in_world() takes
// that frame's pose and gives world coordinates, which the projections expect.

#include <Eigen/Core>

#include "sim/camera/pinhole.hpp"

namespace vservo {

struct ScenePoint {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();  // m
};

struct SceneSegment {
  Eigen::Vector3d a = Eigen::Vector3d::Zero(), b = Eigen::Vector3d::Zero();  // end points, m
};

// An infinite line: a point on it (m) and a direction (any non-zero length).
struct SceneLine {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();
};

ScenePoint in_world(const Pose& world_T_frame, const ScenePoint& f);
SceneSegment in_world(const Pose& world_T_frame, const SceneSegment& f);
SceneLine in_world(const Pose& world_T_frame, const SceneLine& f);

ImagePoint project(const PinholeCamera& cam, const ScenePoint& world);

// A segment's image: from its end points' pixels (digitised when the camera digitises).
struct ImageSegment {
  ImagePoint a, b;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  // (a + b) / 2, px
  double length = 0.0;                               // |b - a|, px
  double angle = 0.0;                                // atan2 of b - a (v down), rad, (-pi, pi]
  bool visible = false;                              // both ends seen
};
ImageSegment project(const PinholeCamera& cam, const SceneSegment& world);
// (end points' images) => the segment's image (centre, length, angle, visible as above)
ImageSegment image_segment(const ImagePoint& a, const ImagePoint& b);

// An infinite line's image, u cos(theta) + v sin(theta) = rho in pixels (as ViSP's vpLine),
// rho >= 0, theta in (-pi, pi]. Undistorted pinhole only: the lens distortion and the
// digitisation of the camera are ignored (it is the line of the undistorted image).
struct ImageLine {
  double rho = 0.0;    // px
  double theta = 0.0;  // rad
  bool visible = false;
  // behind: no point of the line is deeper than near; degenerate: through the optical
  // centre; outside: the image line misses [0, width) x [0, height)
  Visibility why = Visibility::behind;
};
ImageLine project(const PinholeCamera& cam, const SceneLine& world);

// Depth from a segment's image length, for a segment parallel to the image plane (its image
// length is f L / Z exactly): eta = l / l_org, Z = z_org / eta, where l_org was measured at
// the calibration depth z_org.
struct SegmentDepth {
  double l_org = 0.0;  // px
  double z_org = 0.0;  // m
  double eta(double length) const { return length / l_org; }
  double depth(double length) const { return z_org / eta(length); }
};

}  // namespace vservo
