#pragma once
// Cameras as a list and the scene they look at: each camera (a projection model, a mount in the
// world or on a robot frame, timing, digitisation, image noise, nominal and true parameters)
// projects every scene feature (points, segments, lines attached to robot frames or to targets
// in the world) into an image with visibility per feature (docs/cameras.md). The engine's
// stage_measure captures the true images on the cameras' schedule and delivers them, with the
// desired images, in the Observation; estimators and laws read them there.

#include <array>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "sim/camera/camera_model.hpp"
#include "sim/model.hpp"
#include "sim/random.hpp"
#include "sim/scene/features.hpp"

namespace vservo {

// Where a camera is: fixed in the world, or on a robot frame (eye-in-hand).
struct CameraMount {
  int frame = -1;                          // the robot's frame index; -1: the world
  Pose frame_T_camera = Pose::Identity();  // x_frame = frame_T_camera * x_camera, m
};

struct CameraSpec {
  std::string name;
  std::shared_ptr<const CameraModel> nominal;  // what the controller knows
  std::shared_ptr<const CameraModel> actual;   // the true camera (calibration error)
  CameraMount mount_nominal, mount_actual;     // the true mount: the nominal one offset
  CameraTiming timing;                         // frame rate, latency (sim/model.hpp)
  bool digitise = false;                       // pixel coordinates rounded (`rounding`)
  Rounding rounding = Rounding::nearest;
  double noise_sigma = 0.0;                    // px, analog coordinates, before digitising
  double noise_max = 0.0;                      // px, |n| clipped here; 0 with sigma 0: none
};

// A target in the world: pose(t) = (p0 + v t, exp(w t) R0), v and w in world axes.
struct Target {
  Pose pose0 = Pose::Identity();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();          // m/s
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  // rad/s
  Pose at(double t) const;
};

struct SceneFeature {
  std::string name;
  std::variant<ScenePoint, SceneSegment, SceneLine> shape;  // in the frame it is attached to
  int frame = -1;  // the robot's frame index (a mark); -1: attached to `target`
  Target target;
};

// One feature as one camera sees it.
//   point:   value = (u, v) px
//   segment: value = (u, v) of the centre px, length px, angle rad (as ImageSegment)
//   line:    value = (rho px, theta rad) (as ImageLine)
struct FeatureImage {
  std::array<double, 4> value{};
  int size = 0;            // entries of value used: 2, 4 or 2
  double depth = 0.0;      // m: Z of the point, the segment's centre (camera frame); 0: line
  bool visible = false;
  Visibility why = Visibility::behind;
  bool operator==(const FeatureImage&) const = default;
};

using CameraImage = std::vector<FeatureImage>;  // one per scene feature, in scene order

class FeatureVision {
 public:
  FeatureVision(std::vector<CameraSpec> cameras, std::vector<SceneFeature> scene);
  const std::vector<CameraSpec>& cameras() const { return cameras_; }
  const std::vector<SceneFeature>& scene() const { return scene_; }

  // (the true robot at q or null, time t, camera c, noise from rng) => what camera c captures
  // (true camera, true mount, noise, digitisation). `out` is resized to the scene once.
  // Noise (noise_sigma > 0): one rng.clipped_normal(sigma, max) per pixel coordinate, in
  // scene order, a point's u then v, a segment's a.u, a.v, b.u, b.v, none for a line (lines
  // are analog and noise-free); drawn for features not seen too, so visibility never shifts
  // the stream. Lines: pinhole cameras only (the constructor throws std::invalid_argument),
  // undistorted (as ImageLine). A robot frame with a null robot: std::invalid_argument.
  void capture(int c, const RobotModel* robot, RobotData* data, const JointVec& q, double t,
               Rng& rng, CameraImage& out) const;
  // The image the controller wants to see: the nominal robot at q_des, the nominal camera and
  // mount, no noise, digitised like the true one.
  void desired(int c, const RobotModel* robot, RobotData* data, const JointVec& q_des, double t,
               CameraImage& out) const;
  // Camera c's nominal model, no noise, not digitised, seen from camera_T_frame: every scene
  // feature as if the frame it is attached to were at that pose (a visual servo's goal cd_T_o).
  void image_from(int c, const Pose& camera_T_frame, CameraImage& out) const;
  // (robot at q) => camera c's world pose: the true mount (actual) or the nominal one.
  Pose camera_pose(int c, const RobotModel* robot, RobotData* data, const JointVec& q, bool actual) const;
  // (robot at q, t) => the world pose of the frame scene feature f is attached to.
  Pose feature_frame_pose(int f, const RobotModel* robot, RobotData* data, const JointVec& q, double t) const;

 private:
  std::vector<CameraSpec> cameras_;
  std::vector<SceneFeature> scene_;
};

}  // namespace vservo
