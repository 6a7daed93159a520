// Lagrange dynamics of the thin-rod SCARA (docs/model.md, section 2), checked against the
// kinetic energy of the bodies computed here from their own geometry, the Euler-Lagrange
// equations of those bodies, the Christoffel symbols of M, and the bodies' energy under
// integration.

#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "sim/dynamics.hpp"
#include "sim/integrator.hpp"
#include "sim/state.hpp"

#include "bodies.hpp"

using vservo::Mat3;
using vservo::Robot;
using vservo::Vec3;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr unsigned long long kSeed = 4131415ULL;
constexpr int kSamples = 500;

Vec3 random_q(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> ua(-kPi, kPi), u3(0.0, 0.2);
  return Vec3(ua(rng), ua(rng), u3(rng));
}

Vec3 random_qd(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> uw(-6.0, 6.0), uv(-1.5, 1.5);  // the velocity limits
  return Vec3(uw(rng), uw(rng), uv(rng));
}

Vec3 random_tau(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-100.0, 100.0);  // the torque limits
  return Vec3(u(rng), u(rng), u(rng));
}

// Positions written here from the geometry (not the engine's FK): link 2 points at the
// absolute angle q1 - q2; m3 is a point at O2 in (x, y), at height d1 - q3.
Vec3 rod2_centre(const Robot& r, const Vec3& q) {
  return Vec3(r.a1 * std::cos(q[0]) + 0.5 * r.a2 * std::cos(q[0] - q[1]),
              r.a1 * std::sin(q[0]) + 0.5 * r.a2 * std::sin(q[0] - q[1]), r.d1);
}
Vec3 point_mass3(const Robot& r, const Vec3& q) {
  return Vec3(r.a1 * std::cos(q[0]) + r.a2 * std::cos(q[0] - q[1]),
              r.a1 * std::sin(q[0]) + r.a2 * std::sin(q[0] - q[1]), r.d1 - q[2]);
}

// Velocity of a point p(q) moving along q(s) = q + s qd, by central difference in s.
// Truncation h^2/6 |p'''| with |p'''| < (a1 + a2)(6 rad/s)^3 ~ 200 m/s^3: 3e-9 m/s at h = 1e-5;
// rounding eps |p| / h ~ 2e-11 m/s.
template <class F>
Vec3 velocity_fd(F p, const Vec3& q, const Vec3& qd) {
  constexpr double h = 1e-5;  // s
  return (p(q + h * qd) - p(q - h * qd)) / (2.0 * h);
}

// Kinetic energy of the three bodies, from their own geometry.
double body_kinetic_energy(const Robot& r, const Vec3& q, const Vec3& qd) {
  const double m1 = r.mass[0], m2 = r.mass[1], m3 = r.mass[2];
  // rod 1 rotating about the base axis at rate qd1
  const double t1 = 0.5 * (m1 * r.a1 * r.a1 / 3.0) * qd[0] * qd[0];
  // rod 2: its centre translates, and it spins at the absolute rate qd1 - qd2
  const Vec3 v2 = velocity_fd([&](const Vec3& x) { return rod2_centre(r, x); }, q, qd);
  const double w2 = qd[0] - qd[1];
  const double t2 = 0.5 * m2 * v2.squaredNorm() + 0.5 * (m2 * r.a2 * r.a2 / 12.0) * w2 * w2;
  // point mass 3: horizontal velocity of O2 plus the vertical slide
  const Vec3 v3 = velocity_fd([&](const Vec3& x) { return point_mass3(r, x); }, q, qd);
  const double t3 = 0.5 * m3 * v3.squaredNorm();
  return t1 + t2 + t3;
}

// Robots to check: the heavy (default) and the light set of the thesis.
Robot light_robot() {
  Robot r;
  r.mass = Vec3(1.0, 0.8, 0.5);
  r.friction = Vec3(0.2, 0.2, 0.8);
  return r;
}

}  // namespace

TEST_CASE("the mass matrix is symmetric positive definite over the workspace", "[dynamics]") {
  std::mt19937_64 rng(kSeed);
  for (const Robot& r : {Robot{}, light_robot()}) {
    for (int i = 0; i < kSamples; ++i) {
      const Vec3 q = random_q(rng);
      const Mat3 M = vservo::mass_matrix(r, q);
      INFO("q = " << q.transpose() << "\nM =\n" << M);
      CHECK((M - M.transpose()).norm() == 0.0);  // written symmetric: no rounding allowed
      const Eigen::SelfAdjointEigenSolver<Mat3> es(M);
      REQUIRE(es.info() == Eigen::Success);
      CHECK(es.eigenvalues().minCoeff() > 0.0);
    }
  }
}

TEST_CASE("the mass matrix gives the kinetic energy of the three bodies", "[dynamics]") {
  // 0.5 qd' M qd against rod 1 about the base + rod 2 about its centroid + point m3.
  // The finite-difference velocities carry a relative error ~1e-9 (see velocity_fd; measured
  // 2.8e-9 on the energy); a wrong coefficient in M (a factor 1/2 or 1/3, a sign of the cross
  // term) changes T by percent.
  constexpr double kRelTol = 1e-8;
  std::mt19937_64 rng(kSeed + 1);
  for (const Robot& r : {Robot{}, light_robot()}) {
    for (int i = 0; i < kSamples; ++i) {
      const Vec3 q = random_q(rng), qd = random_qd(rng);
      const double t_model = 0.5 * qd.dot(vservo::mass_matrix(r, q) * qd);
      const double t_bodies = body_kinetic_energy(r, q, qd);
      INFO("q = " << q.transpose() << "  qd = " << qd.transpose());
      CHECK(t_model == Approx(t_bodies).epsilon(kRelTol));
    }
  }
}

TEST_CASE("the bias forces are the Christoffel terms of the mass matrix plus gravity",
          "[dynamics]") {
  // N_i = sum_jk c_ijk qd_j qd_k + dV/dq_i with c_ijk = (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i)/2
  // and V = -m3 g q3 (gravity along +q3). dM/dq by central differences of mass_matrix:
  // truncation h^2/6 |M'''| ~ 1e-12 * 2 kg m^2, rounding eps |M| / h ~ 1e-9 kg m^2; times
  // |qd|^2 <= 72 gives < 1e-7 N m (measured 1.2e-8 N m); a wrong term is of order 1-100 N m.
  constexpr double kStep = 1e-6;   // rad
  constexpr double kAbsTol = 1e-7;  // N m, N
  std::mt19937_64 rng(kSeed + 2);
  for (const Robot& r : {Robot{}, light_robot()}) {
    for (int i = 0; i < kSamples; ++i) {
      const Vec3 q = random_q(rng), qd = random_qd(rng);
      Mat3 dM[3];
      for (int k = 0; k < 3; ++k) {
        Vec3 qp = q, qm = q;
        qp[k] += kStep;
        qm[k] -= kStep;
        dM[k] = (vservo::mass_matrix(r, qp) - vservo::mass_matrix(r, qm)) / (2.0 * kStep);
      }
      Vec3 expected(0.0, 0.0, -r.mass[2] * r.gravity);  // dV/dq
      for (int a = 0; a < 3; ++a)
        for (int j = 0; j < 3; ++j)
          for (int k = 0; k < 3; ++k)
            expected[a] += 0.5 * (dM[k](a, j) + dM[j](a, k) - dM[a](j, k)) * qd[j] * qd[k];
      const Vec3 n = vservo::bias_forces(r, q, qd);
      INFO("q = " << q.transpose() << "  qd = " << qd.transpose() << "\nN = "
                  << n.transpose() << "\nChristoffel = " << expected.transpose());
      CHECK((n - expected).cwiseAbs().maxCoeff() < kAbsTol);
    }
  }
}

TEST_CASE("the hand-differentiated body velocities are the derivatives of the positions",
          "[dynamics]") {
  // bodies.hpp's velocities (used below for the Lagrangian) against velocity_fd: relative
  // truncation ~1e-9 there (measured 2.9e-9 on the energy).
  constexpr double kRelTol = 1e-8;
  std::mt19937_64 rng(kSeed + 6);
  for (const Robot& r : {Robot{}, light_robot()}) {
    for (int i = 0; i < kSamples; ++i) {
      const Vec3 q = random_q(rng), qd = random_qd(rng);
      const double t = vservo::test::kinetic_energy(r, q, qd), t_fd = body_kinetic_energy(r, q, qd);
      CHECK(t == Approx(t_fd).epsilon(kRelTol));
    }
  }
}

TEST_CASE("inverse dynamics equals the Euler-Lagrange equations of the bodies", "[dynamics]") {
  // Independent of M and N: the Lagrangian comes from the bodies' geometry (bodies.hpp),
  // differentiated numerically. An error in M, N or F does not cancel here as it does in
  // the forward/inverse round trip.
  std::mt19937_64 rng(kSeed + 7);
  std::uniform_real_distribution<double> ua(-50.0, 50.0);  // rad/s^2, m/s^2
  // Step h = 1 ms: truncation (h^2 / 6) |third derivative| ~ 1e-3 N m, rounding
  // eps |p| / h ~ 1e-11 N m. The error must fall 4x from h to h/2: the deviation from 4 is
  // of relative order (|qd| h)^2 < 4e-5 (measured 1e-5). Richardson's (4 tau(h/2) - tau(h)) / 3
  // leaves O(h^4): measured 1.4e-8 N m. A wrong term in M, N or F is of order 1-100 N m.
  constexpr double kH = 1e-3;             // s, rad
  constexpr double kRatioTol = 1e-4;
  constexpr double kRichardsonTol = 1e-7;  // N m, N
  double sum_h = 0.0, sum_h2 = 0.0;
  for (const Robot& r : {Robot{}, light_robot()}) {
    for (int i = 0; i < kSamples; ++i) {
      const Vec3 q = random_q(rng), qd = random_qd(rng), qdd(ua(rng), ua(rng), ua(rng));
      const Vec3 tau = vservo::inverse_dynamics(r, q, qd, qdd);
      const Vec3 l1 = vservo::test::lagrange_tau(r, q, qd, qdd, kH);
      const Vec3 l2 = vservo::test::lagrange_tau(r, q, qd, qdd, kH / 2);
      const Vec3 richardson = (4.0 * l2 - l1) / 3.0;
      INFO("q = " << q.transpose() << "  qd = " << qd.transpose() << "  qdd = "
                  << qdd.transpose() << "\ntau = " << tau.transpose()
                  << "\nLagrange = " << richardson.transpose());
      CHECK((richardson - tau).cwiseAbs().maxCoeff() < kRichardsonTol);
      sum_h += (l1 - tau).norm();
      sum_h2 += (l2 - tau).norm();
    }
  }
  INFO("summed error " << sum_h << " at h, " << sum_h2 << " at h/2");
  CHECK(sum_h / sum_h2 == Approx(4.0).margin(kRatioTol));
}

TEST_CASE("forward and inverse dynamics are inverses of each other", "[dynamics]") {
  // tau -> qdd -> tau and qdd -> tau -> qdd, friction on. The 2x2 revolute block has a
  // condition number below ~50 for these masses (42 at full extension), so the round trip
  // loses ~50 times a few eps relative: 3e-14 (measured 4.3e-15); an inconsistency between
  // the two would be of order 1.
  constexpr double kRelTol = 3e-14;
  std::mt19937_64 rng(kSeed + 3);
  for (const Robot& r : {Robot{}, light_robot()}) {
    for (int i = 0; i < kSamples; ++i) {
      const Vec3 q = random_q(rng), qd = random_qd(rng), tau = random_tau(rng);
      const Vec3 qdd = vservo::forward_dynamics(r, q, qd, tau);
      const Vec3 tau_back = vservo::inverse_dynamics(r, q, qd, qdd);
      INFO("q = " << q.transpose() << "  qd = " << qd.transpose()
                  << "  tau = " << tau.transpose());
      CHECK((tau_back - tau).norm() < kRelTol * std::max(1.0, tau.norm()));
      const Vec3 qdd_back = vservo::forward_dynamics(r, q, qd, vservo::inverse_dynamics(r, q, qd, qdd));
      CHECK((qdd_back - qdd).norm() < kRelTol * std::max(1.0, qdd.norm()));
    }
  }
}

TEST_CASE("an arm at rest without torque falls only along the prismatic axis", "[dynamics]") {
  // Gravity acts along +q3 (q3 > 0 is down) on m3 alone; with qd = 0 nothing else moves
  // (friction is zero at rest: sgn(0) = 0). N1 = N2 = 0 exactly at qd = 0; qdd3 = g m3 / m3
  // is a product and a quotient, two roundings of g (measured exact).
  constexpr double kTol = 4e-15;  // m/s^2
  std::mt19937_64 rng(kSeed + 4);
  const Robot r;
  for (int i = 0; i < 50; ++i) {
    const Vec3 qdd = vservo::forward_dynamics(r, random_q(rng), Vec3::Zero(), Vec3::Zero());
    CHECK(qdd[0] == 0.0);
    CHECK(qdd[1] == 0.0);
    CHECK(qdd[2] == Approx(r.gravity).margin(kTol));
  }
}

TEST_CASE("Coulomb friction opposes the motion and vanishes when disabled", "[dynamics]") {
  Robot r;
  SECTION("F = b sgn(qd) for each sign") {
    const Vec3 f = vservo::friction_forces(r, Vec3(0.3, -2.0, 0.0));
    CHECK(f[0] == r.friction[0]);
    CHECK(f[1] == -r.friction[1]);
    CHECK(f[2] == 0.0);  // at rest: sgn(0) = 0
    const Vec3 g = vservo::friction_forces(r, Vec3(-1e-9, 1e-9, -0.4));
    CHECK(g[0] == -r.friction[0]);  // Coulomb: independent of the speed
    CHECK(g[1] == r.friction[1]);
    CHECK(g[2] == -r.friction[2]);
  }
  SECTION("friction dissipates power for any motion") {
    std::mt19937_64 rng(kSeed + 5);
    for (int i = 0; i < 100; ++i) {
      const Vec3 qd = random_qd(rng);
      // tau = ... + F: the joint loses power F . qd = sum b_i |qd_i| > 0
      const double power = vservo::friction_forces(r, qd).dot(qd);
      const double expected = r.friction.dot(qd.cwiseAbs());
      CHECK(power == Approx(expected).epsilon(4.5e-16));  // the sums' two roundings (0 measured)
      CHECK(power > 0.0);
    }
  }
  SECTION("a sliding prismatic joint decelerates at b3/m3") {
    r.gravity = 0.0;
    const Vec3 up = vservo::forward_dynamics(r, Vec3(0.0, 0.5, 0.1), Vec3(0, 0, 0.3), Vec3::Zero());
    const Vec3 dn = vservo::forward_dynamics(r, Vec3(0.0, 0.5, 0.1), Vec3(0, 0, -0.3), Vec3::Zero());
    constexpr double kTol = 2.2e-16;  // m/s^2, one division of values near 1 (0 measured)
    CHECK(up[2] == Approx(-r.friction[2] / r.mass[2]).margin(kTol));
    CHECK(dn[2] == Approx(r.friction[2] / r.mass[2]).margin(kTol));
  }
  SECTION("disabled friction is exactly zero") {
    r.friction_enabled = false;
    const Vec3 f = vservo::friction_forces(r, Vec3(2.0, -3.0, 1.0));
    CHECK(f.isZero(0.0));
    // and the dynamics do not see it: inverse dynamics equals M qdd + N
    const Vec3 q(0.3, 1.1, 0.05), qd(2.0, -3.0, 1.0), qdd(1.0, 2.0, -3.0);
    const Vec3 tau = vservo::inverse_dynamics(r, q, qd, qdd);
    const Vec3 expected = vservo::mass_matrix(r, q) * qdd + vservo::bias_forces(r, q, qd);
    CHECK(tau == expected);  // adding a zero friction vector is exact
  }
}

namespace {

// Largest energy drifts over a zero-torque, frictionless run of `duration` seconds, the
// energies from the bodies' geometry (bodies.hpp), not from the engine's M: a motion that
// follows a wrong M or N conserves no energy of the real bodies. M is block diagonal, so the
// revolute pair's energy and the prismatic joint's are conserved separately.
struct Drift {
  double revolute = 0.0;   // max |E12(t) - E12(0)|, J
  double prismatic = 0.0;  // max |E3(t) - E3(0)|, J
  double model = 0.0;      // max |mechanical_energy - (E12 + E3) - its value at t = 0|, J
};

Drift energy_drift(const Robot& r, vservo::Integrator method, double dt, double duration) {
  using vservo::test::kinetic_energy;
  using vservo::test::potential_energy;
  vservo::State s;
  s.q = Vec3(0.3, 0.8, 0.05);
  s.qd = Vec3(2.0, -3.0, -0.5);  // q3 starts moving up, then gravity pulls it down
  s.tau = Vec3::Zero();
  const auto e12 = [&r](const vservo::State& x) {
    return kinetic_energy(r, x.q, Vec3(x.qd[0], x.qd[1], 0.0));
  };
  const auto e3 = [&r](const vservo::State& x) {
    return 0.5 * r.mass[2] * x.qd[2] * x.qd[2] + potential_energy(r, x.q);
  };
  const auto gap = [&](const vservo::State& x) {
    return vservo::mechanical_energy(r, x.q, x.qd) - e12(x) - e3(x);
  };
  const double e12_0 = e12(s), e3_0 = e3(s), gap0 = gap(s);
  Drift d;
  const long steps = std::lround(duration / dt);
  for (long k = 0; k < steps; ++k) {
    s.qdd = vservo::forward_dynamics(r, s.q, s.qd, s.tau);
    vservo::integrate(r, method, vservo::Limits{}, dt, s);
    d.revolute = std::max(d.revolute, std::abs(e12(s) - e12_0));
    d.prismatic = std::max(d.prismatic, std::abs(e3(s) - e3_0));
    d.model = std::max(d.model, std::abs(gap(s) - gap0));
  }
  return d;
}

}  // namespace

TEST_CASE("the frictionless arm conserves the bodies' energy without torque", "[dynamics]") {
  // With tau = 0 and no friction the exact motion keeps T + V of the bodies constant; the
  // integrator's error must shrink with dt at its order. Energy scale: the revolute pair
  // starts with ~23 J; by t = 2 s the tool has fallen ~20 m (no stroke limit in the
  // dynamics), so E3 moves ~500 J between kinetic and potential.
  Robot r;
  r.friction_enabled = false;
  constexpr double kDuration = 2.0;  // s
  SECTION("fourth-order RK4") {
    constexpr double kDt = 4e-3;  // s, large enough for truncation to dominate rounding
    const Drift d1 = energy_drift(r, vservo::Integrator::rk4, kDt, kDuration);
    const Drift d2 = energy_drift(r, vservo::Integrator::rk4, kDt / 2, kDuration);
    INFO("RK4 revolute drift " << d1.revolute << " J at dt, " << d2.revolute << " J at dt/2");
    // measured 8.5e-8 J
    constexpr double kRk4DriftTol = 2e-7;  // J
    CHECK(d1.revolute < kRk4DriftTol);
    // 4th order: 16x for dt/2 (measured 15.1); a 2nd/3rd-order error gives 4 or 8, a motion
    // with a wrong M or N a drift that does not shrink
    const double ratio = d1.revolute / d2.revolute;
    CHECK(ratio > 14.0);
    CHECK(ratio < 18.0);
    // Joint 3 under constant g is a quadratic, which RK4 integrates exactly: rounding only,
    // over E3 ~ 500 J (measured 5.4e-12 J).
    constexpr double kRoundingTol = 3e-11;  // J
    CHECK(d1.prismatic < kRoundingTol);
    CHECK(d2.prismatic < kRoundingTol);
    // mechanical_energy differs from the bodies' T + V by the constant g (m1 + m2 + m3) d1:
    // rounding of ~500 J (measured 1.1e-13 J)
    constexpr double kGapTol = 1e-12;  // J
    CHECK(d1.model < kGapTol);
  }
  SECTION("first-order semi-implicit Euler") {
    constexpr double kDt = 1e-3;  // s
    const Drift d1 = energy_drift(r, vservo::Integrator::semi_implicit_euler, kDt, kDuration);
    const Drift d2 =
        energy_drift(r, vservo::Integrator::semi_implicit_euler, kDt / 2, kDuration);
    INFO("semi-implicit revolute drift " << d1.revolute << " J at dt, " << d2.revolute
                                         << " J at dt/2");
    // measured 0.134 J
    constexpr double kEulerDriftTol = 0.16;  // J
    CHECK(d1.revolute < kEulerDriftTol);
    // 1st order: 2x for dt/2 (measured 2.003); the next order changes it by ~omega dt ~ 0.5 %
    // with the revolute rates omega ~ 5 rad/s
    CHECK(d1.revolute / d2.revolute == Approx(2.0).margin(0.02));
    // Joint 3 under constant g: the velocity is exact, the position leads by g dt t / 2, so
    // E3 drifts by exactly m3 g^2 dt t / 2 (0.24 J at t = 2 s); rounding as above.
    const double g = r.gravity, m3 = r.mass[2];
    INFO("semi-implicit prismatic drift " << d1.prismatic << " J");
    // Rounding of q3 ~ 20 m over 4000 steps (measured 1.9e-11 and 6.2e-11 J).
    constexpr double kRoundingTol = 2e-10;  // J
    CHECK(d1.prismatic == Approx(m3 * g * g * kDt * kDuration / 2).margin(kRoundingTol));
    CHECK(d2.prismatic == Approx(m3 * g * g * kDt / 2 * kDuration / 2).margin(kRoundingTol));
  }
}
