#pragma once
// A point from a moving camera's viewing rays (Koch 2010, 2.3.6 and 3.2.2; docs/grasping.md):
// depth from the disparity of a sideways move, the back-projection of a pixel at a depth, the
// midpoint of the common perpendicular of two rays, and the point nearest to several rays in
// the least-squares sense (Hartley & Zisserman 12.2's midpoint method, generalised).

#include <Eigen/Core>

#include <vector>

#include "sim/robot/robot.hpp"

namespace vservo::rays {

using Vec3 = Eigen::Vector3d;

// A viewing ray in the world: the camera's centre and a unit direction.
struct Ray {
  Vec3 origin = Vec3::Zero();               // m
  Vec3 direction = Vec3::UnitZ();           // unit
};

// (camera's world pose, normalised image point (x, y) = (X/Z, Y/Z)) => the ray through it
Ray viewing_ray(const Pose& world_T_camera, const Eigen::Vector2d& normalised);

// Depth of a point from two views a baseline b apart along the image plane with the same
// orientation (rectified): Z = b f / d, the disparity d in px, f in px, b in m. d = 0: infinity.
double depth_from_disparity(double baseline, double focal_px, double disparity_px);

// (camera pose, normalised point, depth Z) => the world point at that depth on the ray
Vec3 back_project(const Pose& world_T_camera, const Eigen::Vector2d& normalised, double depth);

// The two rays' closest points and the midpoint between them; `parallel` when the directions
// are parallel to within 1e-12 (then the midpoint is the first ray's origin's projection).
struct Closest {
  Vec3 midpoint = Vec3::Zero();
  double gap = 0.0;     // m: the length of the common perpendicular
  bool parallel = false;
};
Closest closest_point(const Ray& a, const Ray& b);

// The point minimising the summed squared distances to the rays: sum (I - d d^T) (x - o) = 0.
// ok is false when the rays are (nearly) parallel: the 3 x 3 system's condition number above
// 1e12.
struct LeastSquares {
  Vec3 point = Vec3::Zero();
  double rms = 0.0;  // m: root mean square distance of the point to the rays
  bool ok = false;
};
LeastSquares least_squares_point(const std::vector<Ray>& rays);

// The angle between two rays' directions, rad in [0, pi]
double ray_angle(const Ray& a, const Ray& b);

}  // namespace vservo::rays
