// ViSP's four-point IBVS, one control iteration as tutorial-ibvs-4pts.cpp's loop body does it:
// cMo from the simulated camera's pose, the four points projected and their features rebuilt
// (current depth), computeControlLaw() (CURRENT interaction matrix, gain 0.5: the pseudo-inverse
// of the 8 x 6 L), setVelocity (saturation check and exponential map). Compiled as C++17.

#include "bench/bench_visp.hpp"

#include "test/visp/visp_four_points.hpp"

namespace vservo_visp {

void ibvs_4points_iteration(benchmark::State& st) {
  FourPointServo servo(Scheme::ibvs, vpServo::CURRENT, vpAdaptiveGain(0.5));
  int k = 0;
  for (auto _ : st) {
    servo.apply(servo.control(-1.0));
    // Back to the start every 100 iterations (|e| 0.47 -> 0.063: far from the converged
    // state). Timed with the rest, amortised: one pose copy per 100 iterations.
    if (++k == 100) {
      servo.reset();
      k = 0;
    }
  }
  st.SetItemsProcessed(st.iterations());
}

}  // namespace vservo_visp
