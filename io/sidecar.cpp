#include "io/sidecar.hpp"

#include <cmath>
#include <limits>

#include "io/atomic_file.hpp"
#include "io/metric_table.hpp"
#include "io/version.hpp"

namespace vservo {

namespace {
nlohmann::json arr(const JointVec& v) {
  nlohmann::json a = nlohmann::json::array();
  for (double x : v) a.push_back(std::isfinite(x) ? nlohmann::json(x) : nullptr);
  return a;
}
}  // namespace

nlohmann::json servo_json(const ServoMetrics& s) {
  nlohmann::json j = nlohmann::json::object();
  for (const ServoColumn& c : servo_columns()) {
    const double v = c.get(s);
    j[c.name] = std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
  }
  j["converged"] = s.converged;
  j["iterations"] = s.iterations;
  return j;
}

nlohmann::json skill_json(const RunResult& r, const SkillTask& task) {
  const SkillMetrics& s = r.metrics.skill;
  nlohmann::json j = nlohmann::json::object();
  for (const SkillColumn& c : skill_columns()) {
    const double v = c.get(s);
    j[c.name] = std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
  }
  j["converged"] = s.converged;
  j["iterations"] = s.iterations;
  nlohmann::json per = nlohmann::json::object();
  for (std::size_t k = 0; k < task.names.size(); ++k) {
    const int i = 3 * static_cast<int>(k);
    if (i + 3 <= s.task_final.size()) per[task.names[k]] = s.task_final.segment<3>(i).norm();
  }
  j["task_errors"] = per;
  return j;
}

nlohmann::json grasp_json(const RunResult& r, const GraspTask& task) {
  const GraspMetrics& g = r.metrics.grasp;
  nlohmann::json j = nlohmann::json::object();
  for (const GraspColumn& c : grasp_columns()) {
    if (c.text) {
      j[c.name] = c.text(g);
      continue;
    }
    const double v = c.number(g);
    j[c.name] = std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
  }
  j["success"] = g.success;
  j["phases"] = task.phase_names;
  j["phase_reached"] = g.phase < 0 ? nlohmann::json(nullptr)
                       : g.phase >= static_cast<int>(task.phase_names.size()) ? nlohmann::json("done")
                                                                              : nlohmann::json(task.phase_names[static_cast<std::size_t>(g.phase)]);
  return j;
}

nlohmann::json metrics_json(const RunResult& r, const SkillTask* skill, const GraspTask* grasp) {
  const Metrics& m = r.metrics;
  nlohmann::json j = {
      {"steps", r.steps},
      {"diverged", r.diverged},
      {"failed", r.failed},
      {"divergence", r.diverged ? r.message : std::string()},
      {"failure", r.failed ? r.message : std::string()},
      {"false_alarms", m.false_alarms},
      {"recovery_started_at", m.t_switch < 0 ? nlohmann::json(nullptr) : nlohmann::json(m.t_switch)},
  };
  for (const MetricColumn& c : metric_columns()) j[c.name] = arr(c.get(r));
  if (m.servo.enabled) j["servo"] = servo_json(m.servo);
  if (skill && skill->enabled) j["skill"] = skill_json(r, *skill);
  if (grasp && grasp->enabled && r.metrics.grasp.enabled) j["grasp"] = grasp_json(r, *grasp);
  return j;
}

nlohmann::json sidecar_json(const Scenario& sc, const RunResult& r, const std::string& csv_path,
                            long rows) {
  nlohmann::json cols = nlohmann::json::array();
  for (const Column& c : trace_columns(sc))
    cols.push_back({{"name", c.name}, {"unit", c.unit}, {"description", c.what}});
  return {
      {"program", "vservo-sim"},
      {"version", kVersion},
      {"commit", git_commit()},
      {"scenario", sc.model.name},
      {"source", sc.source},
      {"seed", sc.model.seed},
      {"csv", csv_path},
      {"rows", rows},
      {"metrics", metrics_json(r, &sc.model.skill, &sc.model.grasp)},
      {"columns", cols},
      {"parameters", sc.resolved},
  };
}

std::string json_text(const nlohmann::json& j) {
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

void write_sidecar(const std::string& path, const nlohmann::json& j) {
  AtomicFile f(path);
  f.write(json_text(j));
  f.commit();
}

std::string sidecar_path(const std::string& csv) {
  std::filesystem::path p(csv);
  p.replace_extension(".json");
  return p.string();
}

void publish_run(TraceWriter& trace, const nlohmann::json& sidecar) {
  AtomicFile side(sidecar_path(trace.file()->path().string()));
  side.write(json_text(sidecar));
  trace.finish();
  publish_together(side, *trace.file());
}

}  // namespace vservo
