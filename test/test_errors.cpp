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
  constexpr int kDraws = 2000000;
  constexpr double kSigma = 0.2, kMax = 0.5;
  double sum = 0, sum_sq = 0, worst = 0;
  long at_clip = 0;
  for (int i = 0; i < kDraws; ++i) {
    const double v = rng.clipped_normal(kSigma, kMax);
    sum += v;
    sum_sq += v * v;
    worst = std::max(worst, std::abs(v));
    at_clip += std::abs(v) == kMax;
  }
  const double mean = sum / kDraws, var = sum_sq / kDraws - mean * mean;
  // A normal clipped (not truncated) at c = max / sigma = 2.5 keeps the variance
  //   sigma^2 [erf(c / sqrt 2) - 2 c phi(c) + 2 c^2 (1 - Phi(c))]  = 0.97757 sigma^2,
  // phi, Phi the standard normal density and distribution: 2.24 % of it is removed.
  const double c = kMax / kSigma;
  const double phi = std::exp(-0.5 * c * c) / std::sqrt(2.0 * M_PI);
  const double tail = 0.5 * std::erfc(c / std::sqrt(2.0));  // 1 - Phi(c)
  const double kept = std::erf(c / std::sqrt(2.0)) - 2.0 * c * phi + 2.0 * c * c * tail;
  // Standard errors over N draws: of the mean sigma / sqrt(N) = 1.4e-4, of the variance about
  // sigma^2 sqrt(2 / N) = 1e-3 relative, of the clipped share sqrt(2 tail / N) = 5.6e-5.
  // Five of each; the wrong constant 1.47 % is 7.7 standard errors from the right one.
  CHECK(std::abs(mean) < 5 * kSigma / std::sqrt(kDraws));
  CHECK(var == Approx(kSigma * kSigma * kept).epsilon(5 * std::sqrt(2.0 / kDraws)));
  CHECK(static_cast<double>(at_clip) / kDraws ==
        Approx(2 * tail).margin(5 * std::sqrt(2 * tail / kDraws)));
  CHECK(worst == kMax);
}

TEST_CASE("successive normal draws are uncorrelated", "[errors]") {
  // Box-Muller gives its values in pairs: a pair that shares its angle would still have the
  // right spread, but a lag-1 correlation of 1 within each pair. Over N draws the sample
  // correlation of independent values has a standard error 1 / sqrt(N) = 7e-4: five of it.
  vservo::Rng rng(11, vservo::Stream::sensors);
  constexpr int kDraws = 2000000;
  double prev = rng.normal(), sum_xy = 0, sum_xx = 0, sum_even_odd = 0;
  for (int i = 1; i < kDraws; ++i) {
    const double v = rng.normal();
    sum_xy += prev * v;
    sum_xx += v * v;
    if (i % 2 == 1) sum_even_odd += prev * v;  // within the pair of draws 2k, 2k+1
    prev = v;
  }
  CHECK(std::abs(sum_xy / sum_xx) < 5.0 / std::sqrt(kDraws));
  CHECK(std::abs(sum_even_odd / (0.5 * sum_xx)) < 5.0 / std::sqrt(kDraws / 2));
  CHECK(sum_xx / kDraws == Approx(1.0).margin(5 * std::sqrt(2.0 / kDraws)));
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
  // x (1 / p) against x / p: two roundings apart at most.
  CHECK(o.I1 == Approx(d[0] / cams.overhead.pixel_size).epsilon(1e-15));
  CHECK(o.J2 == Approx(d[3] / cams.overhead.pixel_size).epsilon(1e-15));
  CHECK(o.K == Approx(d[4] / cams.side.pixel_size).epsilon(1e-15));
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
  // Link lengths redrawn at 0.1 s, after image noise has drawn from its own stream for a
  // thousand steps: the same lengths with and without the noise.
  const std::vector<std::string> base = {"errors.link_length.enabled=true",
                                         "errors.link_length.redraw_period=0.1",
                                         "simulation.duration=0.25", "seed=9"};
  auto with_noise = base;
  with_noise.push_back("errors.image_noise.enabled=true");
  const auto a = trace(model_of("traj1.yaml", base));
  const auto b = trace(model_of("traj1.yaml", with_noise));
  REQUIRE(a.size() == b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    REQUIRE(a[k].robot.a1 == b[k].robot.a1);
    REQUIRE(a[k].robot.a2 == b[k].robot.a2);
  }
  CHECK(a.back().robot.a1 != a.front().robot.a1);  // redrawn
}

TEST_CASE("each source draws the documented stream of the seed", "[errors]") {
  // The draws rebuilt from vservo::Rng(seed, stream) directly: link lengths a1 then a2 at
  // each draw, image noise I1 J1 I2 J2 K per frame, sensor noise joint by joint per step.
  constexpr int kSeed = 21;
  const vservo::Model m = model_of(
      "fig6_3_2.yaml", {"errors.link_length.enabled=true", "errors.image_noise.enabled=true",
                        "sensors.noise=[1e-4, 2e-4, 3e-5]", "faults=[]", "recovery.policy=none",
                        "simulation.duration=0.002", "seed=" + std::to_string(kSeed)});
  const auto rows = trace(m);
  vservo::Rng link(kSeed, vservo::Stream::link_length);
  const vservo::Robot drawn = vservo::draw_link_lengths(m.errors.link_length, m.robot, link);
  CHECK(rows.front().robot.a1 == drawn.a1);
  CHECK(rows.front().robot.a2 == drawn.a2);
  CHECK(drawn.a2 != m.robot.a2);
  vservo::Rng image(kSeed, vservo::Stream::image_noise);
  vservo::Rng sensors(kSeed, vservo::Stream::sensors);
  for (const auto& s : rows) {
    const vservo::ImagePoints n = vservo::draw_image_noise(m.errors.image_noise, m.cameras, image);
    REQUIRE(s.img == vservo::project(m.cameras, s.origins, &n));
    for (int i = 0; i < 3; ++i) {
      // Ideal encoders: the reading is q plus the draw, exactly up to the one addition.
      const double want = s.q[i] + m.sensors.noise[i] * sensors.normal();
      REQUIRE(s.q_sens[i] == want);
    }
  }
}

TEST_CASE("a link-length error on a2 moves O2 only", "[errors]") {
  vservo::Robot nominal;
  vservo::Robot longer = nominal;
  longer.a2 += 0.002;
  vservo::Cameras cams;
  for (const Vec3& q : {Vec3(0.3, 0.7, 0.05), Vec3(-2.0, 1.2, 0.1), Vec3(1.0, 0.3, 0.0)}) {
    const auto o = vservo::forward_kinematics(longer, q);
    const auto o0 = vservo::forward_kinematics(nominal, q);
    CHECK(o.O1 == o0.O1);
    // O2 moves 2 mm along link 2, at the absolute angle q1 - q2.
    const Vec3 along(std::cos(q[0] - q[1]), std::sin(q[0] - q[1]), 0.0);
    CHECK((o.O2 - o0.O2 - 0.002 * along).norm() < 1e-15);
    // The directions method still recovers the joints within the digitisation bound.
    const Vec3 rec = vservo::joints_from_image(nominal, cams, vservo::project(cams, o), q);
    const double p = cams.overhead.pixel_size;
    const double b1 = std::asin(std::sqrt(0.5) * p / nominal.a1);
    CHECK(std::abs(rec[0] - q[0]) <= b1);
    CHECK(std::abs(rec[1] - q[1]) <= b1 + std::asin(std::sqrt(2.0) * p / nominal.a2));
  }
  // Through a run: the true a2 of the rows is the nominal one plus the second link draw.
  const vservo::Model m = model_of(
      "traj3.yaml", {"errors.link_length.enabled=true", "simulation.duration=0.01", "seed=4"});
  const auto rows = trace(m);
  vservo::Rng link(4, vservo::Stream::link_length);
  link.clipped_normal(m.errors.link_length.sigma, m.errors.link_length.max);  // a1's draw
  const double da2 = link.clipped_normal(m.errors.link_length.sigma, m.errors.link_length.max);
  CHECK(rows.front().robot.a2 == m.robot.a2 + da2);
  for (const auto& s : rows) REQUIRE(s.origins.O2.z() == m.robot.d1);
  for (const auto& s : rows)
    REQUIRE((s.origins.O2 - s.origins.O1).norm() == Approx(m.robot.a2 + da2).epsilon(1e-12));
}

TEST_CASE("the disturbance is A cos(w t + phase) and enters the dynamics beside tau",
          "[errors]") {
  const vservo::Model m = model_of(
      "traj3.yaml", {"errors.disturbance.amplitude=[50, 40, 30]",
                     "errors.disturbance.frequency=[5, 6, 7]",
                     "errors.disturbance.phase=[0, 0.5, 1]", "simulation.duration=0.5"});
  // Measured: the residual of the equations of motion 2.8e-15 relative, the disturbance exact
  // (the same operations). Allowed: 2e-14, and 1e-13 N m for another libm's cos (1 ulp of 50
  // is 7e-15).
  constexpr double kRel = 2e-14;
  for (const auto& s : trace(m)) {
    REQUIRE(s.tau_dist[0] == Approx(50 * std::cos(5 * s.t)).margin(1e-13));
    REQUIRE(s.tau_dist[1] == Approx(40 * std::cos(6 * s.t + 0.5)).margin(1e-13));
    REQUIRE(s.tau_dist[2] == Approx(30 * std::cos(7 * s.t + 1)).margin(1e-13));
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
  // Converged: over the last second the true revolute errors are within 1 mrad (measured
  // 0.16 and 0.30 mrad; the digitisation bounds are 1.7 and 5.4 mrad).
  for (const auto& s : rows)
    if (s.t >= 2.0)
      for (int i = 0; i < 2; ++i) REQUIRE(std::abs(s.ref.q[i] - s.q[i]) < 0.001);
}

TEST_CASE("the joints never move faster than their velocity limits", "[errors][limits]") {
  // TRAJ1 asks for 1 rad/s and 0.1 m/s: limits below that must hold the joints back.
  for (const char* method : {"semi_implicit_euler", "explicit_euler", "rk4"}) {
    INFO(method);
    const vservo::Model m = model_of(
        "traj1.yaml", {"limits.velocity.enabled=true", "limits.velocity.max=[0.8, 0.8, 0.05]",
                       "simulation.duration=1", std::string("simulation.integrator=") + method});
    bool clamped = false;
    for (const auto& s : trace(m)) {
      for (int i = 0; i < 3; ++i) {
        REQUIRE(std::abs(s.qd[i]) <= m.limits.velocity[i]);
        clamped = clamped || std::abs(s.qd[i]) == m.limits.velocity[i];
      }
    }
    CHECK(clamped);
  }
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

TEST_CASE("noise and link-length sigmas default to a third of their clip", "[errors]") {
  // docs/scenario-schema.md: sigma = max / 3 unless given, whatever max is set to.
  const vservo::Model m = vservo::scenario_from_text(
      "errors:\n  image_noise: {max: 0.9}\n  link_length: {max: 0.006}\n", "f.yaml").model;
  CHECK(m.errors.image_noise.sigma == 0.9 / 3.0);
  CHECK(m.errors.link_length.sigma == 0.006 / 3.0);
  const vservo::Model metres =
      vservo::scenario_from_text("errors:\n  image_noise: {unit: m}\n", "f.yaml").model;
  CHECK(metres.errors.image_noise.max == 0.0005);
  CHECK(metres.errors.image_noise.sigma == 0.0005 / 3.0);
}
