#include "sim/vision/feature_vision.hpp"

#include <stdexcept>

#include "sim/camera/pinhole_model.hpp"

namespace vservo {

namespace {

// (robot at q, frame) => the frame's world pose; a frame needs a robot
Pose frame_in_world(const RobotModel* robot, RobotData* data, const JointVec& q, int frame) {
  if (!robot || !data)
    throw std::invalid_argument("feature vision: robot frame " + std::to_string(frame) +
                                " without a robot");
  return robot->frame_pose(*data, q, frame);
}

Pose mount_pose(const CameraMount& mount, const RobotModel* robot, RobotData* data, const JointVec& q) {
  return mount.frame >= 0 ? frame_in_world(robot, data, q, mount.frame) * mount.frame_T_camera
                          : mount.frame_T_camera;
}

// One camera's view for one capture: the model, where it is, the digitisation and the noise.
struct View {
  const CameraModel& model;
  const CameraSpec& spec;
  Pose world_T_camera;
  Pose camera_T_world;
  Rng* rng;  // null: no noise

  // world point => camera-frame point => analog pixel (+ noise, u then v) => visibility on
  // that pixel => digitised
  ImagePoint point(const Eigen::Vector3d& p_world) const {
    ImagePoint ip = model.project(camera_T_world * p_world);
    if (rng) {
      ip.px.x() += rng->clipped_normal(spec.noise_sigma, spec.noise_max);
      ip.px.y() += rng->clipped_normal(spec.noise_sigma, spec.noise_max);
      if (ip.why != Visibility::behind) {
        const bool inside = ip.px.x() >= 0.0 && ip.px.x() < model.width() && ip.px.y() >= 0.0 &&
                            ip.px.y() < model.height();
        ip.visible = inside;
        ip.why = inside ? Visibility::seen : Visibility::outside;
      }
    }
    if (spec.digitise && ip.why != Visibility::behind)
      ip.px = {quantise(ip.px.x(), spec.rounding), quantise(ip.px.y(), spec.rounding)};
    return ip;
  }

  FeatureImage image(const ScenePoint& f) const {
    const ImagePoint ip = point(f.p);
    return {{ip.px.x(), ip.px.y(), 0.0, 0.0}, 2, ip.depth, ip.visible, ip.why};
  }

  FeatureImage image(const SceneSegment& f) const {
    const ImagePoint a = point(f.a);  // a's draws before b's
    const ImagePoint b = point(f.b);
    const ImageSegment s = image_segment(a, b);
    const Visibility why = !a.visible ? a.why : b.why;
    // the centre's Z: depth is affine in the point for both models
    return {{s.centre.x(), s.centre.y(), s.length, s.angle}, 4, 0.5 * (a.depth + b.depth),
            s.visible, why};
  }

  // pinhole only (the constructor checks): the undistorted line, no noise, not digitised
  FeatureImage image(const SceneLine& f) const {
    const auto& pm = static_cast<const PinholeModel&>(model);
    PinholeCamera cam;
    cam.k = pm.intrinsics();
    cam.near = pm.near();
    cam.world_T_camera = world_T_camera;
    const ImageLine l = project(cam, f);
    return {{l.rho, l.theta, 0.0, 0.0}, 2, 0.0, l.visible, l.why};
  }
};

void image(const View& view, const std::vector<SceneFeature>& scene, const RobotModel* robot,
           RobotData* data, const JointVec& q, double t, CameraImage& out) {
  if (out.size() != scene.size()) out.resize(scene.size());
  int posed = -1;  // the robot frame whose pose `frame_pose` holds: marks on one frame share it
  Pose frame_pose = Pose::Identity();
  for (std::size_t i = 0; i < scene.size(); ++i) {
    const SceneFeature& f = scene[i];
    if (f.frame >= 0 && f.frame != posed) {
      frame_pose = frame_in_world(robot, data, q, f.frame);
      posed = f.frame;
    }
    const Pose world_T_f = f.frame >= 0 ? frame_pose : f.target.at(t);
    out[i] = std::visit([&](const auto& shape) { return view.image(in_world(world_T_f, shape)); },
                        f.shape);
  }
}

View make_view(const CameraModel& model, const CameraMount& mount, const CameraSpec& spec,
               const RobotModel* robot, RobotData* data, const JointVec& q, Rng* rng) {
  const Pose world_T_camera = mount_pose(mount, robot, data, q);
  // the inverse as to_camera() takes it: a pinhole model sees what project(PinholeCamera) sees
  return {model, spec, world_T_camera, world_T_camera.inverse(Eigen::Isometry), rng};
}

}  // namespace

Pose Target::at(double t) const {
  Pose p = pose0;
  p.translation() += velocity * t;
  const double w = angular_velocity.norm();
  if (w > 0.0)
    p.linear() = Eigen::AngleAxisd(w * t, angular_velocity / w).toRotationMatrix() * pose0.linear();
  return p;
}

FeatureVision::FeatureVision(std::vector<CameraSpec> cameras, std::vector<SceneFeature> scene)
    : cameras_(std::move(cameras)), scene_(std::move(scene)) {
  for (const SceneFeature& f : scene_)
    if (f.frame < -1)
      throw std::invalid_argument("feature vision: feature '" + f.name + "' has frame " +
                                  std::to_string(f.frame));
  for (const CameraSpec& c : cameras_) {
    const std::string what = "feature vision: camera '" + c.name + "'";
    if (!c.nominal || !c.actual) throw std::invalid_argument(what + " has no model");
    if (c.mount_nominal.frame < -1 || c.mount_actual.frame < -1)
      throw std::invalid_argument(what + " is mounted on frame < -1");
    if (!(c.noise_sigma >= 0.0) || !(c.noise_max >= 0.0))
      throw std::invalid_argument(what + " has a negative noise");
    for (const SceneFeature& f : scene_) {
      if (!std::holds_alternative<SceneLine>(f.shape)) continue;
      if (!dynamic_cast<const PinholeModel*>(c.nominal.get()) ||
          !dynamic_cast<const PinholeModel*>(c.actual.get()))
        throw std::invalid_argument(what + " is not a pinhole camera: it cannot see line '" +
                                    f.name + "'");
    }
  }
}

void FeatureVision::capture(int c, const RobotModel* robot, RobotData* data, const JointVec& q,
                            double t, Rng& rng, CameraImage& out) const {
  const CameraSpec& s = cameras_.at(static_cast<std::size_t>(c));
  const View view = make_view(*s.actual, s.mount_actual, s, robot, data, q,
                              s.noise_sigma > 0.0 ? &rng : nullptr);
  image(view, scene_, robot, data, q, t, out);
}

void FeatureVision::desired(int c, const RobotModel* robot, RobotData* data, const JointVec& q_des,
                            double t, CameraImage& out) const {
  const CameraSpec& s = cameras_.at(static_cast<std::size_t>(c));
  image(make_view(*s.nominal, s.mount_nominal, s, robot, data, q_des, nullptr), scene_, robot,
        data, q_des, t, out);
}

void FeatureVision::image_from(int c, const Pose& camera_T_frame, CameraImage& out) const {
  CameraSpec analog = cameras_.at(static_cast<std::size_t>(c));
  analog.digitise = false;
  const View view{*analog.nominal, analog, camera_T_frame.inverse(Eigen::Isometry), camera_T_frame, nullptr};
  if (out.size() != scene_.size()) out.resize(scene_.size());
  for (std::size_t i = 0; i < scene_.size(); ++i)
    out[i] = std::visit([&](const auto& shape) { return view.image(shape); }, scene_[i].shape);
}

Pose FeatureVision::camera_pose(int c, const RobotModel* robot, RobotData* data, const JointVec& q,
                                bool actual) const {
  const CameraSpec& s = cameras_.at(static_cast<std::size_t>(c));
  return mount_pose(actual ? s.mount_actual : s.mount_nominal, robot, data, q);
}

Pose FeatureVision::feature_frame_pose(int f, const RobotModel* robot, RobotData* data,
                                       const JointVec& q, double t) const {
  const SceneFeature& sf = scene_.at(static_cast<std::size_t>(f));
  return sf.frame >= 0 ? frame_in_world(robot, data, q, sf.frame) : sf.target.at(t);
}

}  // namespace vservo
