#include "sim/simulation.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "sim/control/inner_loop.hpp"
#include "sim/control/law.hpp"
#include "sim/controller.hpp"
#include "sim/dynamics.hpp"
#include "sim/errors.hpp"
#include "sim/fault_tolerance.hpp"
#include "sim/grasp/world.hpp"
#include "sim/integrator.hpp"
#include "sim/measure/joint_vision.hpp"
#include "sim/measurement.hpp"

namespace vservo {

void stage_reference(const Model& m, State& s) {
  reference_at(m.robot, m.trajectory, s.t, s.ref);
  recovered_reference(m, s);
}

void stage_sense(const Model& m, State& s) { read_sensors(m, s); }

void stage_world(const Model& m, State& s) {
  if (m.grasp.enabled) update_world(m, s);
}

void stage_detect(const Model& m, State& s) {
  detect_and_switch(m, s);
  // A recovery that starts now changes this step's reference already, not the next one's.
  if (s.t_switch == s.t) recovered_reference(m, s);
}

void stage_robot(const Model& m, State& s) {
  const LinkLengthError& le = m.errors.link_length;
  if (!le.enabled || s.t < s.next_link_draw) return;
  s.robot = draw_link_lengths(le, m.robot, s.rng_link);
  s.next_link_draw = le.redraw_period > 0.0 ? s.t + le.redraw_period
                                            : std::numeric_limits<double>::infinity();
}

namespace {

// Captures a frame of each camera that is due, returns what the cameras deliver now: the
// overhead coordinates (I1, J1, I2, J2) from one queue, the side coordinate K from the other.
ImagePoints delivered_image(const Model& m, State& s) {
  const OverheadCamera& c1 = m.cameras.overhead;
  const SideCamera& c2 = m.cameras.side;
  const double slack = 1e-6 * m.sim.dt;  // k dt and n / rate may differ in the last bit
  const bool due1 = s.overhead_frames.due(s.t, slack);
  const bool due2 = s.side_frames.due(s.t, slack);
  if (due1 || due2) {
    ImagePoints noise;
    const bool noisy = m.errors.image_noise.enabled;
    if (noisy) noise = draw_image_noise(m.errors.image_noise, m.cameras, s.rng_image);
    ImagePoints shot;
    if (m.pixels) {
      // Rendered: search where the marks were last seen; coordinate noise on what is found.
      const FrameQueue& q = s.overhead_frames;
      const ImagePoints* last =
          q.captured > 0 ? &q.frames[static_cast<std::size_t>(q.captured - 1) & (FrameQueue::kRing - 1)]
                         : nullptr;
      const long frame = std::max(s.overhead_frames.captured, s.side_frames.captured);
      shot = m.pixels->measure(s.origins, last, stream_seed(m.seed, 1000 + static_cast<std::uint64_t>(frame)));
      if (noisy) {
        shot.I1 += noise.I1, shot.J1 += noise.J1, shot.I2 += noise.I2, shot.J2 += noise.J2;
        shot.K += noise.K;
      }
    } else {
      shot = project(m.cameras, s.origins, noisy ? &noise : nullptr);
    }
    const auto advance = [&](FrameQueue& q, double rate) {
      q.push(shot);
      q.schedule(rate, s.t);
    };
    if (due1) advance(s.overhead_frames, c1.timing.frame_rate);
    if (due2) advance(s.side_frames, c2.timing.frame_rate);
  }
  ImagePoints img = s.overhead_frames.delivered(c1.timing.latency, s.frame_overhead);
  img.K = s.side_frames.delivered(c2.timing.latency, s.frame_side).K;
  return img;
}

// (true robot, scene) => the stereo skills' true task errors and the tool's pose
void measure_skill_task(const Model& m, State& s) {
  const FeatureVision& v = *m.vision;
  const auto& scene = v.scene();
  thread_local std::vector<Vec3> world;
  world.assign(scene.size(), Vec3::Zero());
  for (std::size_t i = 0; i < scene.size(); ++i)
    if (const auto* p = std::get_if<ScenePoint>(&scene[i].shape))
      world[i] = v.feature_frame_pose(static_cast<int>(i), s.arm.get(), s.arm_data.get(), s.q, s.t) * p->p;
  s.task_true.resize(3 * static_cast<int>(m.skill.skills.size()));
  for (std::size_t k = 0; k < m.skill.skills.size(); ++k)
    s.task_true.segment<3>(3 * static_cast<int>(k)) = m.skill.skills[k]->task_error(world);
  s.tool_pose = s.arm->frame_pose(*s.arm_data, s.q, m.skill.frame);
}

// (the tracker camera's delivered frame, the true robot) => tracked (drift, loss, centre), the
// selection's true centre: its features projected by the true camera without noise or drift
void track_selection(const Model& m, State& s, std::size_t c) {
  const Tracker& tr = *m.tracker;
  tr.update(s.images[c], s.image_frame[c], s.t, s.rng_tracker, s.tracked);
  if (!m.grasp.enabled) return;
  const FeatureVision& v = *m.vision;
  const int ci = static_cast<int>(c);
  const Pose cam = v.camera_pose(ci, s.arm.get(), s.arm_data.get(), s.q, true);
  const CameraModel& model = *v.cameras()[c].actual;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  int n = 0;
  for (int f : tr.params().features) {
    const auto& pt = std::get<ScenePoint>(v.scene()[static_cast<std::size_t>(f)].shape);
    const Eigen::Vector3d world = v.feature_frame_pose(f, s.arm.get(), s.arm_data.get(), s.q, s.t) * pt.p;
    const ImagePoint ip = model.project(cam.inverse() * world);
    if (ip.visible) sum += ip.px, ++n;
  }
  s.world.true_centre = n > 0 ? Eigen::Vector2d(sum / n) : Eigen::Vector2d::Constant(kNaN);
  s.world.camera = cam.translation();
}

// Each listed camera: a frame captured of the true robot and scene when one is due, the frame
// `latency` frames old delivered; the desired image from the nominal robot at q_des.
void measure_listed_cameras(const Model& m, State& s) {
  const FeatureVision& v = *m.vision;
  const double slack = 1e-6 * m.sim.dt;  // k dt and n / rate may differ in the last bit
  for (std::size_t c = 0; c < v.cameras().size(); ++c) {
    const CameraTiming& timing = v.cameras()[c].timing;
    FrameRing<CameraImage>& ring = s.camera_frames[c];
    const int ci = static_cast<int>(c);
    if (ring.due(s.t, slack)) {
      v.capture(ci, s.arm.get(), s.arm_data.get(), s.q, s.t, s.rng_camera, ring.slot());
      ring.push_slot();
      ring.schedule(timing.frame_rate, s.t);
    }
    s.images[c] = ring.delivered(timing.latency, s.image_frame[c]);
    if (m.tracker && ci == m.tracker->params().camera && s.image_frame[c] != s.tracked.frame) track_selection(m, s, c);
    // a law with a goal of its own leaves the image it set at the start (or none)
    if (follows_reference(m)) v.desired(ci, m.arm.get(), s.nominal_data.get(), s.ref.q, s.t, s.images_des[c]);
  }
  if (m.servo.camera >= 0) s.servo_camera = v.camera_pose(m.servo.camera, s.arm.get(), s.arm_data.get(), s.q, true);
  if (m.skill.enabled) measure_skill_task(m, s);
}

}  // namespace

void stage_measure(const Model& m, State& s) {
  if (m.vision) measure_listed_cameras(m, s);
  if (m.joint_vision) {
    // A general arm's cameras: the true robot measured, the desired pose through the nominal.
    const bool first = s.step == 0;
    s.q_img = m.joint_vision->measure(*s.arm, s.q, first ? s.q : s.q_img, s.rng_image);
    s.q_des_img = m.joint_vision->desired(s.ref.q, first ? s.ref.q : s.q_des_img);
    return;
  }
  if (!m.cameras.enabled) return;
  // The digital image changes only when a mark crosses a pixel: between crossings the
  // recovered joints are the same numbers, so they are recomputed only on change.
  // The cameras see the true robot; the desired image is drawn with the nominal one.
  s.origins = forward_kinematics(s.robot, Vec3(s.q));
  const ImagePoints img = delivered_image(m, s);
  if (s.step == 0 || !(img == s.img))
    s.q_img = joints_from_image(m.robot, m.cameras, img, Vec3(s.step == 0 ? s.q : s.q_img));
  s.img = img;
  s.origins_des = forward_kinematics(m.robot, Vec3(s.ref.q));
  const ImagePoints img_des = project(m.cameras, s.origins_des);
  if (s.step == 0 || !(img_des == s.img_des))
    s.q_des_img = joints_from_image(m.robot, m.cameras, img_des,
                                    Vec3(s.step == 0 ? s.ref.q : s.q_des_img));
  s.img_des = img_des;
}

void stage_control(const Model& m, State& s) {
  if (!m.law) {
    pd_control(m.controller, m.limits, m.sim.dt, s, s);  // State: an Observation, a ControlMemory
    return;
  }
  m.law->control(s, m.sim.dt, s);
  if (m.law->command() != Command::joint_velocity) return;
  if (s.arm->kinematic()) {
    // qd_ref is the robot's velocity over the next step (stage_integrate): no torque.
    s.tau_cmd.setZero();
    s.tau.setZero();
    return;
  }
  JointVec q, qd;
  measured_joints(s, q, qd);
  inner_loop(*m.inner, m.arm.get(), s.nominal_data.get(), m.limits, m.sim.dt, q, qd, s);
}

void stage_dynamics(const Model& m, State& s) {
  if (s.disturbed) s.tau_dist = disturbance_at(m.errors.disturbance, s.t);
  if (s.arm && s.arm->kinematic()) return;  // velocity-controlled: qdd stays zero
  if (s.arm) {
    s.qdd = m.grasp.enabled ? s.arm->forward_dynamics(*s.arm_data, s.q, s.qd, s.tau + s.tau_dist + s.tau_contact)
                            : s.arm->forward_dynamics(*s.arm_data, s.q, s.qd, s.tau + s.tau_dist);
    return;
  }
  // The analytic SCARA: cos q2, sin q2 of this pose come from the kinematics of stage_measure.
  const Vec3 qd(s.qd[0], s.qd[1], s.qd[2]);
  const Vec3 f(s.tau[0] + s.tau_dist[0], s.tau[1] + s.tau_dist[1], s.tau[2] + s.tau_dist[2]);
  const Vec3 qdd = forward_dynamics(s.robot, s.origins.cos_q2, s.origins.sin_q2, qd, f);
  for_each_joint(kScaraJoints, [&](int i) { s.qdd[i] = qdd[i]; });
}

void stage_integrate(const Model& m, State& s) {
  if (s.arm && s.arm->kinematic()) {
    // The commanded velocity held over the step, integrated exactly by the robot.
    s.qd = s.qd_ref;
    clamp_velocity(m.limits, s.qd);
    s.q = s.arm->integrate(s.q, s.qd, m.sim.dt);
    ++s.step;
    s.t = static_cast<double>(s.step) * m.sim.dt;
    return;
  }
  const Plant plant = s.arm ? Plant{nullptr, s.arm.get(), s.arm_data.get()} : Plant::analytic(s.robot);
  integrate(plant, m.sim.integrator, m.limits, m.sim.dt, s);
  ++s.step;
  s.t = static_cast<double>(s.step) * m.sim.dt;
}

State initial_state(const Model& m) {
  State s;
  s.resize(m.dof());
  if (m.sim.has_initial) {
    s.q = m.sim.q0;
    s.qd = m.sim.qd0;
  } else {
    s.q = reference_at(m.robot, m.trajectory, 0.0).q;
  }
  s.robot = m.robot;
  if (m.arm) {
    s.arm = m.arm_offsets.empty() ? m.arm : m.arm->with_offsets(m.arm_offsets);
    s.arm_data = s.arm->make_data();
  }
  s.rng_image = Rng(m.seed, Stream::image_noise);
  s.rng_link = Rng(m.seed, Stream::link_length);
  s.rng_sensors = Rng(m.seed, Stream::sensors);
  if (m.arm) s.nominal_data = m.arm->make_data();
  if (m.law) s.law_data = m.law->make_data();
  if (m.vision) {
    const std::size_t n = m.vision->cameras().size();
    s.rng_camera = Rng(m.seed, Stream::cameras);
    s.camera_frames.resize(n);
    s.image_frame.assign(n, 0);
    s.images.resize(n);
    s.images_des.resize(n);
    if (!follows_reference(m))
      for (std::size_t c = 0; c < n; ++c) m.law->goal_image(static_cast<int>(c), s.images_des[c]);
  }
  s.sensors_exact = m.faults.list.empty() && m.sensors.resolution.isZero(0.0) &&
                    m.sensors.noise.isZero(0.0);
  s.disturbed = !m.errors.disturbance.amplitude.isZero(0.0);
  if (m.tracker) s.rng_tracker = Rng(m.seed, Stream::tracker);
  if (m.grasp.enabled) {
    s.rng_force = Rng(m.seed, Stream::force);
    start_world(m, s);
  }
  for (int i = 0; i < m.dof(); ++i) s.source[i] = s.source_prev[i] = m.sensors.source[i];
  return s;
}

void State::resize(int n) {
  for (JointVec* v : {&q, &qd, &q_img, &q_des_img, &q_sens, &qd_sens, &qd_vel, &q_sens_prev, &residual, &q_held, &e,
                      &edot, &e_prev, &tau_cmd, &tau, &qd_ref, &integral, &tau_dist, &tau_contact, &qdd, &ref.q, &ref.qd,
                      &ref_switch.q, &ref_switch.qd})
    v->setZero(n);
  detected.setConstant(n, -1.0);
  sens_valid.fill(true);
}

void evaluate(const Model& m, State& s) {
  stage_reference(m, s);
  stage_robot(m, s);
  stage_measure(m, s);
  stage_world(m, s);
  stage_sense(m, s);
  stage_detect(m, s);
  stage_control(m, s);
  stage_dynamics(m, s);
}

std::string divergence_message(const Model& m, const State& s) {
  const int n = s.dof();
  for (int i = 0; i < 2 * n; ++i) {
    const bool vel = i >= n;
    const double v = vel ? s.qd[i - n] : s.q[i];
    const bool bad = !std::isfinite(v) || (vel && std::abs(v) > m.sim.max_velocity);
    if (bad) {
      std::ostringstream os;
      os << "simulation diverged at t = " << s.t << " s (step " << s.step << "): "
         << (vel ? "qd" : "q") << (vel ? i - n : i) + 1 << " = " << v;
      if (std::isfinite(v)) os << " exceeds simulation.max_velocity = " << m.sim.max_velocity;
      return os.str();
    }
  }
  return "simulation diverged";
}

long step_count(const Model& m) {
  const double n = std::round(m.sim.duration / m.sim.dt);
  return n < static_cast<double>(kMaxSteps) ? static_cast<long>(n) : kMaxSteps;
}

RunResult run(const Model& m, long log_every, const std::function<void(const State&)>& on_row) {
  RunResult result;
  result.metrics = Metrics(m.dof());
  if (m.skill.enabled) start_skill_metrics(result.metrics.skill, m);  // known before any step
  if (m.grasp.enabled) start_grasp_metrics(result.metrics.grasp, m);
  State s = initial_state(m);
  const long n = step_count(m);
  for (long k = 0; k < n; ++k) {
    try {
      evaluate(m, s);
    } catch (const ModelFailure& e) {
      result.failed = true;
      char at[48];
      std::snprintf(at, sizeof at, "stopped at t = %g s: ", s.t);
      result.message = at + std::string(e.what());
      if (m.grasp.enabled) note_grasp_failure(result.metrics.grasp, s, result.message);
      break;
    }
    accumulate(result.metrics, m, s);
    if (s.servo.stop) {
      // A visual-servo law ended the run: this row is its last (converged, or out of iterations).
      if (on_row) on_row(s);
      break;
    }
    if (on_row && k % log_every == 0) on_row(s);
    stage_integrate(m, s);
    ++result.steps;
    if (!state_ok(m, s)) {
      result.diverged = true;
      result.message = divergence_message(m, s);
      break;
    }
  }
  return result;
}

}  // namespace vservo
