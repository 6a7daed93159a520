// The thesis figures' scenarios against the numbers the thesis reports (docs/model.md, section 11).

#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "io/scenario.hpp"
#include "sim/dynamics.hpp"
#include "sim/simulation.hpp"

namespace {

using vservo::Vec3;

// What the tests look at in each row (a whole State per step would cost 160 MB for 8 s).
struct Row {
  double t;
  Vec3 q, qd, q_des, qd_des, e, edot, tau, qdd;
};

struct Run {
  vservo::Model model;
  vservo::RunResult result;
  std::vector<Row> rows;
};

Run run_figure(const std::string& name) {
  Run r;
  r.model = vservo::load_scenario(std::string(VSERVO_SOURCE_DIR) + "/scenarios/" + name).model;
  r.rows.reserve(static_cast<std::size_t>(vservo::step_count(r.model)));
  r.result = vservo::run(r.model, 1, [&](const vservo::State& s) {
    r.rows.push_back({s.t, s.q, s.qd, s.ref.q, s.ref.qd, s.e, s.edot, s.tau, s.qdd});
  });
  return r;
}

// Once out of saturation, joint 1's error decays with the slowest mode of the linear loop
// M x'' + Kd x' + Kp x = 0 about the pose of its peak (the others decay >= 3x faster): from
// the peak e_p at t_p it enters the band b near t_p + ln(e_p / b) / sigma_min.
double settling_estimate(const Run& r, double band) {
  const auto peak = std::max_element(r.rows.begin(), r.rows.end(), [](const Row& a, const Row& b) {
    return std::abs(a.q_des[0] - a.q[0]) < std::abs(b.q_des[0] - b.q[0]);
  });
  const Eigen::Matrix2d M = vservo::mass_matrix(r.model.robot, peak->q).topLeftCorner<2, 2>();
  Eigen::Matrix4d A = Eigen::Matrix4d::Zero();
  A.topRightCorner<2, 2>().setIdentity();
  A.bottomLeftCorner<2, 2>() = -M.inverse() * r.model.controller.kp.head<2>().asDiagonal();
  A.bottomRightCorner<2, 2>() = -M.inverse() * r.model.controller.kd.head<2>().asDiagonal();
  const Eigen::Vector4cd eig = Eigen::EigenSolver<Eigen::Matrix4d>(A).eigenvalues();
  const double sigma_min = -eig.real().maxCoeff();
  return peak->t + std::log(std::abs(peak->q_des[0] - peak->q[0]) / band) / sigma_min;
}

}  // namespace

TEST_CASE("Fig 5.11-1: a torque-limited TRAJ1 peaks at 0.01-0.03 rad and settles within 3 s",
          "[figures]") {
  const Run r = run_figure("fig5_11_1.yaml");
  REQUIRE_FALSE(r.result.diverged);
  for (const auto& s : r.rows)
    for (int i = 0; i < 3; ++i) REQUIRE(std::abs(s.tau[i]) <= r.model.limits.torque[i]);
  const double peak1 = r.result.metrics.max_abs_e_true[0];
  CHECK(peak1 >= 0.01);
  CHECK(peak1 <= 0.03);
  constexpr double kBand = 0.003;  // rad, the thesis' tracking bound
  REQUIRE(r.model.metrics.settling_band[0] == kBand);
  const double settle1 = r.result.metrics.settling_time()[0];
  CHECK(settle1 < 3.0);  // the thesis: "about 2.5 s"
  for (const auto& s : r.rows)
    if (s.t >= settle1) REQUIRE(std::abs(s.q_des[0] - s.q[0]) <= kBand);
  // The simulator settles far sooner than the thesis' figure: 12 mrad at 0.044 s decaying at
  // the slowest mode's 10.9 /s reaches the band at 0.173 s (measured 0.179 s: the estimate
  // ignores the faster modes' share, 3 %).
  constexpr double kEstimateRelTol = 0.15;
  CHECK(settle1 == Approx(settling_estimate(r, kBand)).epsilon(kEstimateRelTol));

  SECTION("Fig 5.11-2's gains settle joint 1 faster") {
    const Run r2 = run_figure("fig5_11_2.yaml");
    const double settle2 = r2.result.metrics.settling_time()[0];
    CHECK(settle2 < settle1);
    // slowest mode 18.6 /s: estimate 0.085 s, measured 0.091 s (7 %); the thesis: 1-1.5 s
    CHECK(settle2 == Approx(settling_estimate(r2, kBand)).epsilon(kEstimateRelTol));
  }
}

TEST_CASE("Fig 5.2-6: without friction the joint 3 error averages the gravity sag",
          "[figures]") {
  const Run r = run_figure("fig5_2_6.yaml");
  REQUIRE_FALSE(r.model.robot.friction_enabled);
  std::vector<double> e3;
  const Row* first = nullptr;
  for (const auto& s : r.rows)
    if (s.t >= r.model.metrics.transient) {
      e3.push_back(s.e[2]);
      if (!first) first = &s;
    }
  const Row& last = r.rows.back();
  const double n = static_cast<double>(e3.size());
  const double mean = std::accumulate(e3.begin(), e3.end(), 0.0) / n;
  // Joint 3 without friction: m3 qdd3 = Kp3 e3 + Kd3 edot3 + g m3 at every step. Averaged over
  // the window, e3 = -g m3 / Kp3 (the sag, -1.23 mm for the heavy set) plus
  // (m3 / Kp3) mean(qdd3) = (m3 / Kp3) (qd3 at the end - at the start) / window, -3.4e-6 m
  // here (the velocity reverses from +v3 to -v3), minus (Kd3 / Kp3) mean(edot3), where
  // edot3 = qd3_des - qd3 averages to the change of the true error over the window. At both
  // ends the arm is in its quasi-static balance: the image error within a pixel of the sag
  // and the true error within another of the image error, so |change| <= 4 p2 and the term
  // is <= (Kd3 / Kp3) 4 p2 / window = 2.7e-6 m. The thesis: "close to -1 mm". Measured:
  // mean - sag = -3.37e-6 m, the velocity term -3.40e-6 m.
  const double m3 = r.model.robot.mass[2], kp3 = r.model.controller.kp[2];
  const double kd3 = r.model.controller.kd[2], p2 = r.model.cameras.side.pixel_size;
  const double sag = -r.model.robot.gravity * m3 / kp3;
  const double window = n * r.model.sim.dt;
  const double qd_end = last.qd[2] + last.qdd[2] * r.model.sim.dt;  // after the last step
  const double velocity_term = m3 / kp3 * (qd_end - first->qd[2]) / window;
  CHECK(mean == Approx(sag + velocity_term).margin(kd3 / kp3 * 4.0 * p2 / window));
  CHECK(mean <= -0.75e-3);
  CHECK(mean >= -1.5e-3);
}

TEST_CASE("every figure scenario loads and runs to its end", "[figures]") {
  for (const char* f : {"fig5_2_1.yaml", "fig5_2_3.yaml", "fig5_2_5.yaml", "fig5_3.yaml",
                        "fig5_4_1.yaml", "fig5_4_2.yaml", "fig5_5.yaml", "fig5_6_1.yaml",
                        "fig5_6_2.yaml", "fig5_7_1.yaml", "fig5_7_2.yaml", "fig5_8.yaml",
                        "fig5_9.yaml", "fig5_10.yaml"}) {
    INFO(f);
    const vservo::Model m =
        vservo::load_scenario(std::string(VSERVO_SOURCE_DIR) + "/scenarios/" + f).model;
    const vservo::RunResult res = vservo::run(m, 1, nullptr);
    CHECK_FALSE(res.diverged);
    CHECK(res.steps == vservo::step_count(m));
  }
}
