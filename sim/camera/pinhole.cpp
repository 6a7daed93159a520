#include "sim/camera/pinhole.hpp"

#include <cmath>
#include <limits>

namespace vservo {

namespace {

// d (u, v) / d x_d: the affine part of the intrinsics
Eigen::Matrix2d affine(const PinholeIntrinsics& k) {
  Eigen::Matrix2d a;
  a << k.fx, k.skew, 0.0, k.fy;
  return a;
}

// d (X/Z, Y/Z) / d (X, Y, Z)
Matrix23d normalisation_jacobian(const Eigen::Vector3d& p) {
  const double iz = 1.0 / p.z();
  Matrix23d j;
  j << iz, 0.0, -p.x() * iz * iz, 0.0, iz, -p.y() * iz * iz;
  return j;
}

}  // namespace

Eigen::Matrix3d cross_matrix(const Eigen::Vector3d& w) {
  Eigen::Matrix3d m;
  m << 0.0, -w.z(), w.y(), w.z(), 0.0, -w.x(), -w.y(), w.x(), 0.0;
  return m;
}

Eigen::Vector2d normalised(const Eigen::Vector3d& p_camera) {
  return p_camera.head<2>() / p_camera.z();
}

Eigen::Vector2d distort(const PinholeIntrinsics& k, const Eigen::Vector2d& x) {
  const double x0 = x.x(), y0 = x.y();
  const double r2 = x0 * x0 + y0 * y0;
  const double radial = 1.0 + r2 * (k.k1 + r2 * (k.k2 + r2 * k.k3));
  return {x0 * radial + 2.0 * k.p1 * x0 * y0 + k.p2 * (r2 + 2.0 * x0 * x0),
          y0 * radial + k.p1 * (r2 + 2.0 * y0 * y0) + 2.0 * k.p2 * x0 * y0};
}

Eigen::Matrix2d distortion_jacobian(const PinholeIntrinsics& k, const Eigen::Vector2d& x) {
  const double x0 = x.x(), y0 = x.y();
  const double r2 = x0 * x0 + y0 * y0;
  const double radial = 1.0 + r2 * (k.k1 + r2 * (k.k2 + r2 * k.k3));
  // d radial / d r^2; d r^2 / dx = 2x
  const double dradial = k.k1 + r2 * (2.0 * k.k2 + 3.0 * r2 * k.k3);
  Eigen::Matrix2d j;
  j(0, 0) = radial + 2.0 * x0 * x0 * dradial + 2.0 * k.p1 * y0 + 6.0 * k.p2 * x0;
  j(0, 1) = 2.0 * x0 * y0 * dradial + 2.0 * k.p1 * x0 + 2.0 * k.p2 * y0;
  j(1, 0) = 2.0 * x0 * y0 * dradial + 2.0 * k.p1 * x0 + 2.0 * k.p2 * y0;
  j(1, 1) = radial + 2.0 * y0 * y0 * dradial + 6.0 * k.p1 * y0 + 2.0 * k.p2 * x0;
  return j;
}

double undistortion_radius(const PinholeIntrinsics& k) {
  // slope of r (1 + k1 s + k2 s^2 + k3 s^3), s = r^2, minus the 1/2 it must keep
  const auto margin = [&](double s) { return 0.5 + s * (3.0 * k.k1 + s * (5.0 * k.k2 + 7.0 * s * k.k3)); };
  // scan s up to 100 (r = 10, past any lens' field) for the first sign change, then bisect
  constexpr double kStep = 1e-3, kEnd = 100.0;
  double lo = 0.0;
  for (double hi = kStep; hi <= kEnd; lo = hi, hi += kStep) {
    if (margin(hi) > 0.0) continue;
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (lo + hi);
      (margin(mid) > 0.0 ? lo : hi) = mid;
    }
    return std::sqrt(lo);
  }
  return std::numeric_limits<double>::infinity();
}

Eigen::Vector2d undistort(const PinholeIntrinsics& k, const Eigen::Vector2d& x_d) {
  Eigen::Vector2d x = x_d;
  Eigen::Vector2d res = distort(k, x) - x_d;
  constexpr int kMaxIterations = 30;
  constexpr double kStepTol = 1e-16;  // a step this small no longer changes x above 1e-12
  for (int it = 0; it < kMaxIterations && res.squaredNorm() > 0.0; ++it) {
    const Eigen::Vector2d step = distortion_jacobian(k, x).partialPivLu().solve(res);
    // halve the step while the residual grows: keeps the iteration on the branch through x_d
    double t = 1.0;
    Eigen::Vector2d next = x - step, next_res = distort(k, next) - x_d;
    for (int h = 0; h < 30 && next_res.squaredNorm() > res.squaredNorm(); ++h) {
      t *= 0.5;
      next = x - t * step;
      next_res = distort(k, next) - x_d;
    }
    x = next;
    res = next_res;
    if (t * step.norm() <= kStepTol * (1.0 + x.norm())) break;
  }
  return x;
}

Eigen::Vector2d pixel_from_normalised(const PinholeIntrinsics& k, const Eigen::Vector2d& x_d) {
  return affine(k) * x_d + Eigen::Vector2d(k.cx, k.cy);
}

Eigen::Vector2d normalised_from_pixel(const PinholeIntrinsics& k, const Eigen::Vector2d& px) {
  const double y = (px.y() - k.cy) / k.fy;
  return {(px.x() - k.cx - k.skew * y) / k.fx, y};
}

Eigen::Vector3d to_camera(const PinholeCamera& cam, const Eigen::Vector3d& p_world) {
  return cam.world_T_camera.inverse(Eigen::Isometry) * p_world;
}

ImagePoint project_analog(const PinholeIntrinsics& k, double near, const Eigen::Vector3d& p) {
  ImagePoint ip;
  ip.depth = p.z();
  if (!(p.z() > near)) return ip;  // behind (NaN depth too)
  // without distortion coefficients distort() is the identity to the bit: skipped
  const bool lens = k.k1 != 0.0 || k.k2 != 0.0 || k.k3 != 0.0 || k.p1 != 0.0 || k.p2 != 0.0;
  ip.px = pixel_from_normalised(k, lens ? distort(k, normalised(p)) : normalised(p));
  const bool inside =
      ip.px.x() >= 0.0 && ip.px.x() < k.width && ip.px.y() >= 0.0 && ip.px.y() < k.height;
  ip.visible = inside;
  ip.why = inside ? Visibility::seen : Visibility::outside;
  return ip;
}

ImagePoint project(const PinholeCamera& cam, const Eigen::Vector3d& p_world) {
  ImagePoint ip = project_analog(cam.k, cam.near, to_camera(cam, p_world));
  if (cam.digitise && ip.why != Visibility::behind)
    ip.px = {quantise(ip.px.x(), cam.rounding), quantise(ip.px.y(), cam.rounding)};
  return ip;
}

Matrix23d pixel_jacobian(const PinholeIntrinsics& k, const Eigen::Vector3d& p_camera) {
  return affine(k) * distortion_jacobian(k, normalised(p_camera)) *
         normalisation_jacobian(p_camera);
}

Matrix26d interaction_matrix(double x, double y, double Z) {
  Matrix26d l;
  l << -1.0 / Z, 0.0, x / Z, x * y, -(1.0 + x * x), y,  //
      0.0, -1.0 / Z, y / Z, 1.0 + y * y, -x * y, -x;
  return l;
}

Matrix26d pixel_twist_jacobian(const PinholeIntrinsics& k, const Eigen::Vector3d& p_camera) {
  // a fixed point seen from a camera moving with (v, w): dP/dt = -v - w x P = -v + [P]x w
  Eigen::Matrix<double, 3, 6> dp;
  dp << -Eigen::Matrix3d::Identity(), cross_matrix(p_camera);
  return pixel_jacobian(k, p_camera) * dp;
}

PinholeCamera with_offsets(const PinholeCamera& nominal, const CameraOffsets& d) {
  PinholeCamera c = nominal;
  c.k.fx += d.fx;
  c.k.fy += d.fy;
  c.k.cx += d.cx;
  c.k.cy += d.cy;
  Pose delta = Pose::Identity();
  delta.translation() = d.translation;
  const double angle = d.rotation.norm();
  if (angle > 0.0) delta.linear() = Eigen::AngleAxisd(angle, d.rotation / angle).toRotationMatrix();
  c.world_T_camera = nominal.world_T_camera * delta;
  return c;
}

StereoRig stereo_rig(double baseline, double vergence, double distance, const PinholeIntrinsics& k,
                     const Pose& world_T_target) {
  Pose target_T_rig = Pose::Identity();
  target_T_rig.translation() = Eigen::Vector3d(0.0, 0.0, -distance);
  const auto camera = [&](double side) {  // side: -1 left, +1 right
    Pose rig_T_cam = Pose::Identity();
    rig_T_cam.translation() = Eigen::Vector3d(0.5 * side * baseline, 0.0, 0.0);
    // +y is down: a positive turn about y swings z towards +x, so the left camera turns by +v
    rig_T_cam.linear() = Eigen::AngleAxisd(-side * vergence, Eigen::Vector3d::UnitY()).toRotationMatrix();
    PinholeCamera c;
    c.k = k;
    c.world_T_camera = world_T_target * target_T_rig * rig_T_cam;
    return c;
  };
  return {camera(-1.0), camera(1.0)};
}

double fixation_vergence(double baseline, double distance) {
  return std::atan2(0.5 * baseline, distance);
}

StereoRig with_baseline_offset(const StereoRig& nominal, double delta) {
  StereoRig r = nominal;
  const Eigen::Vector3d l = nominal.left.world_T_camera.translation();
  const Eigen::Vector3d b = nominal.right.world_T_camera.translation() - l;
  r.right.world_T_camera.translation() += delta * b.normalized();
  return r;
}

}  // namespace vservo
