#include "io/sidecar.hpp"

#include <cmath>
#include <limits>

#include "io/atomic_file.hpp"
#include "io/csv_writer.hpp"
#include "io/version.hpp"

namespace vservo {

namespace {
nlohmann::json arr(const Vec3& v) {
  nlohmann::json a = nlohmann::json::array();
  for (int i = 0; i < 3; ++i) a.push_back(std::isfinite(v[i]) ? nlohmann::json(v[i]) : nullptr);
  return a;
}
}  // namespace

nlohmann::json metrics_json(const RunResult& r) {
  const Metrics& m = r.metrics;
  return {
      {"steps", r.steps},
      {"diverged", r.diverged},
      {"divergence", r.message},
      {"max_abs_e", arr(m.max_abs_e)},
      {"rms_e", arr(m.rms_e())},
      {"max_abs_e_true", arr(m.max_abs_e_true)},
      {"max_abs_e_true_after_transient", arr(m.max_abs_e_true_after)},
      {"peak_abs_tau", arr(m.max_abs_tau)},
      {"peak_abs_tau_after_transient", arr(m.max_abs_tau_after)},
      {"settling_time", arr(m.settling_time())},
      {"saturated_time", arr(m.saturated_time())},
      {"fault_detected_at", arr(m.detected.unaryExpr([](double v) {
         return v < 0 ? std::numeric_limits<double>::quiet_NaN() : v; }))},
      {"false_alarms", m.false_alarms},
      {"recovery_started_at", m.t_switch < 0 ? nlohmann::json(nullptr) : nlohmann::json(m.t_switch)},
  };
}

nlohmann::json sidecar_json(const Scenario& sc, const RunResult& r, const std::string& csv_path,
                            long rows) {
  nlohmann::json cols = nlohmann::json::array();
  for (const Column& c : csv_columns())
    cols.push_back({{"name", c.name}, {"unit", c.unit}, {"description", c.what}});
  return {
      {"program", "vservo-sim"},
      {"version", kVersion},
      {"scenario", sc.model.name},
      {"source", sc.source},
      {"seed", sc.model.seed},
      {"csv", csv_path},
      {"rows", rows},
      {"metrics", metrics_json(r)},
      {"columns", cols},
      {"parameters", sc.resolved},
  };
}

void write_sidecar(const std::string& path, const nlohmann::json& j) {
  AtomicFile f(path);
  f.write(j.dump(2));
  f.write("\n");
  f.commit();
}

}  // namespace vservo
