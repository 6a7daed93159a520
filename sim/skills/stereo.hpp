#pragma once
// Stereo geometry of the positioning skills (Hager 1997, docs/stereo-skills.md): two calibrated
// cameras, the normalised projection of world points and its Jacobian, the triangulation of
// a point from its two images, image lines through two image points, and the velocity a
// screw about a centre gives a point. Everything in world (robot base) coordinates; image
// quantities in normalised coordinates (pixels through the camera's intrinsics, undistorted).

#include <Eigen/Core>

namespace vservo::skills {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Mat23 = Eigen::Matrix<double, 2, 3>;
using Mat36 = Eigen::Matrix<double, 3, 6>;
using Vec6 = Eigen::Matrix<double, 6, 1>;  // a screw (v, w): v the velocity of the centre O (m/s), w (rad/s), world axes

// One camera as the skills see it: camera_R_world (its rows are the camera's x, y, z axes in
// world coordinates) and the centre of projection c (world, m).
struct StereoCamera {
  Mat3 R = Mat3::Identity();
  Vec3 c = Vec3::Zero();
};

struct StereoRig2 {
  StereoCamera cam[2];  // 0 left, 1 right
};

// World point => normalised image point (x, y) = (X / Z, Y / Z) of X = R (P - c); Z must be
// non-zero.
Vec2 project(const StereoCamera& cam, const Vec3& P);
// d(x, y)/dP (2 x 3, 1/m) = (1 / Z) [r_x - x r_z; r_y - y r_z] (r_* the rows of R).
Mat23 projection_jacobian(const StereoCamera& cam, const Vec3& P);

// The least-squares point whose projections are x0 (camera 0) and x1 (camera 1): each image
// point gives two planes through the camera's centre, [r_x - x r_z; r_y - y r_z] (P - c) = 0,
// and the four are solved together (Hager eqs. 17-21). Exact (to round-off) when x0, x1 are
// projections of one point. `ray_angle` (rad) is the angle between the two viewing lines at the
// point, in [0, pi/2]: 0 on the baseline, beyond the cameras (rays parallel) or between them
// (rays opposite), the singular set of stereo point projection.
struct Triangulation {
  Vec3 point = Vec3::Zero();
  double ray_angle = 0.0;
};
Triangulation triangulate(const StereoRig2& rig, const Vec2& x0, const Vec2& x1);

// The homogeneous image line through normalised points a then b: l = (a, 1) x (b, 1) scaled so
// that (l0, l1) is a unit vector; l . (p, 1) is the signed distance of p from the line
// (normalised units). Orientation: the direction a -> b fixes the sign.
Vec3 image_line(const Vec2& a, const Vec2& b);
// d l / d m of l = m / |(m0, m1)| (the normalisation, Hager eq. 41), m unnormalised.
Mat3 line_normalisation_jacobian(const Vec3& m);

// [a]x: [a]x b = a x b
Mat3 skew(const Vec3& a);

// The velocity of the point at world position X under the screw u = (v, w) about O:
// dX/dt = v + w x (X - O) = [I | -[X - O]x] u.
Mat36 screw_to_point(const Vec3& X_minus_O);

// The angle (rad) between the line through `point` with unit `direction` and the epipolar
// plane through `point` (the plane through both centres and the point): 0 when the line lies
// in an epipolar plane, the singular set of stereo line projection. A point on the baseline
// gives 0 too.
double epipolar_angle(const StereoRig2& rig, const Vec3& point, const Vec3& direction);

}  // namespace vservo::skills
