#pragma once
// The inner joint loop of a velocity law on an arm with dynamics (docs/control-laws.md): a
// PI on the joint-velocity error with the nominal robot's gravity fed forward,
//   tau_cmd = g(q) + kv (qd_ref - qd) + ki integral(qd_ref - qd) dt,
// or computed torque on the nominal robot, the same PI as an acceleration,
//   tau_cmd = M(q) (kv (qd_ref - qd) + ki integral) + b(q, qd)      (kv 1/s, ki 1/s^2),
// saturated at the torque limits as the PD law is.

#include "sim/model.hpp"
#include "sim/state.hpp"

namespace vservo {

enum class InnerLoopType { pi, computed_torque };

struct InnerLoop {
  JointVec kv;  // pi: N m s/rad (revolute) or N s/m (prismatic); computed_torque: 1/s; per joint
  JointVec ki;  // pi: N m/rad or N/m; computed_torque: 1/s^2; per joint
  bool gravity = true;  // pi: feed forward the nominal robot's g(q) = bias_forces(q, 0)
  InnerLoopType type = InnerLoopType::pi;
};

// (gains, nominal robot and its data (may be null without gravity), limits, measured q, qd;
//  memory: qd_ref, integral) => memory: integral, tau_cmd, tau
// Anti-windup by conditional integration: a joint whose command with the updated integral
// would exceed its torque limit keeps its previous integral (and its command is made from
// that one), so the integral never grows while the actuator cannot follow.
void inner_loop(const InnerLoop& c, const RobotModel* nominal, RobotData* data, const Limits& lim,
                double dt, const JointVec& q_meas, const JointVec& qd_meas, ControlMemory& mem);

}  // namespace vservo
