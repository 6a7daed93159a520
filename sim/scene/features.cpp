#include "sim/scene/features.hpp"

#include <cmath>
#include <numbers>

namespace vservo {

ScenePoint in_world(const Pose& world_T_frame, const ScenePoint& f) { return {world_T_frame * f.p}; }

SceneSegment in_world(const Pose& world_T_frame, const SceneSegment& f) {
  return {world_T_frame * f.a, world_T_frame * f.b};
}

SceneLine in_world(const Pose& world_T_frame, const SceneLine& f) {
  return {world_T_frame * f.point, world_T_frame.linear() * f.direction};
}

ImagePoint project(const PinholeCamera& cam, const ScenePoint& world) {
  return project(cam, world.p);
}

ImageSegment project(const PinholeCamera& cam, const SceneSegment& world) {
  return image_segment(project(cam, world.a), project(cam, world.b));
}

ImageSegment image_segment(const ImagePoint& a, const ImagePoint& b) {
  ImageSegment s;
  s.a = a;
  s.b = b;
  const Eigen::Vector2d d = s.b.px - s.a.px;
  s.centre = 0.5 * (s.a.px + s.b.px);
  s.length = d.norm();
  s.angle = std::atan2(d.y(), d.x());
  s.visible = s.a.visible && s.b.visible;
  return s;
}

ImageLine project(const PinholeCamera& cam, const SceneLine& world) {
  const Eigen::Vector3d p = to_camera(cam, world.point);
  const Eigen::Vector3d d = cam.world_T_camera.linear().transpose() * world.direction;
  ImageLine line;
  // an infinite line reaches in front of the camera unless it runs at a constant depth <= near
  if (d.z() == 0.0 && !(p.z() > cam.near)) return line;
  // the plane through the optical centre and the line, n . (x, y, 1) = 0 in normalised
  // coordinates; in pixels (u, v, 1) = K (x, y, 1), so the pixel line is K^-T n
  const Eigen::Vector3d n = p.cross(d);
  if (n.norm() <= 1e-12 * p.norm() * d.norm()) {
    line.why = Visibility::degenerate;
    return line;
  }
  const PinholeIntrinsics& k = cam.k;
  Eigen::Matrix3d K;
  K << k.fx, k.skew, k.cx, 0.0, k.fy, k.cy, 0.0, 0.0, 1.0;
  Eigen::Vector3d l = K.transpose().triangularView<Eigen::Lower>().solve(n);
  l /= l.head<2>().norm();
  if (-l.z() < 0.0) l = -l;  // rho = -l.z() >= 0
  line.rho = -l.z();
  line.theta = std::atan2(l.y(), l.x());
  if (line.theta == -std::numbers::pi) line.theta = std::numbers::pi;
  // seen when the image corners are not all on one side of the line
  int above = 0;
  for (const double u : {0.0, static_cast<double>(k.width)})
    for (const double v : {0.0, static_cast<double>(k.height)})
      above += l.x() * u + l.y() * v + l.z() > 0.0 ? 1 : 0;
  line.visible = above != 0 && above != 4;
  line.why = line.visible ? Visibility::seen : Visibility::outside;
  return line;
}

}  // namespace vservo
