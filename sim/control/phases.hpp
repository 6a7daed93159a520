#pragma once
// A phase sequencer as a control law (`controller.type: phases`, docs/phases.md): a list of
// phases, each a behaviour (centre the object, move the camera sideways, approach, a guarded
// move, the gripper) with guards that end it (its error below a bound for some updates, a
// distance travelled, a force felt, a time) and limits that fail the run (a timeout, a
// travel limit). At each control update (every `period`) the running behaviour commands the
// TCP's velocity and the hand's angular velocity; the motion becomes joint motion through the
// nominal robot either by its inverse kinematics (the pose one period ahead, Koch's way) or
// by its Jacobian (every step). Koch 2010's grasp (scenarios/koch/) is one sequence; any
// scenario may build its own from the same behaviours.

#include <memory>
#include <string>
#include <vector>

#include "sim/control/law.hpp"
#include "sim/control/phases/behaviour.hpp"
#include "sim/robot/robot.hpp"
#include "sim/vision/feature_vision.hpp"

namespace vservo {

struct PhaseGuard {
  double e_below = kNaN;      // the behaviour's error below this (its unit) ...
  int updates = 1;            // ... at this many consecutive updates
  double travelled = kNaN;    // m, the moving point has travelled at least this
  double force_above = kNaN;  // N, the force reading above this
  double after = kNaN;        // s in the phase
};

struct Phase {
  std::string name;
  std::shared_ptr<const phases::Behaviour> behaviour;
  PhaseGuard until;             // every condition given must hold
  double timeout = 0.0;         // s; 0: none
  double max_travel = 0.0;      // m; 0: none
  GraspFailure on_limit = GraspFailure::timeout;  // the failure a timeout or the travel limit is
};

enum class JointMotion {
  inverse_kinematics,  // the hand's pose one period ahead solved for the joints, reached in a period
  jacobian,            // the motion through the nominal Jacobian's inverse, every step
};

struct PhasedParams {
  std::vector<Phase> phases;
  int camera = 0;           // the tracker's camera (its nominal intrinsics and mount)
  int frame = -1;           // the robot frame that carries the hand and the camera
  Pose frame_T_tcp = Pose::Identity();     // nominal
  double period = 1.0 / 30.0;             // s, between control updates
  JointMotion motion = JointMotion::inverse_kinematics;
  // inverse kinematics: seeded from the measured joints, or from a fixed posture (Koch's arm
  // software's choice is not known; a far seed makes the excursions he reports)
  bool ik_seed_current = true;
  JointVec ik_seed;
  // The redundancy: each update's seed moved by this fraction of each joint's way to the middle
  // of its range, within the hand's null space (the pose kept to first order); 0: off.
  double centering = 0.0;
  double excursion = 0.2;   // rad: an update whose joint step exceeds this is an excursion (for the failure text)
  double damping = 0.0;     // Jacobian: damped least squares when > 0
};

class PhasedLaw final : public ControlLaw {
 public:
  // Throws std::invalid_argument: no robot or cameras, no phases, a non-pinhole camera, no frame.
  PhasedLaw(std::shared_ptr<const RobotModel> nominal, std::shared_ptr<const FeatureVision> vision, PhasedParams p);
  const PhasedParams& params() const { return p_; }

  std::string_view type() const override { return "phases"; }
  bool follows_reference() const override { return false; }
  Command command() const override { return Command::joint_velocity; }
  std::shared_ptr<RobotData> make_data() const override;
  // (observation: tracker selection, force reading, measured joints, t; memory: phases) =>
  // phases (phase, error, estimate, motion, gripper, done), servo.stop when the last phase
  // ends, qd_ref. A failure (features lost, no inverse kinematics, a joint out of range, a
  // limit): ModelFailure with the reason, phases.failure set.
  void control(const Observation& o, double dt, ControlMemory& mem) const override;

 private:
  void fail(PhaseMemory& m, GraspFailure f, const std::string& why) const;
  void joints_from_motion(RobotData& d, const phases::Context& c, const JointVec& q, ControlMemory& mem, bool update) const;

  std::shared_ptr<const RobotModel> nominal_;
  std::shared_ptr<const FeatureVision> vision_;
  PhasedParams p_;
  PinholeIntrinsics k_;
  Pose mount_ = Pose::Identity();  // frame_T_camera, nominal
  std::vector<JointLimits> limits_;
};

}  // namespace vservo
