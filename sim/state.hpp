#pragma once
// The mutable state of a run. Each field names the stage that writes it.

#include "sim/camera.hpp"
#include "sim/grasp/memory.hpp"
#include "sim/random.hpp"
#include "sim/trajectory.hpp"
#include "sim/vision/feature_vision.hpp"
#include "sim/vision/tracker.hpp"

#include <array>
#include <memory>

namespace vservo {

// The frames a camera has captured and not yet delivered: a ring of the last latency + 1.
template <class Frame>
struct FrameRing {
  static constexpr std::size_t kRing = 16;  // >= kMaxLatency + 1, a power of two: cheap index
  static_assert(kRing >= CameraTiming::kMaxLatency + 1);
  std::array<Frame, kRing> frames;
  long captured = 0;       // frames captured so far
  double next_time = 0.0;  // s, when the next frame is due

  // The frame `latency` frames before the newest (the first one until enough are in).
  const Frame& delivered(int latency, long& index) const {
    index = std::max(0L, captured - 1 - latency);
    return frames[static_cast<std::size_t>(index) & (kRing - 1)];
  }
  void push(const Frame& p) { frames[static_cast<std::size_t>(captured++) & (kRing - 1)] = p; }
  // Whether a frame is due at t (slack: k dt and n / rate may differ in the last bit).
  bool due(double t, double slack) const { return t + slack >= next_time; }
  // After a capture at t: frame n is due at n / rate; rate 0: every step.
  void schedule(double rate, double t) {
    next_time = rate > 0.0 ? static_cast<double>(captured) / rate : t;
  }
  // The slot the next frame is captured into (filled in place, then push_slot()).
  Frame& slot() { return frames[static_cast<std::size_t>(captured) & (kRing - 1)]; }
  void push_slot() { ++captured; }
};
using FrameQueue = FrameRing<ImagePoints>;  // the thesis cameras' frames

// One flag or index per joint (the first dof() entries are used).
template <typename T>
using PerJoint = std::array<T, kMaxJoints>;

// A visual-servo law's task (sim/control/visual_servo.hpp): the stacked features of the last
// control update and the twist it commands. Rows in the features' own units (normalised image
// coordinates, m, rad).
inline constexpr int kMaxTaskRows = 32;

// Twists in flight: one computed at time t acts from t + delay (a law's transport delay), the
// last one due acting until the next is.
struct TwistQueue {
  using Twist = Eigen::Matrix<double, 6, 1>;
  static constexpr int kCapacity = 256;
  std::array<double, kCapacity> due{};  // s
  std::array<Twist, kCapacity> twist{};
  int head = 0, count = 0;
  Twist applied = Twist::Zero();  // the twist acting now
  bool full() const { return count == kCapacity; }
  void push(double t_due, const Twist& v) {
    const int i = (head + count) % kCapacity;
    due[static_cast<std::size_t>(i)] = t_due, twist[static_cast<std::size_t>(i)] = v, ++count;
  }
  // (t) => applied: the newest twist due by t (slack: k dt and the due time may differ in the last bit)
  void advance(double t, double slack) {
    while (count > 0 && due[static_cast<std::size_t>(head)] <= t + slack) {
      applied = twist[static_cast<std::size_t>(head)];
      head = (head + 1) % kCapacity, --count;
    }
  }
};
using ServoVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxTaskRows, 1>;
struct ServoMemory {
  ServoVec s, s_des, e;      // features, desired features, e = s - s* (angles wrapped)
  double e_norm = 0.0;      // |e|, Euclidean
  double gain = 0.0;        // lambda of the last update, 1/s
  Eigen::Matrix<double, 6, 1> v = Eigen::Matrix<double, 6, 1>::Zero();   // camera twist, camera frame, m/s, rad/s
  Eigen::Matrix<double, 6, 1> v0 = Eigen::Matrix<double, 6, 1>::Zero();  // smooth start: L+ e at the first update
  double t0 = 0.0;          // s, the first update's time
  long iteration = -1;      // index k of the last update (k twists commanded before it); -1: none yet
  long frame = -1;          // the delivered frame the last update used
  bool converged = false;   // |e| below the stop threshold at the last update
  bool stop = false;        // the run ends after this step: converged or out of iterations
  Eigen::Isometry3d estimate = Eigen::Isometry3d::Identity();  // c_T_o, the pose estimator's
  bool has_estimate = false;
  TwistQueue delayed;       // stereo skills: the commanded screws in flight
  double approach = 0.0;    // stereo skills: the approach's estimated distance left, m
};

// What the control law keeps between steps and what it commands: the only part of the state
// it may write. It reads an Observation, never the rest of the state.
struct ControlMemory {
  JointVec e;        // error in the joint's source space (image or joint), rad or m
  JointVec edot;     // its rate as used by the PD law, rad/s or m/s
  JointVec e_prev;   // e of the previous step
  JointVec tau_cmd;  // law output before saturation, N m or N
  JointVec tau;      // applied (saturated) torques/forces over the next step
  PerJoint<Source> source_prev{};  // each joint's source at the previous step
  JointVec qd_ref;    // velocity laws: joint-velocity reference, rad/s or m/s
  JointVec integral;  // inner loop: integral of qd_ref - qd (a position error), rad or m
  std::shared_ptr<RobotData> law_data;  // the law's scratch space (ControlLaw::make_data)
  ServoMemory servo;                    // visual-servo laws: the task
  PhaseMemory phases;                   // phased laws: the phase, the estimate, the hand's command
};

// What a controller sees: time, the reference, delivered images (as joint values), sensor
// readings, each joint's source. The state's part the control law may read.
struct Observation {
  long step = 0;     // step index k                                               (integrate)
  double t = 0.0;    // s, = k dt                                                  (integrate)
  Reference ref;     // desired q, qd                                              (reference)
  JointVec q_img;      // joints seen by the cameras (unwrapped)                   (measure)
  JointVec q_des_img;  // desired joints seen through the cameras                  (measure)
  JointVec q_sens;     // joint sensor readings, rad or m                          (sense)
  JointVec qd_sens;    // velocity the sensors imply, rad/s or m/s                 (sense)
  JointVec qd_vel;     // velocity sensor reading, rad/s or m/s (sensors.velocity) (sense)
  PerJoint<Source> source{};  // what measures each joint for the controller       (detect)
  std::vector<CameraImage> images;      // each listed camera's delivered image    (measure)
  std::vector<CameraImage> images_des;  // each listed camera's desired image      (measure)
  std::vector<long> image_frame;  // index of the frame each listed camera delivers  (measure)
  TrackedSelection tracked;  // the tracker's selection on its camera's delivered frames (measure)
  double force = 0.0;        // N, the hand's force sensor: the vertical push on it     (world)
  int dof() const { return static_cast<int>(q_img.size()); }
};

// The whole state: what is observed, the law's memory, and what the controller never sees
// (the true joints, the true robot, the cameras' frames, the random streams).
struct State : Observation, ControlMemory {  // Joint-indexed vectors have the robot's dof() entries (initial_state sizes them).
  JointVec q;             // joints, rad or m                         (integrate)
  JointVec qd;            // joint velocities, rad/s or m/s           (integrate)

  Robot robot;              // the true SCARA geometry (link-length error)  (robot)
  std::shared_ptr<const RobotModel> arm;  // the true robot of a general arm; null: SCARA
  std::shared_ptr<RobotData> arm_data;    // its scratch space                (dynamics)
  double next_link_draw = 0.0;  // s, when the link lengths are drawn again (robot)
  Rng rng_image;            // image-noise stream                   (measure)
  Rng rng_link;             // link-length stream                   (robot)

  JointOrigins origins;     // true O1, O2, O3, m                 (measure)
  JointOrigins origins_des; // desired O1, O2, O3, m              (measure)
  FrameQueue overhead_frames;   // captured overhead frames                (measure)
  FrameQueue side_frames;       // captured side frames                    (measure)
  long frame_overhead = 0;      // index of the overhead frame delivered   (measure)
  long frame_side = 0;          // index of the side frame delivered       (measure)
  ImagePoints img;          // digital coordinates of the robot, px        (measure)
  ImagePoints img_des;      // digital coordinates of the desired pose, px (measure)
  std::vector<FrameRing<CameraImage>> camera_frames;  // each listed camera's frames (measure)
  Pose servo_camera = Pose::Identity();  // the servo camera's true world pose     (measure)
  ServoVec task_true;  // stereo skills: each primitive's true task error, 3 rows each, m (measure)
  Pose tool_pose = Pose::Identity();  // stereo skills: the tool frame's true world pose    (measure)
  Rng rng_camera;                  // the listed cameras' image noise                   (measure)
  Rng rng_tracker;                 // the tracker's drift and random loss               (measure)
  GraspWorld world;                // objects, contact, the held object                 (world)
  Rng rng_force;                   // the force sensor's noise                          (world)
  JointVec tau_contact;            // the contact's joint torques on an arm with dynamics (world)
  std::shared_ptr<RobotData> nominal_data;  // the nominal arm's scratch (desired images, inner loop)

  JointVec q_sens_prev;            // q_sens of the previous step (difference velocity) (sense)
  PerJoint<bool> sens_valid{};     // false: no answer this sample                     (sense)
  PerJoint<bool> faulty{};         // a configured fault is active                     (sense)
  Rng rng_sensors;                 // sensor noise and dropout stream                  (sense)
  bool sensors_exact = true;       // ideal, no noise, no fault: readings are q (set at the start)
  bool disturbed = false;          // a disturbance is configured (set at the start)
  JointVec residual;               // |q_sens - q_img| while detection is on, rad or m (detect)
  PerJoint<int> over{};            // consecutive samples above the threshold          (detect)
  JointVec detected;               // s, when a fault was declared; -1: not            (detect)
  long false_alarms = 0;           // declarations on a joint without a fault (yet)    (detect)
  double t_switch = -1.0;          // s, when recovery started; -1: not yet            (detect)
  Reference ref_switch;            // the reference at the switch                       (detect)
  PerJoint<bool> held{};           // partial recovery: joint stopped and held     (reference)
  JointVec q_held;                 // where held joints are held                   (reference)

  JointVec tau_dist;   // disturbance added to tau over the next step                  (dynamics)
  JointVec qdd;        // joint accelerations produced by tau + tau_dist at (q, qd)    (dynamics)

  int dof() const { return static_cast<int>(q.size()); }

  // At rest at q = 0 with n joints: every joint-indexed vector sized and zero, nothing
  // detected. A default State is the thesis SCARA's.
  State() { resize(kScaraJoints); }
  void resize(int n);
};

}  // namespace vservo
