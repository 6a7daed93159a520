#include "io/metric_table.hpp"

#include <limits>

namespace vservo {

namespace {
constexpr const char* kError = "rad, rad, m";
constexpr const char* kTorque = "N m, N m, N";
using Shown = MetricColumn::Shown;

Vec3 detection_times(const RunResult& r) {
  return r.metrics.detected.unaryExpr(
      [](double v) { return v < 0 ? std::numeric_limits<double>::quiet_NaN() : v; });
}
}  // namespace

const std::vector<MetricColumn>& metric_columns() {
  static const std::vector<MetricColumn> table = {
      {"max_abs_e", "max |e| (image)", kError, Shown::always,
       [](const RunResult& r) { return r.metrics.max_abs_e; }},
      {"rms_e", "RMS e (image)", kError, Shown::always,
       [](const RunResult& r) { return r.metrics.rms_e(); }},
      {"max_abs_e_true", "max |e_true|", kError, Shown::always,
       [](const RunResult& r) { return r.metrics.max_abs_e_true; }},
      {"max_abs_e_true_after", "max |e_true|, t >= %g s", kError, Shown::always,
       [](const RunResult& r) { return r.metrics.max_abs_e_true_after; }},
      {"settling_time", "settling time (band)", "s (nan: not settled)", Shown::always,
       [](const RunResult& r) { return r.metrics.settling_time(); }},
      {"peak_abs_tau", "peak |tau|", kTorque, Shown::always,
       [](const RunResult& r) { return r.metrics.max_abs_tau; }},
      {"peak_abs_tau_after", "peak |tau|, t >= %g s", kTorque, Shown::always,
       [](const RunResult& r) { return r.metrics.max_abs_tau_after; }},
      {"saturated_time", "time saturated", "s", Shown::torque_limited,
       [](const RunResult& r) { return r.metrics.saturated_time(); }},
      {"fault_detected_at", "fault detected at", "s (nan: never)", Shown::never, detection_times},
  };
  return table;
}

}  // namespace vservo
