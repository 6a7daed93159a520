#pragma once
// The JSON sidecar FILE.json beside FILE.csv: program, scenario, seed, resolved parameters,
// columns with units, and the run's metrics. No wall time: the same scenario and seed
// give the same bytes.

#include <nlohmann/json.hpp>
#include <string>

#include "io/trace_writer.hpp"
#include "io/scenario.hpp"
#include "sim/simulation.hpp"

namespace vservo {

// The metrics of a run, with units in the key names' documentation (docs/scenario-schema.md).
// skill: a stereo-skill run's task (metrics.skill, docs/stereo-skills.md#metrics), or null.
nlohmann::json metrics_json(const RunResult& r, const SkillTask* skill = nullptr, const GraspTask* grasp = nullptr);
nlohmann::json skill_json(const RunResult& r, const SkillTask& task);
// A visual-servo run's outcome: metrics.servo (docs/visual-servoing.md#metrics).
nlohmann::json servo_json(const ServoMetrics& s);

nlohmann::json sidecar_json(const Scenario& sc, const RunResult& r, const std::string& csv_path,
                            long rows);

// Indented JSON and a newline; bytes that are not UTF-8 (a path) become U+FFFD, not an error.
std::string json_text(const nlohmann::json& j);

// Written atomically to `path`.
void write_sidecar(const std::string& path, const nlohmann::json& j);

// The sidecar beside a trace: FILE.json for FILE.csv, FILE.h5 (or FILE).
std::string sidecar_path(const std::string& csv);

// Finishes the trace, writes its sidecar, and publishes the two together (or neither).
void publish_run(TraceWriter& trace, const nlohmann::json& sidecar);

}  // namespace vservo
