#pragma once
// The step, as the thesis' flow chart (Fig 5.1):
//   reference (recovery stop) -> robot (link-length error) -> measure (project, noise,
//   digitise, recover joints; the tracker) -> world (contact, force sensor, the hand) -> sense (joint sensors, faults) -> detect (residuals, switch to
//   the camera) -> control (PD, saturation) -> dynamics (disturbance) -> integrate (velocity
//   limits). A general model runs the same stages with its components in them: listed cameras
//   in measure, a control law and the inner joint loop in control, a kinematic robot's exact
//   integration in integrate (docs/architecture.md).

#include <cmath>
#include <functional>
#include <string>

#include "sim/metrics.hpp"

namespace vservo {

// (t, t_switch, ref_switch) => ref (desired q, qd), held, q_held
void stage_reference(const Model& m, State& s);
// (t, rng_link) => robot: the true robot, lengths redrawn when due
void stage_robot(const Model& m, State& s);
// thesis cameras: (q, robot, ref.q, rng_image) => origins, img, q_img, origins_des, img_des,
//   q_des_img; a general arm's joint vision: (q, arm, ref.q, rng_image) => q_img, q_des_img;
//   listed cameras: (q, arm, t, ref.q, rng_camera, camera_frames) => camera_frames,
//   image_frame, images, images_des; the servo camera's true pose => servo_camera; the tracker
//   camera's new frame: (images, rng_tracker) => tracked, world.true_centre, world.camera
void stage_measure(const Model& m, State& s);
// a grasping scene: (q, qd, arm, phases.gripper_closed, objects, rng_force) => world (TCP,
//   contact, held object, object poses), force, tau_contact (sim/grasp/world.hpp)
void stage_world(const Model& m, State& s);
// (q, qd, t, rng_sensors) => q_sens, qd_sens, sens_valid
void stage_sense(const Model& m, State& s);
// (q_sens, q_img, t) => residual, detected, source, t_switch, ref_switch; ref at the switch
void stage_detect(const Model& m, State& s);
// thesis PD: (source, q_des_img, q_img, ref, q_sens, qd_sens, qd_vel) => e, edot, tau_cmd, tau;
//   a law (the Observation, law_data) => its memory, tau_cmd or qd_ref; a velocity law on an
//   arm with dynamics, the inner loop: (qd_ref, measured q, qd, nominal_data) => integral,
//   tau_cmd, tau
void stage_control(const Model& m, State& s);
// (q, qd, tau, t, robot, origins' cos/sin q2) => tau_dist, qdd
void stage_dynamics(const Model& m, State& s);
// (q, qd, qdd, tau, tau_dist, robot) => q, qd, step, t; a kinematic robot: (q, qd_ref) => q, qd
void stage_integrate(const Model& m, State& s);

// The state at t = 0: at rest at the desired pose unless the model gives q0, qd0.
State initial_state(const Model& m);

// Runs the stages up to dynamics: afterwards s holds one consistent row
// (state, the tau applied over the next step, the qdd it produces).
void evaluate(const Model& m, State& s);

// Whether s is finite and within the divergence bound.
inline bool state_ok(const Model& m, const State& s) {
  bool ok = true;
  for_each_joint(s.dof(), [&](int i) {
    ok &= std::isfinite(s.q[i]) && std::abs(s.qd[i]) <= m.sim.max_velocity;  // NaN fails too
  });
  return ok;
}

// What is wrong with a state that is not state_ok().
std::string divergence_message(const Model& m, const State& s);

struct RunResult {
  Metrics metrics;
  long steps = 0;         // steps integrated
  bool diverged = false;
  bool failed = false;    // stopped by a ModelFailure (a mark lost, ...)
  std::string message;    // why it diverged or failed
};

// The most steps a run may take (about 4 minutes of the SCARA step); the loader refuses more.
inline constexpr long kMaxSteps = 1'000'000'000;

// Number of steps of the model: round(duration / dt), at most kMaxSteps.
long step_count(const Model& m);

// Runs the model to its duration; on_row sees every log_every-th evaluated step.
RunResult run(const Model& m, long log_every, const std::function<void(const State&)>& on_row);

}  // namespace vservo
