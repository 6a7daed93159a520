#pragma once
// Stereo positioning skills (Hager 1997; docs/stereo-skills.md): two fixed cameras watch the
// tool and the target; the stacked image errors of the primitive skills (sim/skills/) drive
// the screw u = -k J+ e about a rotation centre O, J evaluated at the points triangulated with
// the NOMINAL calibration. The task ends where the images say it is done, whatever the
// calibration; the calibration shapes only the path (stable while the eigenvalues of
// J_true J^+ keep positive real parts). A position-based (endpoint open-loop) comparator
// servoes the tool's points as the robot's kinematics place them onto the target's
// triangulation instead.
//
// The screw is computed on each delivered frame of camera 0 and acts `delay` seconds later,
// held until the next one acts; it becomes the moving frame's twist and, through the nominal
// robot's Jacobian, a joint-velocity reference (a free body takes it as its velocity).

#include <memory>
#include <string>
#include <vector>

#include "sim/control/law.hpp"
#include "sim/robot/robot.hpp"
#include "sim/skills/skill.hpp"
#include "sim/vision/feature_vision.hpp"

namespace vservo {

enum class SkillFeedback {
  image,     // Hager's endpoint closed loop: errors in both images
  position,  // endpoint open loop: the tool from the kinematics, the target triangulated
};
enum class SkillMotion {
  screw,        // the minimum-norm screw (v, w) about O
  translation,  // w = 0: the translation alone (Hager eq. 30)
};

// A stacked primitive: its skill and the trace's name.
struct SkillEntry {
  std::string name;  // columns e_NAME_*, task_NAME_*
  std::shared_ptr<const skills::Skill> skill;
};

// A composition as the scenario names it (alignment, ...): its primitives and its degree.
struct SkillGroup {
  std::string name, type;
  int first = 0, count = 0;  // entries [first, first + count)
  int degree = 0;            // the kinematic constraint's degrees of freedom
};

// A motion superimposed in the task's null space (Hager eq. 15): toward `target` along the
// line from `from` to `to` (scene points, triangulated), proportional to the estimated distance
// of the tool point left along it, at most `speed`, once |e| is below `when_e_below`.
struct Approach {
  bool enabled = false;
  int from = -1, to = -1;  // the axis: its direction from -> to
  int tool = -1, target = -1;  // the distance left: (target - tool) . direction
  double speed = 0.01;       // m/s
  double gain = 1.0;         // 1/s
  double when_e_below = 0.0; // |e| gate (normalised units); 0: always
  double tolerance = 1e-4;   // m: converged when the distance left is below this
};

struct StereoSkillParams {
  int cameras[2] = {0, 1};
  std::vector<SkillEntry> skills;
  std::vector<SkillGroup> groups;
  SkillFeedback feedback = SkillFeedback::image;
  SkillMotion motion = SkillMotion::screw;
  int centre = -1;           // the scene point (on the tool) whose estimate is O; -1: the world origin
  double gain = 2.0;         // k, 1/s
  double delay = 0.0;        // s, from the delivered image to the motion
  double max_speed = 0.0;    // m/s, the moving frame's origin; the screw scaled down; 0: none
  Eigen::Matrix<double, 6, 1> secondary = Eigen::Matrix<double, 6, 1>::Zero();  // screw about O, world
  Approach approach;
  double singular_angle = 0.03490658503988659;  // rad (2 deg): the singular sets' margin
  double stop_e_norm = 0.0;  // converged: |e| below it; 0: never
  bool stop_at_convergence = true;
  long max_iterations = 0;
  double damping = 0.0;      // robot Jacobian: damped least squares when > 0
  int frame = -1;            // the robot frame carrying the tool
};

class StereoSkillLaw final : public ControlLaw {
 public:
  // Throws std::invalid_argument: no robot or vision, cameras that are not pinhole, fixed in
  // the world and sharing one timing, an operand that is not a scene point (or on the wrong
  // side: tool operands on `frame`, target operands fixed), more than kMaxTaskRows rows.
  StereoSkillLaw(std::shared_ptr<const RobotModel> nominal, std::shared_ptr<const FeatureVision> vision,
                 StereoSkillParams p);
  const StereoSkillParams& params() const { return p_; }
  int rows() const { return rows_; }
  const skills::StereoRig2& rig() const { return rig_; }

  std::string_view type() const override { return "stereo_skill"; }
  bool follows_reference() const override { return false; }
  std::vector<int> goal_features() const override;  // the skills' target points
  Command command() const override { return Command::joint_velocity; }
  std::shared_ptr<RobotData> make_data() const override;
  // (observation: both cameras' delivered images, measured joints, t; memory: servo)
  // => servo (on a new frame of camera 0: e, |e|, the screw, iterations, converged, stop; the
  //    screw queued to act after the delay), qd_ref (every step: the screw acting now as the
  //    frame's twist through J(q)^+). A point not seen, a singular configuration: ModelFailure.
  void control(const Observation& o, double dt, ControlMemory& mem) const override;

  // One update, exposed for tests: (both images, measured joints, t) => sv.e, e_norm, v (the
  // screw about O commanded by this update), iteration, converged, stop, approach.
  void update(const CameraImage& left, const CameraImage& right, RobotData& d, const JointVec& q,
              ServoMemory& sv) const;
  // The view of one update: each scene point's normalised coordinates and triangulation.
  struct View {
    std::vector<skills::Vec2> x[2];
    std::vector<skills::Vec3> X;
    std::vector<double> ray_angle;
    skills::StereoView view() const;
  };
  void make_view(const CameraImage& left, const CameraImage& right, View& v) const;
  // The rotation centre O (world): the centre point's triangulation, or the origin.
  skills::Vec3 centre(const View& v) const;
  // (screw about O, the frame's world pose) => the frame's twist at its origin, world axes
  Eigen::Matrix<double, 6, 1> frame_twist(const Pose& T_wf, const skills::Vec3& O,
                                          const Eigen::Matrix<double, 6, 1>& u) const;

 private:
  std::shared_ptr<const RobotModel> nominal_;
  std::shared_ptr<const FeatureVision> vision_;
  StereoSkillParams p_;
  skills::StereoRig2 rig_;     // the nominal calibration
  PinholeIntrinsics k_[2];     // nominal intrinsics
  std::vector<int> points_;    // scene indices of the points the skills read
  std::vector<skills::Vec3> tool_local_;  // each scene point in the tool frame (kinematics), tool points only
  std::vector<std::string> names_;
  std::vector<JointLimits> limits_;
  int rows_ = 0;
};

}  // namespace vservo
