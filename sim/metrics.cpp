#include "sim/metrics.hpp"

namespace vservo {

Vec3 Metrics::rms_e() const {
  if (samples == 0) return Vec3::Zero();
  return (sum_sq_e / static_cast<double>(samples)).cwiseSqrt();
}

void accumulate(Metrics& m, const State& s, double transient) {
  ++m.samples;
  m.max_abs_e = m.max_abs_e.cwiseMax(s.e.cwiseAbs());
  m.sum_sq_e += s.e.cwiseAbs2();
  const Vec3 e_true = (s.ref.q - s.q).cwiseAbs();
  m.max_abs_e_true = m.max_abs_e_true.cwiseMax(e_true);
  if (s.t >= transient) m.max_abs_e_true_after = m.max_abs_e_true_after.cwiseMax(e_true);
  m.max_abs_tau = m.max_abs_tau.cwiseMax(s.tau.cwiseAbs());
}

}  // namespace vservo
