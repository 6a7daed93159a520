#include "sim/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/vision/feature_vision.hpp"

namespace vservo {

Metrics::Metrics(int n) {
  for (JointVec* v : {&max_abs_e, &sum_sq_e, &max_abs_e_true, &max_abs_e_true_after,
                      &max_abs_tau, &max_abs_tau_after, &saturated_steps})
    v->setZero(n);
  last_outside.setConstant(n, -1.0);
  detected.setConstant(n, -1.0);
}

JointVec Metrics::rms_e() const {
  if (samples == 0) return JointVec::Zero(dof());
  return (sum_sq_e / static_cast<double>(samples)).cwiseSqrt();
}

JointVec Metrics::settling_time() const {
  JointVec ts(dof());
  for (int i = 0; i < dof(); ++i) {
    if (last_outside[i] < 0.0)
      ts[i] = 0.0;
    else if (last_outside[i] >= t_last)
      ts[i] = std::numeric_limits<double>::quiet_NaN();
    else
      ts[i] = last_outside[i] + dt;
  }
  return ts;
}

JointVec Metrics::saturated_time() const { return saturated_steps * dt; }

namespace {

// (servo memory, the servo camera's delivered image and true pose, the target's pose) => servo
void accumulate_servo(ServoMetrics& sm, const Model& model, const State& s) {
  const FeatureVision& v = *model.vision;
  const std::size_t c = static_cast<std::size_t>(model.servo.camera);
  const CameraModel& cam = *v.cameras()[c].actual;
  const ServoMemory& sv = s.servo;
  const bool first = !sm.enabled;
  sm.enabled = true;
  const Pose target = v.feature_frame_pose(model.servo.target, s.arm.get(), s.arm_data.get(), s.q, s.t);
  sm.last_pose = target.inverse(Eigen::Isometry) * s.servo_camera;
  if (first) sm.goal = model.servo.goal;
  const Eigen::Vector3d camera = sm.last_pose.translation();
  if (!first) sm.camera_path += (camera - sm.last_camera).norm();
  sm.last_camera = camera;
  if (first) sm.min_margin = std::numeric_limits<double>::infinity();
  if (sv.iteration != sm.iterations) {
    if (sv.iteration == 0) sm.e_norm_initial = sv.e_norm;
    sm.e_norm_final = sv.e_norm;
    sm.iterations = sv.iteration;
    if (sv.converged && !sm.converged) sm.converged = true, sm.t_converged = s.t;
  }
  if (s.image_frame[c] == sm.frame) return;
  sm.frame = s.image_frame[c];
  const CameraImage& img = s.images[c];
  // per scene feature: its last pixel, NaN until it is first in front of the camera
  if (sm.last_px.size() != img.size())
    sm.last_px.assign(img.size(), Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN()));
  for (std::size_t i = 0; i < img.size(); ++i) {
    if (!std::holds_alternative<ScenePoint>(v.scene()[i].shape)) continue;
    const FeatureImage& fi = img[i];
    if (fi.why == Visibility::behind) continue;
    const Eigen::Vector2d px(fi.value[0], fi.value[1]);
    const double margin = std::min({px.x(), cam.width() - px.x(), px.y(), cam.height() - px.y()});
    sm.min_margin = std::min(sm.min_margin, margin);
    if (!std::isnan(sm.last_px[i].x())) sm.image_path += (px - sm.last_px[i]).norm();
    sm.last_px[i] = px;
  }
}

// (servo memory: the law's updates; true task errors, tool pose) => skill
void accumulate_skill(SkillMetrics& k, const State& s) {
  const ServoMemory& sv = s.servo;
  const bool first = !k.enabled;
  k.enabled = true;
  if (first) k.task_initial = s.task_true;
  k.task_final = s.task_true;
  const double e0 = k.task_initial.squaredNorm();
  if (e0 > 0.0) k.overshoot = std::max(k.overshoot, -s.task_true.dot(k.task_initial) / e0);
  const Vec3 tool = s.tool_pose.translation();
  if (!first) k.tool_path += (tool - k.last_tool).norm();
  k.last_tool = tool;
  if (sv.iteration != k.iterations) {
    if (sv.iteration == 0) k.e_norm_initial = sv.e_norm;
    k.e_norm_final = sv.e_norm;
    k.iterations = sv.iteration;
    if (sv.converged && !k.converged) k.converged = true, k.t_converged = s.t;
  }
}

// (the law's memory, the true world) => grasp
void accumulate_grasp(GraspMetrics& g, const Model& model, const State& s) {
  const GraspTask& task = model.grasp;
  const PhaseMemory& pm = s.phases;
  const GraspWorld& w = s.world;
  const Vec3 tcp = w.tcp.translation();
  if (!g.started) g.tcp_start = tcp, g.started = true;
  else g.path += (tcp - g.last_tcp).norm();
  g.last_tcp = tcp;
  const Vec3 point = w.objects[static_cast<std::size_t>(task.target)] * task.reference;  // the tracked point, true
  const int before = g.phase;
  g.phase = pm.phase;
  const bool tracking = pm.phase >= 0 && pm.phase <= task.approach_phase && !pm.frozen;
  if (tracking && s.tracked.alive > 0 && !std::isnan(w.true_centre.x()))
    g.error_2d = (s.tracked.centre - w.true_centre).norm();
  if (pm.has_estimate) {
    const double err = (pm.estimate - point).norm();
    if (std::isnan(g.est_error_initial)) g.est_error_initial = (pm.initial_estimate - point).norm();
    if (tracking || std::isnan(g.est_error_final)) g.est_error_final = err;
    g.delta_est = (pm.estimate - pm.initial_estimate).norm();
  }
  if (task.approach_phase >= 0 && before == task.approach_phase && pm.phase > task.approach_phase) {
    g.error_3d = (tcp - (point + task.approach_offset)).norm();
  }
  if (w.closed && !g.closed) g.distance = (tcp - g.tcp_start).norm();
  g.force_max = std::max(g.force_max, w.contact.force);
  g.penetration_max = std::max(g.penetration_max, w.contact.penetration);
  if (task.descent_phase >= 0) {
    if (pm.phase == task.descent_phase && std::isnan(g.t_force_cross) && w.contact.force > task.force_threshold)
      g.t_force_cross = s.t;
    if (before == task.descent_phase && pm.phase > task.descent_phase)
      g.t_descent_end = s.t, g.penetration_at_stop = w.contact.penetration;
  }
  g.max_excursion = pm.max_excursion;
  g.closed = w.closed;
  g.capture = w.capture;
  if (w.held >= 0) g.lifted = w.objects[static_cast<std::size_t>(w.held)].translation().z() -
                             task.objects[static_cast<std::size_t>(w.held)].pose(task.table).translation().z();
  if (!pm.done || g.done) return;
  g.done = true;
  g.t_end = s.t;
  g.success = w.held == task.target && g.lifted >= task.lifted;
  if (g.success) return;
  char text[200];
  if (!w.closed) {
    g.failure = GraspFailure::timeout, g.reason = "the hand never closed";
  } else if (w.capture.result == grasp::Capture::too_wide) {
    g.failure = GraspFailure::orientation;
    std::snprintf(text, sizeof text, "orientation: the object is %.3g m across the fingers, which open %.3g m",
                  w.capture.width, model.grasp.hand.opening);
    g.reason = text;
  } else if (w.capture.result != grasp::Capture::caught) {
    g.failure = GraspFailure::wrong_estimate;
    std::snprintf(text, sizeof text, "wrong estimate: the hand closed %.3g m off the object's centre along the fingers, %.3g m across%s",
                  w.capture.offset_closing, w.capture.offset_across,
                  w.capture.result == grasp::Capture::too_high ? ", its fingertips above the object's middle" : "");
    g.reason = text;
  } else if (w.slipped) {
    g.failure = GraspFailure::slipped, g.reason = "slipped: the grip cannot hold the object's weight";
  } else {
    g.failure = GraspFailure::wrong_estimate, g.reason = "the object was not lifted";
  }
}

}  // namespace

void start_grasp_metrics(GraspMetrics& g, const Model& model) {
  g.enabled = true;
  g.object = model.grasp.objects[static_cast<std::size_t>(model.grasp.target)].label;
}

void note_grasp_failure(GraspMetrics& g, const State& s, const std::string& message) {
  g.failure = s.phases.failure == GraspFailure::none ? GraspFailure::timeout : s.phases.failure;
  g.reason = message;
  g.t_end = s.t;
  g.success = false;
}

void start_skill_metrics(SkillMetrics& k, const Model& model) {
  const SkillTask& t = model.skill;
  k.depth_axis = t.depth_axis;
  k.calibration_rotation = std::max(t.calibration_rotation[0], t.calibration_rotation[1]);
  k.calibration_translation = std::max(t.calibration_translation[0], t.calibration_translation[1]);
  for (std::size_t i = 0; i < t.skills.size() && k.point_to_point < 0; ++i)
    if (t.skills[i]->type() == skills::SkillType::point_to_point) k.point_to_point = static_cast<int>(i);
}

double SkillMetrics::task_error() const {
  if (!enabled) return std::numeric_limits<double>::quiet_NaN();  // not one step run
  double worst = 0.0;
  for (int i = 0; i + 3 <= task_final.size(); i += 3) worst = std::max(worst, task_final.segment<3>(i).norm());
  return worst;
}

double SkillMetrics::depth_error() const {
  if (point_to_point < 0 || !enabled) return std::numeric_limits<double>::quiet_NaN();
  return std::abs(task_final.segment<3>(3 * point_to_point).dot(depth_axis));
}

double SkillMetrics::lateral_error() const {
  if (point_to_point < 0 || !enabled) return std::numeric_limits<double>::quiet_NaN();
  const Vec3 e = task_final.segment<3>(3 * point_to_point);
  return (e - e.dot(depth_axis) * depth_axis).norm();
}

double ServoMetrics::position_error() const {
  return (last_pose.translation() - goal.inverse(Eigen::Isometry).translation()).norm();
}

double ServoMetrics::rotation_error() const {
  return Eigen::AngleAxisd(goal.linear() * last_pose.linear()).angle();  // c*_R_o o_R_c = c*_R_c
}

void accumulate(Metrics& m, const Model& model, const State& s) {
  if (model.servo.camera >= 0) accumulate_servo(m.servo, model, s);
  if (model.skill.enabled) accumulate_skill(m.skill, s);
  if (model.grasp.enabled) accumulate_grasp(m.grasp, model, s);
  ++m.samples;
  m.dt = model.sim.dt;
  m.t_last = s.t;
  m.false_alarms = s.false_alarms;
  m.t_switch = s.t_switch;
  const bool after = s.t >= model.metrics.transient;
  m.reached_after = m.reached_after || after;
  // One pass over the joints: the step's hottest loop after the physics.
  for_each_joint(m.dof(), [&](int i) {
    const double e = std::abs(s.e[i]), tau = std::abs(s.tau[i]);
    const double e_true = std::abs(s.ref.q[i] - s.q[i]);
    m.max_abs_e[i] = std::max(m.max_abs_e[i], e);
    m.sum_sq_e[i] += s.e[i] * s.e[i];
    m.max_abs_e_true[i] = std::max(m.max_abs_e_true[i], e_true);
    if (after) {
      m.max_abs_e_true_after[i] = std::max(m.max_abs_e_true_after[i], e_true);
      m.max_abs_tau_after[i] = std::max(m.max_abs_tau_after[i], tau);
    }
    m.max_abs_tau[i] = std::max(m.max_abs_tau[i], tau);
    m.detected[i] = s.detected[i];
    if (e_true > model.metrics.settling_band[i]) m.last_outside[i] = s.t;
    if (model.limits.torque_enabled && std::abs(s.tau_cmd[i]) > model.limits.torque[i])
      m.saturated_steps[i] += 1.0;
  });
}

}  // namespace vservo
