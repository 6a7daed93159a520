#pragma once
// Classical visual servoing (docs/visual-servoing.md): image-based (IBVS), position-based
// (PBVS) and 2.5D laws, v = -lambda L+ e, on a listed camera's delivered images, for a camera on
// a robot frame (eye-in-hand) or a fixed camera watching features on one (eye-to-hand). The
// scheme is the list of features: image points, lines, segments, 3-D points, the pose, the
// 2.5D set (sim/vs/features.hpp). The camera twist becomes a joint-velocity reference through
// the NOMINAL robot's Jacobian; a free body takes it as its velocity, an arm's inner joint loop
// tracks it through the dynamics.

#include <memory>
#include <string>
#include <vector>

#include "sim/control/law.hpp"
#include "sim/robot/robot.hpp"
#include "sim/vision/feature_vision.hpp"
#include "sim/vs/pose.hpp"

namespace vservo {

enum class ServoFeatureType { point, line, segment, point3d, pose, hybrid };

struct ServoFeature {
  ServoFeatureType type = ServoFeatureType::point;
  std::string name;   // the trace's columns s_NAME_*, sd_NAME_*, e_NAME_*
  int scene = -1;     // the scene feature (point, line, segment, point3d; hybrid: its point); pose: -1
  vs::PoseTranslation translation = vs::PoseTranslation::desired_to_current;  // pose only
  int rows() const;   // 2, 2, 4, 3, 6, 6
  // The components' names: x y | rho theta | xc yc l alpha | x y z | tx ty tz tux tuy tuz |
  // x y logz tux tuy tuz
  std::vector<std::string> components() const;
  std::vector<std::string> units() const;  // "1" (normalised), "m", "rad"
};

enum class InteractionAt { current, desired, mean };
// Where a point's depth Z comes from: delivered with the image (a depth-sensing camera; the
// ViSP and Corke simulations' assumption), the goal's Z*, or the pose estimate.
enum class DepthFrom { current, desired, estimated };

// ViSP's vpAdaptiveGain: lambda(x) = (l0 - linf) exp(-slope x / (l0 - linf)) + linf, x the
// infinity norm of L+ e (as vpServo takes it, the twist before the gain); lambda(0) = l0,
// lambda(inf) = linf, lambda'(0) = -slope.
struct AdaptiveGain {
  double at_zero = 4.0, at_infinity = 0.4, slope_at_zero = 30.0;
  double operator()(double x) const;
};

struct VisualServoParams {
  int camera = 0;  // index in the FeatureVision's cameras
  std::vector<ServoFeature> features;
  std::vector<int> pose_points;  // the scene points the pose estimator uses (the target's)
  vs::Pose3 cd_T_o = vs::Pose3::Identity();  // the goal: desired camera-to-target pose
  InteractionAt interaction = InteractionAt::current;
  DepthFrom depth = DepthFrom::current;
  double depth_scale = 1.0;  // every depth the law uses times this (a depth-estimate error)
  double gain = 0.5;         // lambda, 1/s, when not adaptive
  bool adaptive = false;
  AdaptiveGain adaptive_gain;
  double mu = 0.0;  // smooth start, 1/s: v -= lambda exp(-mu (t - t0)) L+(0) e(0); 0: off
  vs::Vec6 secondary = vs::Vec6::Zero();  // camera twist projected on the task's null space
  double stop_e_norm = 0.0;  // converged: |e| below it; 0: never
  bool stop_at_convergence = true;  // the run ends at the first converged update
  long max_iterations = 0;   // the run ends after this many updates; 0: the duration governs
  double damping = 0.0;      // robot Jacobian: damped least squares when > 0
  // The robot frame that moves: the camera's mount frame (eye-in-hand) or the frame the
  // features are on (eye-to-hand, a fixed camera).
  int frame = -1;
  bool eye_in_hand = true;
};

class VisualServoLaw final : public ControlLaw {
 public:
  // Throws std::invalid_argument: no robot or vision, a camera that is not a pinhole, a
  // feature of the wrong kind, more than kMaxTaskRows rows, a pose that needs fewer than 4
  // points.
  VisualServoLaw(std::shared_ptr<const RobotModel> nominal, std::shared_ptr<const FeatureVision> vision,
                 VisualServoParams p, std::shared_ptr<const vs::PoseEstimator> estimator);
  const VisualServoParams& params() const { return p_; }
  int rows() const { return rows_; }
  bool needs_pose() const { return needs_pose_; }

  std::string_view type() const override { return "visual_servo"; }
  Command command() const override { return Command::joint_velocity; }
  std::shared_ptr<RobotData> make_data() const override;
  // (observation: the camera's delivered image and its frame index, measured joints, t;
  //  memory: servo) => servo (on a new frame: s, s*, e, |e|, the twist, iterations, the pose
  //  estimate, converged, stop), qd_ref (every step: the held twist through J(q)^+), e = edot = 0.
  // A feature not seen, no pose, a measured joint outside its range: ModelFailure (the run
  // stops with the reason).
  void control(const Observation& o, double dt, ControlMemory& mem) const override;
  bool follows_reference() const override { return false; }
  // The servo camera's goal image: the features the law uses (and the pose's points) seen from
  // cd_T_o with the nominal camera, analog pixels (s* in pixels).
  bool goal_image(int c, CameraImage& out) const override;

  // One update from an image, exposed for tests and the benchmark:
  // (delivered image, t, servo memory) => servo memory (s, s*, e, |e|, gain, v, estimate).
  void update(const CameraImage& image, double t, ServoMemory& sv) const;
  // (camera twist, measured joints) => qd_ref through the nominal robot's Jacobian.
  void twist_to_joints(RobotData& d, const vs::Vec6& v, const JointVec& q, JointVec& qd_ref) const;

 private:
  std::shared_ptr<const RobotModel> nominal_;
  std::shared_ptr<const FeatureVision> vision_;
  VisualServoParams p_;
  std::shared_ptr<const vs::PoseEstimator> estimator_;
  PinholeIntrinsics k_;       // the nominal camera's
  bool distorted_ = false;
  Pose mount_ = Pose::Identity();  // eye-in-hand: frame_T_camera; eye-to-hand: world_T_camera
  std::vector<JointLimits> limits_;  // the nominal robot's: the law stops at a joint's range
  int rows_ = 0;
  bool needs_pose_ = false;
};

}  // namespace vservo
