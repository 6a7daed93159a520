#pragma once
// The per-joint metrics of a run, named once: the sidecar's `metrics`, the sweep summary's
// columns (NAME1 .. NAMEn) and the CLI's summary rows all come from this table.

#include <string>
#include <vector>

#include "sim/simulation.hpp"

namespace vservo {

struct MetricColumn {
  enum class Quantity { position, torque, time };
  const char* name;   // sidecar key; summary columns add the joint number
  const char* label;  // CLI row; "%g" stands for metrics.transient
  Quantity quantity;  // the unit of each joint's entry follows from it and the joint's kind
  const char* note;   // after the unit ("" or what NaN means)
  enum class Shown { always, torque_limited, never } shown;  // in the CLI summary
  JointVec (*get)(const RunResult&);  // NaN: none (never settled, never detected, not reached)
  bool after_transient = false;       // counts t >= transient only: NaN when the run ended before
};

const std::vector<MetricColumn>& metric_columns();
// Whether the model's run produces the metric (as its trace columns: image and true joint errors
// where a joint reference is followed, torques where the robot has dynamics, detections where a
// detector can run): the sweep summary's columns.
bool metric_fits(const MetricColumn& c, const Model& m);

// A visual-servo run's outcome in words: "converged in N iterations (t = T s)", "did not
// converge in N iterations (|e| = E)", or the reason it stopped.
std::string servo_outcome(const RunResult& r);

// A visual-servo run's scalar metrics as the sweep summary's columns (metrics.servo's keys).
struct ServoColumn {
  const char* name;
  const char* unit;
  double (*get)(const ServoMetrics&);  // NaN: none
};
const std::vector<ServoColumn>& servo_columns();

// A stereo-skill run's outcome in words, and its scalar metrics (metrics.skill's keys, the
// sweep summary's columns).
std::string skill_outcome(const RunResult& r);
struct SkillColumn {
  const char* name;
  const char* unit;
  double (*get)(const SkillMetrics&);  // NaN: none
};
const std::vector<SkillColumn>& skill_columns();

// A phased grasp's outcome in words, and its metrics (metrics.grasp's keys, the sweep
// summary's columns): numbers, or texts where `text` is given.
std::string grasp_outcome(const RunResult& r);
struct GraspColumn {
  const char* name;
  const char* unit;
  double (*number)(const GraspMetrics&);       // NaN: none
  std::string (*text)(const GraspMetrics&) = nullptr;  // a text column when given
};
const std::vector<GraspColumn>& grasp_columns();

// The units of a metric's entries for the model's joints: "rad, rad, m", "s (nan: never)".
std::string metric_unit(const MetricColumn& c, const Model& m);

}  // namespace vservo
