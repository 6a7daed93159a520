// Error inputs and actuator limits: each changes what it should and nothing else.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "io/scenario.hpp"
#include "sim/dynamics.hpp"
#include "sim/errors.hpp"
#include "sim/measurement.hpp"
#include "sim/simulation.hpp"

#include "support.hpp"

namespace {

using vservo::test::error_of;
using vservo::test::model_of;
using vservo::test::shipped;

using vservo::Vec3;


std::vector<vservo::State> trace(const vservo::Model& m) {
  std::vector<vservo::State> rows;
  vservo::run(m, 1, [&](const vservo::State& s) { rows.push_back(s); });
  return rows;
}


}  // namespace

TEST_CASE("clipped normal draws have the configured spread and never pass the clip",
          "[errors]") {
  vservo::Rng rng(7, vservo::Stream::image_noise);
  constexpr int kDraws = 200000;
  constexpr double kSigma = 0.2, kMax = 0.5;
  double sum = 0, sum_sq = 0, worst = 0;
  for (int i = 0; i < kDraws; ++i) {
    const double v = rng.clipped_normal(kSigma, kMax);
    sum += v;
    sum_sq += v * v;
    worst = std::max(worst, std::abs(v));
  }
  const double mean = sum / kDraws, sd = std::sqrt(sum_sq / kDraws - mean * mean);
  // Standard error of the mean sigma / sqrt(N) = 4.5e-4; of the sd about sigma / sqrt(2N).
  CHECK(std::abs(mean) < 5 * kSigma / std::sqrt(kDraws));
  // Clipping at 2.5 sigma removes about 1.5% of the variance.
  CHECK(sd == Approx(kSigma * std::sqrt(1.0 - 0.0147)).epsilon(0.01));
  CHECK(worst <= kMax);
  CHECK(worst > 0.9 * kMax);  // the tails do reach the clip
}

TEST_CASE("the same seed gives the same noisy run and another seed a different one",
          "[errors]") {
  const std::vector<std::string> noisy = {"errors.image_noise.enabled=true",
                                          "simulation.duration=0.3"};
  auto with_seed = [&](int seed) {
    auto sets = noisy;
    sets.push_back("seed=" + std::to_string(seed));
    return trace(model_of("traj3.yaml", sets));
  };
  const auto a = with_seed(3), b = with_seed(3), c = with_seed(4);
  REQUIRE(a.size() == b.size());
  bool differs = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    REQUIRE(a[i].q == b[i].q);
    REQUIRE(a[i].img == b[i].img);
    differs = differs || !(a[i].img == c[i].img);
  }
  CHECK(differs);
}

TEST_CASE("image noise moves the measured image only, within its clip", "[errors]") {
  const vservo::Model m = model_of("traj3.yaml", {"errors.image_noise.enabled=true",
                                                  "errors.image_noise.max=0.5",
                                                  "simulation.duration=0.5"});
  long changed = 0;
  for (const auto& s : trace(m)) {
    // Without noise the image would be the digitised true pose; with noise of at most half a
    // pixel, each coordinate lies within one pixel of it.
    const vservo::ImagePoints clean = vservo::project(m.cameras, s.origins);
    for (double d : {s.img.I1 - clean.I1, s.img.J1 - clean.J1, s.img.I2 - clean.I2,
                     s.img.J2 - clean.J2, s.img.K - clean.K})
      REQUIRE(std::abs(d) <= 1.0);
    changed += !(s.img == clean);
    // The desired image carries no noise.
    REQUIRE(s.img_des == vservo::project(m.cameras, s.origins_des));
  }
  CHECK(changed > 0);
}

TEST_CASE("noise in object-space metres is divided by each camera's pixel size", "[errors]") {
  vservo::ImageNoise n;
  n.enabled = true;
  n.in_pixels = false;
  n.sigma = 1e-4;
  n.max = 3e-4;
  vservo::Cameras cams;
  vservo::Rng a(1, vservo::Stream::image_noise), b(1, vservo::Stream::image_noise);
  const vservo::ImagePoints o = vservo::draw_image_noise(n, cams, a);
  // The same draws in metres, in the order I1, J1, I2, J2, K.
  const double d[5] = {b.clipped_normal(n.sigma, n.max), b.clipped_normal(n.sigma, n.max),
                       b.clipped_normal(n.sigma, n.max), b.clipped_normal(n.sigma, n.max),
                       b.clipped_normal(n.sigma, n.max)};
  CHECK(o.I1 == Approx(d[0] / cams.overhead.pixel_size));
  CHECK(o.J2 == Approx(d[3] / cams.overhead.pixel_size));
  CHECK(o.K == Approx(d[4] / cams.side.pixel_size));
}

TEST_CASE("a link-length error moves O1 and O2 in the image but not the measured directions",
          "[errors]") {
  vservo::Robot nominal;
  vservo::Robot longer = nominal;
  longer.a1 += 0.002;  // the thesis' maximum, 2 px of the overhead camera
  longer.a2 += 0.002;
  vservo::Cameras cams;
  const double p = cams.overhead.pixel_size;
  // Digitisation bound of the directions: half a pixel diagonal seen from each radius.
  const double bound1 = std::asin(std::sqrt(0.5) * p / nominal.a1);
  const double bound_phi = std::asin(std::sqrt(2.0) * p / nominal.a2);
  // Elbow angles where the inverse kinematics is sensitive to the reach (away from q2 = pi).
  for (const Vec3& q : {Vec3(0.3, 0.7, 0.05), Vec3(-2.0, 1.2, 0.1), Vec3(1.0, 0.3, 0.0)}) {
    const auto seen = vservo::project(cams, vservo::forward_kinematics(longer, q));
    const auto ideal = vservo::project(cams, vservo::forward_kinematics(nominal, q));
    // O1 moves by about 2 px radially: some coordinate changes.
    CHECK(std::hypot(seen.I1 - ideal.I1, seen.J1 - ideal.J1) >= 1.0);
    const Vec3 rec = vservo::joints_from_image(nominal, cams, seen, q);
    CHECK(std::abs(rec[0] - q[0]) <= bound1);
    CHECK(std::abs(rec[1] - q[1]) <= bound1 + bound_phi);
    // Joint 2 by inverse kinematics with the nominal lengths does see the length error: the
    // longer reach reads as a straighter elbow (by 0.015-0.076 rad at these poses).
    vservo::Cameras ik = cams;
    ik.joint2 = vservo::Joint2From::inverse_kinematics;
    const Vec3 rec_ik = vservo::joints_from_image(nominal, ik, seen, q);
    CHECK(std::abs(rec_ik[1] - q[1]) > bound1 + bound_phi);
  }
}

TEST_CASE("link lengths are drawn once per run, or again at the redraw period", "[errors]") {
  const vservo::Model once = model_of(
      "traj3.yaml", {"errors.link_length.enabled=true", "simulation.duration=0.3", "seed=5"});
  const auto rows = trace(once);
  REQUIRE(rows.front().robot.a1 != once.robot.a1);
  CHECK(std::abs(rows.front().robot.a1 - once.robot.a1) <= once.errors.link_length.max);
  for (const auto& s : rows) REQUIRE(s.robot.a1 == rows.front().robot.a1);

  const vservo::Model redrawn =
      model_of("traj3.yaml", {"errors.link_length.enabled=true", "simulation.duration=0.3",
                              "seed=5", "errors.link_length.redraw_period=0.1"});
  const auto rows2 = trace(redrawn);
  std::vector<double> values;
  for (const auto& s : rows2)
    if (values.empty() || values.back() != s.robot.a1) values.push_back(s.robot.a1);
  CHECK(values.size() == 3);  // t = 0, 0.1, 0.2
  CHECK(values.front() == rows.front().robot.a1);  // the same first draw
  // The desired image keeps the nominal lengths.
  for (const auto& s : rows2)
    REQUIRE(s.origins_des.O1.norm() ==
            Approx(std::hypot(redrawn.robot.a1, redrawn.robot.d1)).epsilon(1e-12));
}

TEST_CASE("one error source does not change another's draws", "[errors]") {
  const std::vector<std::string> base = {"errors.link_length.enabled=true",
                                         "simulation.duration=0.01", "seed=9"};
  auto with_noise = base;
  with_noise.push_back("errors.image_noise.enabled=true");
  CHECK(trace(model_of("traj1.yaml", base)).front().robot.a1 ==
        trace(model_of("traj1.yaml", with_noise)).front().robot.a1);
}

TEST_CASE("the disturbance is A cos(w t + phase) and enters the dynamics beside tau",
          "[errors]") {
  const vservo::Model m = model_of(
      "traj3.yaml", {"errors.disturbance.amplitude=[50, 40, 30]",
                     "errors.disturbance.frequency=[5, 6, 7]",
                     "errors.disturbance.phase=[0, 0.5, 1]", "simulation.duration=0.5"});
  constexpr double kRel = 1e-9;
  for (const auto& s : trace(m)) {
    REQUIRE(s.tau_dist[0] == Approx(50 * std::cos(5 * s.t)).margin(1e-12));
    REQUIRE(s.tau_dist[1] == Approx(40 * std::cos(6 * s.t + 0.5)).margin(1e-12));
    REQUIRE(s.tau_dist[2] == Approx(30 * std::cos(7 * s.t + 1)).margin(1e-12));
    // tau + tau_dist - F = M qdd + N
    const Vec3 lhs = s.tau + s.tau_dist;
    const Vec3 rhs = vservo::inverse_dynamics(s.robot, s.q, s.qd, s.qdd);
    REQUIRE((lhs - rhs).norm() <= kRel * (1.0 + lhs.norm()));
  }
}

TEST_CASE("saturation never exceeds its limit and a torque-limited run converges",
          "[errors][limits]") {
  const vservo::Model m = model_of("traj1.yaml", {"limits.torque.enabled=true",
                                                  "limits.torque.max=[40, 30, 60]",
                                                  "simulation.duration=3"});
  bool saturated = false;
  const auto rows = trace(m);
  for (const auto& s : rows) {
    for (int i = 0; i < 3; ++i) {
      REQUIRE(std::abs(s.tau[i]) <= m.limits.torque[i]);
      if (std::abs(s.tau_cmd[i]) > m.limits.torque[i]) {
        saturated = true;
        REQUIRE(std::abs(s.tau[i]) == m.limits.torque[i]);
        REQUIRE(std::signbit(s.tau[i]) == std::signbit(s.tau_cmd[i]));
      } else {
        REQUIRE(s.tau[i] == s.tau_cmd[i]);
      }
    }
  }
  CHECK(saturated);  // the limits are low enough to bite at the start
  // Converged: over the last second the true revolute errors are within 0.003 rad.
  for (const auto& s : rows)
    if (s.t >= 2.0)
      for (int i = 0; i < 2; ++i) REQUIRE(std::abs(s.ref.q[i] - s.q[i]) < 0.003);
}

TEST_CASE("the joints never move faster than their velocity limits", "[errors][limits]") {
  // TRAJ1 asks for 1 rad/s and 0.1 m/s: limits below that must hold the joints back.
  const vservo::Model m = model_of(
      "traj1.yaml", {"limits.velocity.enabled=true", "limits.velocity.max=[0.8, 0.8, 0.05]",
                     "simulation.duration=1"});
  bool clamped = false;
  for (const auto& s : trace(m)) {
    for (int i = 0; i < 3; ++i) {
      REQUIRE(std::abs(s.qd[i]) <= m.limits.velocity[i]);
      clamped = clamped || std::abs(s.qd[i]) == m.limits.velocity[i];
    }
  }
  CHECK(clamped);
}

TEST_CASE("bad values in the error and limit sections are one-line errors", "[errors]") {
  CHECK(error_of("errors:\n  image_noise:\n    sigma: -0.1\n") ==
        "fixture.yaml:3: errors.image_noise.sigma: expected a number > 0, got -0.1");
  CHECK(error_of("errors:\n  link_length: {max: 0}\n") ==
        "fixture.yaml:2: errors.link_length.max: expected a number > 0, got 0");
  CHECK(error_of("limits:\n  torque:\n    max: [100, 0, 100]\n") ==
        "fixture.yaml:3: limits.torque.max[1]: expected a number > 0, got 0");
  CHECK(error_of("limits:\n  velocity: {max: [6, 6, -1]}\n") ==
        "fixture.yaml:2: limits.velocity.max[2]: expected a number > 0, got -1");
  CHECK(error_of("errors:\n  image_nose: {enabled: true}\n") ==
        "fixture.yaml:2: errors.image_nose: unknown key (did you mean 'errors.image_noise'?)");
  CHECK(error_of("errors:\n  backlash: {enabled: true}\n") ==
        "fixture.yaml:2: errors.backlash: unknown key (valid here: disturbance, image_noise, "
        "link_length)");
  CHECK(error_of("errors:\n  image_noise: {unit: mm}\n") ==
        "fixture.yaml:2: errors.image_noise.unit: expected one of px, m, got 'mm'");
  CHECK(error_of("errors:\n  link_length: {redraw_period: -1}\n") ==
        "fixture.yaml:2: errors.link_length.redraw_period: expected a number >= 0, got -1");
}
