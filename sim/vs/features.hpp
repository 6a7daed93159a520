#pragma once
// Visual features of the classical schemes (docs/visual-servoing.md): each a value computed
// from camera-frame geometry, and its analytic interaction matrix L, ds/dt = L (v, w), for the
// camera twist (v, w) in the camera frame with the scene fixed (Chaumette & Hutchinson 2006;
// ViSP's vpFeature* classes). The laws (sim/control/visual_servo.*) build the geometry from
// the delivered images and a pose estimate; the tests build it from a known pose and check L
// against finite differences.
//
// Camera frame: z forward along the optical axis, x right, y down. Normalised image
// coordinates (x, y) = (X / Z, Y / Z). Angles in rad, lengths in m or normalised units.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace vservo::vs {

using Vec6 = Eigen::Matrix<double, 6, 1>;  // a twist (v, w): m/s, rad/s; or a pose (t, theta u)
using Mat6 = Eigen::Matrix<double, 6, 6>;
using L2 = Eigen::Matrix<double, 2, 6>;
using L3 = Eigen::Matrix<double, 3, 6>;
using L4 = Eigen::Matrix<double, 4, 6>;
using L6 = Eigen::Matrix<double, 6, 6>;
using Pose3 = Eigen::Isometry3d;  // a_T_b: x_a = a_T_b * x_b

// theta u of a rotation: angle in [0, pi], u the unit axis (zero vector for the identity).
Eigen::Vector3d theta_u(const Eigen::Matrix3d& R);
// The rotation exp([theta u]x).
Eigen::Matrix3d rotation(const Eigen::Vector3d& theta_u);
// (t, theta u) => the pose; and back.
Pose3 pose(const Eigen::Vector3d& t, const Eigen::Vector3d& theta_u);
Vec6 pose_vector(const Pose3& T);
// d(theta u)/dt for s = theta u of c*_R_c when the camera turns at w (camera frame):
// ds/dt = Lw w (Malis' L_theta_u). With c*_R_c(t + dt) = c*_R_c exp([w dt]x) the middle term
// of Lw is + (theta/2) [u]x (features.cpp; checked by finite differences).
Eigen::Matrix3d theta_u_interaction(const Eigen::Vector3d& theta_u);

// Image point: s = (x, y). L at depth Z > 0.
Eigen::Vector2d point_value(const Eigen::Vector3d& P);
L2 point_interaction(double x, double y, double Z);

// Image line: the image of a 3-D line (a point P0 on it and a direction d, camera frame) is
// x cos(theta) + y sin(theta) = rho in normalised coordinates, with ViSP's convention for the
// sign (rho may be negative; theta in (-pi, pi], continuous along a path: line_value picks the
// (rho, theta) pair nearest theta_hint, of the two that describe the same line).
// A plane A X + B Y + C Z + D = 0 through the 3-D line, not through the optical centre (D != 0),
// carries the depth L needs: 1/Z = (A x + B y + C) / (-D) along the line's image.
struct Plane {
  double A = 0.0, B = 0.0, C = 0.0, D = 0.0;
};
// Throws std::invalid_argument when the image is not a line (the line through the optical
// centre, or in a plane parallel to the image plane through it).
Eigen::Vector2d line_value(const Eigen::Vector3d& P0, const Eigen::Vector3d& d, double theta_hint = 0.0);
// A plane through the 3-D line that does not contain the optical centre (throws
// std::invalid_argument if the line passes through it).
Plane line_plane(const Eigen::Vector3d& P0, const Eigen::Vector3d& d);
L2 line_interaction(double rho, double theta, const Plane& plane);

// Segment: s = (xc, yc, l, alpha) of the image of end points P1, P2: the centre of the two
// normalised image points, their distance, and alpha = atan2(y2 - y1, x2 - x1).
Eigen::Vector4d segment_value(const Eigen::Vector3d& P1, const Eigen::Vector3d& P2);
// From the end points' normalised images and depths (distinct images: l > 0).
L4 segment_interaction(double x1, double y1, double Z1, double x2, double y2, double Z2);

// 3-D point in the camera frame: s = P. L = [-I, [P]x].
L3 point3d_interaction(const Eigen::Vector3d& P);

// Pose, translation part, two variants; rotation part always theta u of c*_R_c (s* = 0):
//   camera_to_target:    s = c_t_o, s* = c*_t_o;  L = [-I, [c_t_o]x ; 0, Lw]
//   desired_to_current:  s = c*_t_c, s* = 0;      L = [c*_R_c, 0 ; 0, Lw]  (straight camera path)
enum class PoseTranslation { camera_to_target, desired_to_current };
// (c_T_o current, c*_T_o desired) => s (6)
Vec6 pose_value(PoseTranslation kind, const Pose3& c_T_o, const Pose3& cd_T_o);
Vec6 pose_desired(PoseTranslation kind, const Pose3& cd_T_o);
L6 pose_interaction(PoseTranslation kind, const Pose3& c_T_o, const Pose3& cd_T_o);

// 2.5D (Malis): s = (x, y, log(Z / Z*), theta u of c*_R_c) of a reference point at P (camera
// frame) whose desired depth is Z*; s* = (x*, y*, 0, 0).
Vec6 hybrid_value(const Eigen::Vector3d& P, double Z_des, const Eigen::Matrix3d& cd_R_c);
L6 hybrid_interaction(double x, double y, double Z, const Eigen::Vector3d& theta_u_cd_c);

// The angle a - b wrapped into (-pi, pi].
double angle_difference(double a, double b);

}  // namespace vservo::vs
