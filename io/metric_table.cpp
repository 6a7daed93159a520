#include "io/metric_table.hpp"

#include "io/csv_writer.hpp"

#include <cstdio>
#include <limits>

namespace vservo {

namespace {
using Shown = MetricColumn::Shown;
using Quantity = MetricColumn::Quantity;

// A maximum over t >= transient of a run that ended before it (diverged, or shorter) is none,
// not 0.
JointVec after(const RunResult& r, const JointVec& v) {
  return r.metrics.reached_after ? v
                                 : JointVec::Constant(v.size(), std::numeric_limits<double>::quiet_NaN());
}

JointVec detection_times(const RunResult& r) {
  return r.metrics.detected.unaryExpr(
      [](double v) { return v < 0 ? std::numeric_limits<double>::quiet_NaN() : v; });
}
}  // namespace

const std::vector<MetricColumn>& metric_columns() {
  static const std::vector<MetricColumn> table = {
      {"max_abs_e", "max |e| (image)", Quantity::position, "", Shown::always,
       [](const RunResult& r) { return r.metrics.max_abs_e; }},
      {"rms_e", "RMS e (image)", Quantity::position, "", Shown::always,
       [](const RunResult& r) { return r.metrics.rms_e(); }},
      {"max_abs_e_true", "max |e_true|", Quantity::position, "", Shown::always,
       [](const RunResult& r) { return r.metrics.max_abs_e_true; }},
      {"max_abs_e_true_after", "max |e_true|, t >= %g s", Quantity::position, "", Shown::always,
       [](const RunResult& r) { return after(r, r.metrics.max_abs_e_true_after); }, true},
      {"settling_time", "settling time (band)", Quantity::time, " (nan: not settled)",
       Shown::always, [](const RunResult& r) { return r.metrics.settling_time(); }},
      {"peak_abs_tau", "peak |tau|", Quantity::torque, "", Shown::always,
       [](const RunResult& r) { return r.metrics.max_abs_tau; }},
      {"peak_abs_tau_after", "peak |tau|, t >= %g s", Quantity::torque, "", Shown::always,
       [](const RunResult& r) { return after(r, r.metrics.max_abs_tau_after); }, true},
      {"saturated_time", "time saturated", Quantity::time, "", Shown::torque_limited,
       [](const RunResult& r) { return r.metrics.saturated_time(); }},
      {"fault_detected_at", "fault detected at", Quantity::time, " (nan: never)", Shown::never,
       detection_times},
  };
  return table;
}

bool metric_fits(const MetricColumn& c, const Model& m) {
  const std::string_view n = c.name;
  if (n == "peak_abs_tau" || n == "peak_abs_tau_after" || n == "saturated_time") return produces(m, Needs::dynamics);
  if (n == "fault_detected_at") return produces(m, Needs::faults);
  return produces(m, Needs::reference);  // the image and true joint errors, the settling time
}

namespace {
// "converged in N WHAT (t = T s, |e| = E)", or why not
std::string outcome(const RunResult& r, bool converged, long n, double t, double e, const char* what) {
  char text[200];
  if (converged)
    std::snprintf(text, sizeof text, "converged in %ld %s (t = %g s, |e| = %.3g)", n, what, t, e);
  else if (r.diverged || r.failed)
    std::snprintf(text, sizeof text, "did not converge: stopped after %ld %s (|e| = %.3g)", n, what, e);
  else
    std::snprintf(text, sizeof text, "did not converge in %ld %s (|e| = %.3g)", n, what, e);
  return text;
}
}  // namespace

std::string servo_outcome(const RunResult& r) {
  const ServoMetrics& s = r.metrics.servo;
  return outcome(r, s.converged, s.iterations, s.t_converged, s.e_norm_final, "iterations");
}

const std::vector<ServoColumn>& servo_columns() {
  constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
  static const std::vector<ServoColumn> table = {
      {"converged", "1", [](const ServoMetrics& s) { return s.converged ? 1.0 : 0.0; }},
      {"iterations", "1", [](const ServoMetrics& s) { return static_cast<double>(s.iterations); }},
      {"converged_at", "s", [](const ServoMetrics& s) { return s.converged ? s.t_converged : kNone; }},
      {"e_norm_initial", "1", [](const ServoMetrics& s) { return s.e_norm_initial; }},
      {"e_norm_final", "1", [](const ServoMetrics& s) { return s.e_norm_final; }},
      {"image_path", "px", [](const ServoMetrics& s) { return s.image_path; }},
      {"camera_path", "m", [](const ServoMetrics& s) { return s.camera_path; }},
      {"min_margin", "px", [](const ServoMetrics& s) { return s.min_margin; }},
      {"position_error", "m", [](const ServoMetrics& s) { return s.position_error(); }},
      {"rotation_error", "rad", [](const ServoMetrics& s) { return s.rotation_error(); }},
  };
  return table;
}

std::string skill_outcome(const RunResult& r) {
  const SkillMetrics& s = r.metrics.skill;
  return outcome(r, s.converged, s.iterations, s.t_converged, s.e_norm_final, "updates");
}

const std::vector<SkillColumn>& skill_columns() {
  constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
  static const std::vector<SkillColumn> table = {
      {"converged", "1", [](const SkillMetrics& s) { return s.converged ? 1.0 : 0.0; }},
      {"iterations", "1", [](const SkillMetrics& s) { return static_cast<double>(s.iterations); }},
      {"converged_at", "s", [](const SkillMetrics& s) { return s.converged ? s.t_converged : kNone; }},
      {"e_norm_initial", "1", [](const SkillMetrics& s) { return s.iterations >= 0 ? s.e_norm_initial : kNone; }},
      {"e_norm_final", "1", [](const SkillMetrics& s) { return s.iterations >= 0 ? s.e_norm_final : kNone; }},
      {"task_error", "m", [](const SkillMetrics& s) { return s.task_error(); }},
      {"lateral_error", "m", [](const SkillMetrics& s) { return s.lateral_error(); }},
      {"depth_error", "m", [](const SkillMetrics& s) { return s.depth_error(); }},
      {"overshoot", "1", [](const SkillMetrics& s) { return s.enabled ? s.overshoot : kNone; }},
      {"tool_path", "m", [](const SkillMetrics& s) { return s.enabled ? s.tool_path : kNone; }},
      {"calibration_rotation", "rad", [](const SkillMetrics& s) { return s.calibration_rotation; }},
      {"calibration_translation", "m", [](const SkillMetrics& s) { return s.calibration_translation; }},
  };
  return table;
}

std::string grasp_outcome(const RunResult& r) {
  const GraspMetrics& g = r.metrics.grasp;
  char text[400];
  if (g.success)
    std::snprintf(text, sizeof text, "grasped and lifted the %s (t = %g s; 3-D error %.3g cm, 2-D error %.3g px)",
                  g.object.c_str(), g.t_end, 100.0 * g.error_3d, g.error_2d);
  else
    std::snprintf(text, sizeof text, "failed (%s): %s", failure_name(g.failure), g.reason.c_str());
  return text;
}

const std::vector<GraspColumn>& grasp_columns() {
  constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
  static const std::vector<GraspColumn> table = {
      {"object", "", nullptr, [](const GraspMetrics& g) { return g.object; }},
      {"success", "1", [](const GraspMetrics& g) { return g.success ? 1.0 : 0.0; }},
      {"failure", "", nullptr, [](const GraspMetrics& g) { return std::string(failure_name(g.failure)); }},
      {"error_2d", "px", [](const GraspMetrics& g) { return g.error_2d; }},
      {"error_3d", "m", [](const GraspMetrics& g) { return g.error_3d; }},
      {"delta_est", "m", [](const GraspMetrics& g) { return g.delta_est; }},
      {"distance", "m", [](const GraspMetrics& g) { return g.distance; }},
      {"est_error_initial", "m", [](const GraspMetrics& g) { return g.est_error_initial; }},
      {"est_error_final", "m", [](const GraspMetrics& g) { return g.est_error_final; }},
      {"tcp_path", "m", [](const GraspMetrics& g) { return g.enabled ? g.path : kNone; }},
      {"t_end", "s", [](const GraspMetrics& g) { return g.t_end; }},
      {"force_max", "N", [](const GraspMetrics& g) { return g.force_max; }},
      {"penetration_max", "m", [](const GraspMetrics& g) { return g.penetration_max; }},
      {"t_force_cross", "s", [](const GraspMetrics& g) { return g.t_force_cross; }},
      {"t_descent_end", "s", [](const GraspMetrics& g) { return g.t_descent_end; }},
      {"penetration_at_stop", "m", [](const GraspMetrics& g) { return g.penetration_at_stop; }},
      {"max_excursion", "rad", [](const GraspMetrics& g) { return g.max_excursion; }},
      {"lifted", "m", [](const GraspMetrics& g) { return g.lifted; }},
      {"capture_offset_closing", "m", [](const GraspMetrics& g) { return g.closed ? g.capture.offset_closing : kNone; }},
      {"capture_offset_across", "m", [](const GraspMetrics& g) { return g.closed ? g.capture.offset_across : kNone; }},
      {"reason", "", nullptr, [](const GraspMetrics& g) { return g.reason; }},
  };
  return table;
}

std::string metric_unit(const MetricColumn& c, const Model& m) {
  std::string u;
  if (c.quantity == Quantity::time) {
    u = "s";
  } else {
    for (int i = 0; i < m.dof(); ++i) {
      if (i) u += ", ";
      u += joint_unit(m.joint_kind(i), c.quantity == Quantity::torque ? JointQuantity::force
                                                                      : JointQuantity::position);
    }
  }
  return u + c.note;
}

}  // namespace vservo
