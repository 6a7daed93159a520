#pragma once
// Run metrics accumulated over every step (not only the logged ones).

#include "sim/model.hpp"
#include "sim/state.hpp"

namespace vservo {

// A visual-servo run's outcome (docs/visual-servoing.md#metrics). Image quantities are the
// servo camera's delivered pixels of every scene point; the camera path is relative to the
// target (eye-in-hand: the camera's path; eye-to-hand: the target's seen from the camera).
struct ServoMetrics {
  bool enabled = false;       // a visual-servo law runs
  long iterations = -1;       // index k of the last control update
  bool converged = false;
  double t_converged = -1.0;  // s; -1: not converged
  double e_norm_initial = 0.0, e_norm_final = 0.0;  // |e| at the first and last update
  double image_path = 0.0;    // px, summed over the points: the length of their image paths
  double camera_path = 0.0;   // m, the camera origin's path relative to the target
  double min_margin = 0.0;    // px, the least distance of a point to the image border (< 0: out)
  // The true camera against the goal at the last step: |o_t_c - o_t_c*| (m) and the angle of
  // c*_R_c (rad), the pose the task was meant to reach.
  double position_error() const;
  double rotation_error() const;
  Pose goal = Pose::Identity();     // c*_T_o
  Pose last_pose = Pose::Identity(); // o_T_c at the last step
  std::vector<Eigen::Vector2d> last_px;  // each scene feature's pixel at the last frame (NaN: not yet)
  Eigen::Vector3d last_camera = Eigen::Vector3d::Zero();  // m, target frame
  long frame = -1;            // the delivered frame of the last update
};

// A stereo-skill run's outcome (docs/stereo-skills.md#metrics), from the true scene: each
// primitive's task error (the kinematic constraint it enforces, m), the tool's path.
struct SkillMetrics {
  bool enabled = false;        // a step was measured (false: the run failed before its first)
  long iterations = -1;        // index k of the last control update
  bool converged = false;
  double t_converged = -1.0;   // s; -1: not converged
  double e_norm_initial = 0.0, e_norm_final = 0.0;  // |e| at the first and last update
  ServoVec task_initial, task_final;  // the stacked true task errors, m (3 rows per primitive)
  // max over the run of -E(t).E(0) / |E(0)|^2: how far past the goal the task error swings,
  // along where it started, as a fraction of the start (0: never past; underdamping above)
  double overshoot = 0.0;
  double tool_path = 0.0;      // m, the tool frame's origin
  Vec3 last_tool = Vec3::Zero();
  Vec3 depth_axis = Vec3::UnitZ();  // the model's SkillTask::depth_axis
  int point_to_point = -1;     // the first point_to_point primitive; -1: none
  double calibration_rotation = 0.0;     // rad, the larger of the two cameras' (SkillTask)
  double calibration_translation = 0.0;  // m, the same
  // The largest |task error| of a primitive at the last step (m), and a point_to_point's split
  // into the part along the depth axis and the rest.
  double task_error() const;
  // (NaN without a point_to_point primitive)
  double depth_error() const;
  double lateral_error() const;
};

// A phased grasp's outcome (docs/grasping.md#metrics), Koch 2010's table rows: from the true
// world (the object's tracked point, the TCP) against what the law estimated and did.
struct GraspMetrics {
  bool enabled = false;        // a grasping scene with a phased law
  std::string object;          // the target's label
  int phase = -1;              // the last phase reached (= the phase count: all done)
  bool done = false;           // every phase ended
  bool success = false;        // held and lifted at the end
  GraspFailure failure = GraspFailure::none;
  std::string reason;          // the failure in words ("" when it succeeded)
  double error_2d = kNaN;      // px: the tracked centre against the true one when the tracking ended (the approach froze)
  double error_3d = kNaN;      // m: the TCP at the approach's end against the true target + offset
  double est_error_initial = kNaN, est_error_final = kNaN;  // m: |estimate - the tracked point|
  double delta_est = kNaN;     // m: |final - initial estimate|
  double distance = kNaN;      // m: the TCP's start to where the hand closed
  double path = 0.0;           // m: the TCP's path over the run
  double t_end = kNaN;         // s: when the last phase ended (or the run stopped)
  double force_max = 0.0;      // N, true
  double penetration_max = 0.0;  // m
  double t_force_cross = kNaN; // s: the first step of the descent with the true force above its threshold
  double t_descent_end = kNaN; // s: the update that ended the descent
  double penetration_at_stop = kNaN;  // m, then
  double max_excursion = 0.0;  // rad: the largest joint step of an inverse-kinematics update
  double lifted = kNaN;        // m: the held object's rise above its rest, at the end
  grasp::CaptureCheck capture; // what closing found
  bool closed = false;
  Vec3 tcp_start = Vec3::Zero(), last_tcp = Vec3::Zero();
  bool started = false;
};

struct Metrics {
  long samples = 0;
  double dt = 0.0;                        // s, the step
  double t_last = 0.0;                    // s, time of the last sample
  // One entry per joint (rad or m, N m or N); sized by Metrics(n), the SCARA's by default.
  JointVec max_abs_e;             // max |e|, image space
  JointVec sum_sq_e;              // for RMS e
  JointVec max_abs_e_true;        // max |q_des - q|, whole run
  JointVec max_abs_e_true_after;  // max |q_des - q| for t >= transient
  JointVec max_abs_tau;           // peak |tau| applied
  JointVec max_abs_tau_after;     // the same for t >= transient
  JointVec last_outside;          // s, last time |e_true| > settling band; -1: never
  JointVec saturated_steps;       // steps with |tau_cmd| above the torque limit
  JointVec detected;              // s, when a sensor fault was declared; -1: never
  long false_alarms = 0;                  // declarations on a joint without an active fault
  double t_switch = -1.0;                 // s, when recovery started; -1: never
  bool reached_after = false;             // a sample at t >= transient (else the *_after are none)
  ServoMetrics servo;
  SkillMetrics skill;
  GraspMetrics grasp;

  explicit Metrics(int n = kScaraJoints);
  int dof() const { return static_cast<int>(max_abs_e.size()); }
  JointVec rms_e() const;
  // Settling time per joint, s: the first time after which |e_true| stays within the band
  // (0 if it never left it); NaN if it is outside at the last sample (not settled).
  JointVec settling_time() const;
  JointVec saturated_time() const;  // s
};

// (the model's skill task) => what a stereo-skill run's metrics know before its first step:
// the calibration error's size, the depth axis, the first point_to_point
void start_skill_metrics(SkillMetrics& k, const Model& model);

// (the model's grasping scene) => what a grasp's metrics know before its first step: the object
void start_grasp_metrics(GraspMetrics& g, const Model& model);
// (the run's failure message, the law's memory) => a phased grasp's failure and reason
void note_grasp_failure(GraspMetrics& g, const State& s, const std::string& message);

// (e, ref.q, q, tau_cmd, tau, t) => metrics
void accumulate(Metrics& m, const Model& model, const State& s);

}  // namespace vservo
