#pragma once
// The per-joint metrics of a run, named once: the sidecar's `metrics`, the sweep summary's
// columns (NAME1, NAME2, NAME3) and the CLI's summary rows all come from this table.

#include <vector>

#include "sim/simulation.hpp"

namespace vservo {

struct MetricColumn {
  const char* name;   // sidecar key; summary columns add the joint number
  const char* label;  // CLI row; "%g" stands for metrics.transient
  const char* unit;   // joints 1, 2, 3
  enum class Shown { always, torque_limited, never } shown;  // in the CLI summary
  Vec3 (*get)(const RunResult&);  // NaN: none (never settled, never detected)
};

const std::vector<MetricColumn>& metric_columns();

}  // namespace vservo
