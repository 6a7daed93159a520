#pragma once
// Run metrics accumulated over every step (not only the logged ones).

#include "sim/state.hpp"

namespace vservo {

struct Metrics {
  long samples = 0;
  Vec3 max_abs_e = Vec3::Zero();          // max |e|, image space, rad, rad, m
  Vec3 sum_sq_e = Vec3::Zero();           // for RMS e
  Vec3 max_abs_e_true = Vec3::Zero();     // max |q_des - q|, whole run
  Vec3 max_abs_e_true_after = Vec3::Zero();  // max |q_des - q| for t >= transient
  Vec3 max_abs_tau = Vec3::Zero();        // peak |tau|, N m, N m, N

  Vec3 rms_e() const;
};

// (e, ref.q, q, tau, t) => metrics
void accumulate(Metrics& m, const State& s, double transient);

}  // namespace vservo
