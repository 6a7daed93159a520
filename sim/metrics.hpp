#pragma once
// Run metrics accumulated over every step (not only the logged ones).

#include "sim/model.hpp"
#include "sim/state.hpp"

namespace vservo {

struct Metrics {
  long samples = 0;
  double dt = 0.0;                        // s, the step
  double t_last = 0.0;                    // s, time of the last sample
  Vec3 max_abs_e = Vec3::Zero();          // max |e|, image space, rad, rad, m
  Vec3 sum_sq_e = Vec3::Zero();           // for RMS e
  Vec3 max_abs_e_true = Vec3::Zero();     // max |q_des - q|, whole run
  Vec3 max_abs_e_true_after = Vec3::Zero();  // max |q_des - q| for t >= transient
  Vec3 max_abs_tau = Vec3::Zero();        // peak |tau| applied, N m, N m, N
  Vec3 max_abs_tau_after = Vec3::Zero();  // the same for t >= transient
  Vec3 last_outside = Vec3::Constant(-1.0);  // s, last time |e_true| > settling band; -1: never
  Vec3 saturated_steps = Vec3::Zero();    // steps with |tau_cmd| above the torque limit
  Vec3 detected = Vec3::Constant(-1.0);   // s, when a sensor fault was declared; -1: never
  long false_alarms = 0;                  // declarations on a joint without an active fault
  double t_switch = -1.0;                 // s, when recovery started; -1: never

  Vec3 rms_e() const;
  // Settling time per joint, s: the first time after which |e_true| stays within the band
  // (0 if it never left it); NaN if it is outside at the last sample (not settled).
  Vec3 settling_time() const;
  Vec3 saturated_time() const;  // s
};

// (e, ref.q, q, tau_cmd, tau, t) => metrics
void accumulate(Metrics& m, const Model& model, const State& s);

}  // namespace vservo
