#pragma once
// The mutable state of a run. Each field names the stage that writes it.

#include "sim/camera.hpp"
#include "sim/random.hpp"
#include "sim/trajectory.hpp"

#include <array>

namespace vservo {

// The frames a camera has captured and not yet delivered: a ring of the last latency + 1.
struct FrameQueue {
  static constexpr std::size_t kRing = 16;  // >= kMaxLatency + 1, a power of two: cheap index
  static_assert(kRing >= CameraTiming::kMaxLatency + 1);
  std::array<ImagePoints, kRing> frames;
  long captured = 0;       // frames captured so far
  double next_time = 0.0;  // s, when the next frame is due

  // The frame `latency` frames before the newest (the first one until enough are in).
  const ImagePoints& delivered(int latency, long& index) const {
    index = std::max(0L, captured - 1 - latency);
    return frames[static_cast<std::size_t>(index) & (kRing - 1)];
  }
  void push(const ImagePoints& p) { frames[static_cast<std::size_t>(captured++) & (kRing - 1)] = p; }
};

struct State {
  long step = 0;     // step index k
  double t = 0.0;    // s, = k dt
  Vec3 q = Vec3::Zero();            // joints, rad, rad, m                      (integrate)
  Vec3 qd = Vec3::Zero();           // joint velocities, rad/s, rad/s, m/s      (integrate)

  Robot robot;              // the true robot (link-length error)  (robot)
  double next_link_draw = 0.0;  // s, when the link lengths are drawn again (robot)
  Rng rng_image;            // image-noise stream                   (measure)
  Rng rng_link;             // link-length stream                   (robot)

  Reference ref;            // desired q, qd                      (reference)
  JointOrigins origins;     // true O1, O2, O3, m                 (measure)
  JointOrigins origins_des; // desired O1, O2, O3, m              (measure)
  FrameQueue overhead_frames;   // captured overhead frames                (measure)
  FrameQueue side_frames;       // captured side frames                    (measure)
  long frame_overhead = 0;      // index of the overhead frame delivered   (measure)
  long frame_side = 0;          // index of the side frame delivered       (measure)
  ImagePoints img;          // digital coordinates of the robot, px        (measure)
  ImagePoints img_des;      // digital coordinates of the desired pose, px (measure)
  Vec3 q_img = Vec3::Zero();               // joints seen by the cameras (unwrapped)       (measure)
  Vec3 q_des_img = Vec3::Zero();           // desired joints seen through the cameras      (measure)

  Vec3 q_sens = Vec3::Zero();      // joint sensor readings, rad, rad, m               (sense)
  Vec3 qd_sens = Vec3::Zero();     // velocity the sensors imply, rad/s, rad/s, m/s    (sense)
  bool sens_valid[3] = {true, true, true};  // false: no answer this sample          (sense)
  bool faulty[3] = {false, false, false};   // a configured fault is active          (sense)
  Rng rng_sensors;                 // sensor noise and dropout stream                  (sense)
  bool sensors_exact = true;       // ideal, no noise, no fault: readings are q (set at the start)
  bool disturbed = false;          // a disturbance is configured (set at the start)
  Source source[3] = {Source::camera, Source::camera, Source::camera};  // per joint   (detect)
  Source source_prev[3] = {Source::camera, Source::camera, Source::camera};  // (control)
  Vec3 residual = Vec3::Zero();    // |q_sens - q_img| while detection is on, rad, rad, m (detect)
  int over[3] = {0, 0, 0};         // consecutive samples above the threshold          (detect)
  double detected[3] = {-1, -1, -1};  // s, when a fault was declared; -1: not       (detect)
  long false_alarms = 0;           // declarations on a joint without a fault (yet)    (detect)
  double t_switch = -1.0;          // s, when recovery started; -1: not yet            (detect)
  Reference ref_switch;            // the reference at the switch                       (detect)
  bool held[3] = {false, false, false};  // partial recovery: joint stopped and held (reference)
  Vec3 q_held = Vec3::Zero();      // where held joints are held                       (reference)

  Vec3 e = Vec3::Zero();            // image-space error q_des_img - q_img, rad, rad, m    (control)
  Vec3 edot = Vec3::Zero();         // its rate as used by the PD law, rad/s, rad/s, m/s  (control)
  Vec3 e_prev = Vec3::Zero();       // e of the previous step                             (control)
  Vec3 tau_cmd = Vec3::Zero();      // PD output before saturation, N m, N m, N              (control)
  Vec3 tau = Vec3::Zero();          // applied (saturated) torques/forces over the next step (control)
  Vec3 tau_dist = Vec3::Zero();     // disturbance added to tau over the next step          (dynamics)
  Vec3 qdd = Vec3::Zero();          // joint accelerations produced by tau + tau_dist at (q, qd) (dynamics)
};

}  // namespace vservo
