#pragma once
// The immutable model of one run: robot, cameras, controller, trajectory, integrator.
// Plain structs with in-class defaults (the thesis' values, docs/model.md); the scenario
// loader fills them, nothing in the engine changes them during a run.

#include <cstdint>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "sim/grasp/objects.hpp"
#include "sim/robot/robot.hpp"
#include "sim/skills/skill.hpp"
#include "sim/types.hpp"

namespace vservo {

// The SCARA's joints: two revolute, then the prismatic quill.
inline JointKind scara_joint_kind(int i) { return i < 2 ? JointKind::revolute : JointKind::prismatic; }

// 3-DOF SCARA: shoulder q1, elbow q2 (link 2 at absolute angle q1 - q2), prismatic q3
// (q3 > 0 moves the tool down). Thin-rod links, m3 a point mass at O2.
struct Robot {
  double a1 = 0.425;               // link 1 length, m
  double a2 = 0.375;               // link 2 length, m
  double d1 = 0.877;               // base height (top planes of joints 1, 2), m
  double q3_min = 0.0;             // prismatic stroke, lower end, m
  double q3_max = 0.2;             // prismatic stroke, upper end, m
  Vec3 mass{10.0, 5.0, 2.5};       // link masses, kg
  Vec3 friction{0.15, 0.15, 2.5};  // Coulomb coefficients b_i, N m, N m, N
  bool friction_enabled = true;
  double gravity = 9.81;           // m/s^2, acts along +q3
};

enum class Rounding { nearest, floor };

// Scaled orthographic camera: only the object-space pixel size matters (m/px).
// Overhead camera: image axes aligned with base x, y; base axis at (I0, J0).
// When a camera delivers: frames at `frame_rate` (Hz; 0: one frame every control step), held
// between frames (zero-order hold), the controller seeing the frame `latency` frames old.
struct CameraTiming {
  double frame_rate = 0.0;  // Hz
  int latency = 0;          // frames in flight, 0 .. kMaxLatency
  static constexpr int kMaxLatency = 8;
};

struct OverheadCamera {
  double pixel_size = 0.001;  // m/px
  double I0 = 1024.0;         // px: the middle of a 2048 px image
  double J0 = 1024.0;         // px
  Rounding rounding = Rounding::nearest;
  CameraTiming timing;
};

// Side camera: sees the height z of the ring mark on the prismatic cylinder (O3).
struct SideCamera {
  double pixel_size = 0.0005;  // m/px
  double K0 = 0.0;             // px
  Rounding rounding = Rounding::nearest;
  CameraTiming timing;
};

// How joint 2 is recovered from the overhead image.
enum class Joint2From {
  directions,          // q2 = theta1 - phi: directions of O1 and of link 2 (no lengths needed)
  inverse_kinematics,  // q2 = +acos((|O2|^2 - a1^2 - a2^2) / (2 a1 a2)), nominal lengths
};

// The thesis' two cameras measure the SCARA's marks; a robot of another kind runs without
// them (its joints measured by the joint sensors).
struct Cameras {
  bool enabled = true;
  OverheadCamera overhead;
  SideCamera side;
  Joint2From joint2 = Joint2From::directions;
};

// How the controller gets edot.
enum class EdotSource {
  reference,   // qd_des - qd: planner velocity minus joint velocity (thesis Fig 4.6)
  difference,  // backward difference of the image-space error
  filtered,    // backward difference, first-order low-pass with time constant filter_tau
};

// Per-joint vectors below have one entry per joint of the robot (revolute: rad-based units,
// prismatic: m-based); their in-class defaults are the thesis SCARA's three.
struct Controller {
  JointVec kp = joints(4000.0, 3000.0, 20000.0);  // N m/rad, N m/rad, N/m
  JointVec kd = joints(100.0, 100.0, 200.0);      // N m s/rad, N m s/rad, N s/m
  EdotSource edot = EdotSource::reference;
  double filter_tau = 0.001;  // s, for EdotSource::filtered
};

// TRAJ1: constant joint velocities; q3 a triangle wave over the stroke.
struct Traj1 {
  Vec3 velocity{1.0, 1.0, 0.1};  // w1, w2 (rad/s), v3 (m/s)
};

// TRAJ2: q_i = A_i (1 - cos n_i t) (i = 1, 2), q3 = d3 - A3 cos(n3 t - pi/2), A_i = w_i / n_i.
struct Traj2 {
  Vec3 peak_velocity{1.0, 1.0, 0.1};  // w1, w2 (rad/s), v3 (m/s)
  Vec3 frequency{1.0, 1.0, 1.0};      // n1, n2, n3, rad/s
  double d3 = 0.1;                    // centre of the prismatic motion, m
};

// TRAJ3: spiral of the end point, x = a1 + a2/2 (1 + cos wt), y = a2/2 sin wt,
// z = d1 - q3 with q3 a triangle wave over the stroke; joints by inverse kinematics.
struct Traj3 {
  double angular_velocity = 1.5707963267948966;  // w, rad/s
  double z_velocity = 0.1;                      // m/s
};

// Any robot: q_i = start_i + A_i (1 - cos(w_i t)), starting at rest at `start`.
struct JointCosine {
  JointVec start;      // rad or m
  JointVec amplitude;  // rad or m
  JointVec frequency;  // w, rad/s
};

using Trajectory = std::variant<Traj1, Traj2, Traj3, JointCosine>;

enum class Integrator { semi_implicit_euler, explicit_euler, rk4 };

struct Simulation {
  double dt = 1.0e-4;        // s
  double duration = 8.0;     // s
  Integrator integrator = Integrator::semi_implicit_euler;
  double max_velocity = 1.0e4;  // |qd_i| above this (rad/s, m/s) counts as divergence
  bool has_initial = false;     // false: start at rest at the desired q of t = 0
  JointVec q0 = JointVec::Zero(3);   // rad, rad, m
  JointVec qd0 = JointVec::Zero(3);  // rad/s, rad/s, m/s
};

// Error inputs (thesis 5.5.2-5.5.4), all off by default. Random draws come from streams
// seeded by the scenario's seed, one stream per source.
struct ImageNoise {
  bool enabled = false;
  bool in_pixels = true;  // true: sigma, max in px of each camera; false: in m of object space
  double max = 0.5;       // clip |n| <= max (px or m)
  double sigma = 0.5 / 3.0;  // standard deviation (px or m)
};

struct LinkLengthError {
  bool enabled = false;
  double max = 0.002;          // clip, m
  double sigma = 0.002 / 3.0;  // m
  double redraw_period = 0.0;  // s; 0: drawn once per run
};

// tau_dist_i = A_i cos(w_i t + phase_i), added to the applied joint torques/forces.
struct Disturbance {
  JointVec amplitude = JointVec::Zero(3);       // N m, N m, N
  JointVec frequency = joints(5.0, 5.0, 5.0);  // w, rad/s
  JointVec phase = JointVec::Zero(3);           // rad
};

struct Errors {
  ImageNoise image_noise;
  LinkLengthError link_length;
  Disturbance disturbance;
};

// Actuator limits (thesis 5.5.5-5.5.6), off by default.
struct Limits {
  bool velocity_enabled = false;
  JointVec velocity = joints(6.0, 6.0, 1.5);  // |qd| bound, rad/s, rad/s, m/s (joint 3: a choice)
  bool torque_enabled = false;
  JointVec torque = joints(100.0, 100.0, 100.0);  // |tau| bound, N m, N m, N
};

// Joint sensors and their faults, recovery and fault detection (thesis Chapter 6).
enum class Source { camera, sensor };  // what measures a joint for the controller

// The velocity the controller's edot = qd_des - qd uses for camera-measured joints.
enum class VelocitySensor {
  ideal,       // the exact joint velocity (the thesis' Fig 4.6 assumption)
  difference,  // backward difference of the joint sensor readings over one step
};

struct JointSensors {
  VelocitySensor velocity = VelocitySensor::ideal;
  std::vector<Source> source{Source::camera, Source::camera, Source::camera};
  JointVec resolution = JointVec::Zero(3);  // encoder counts per rad, rad, m; 0: ideal (exact)
  JointVec noise = JointVec::Zero(3);       // sigma of the reading, rad, rad, m (before the encoder)
};

enum class FaultMode {
  freeze,   // the reading stays at its value at the fault time
  zero,     // the reading is 0
  silent,   // no answer: the controller keeps its last reading, and can tell it is missing
  bias,     // the reading is off by `value` (rad or m)
  drift,    // the reading drifts at `value` (rad/s or m/s) from the fault time
  dropout,  // each sample is lost with `probability` (the last reading is kept)
};

struct Fault {
  int joint = 1;            // 0-based joint index
  double time = 0.0;        // s
  FaultMode mode = FaultMode::freeze;
  double value = 0.0;       // bias (rad, m) or drift rate (rad/s, m/s)
  double probability = 0.5; // dropout: chance a sample is lost
};

enum class RecoveryPolicy {
  none,     // keep using the failed sensor
  stop,     // every joint's desired velocity zero at once, hold position
  full,     // the failed joint switches to the camera, the trajectory is kept
  partial,  // the failed joint switches to the camera, every joint decelerates harmonically
};

struct Recovery {
  RecoveryPolicy policy = RecoveryPolicy::none;
  bool on_detection = false;  // true: start at the detection time; false: at `time`
  double time = 0.0;          // s
  double decel_time = 1.0;    // s, partial: qd_des = v0 cos(pi/2 (t - ts) / decel_time)
  JointVec stop_speed = joints(0.001, 0.001, 0.001);  // partial: below this |qd_des| a joint is held
  bool stop_uses_camera = false;  // stop: whether the failed joint switches to the camera
};

// Residual |sensor - camera| per joint; a fault is declared after `samples` consecutive
// samples above the threshold (a missing reading counts as above).
struct Detection {
  bool enabled = false;
  JointVec threshold = JointVec::Zero(3);  // rad, rad, m; 0: derived from the digitisation bound
  int samples = 3;
};

struct Faults {
  std::vector<Fault> list;
  Recovery recovery;
  Detection detection;
};

struct MetricsConfig {
  double transient = 0.5;  // s, start-up excluded from the "after transient" maxima
  JointVec settling_band = joints(0.003, 0.003, 0.003);  // |e_true| band for settling time, rad, rad, m
};

struct ServoTask {
  int camera = -1;  // the listed camera the law servos with
  int target = -1;  // a scene feature on the law's target (its frame is the target's)
  Pose goal = Pose::Identity();  // c*_T_o, the desired camera-to-target pose
};

// A stereo-skill law's task (sim/control/stereo_skill.hpp), for the trace and the metrics: its
// primitives (their true task errors from the true scene), the tool's frame, the direction
// depth is counted along.
struct SkillTask {
  bool enabled = false;
  std::vector<std::string> names;  // per primitive: the trace's task_NAME_*
  std::vector<std::shared_ptr<const skills::Skill>> skills;
  int frame = -1;                  // the robot frame carrying the tool
  Vec3 depth_axis = Vec3::UnitZ(); // unit, world: the mean of the true cameras' optical axes
  int cameras[2] = {0, 1};
  // each camera's calibration error: the angle (rad) and the distance (m) between its true
  // and nominal poses
  double calibration_rotation[2] = {0.0, 0.0};
  double calibration_translation[2] = {0.0, 0.0};
};

// A grasping scene (sim/grasp/objects.hpp, docs/grasping.md): the table, the objects, the hand
// and its contact, the force sensor; and, for the trace and the grasp metrics, which object the
// phased law is after and what its phases are.
struct GraspTask {
  bool enabled = false;
  double table = 0.0;               // m, the table's top, world z
  std::vector<grasp::Object> objects;
  int target = 0;                   // the object the law grasps
  grasp::Hand hand;
  grasp::ContactModel contact;
  double force_noise = 0.0;         // N, the force sensor's standard deviation
  double gravity = 9.81;            // m/s^2
  Eigen::Vector3d reference = Eigen::Vector3d::Zero();  // m, target frame: its tracked features' centroid
  int camera = -1;                  // the tracker's camera
  std::vector<std::string> phase_names;
  int approach_phase = -1;          // the first approach phase (3-D error at its end); -1: none
  Eigen::Vector3d approach_offset = Eigen::Vector3d::Zero();  // m, world: its target above the estimate
  int descent_phase = -1;           // the first move guarded by a force; -1: none
  double force_threshold = 0.0;     // N, that move's
  double lifted = 0.05;             // m: the object counts as lifted once this much above the table
};

struct PixelMeasurement;  // sim/camera.hpp
class JointVision;        // sim/measure/joint_vision.hpp
class ControlLaw;         // sim/control/law.hpp
struct InnerLoop;         // sim/control/inner_loop.hpp
class FeatureVision;      // sim/vision/feature_vision.hpp
class Tracker;            // sim/vision/tracker.hpp

struct Model {
  std::string name;
  Robot robot;  // nominal SCARA geometry: trajectories, the desired image, the estimator
  // The robot's dynamics behind the general interface (a KDL chain, ...); null: the analytic
  // SCARA of `robot`, the engine's hand-written fast path.
  std::shared_ptr<const RobotModel> arm;
  std::vector<ParameterOffset> arm_offsets;  // the true arm: its parameters offset by these
  // The joints measured from camera images for a general arm (thesis 6.3's line marks, ...);
  // null: no camera measurement besides the thesis cameras of the SCARA.
  std::shared_ptr<const JointVision> joint_vision;
  // The listed cameras and the scene they see (eye-in-hand, world targets, ...), delivered
  // as images in the observation; null: none.
  std::shared_ptr<const FeatureVision> vision;
  Cameras cameras;
  Controller controller;  // the thesis PD law (`law` null)
  // Any other control law (controller.type); null: the thesis PD of `controller`, the fast path.
  std::shared_ptr<const ControlLaw> law;
  // A visual-servo law's camera, target and goal, for the trace and the servo metrics;
  // camera -1: no visual-servo law.
  ServoTask servo;
  // A stereo-skill law's primitives, for the trace and the skill metrics; enabled false: none.
  SkillTask skill;
  // The feature tracker on a listed camera (sim/vision/tracker.hpp); null: none.
  std::shared_ptr<const Tracker> tracker;
  // Objects, hand, contact and force sensor; enabled false: none.
  GraspTask grasp;
  // The joint loop that tracks a velocity law's qd_ref on an arm with dynamics.
  std::shared_ptr<const InnerLoop> inner;
  Trajectory trajectory = Traj1{};
  Errors errors;
  Limits limits;
  JointSensors sensors;
  Faults faults;
  Simulation sim;
  MetricsConfig metrics;
  std::uint64_t seed = 1;  // every random draw of the run derives from it
  // Measurement from rendered pixels instead of the analytic projection (null: analytic).
  // Stateless and shared: the engine stays free of any image library.
  std::shared_ptr<const PixelMeasurement> pixels;

  // Joint count and kinds: the robot's.
  int dof() const { return arm ? arm->dof() : kScaraJoints; }
  JointKind joint_kind(int i) const {
    return arm ? arm->joint_kind(i) : scara_joint_kind(i);
  }
};

}  // namespace vservo
