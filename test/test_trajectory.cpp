// Desired trajectories TRAJ1-3 (docs/model.md, section 6).

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <random>

#include "sim/kinematics.hpp"
#include "sim/trajectory.hpp"

using vservo::Reference;
using vservo::Robot;
using vservo::Vec3;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr unsigned long long kSeed = 5300ULL;

// Central difference of the desired position. q is smooth away from the kinks, with
// |q'''| < 5 rad/s^3 for all three (computed on a 0.1 ms grid over the 8 s): truncation
// h^2/6 |q'''| < 1e-10; rounding a few ulps of |q| < 8 rad in each of the two positions,
// over 2h: ~4e-10 (measured 5.7e-11, 8.6e-11, 4.5e-10 for TRAJ1, 2, 3). A wrong velocity (a
// sign, a missing factor w) is of order 0.1-1 rad/s.
constexpr double kFdStep = 1e-5;  // s
constexpr double kFdTol = 1e-9;   // rad/s, m/s
// Stay this far from a kink (the triangle wave's reversals, TRAJ3's full extensions).
constexpr double kKinkMargin = 0.05;  // s

Vec3 fd_velocity(const Robot& r, const vservo::Trajectory& traj, double t) {
  return (vservo::reference_at(r, traj, t + kFdStep).q -
          vservo::reference_at(r, traj, t - kFdStep).q) / (2.0 * kFdStep);
}

// Distance from t to the nearest multiple of `period`.
double dist_to_multiple(double t, double period) {
  return std::abs(t - period * std::round(t / period));
}

}  // namespace

TEST_CASE("the TRAJ1 prismatic triangle wave reverses at the stroke ends", "[trajectory]") {
  // stroke L = q3_max - q3_min, speed v3: up for L/v3, down for L/v3, period 2 L / v3.
  // Exercised on the default stroke (0 - 0.2 m, period 4 s) and on a shifted, shorter one.
  struct Case {
    double q3_min, q3_max, v3;
  };
  for (const Case& cs : {Case{0.0, 0.2, 0.1}, Case{0.05, 0.15, 0.04}}) {
    Robot r;
    r.q3_min = cs.q3_min;
    r.q3_max = cs.q3_max;
    const vservo::Traj1 traj{Vec3(1.0, 1.0, cs.v3)};
    const double L = cs.q3_max - cs.q3_min;
    const double half = L / cs.v3;    // s, time of one stroke
    const double period = 2.0 * half;  // s
    INFO("stroke [" << cs.q3_min << ", " << cs.q3_max << "] m, v3 = " << cs.v3
                    << " m/s, period " << period << " s");
    // q3 = q3_min + v3 t on the way up, q3_max - v3 (t - half) on the way down; the phase
    // v3 t (< 2) and its reduction by the period are rounded to an ulp of 2, 4.4e-16
    // (measured 2.2e-16 m; the velocities and q1 = t exact).
    constexpr double kTol = 1e-15;  // m, m/s
    constexpr int kN = 4000;
    const double t_end = 2.5 * period;
    for (int i = 0; i <= kN; ++i) {
      const double t = t_end * i / kN;
      const Reference ref = vservo::reference_at(r, traj, t);
      REQUIRE(ref.q[2] >= cs.q3_min - kTol);
      REQUIRE(ref.q[2] <= cs.q3_max + kTol);
      const double phase = std::fmod(t, period);
      const bool up = phase < half;
      const double expected_q3 = up ? cs.q3_min + cs.v3 * phase : cs.q3_max - cs.v3 * (phase - half);
      if (dist_to_multiple(t, half) > 1e-9) {  // off the reversal instants themselves
        CHECK(ref.qd[2] == Approx(up ? cs.v3 : -cs.v3).margin(kTol));
      }
      CHECK(ref.q[2] == Approx(expected_q3).margin(kTol));
      // periodic: the same height one period later
      CHECK(vservo::reference_at(r, traj, t + period).q[2] == Approx(ref.q[2]).margin(kTol));
      // and the revolute joints turn at constant speed
      CHECK(ref.q[0] == Approx(t).margin(kTol));
      CHECK(ref.qd[0] == 1.0);
      CHECK(ref.qd[1] == 1.0);
    }
    // at the ends: bottom of the stroke at t = 0, top at half a period
    CHECK(vservo::reference_at(r, traj, 0.0).q[2] == Approx(cs.q3_min).margin(kTol));
    CHECK(vservo::reference_at(r, traj, half).q[2] == Approx(cs.q3_max).margin(kTol));
    CHECK(vservo::reference_at(r, traj, half - 1e-3).qd[2] == cs.v3);
    CHECK(vservo::reference_at(r, traj, half + 1e-3).qd[2] == -cs.v3);
    CHECK(vservo::reference_at(r, traj, period - 1e-3).qd[2] == -cs.v3);
    CHECK(vservo::reference_at(r, traj, period + 1e-3).qd[2] == cs.v3);
  }
}

TEST_CASE("the desired velocity is the time derivative of the desired position",
          "[trajectory]") {
  const Robot r;
  std::mt19937_64 rng(kSeed);
  std::uniform_real_distribution<double> ut(kKinkMargin, 8.0 - kKinkMargin);
  constexpr int kN = 400;
  SECTION("TRAJ1") {
    const vservo::Trajectory traj = vservo::Traj1{Vec3(1.0, 1.5, 0.1)};
    for (int i = 0; i < kN; ++i) {
      const double t = ut(rng);
      if (dist_to_multiple(t, 2.0) < kKinkMargin) continue;  // triangle reversals every 2 s
      const Vec3 fd = fd_velocity(r, traj, t), qd = vservo::reference_at(r, traj, t).qd;
      INFO("t = " << t << "  qd = " << qd.transpose() << "  FD = " << fd.transpose());
      CHECK((qd - fd).cwiseAbs().maxCoeff() < kFdTol);
    }
  }
  SECTION("TRAJ2") {
    // non-default frequencies so that each n_i enters
    const vservo::Trajectory traj = vservo::Traj2{Vec3(1.0, 0.8, 0.1), Vec3(1.0, 2.0, 0.5), 0.1};
    for (int i = 0; i < kN; ++i) {
      const double t = ut(rng);
      const Vec3 fd = fd_velocity(r, traj, t), qd = vservo::reference_at(r, traj, t).qd;
      INFO("t = " << t << "  qd = " << qd.transpose() << "  FD = " << fd.transpose());
      CHECK((qd - fd).cwiseAbs().maxCoeff() < kFdTol);
    }
  }
  SECTION("TRAJ3") {
    const vservo::Trajectory traj = vservo::Traj3{};
    for (int i = 0; i < kN; ++i) {
      const double t = ut(rng);
      // full extension every 4 s (w = pi/2), stroke reversals every 2 s
      if (dist_to_multiple(t, 2.0) < kKinkMargin) continue;
      const Vec3 fd = fd_velocity(r, traj, t), qd = vservo::reference_at(r, traj, t).qd;
      INFO("t = " << t << "  qd = " << qd.transpose() << "  FD = " << fd.transpose());
      CHECK((qd - fd).cwiseAbs().maxCoeff() < kFdTol);
    }
  }
}

TEST_CASE("TRAJ2 follows its harmonic formulas", "[trajectory]") {
  // q1 = A1 (1 - cos n1 t), q2 = A2 (1 - cos n2 t), q3 = d3 - A3 cos(n3 t - pi/2), A = w / n
  const Robot r;
  const vservo::Traj2 p{Vec3(1.0, 0.8, 0.1), Vec3(1.0, 2.0, 0.5), 0.1};
  // a few roundings of values below 1 (measured 1.4e-17: cos(x - pi/2) against sin x)
  constexpr double kTol = 2.2e-16;
  for (double t : {0.0, 0.3, 1.7, 4.0, 7.9}) {
    const Reference ref = vservo::reference_at(r, p, t);
    CHECK(ref.q[0] == Approx(1.0 / 1.0 * (1.0 - std::cos(1.0 * t))).margin(kTol));
    CHECK(ref.q[1] == Approx(0.8 / 2.0 * (1.0 - std::cos(2.0 * t))).margin(kTol));
    CHECK(ref.q[2] == Approx(0.1 - 0.1 / 0.5 * std::cos(0.5 * t - kPi / 2)).margin(kTol));
  }
  // starts at rest position (0, 0, d3) with the peak velocity of joint 3 (cos(-pi/2) = 0)
  const Reference r0 = vservo::reference_at(r, p, 0.0);
  CHECK(r0.q.isApprox(Vec3(0.0, 0.0, 0.1)));
  CHECK(r0.qd[2] == Approx(-0.1).margin(kTol));
}

TEST_CASE("the TRAJ3 end point moves on its circle within the stroke", "[trajectory]") {
  // (x - (a1 + a2/2))^2 + y^2 = (a2/2)^2 through the forward kinematics of the desired joints.
  const Robot r;
  const vservo::Trajectory traj = vservo::Traj3{};
  const double cx = r.a1 + 0.5 * r.a2, rad = 0.5 * r.a2;
  // IK then FK of points at radius up to a1 + a2 = 0.8 m: at full extension acos loses
  // sqrt(eps) in q2, which moves the point by only ~eps (test_kinematics.cpp): ~10
  // roundings of 1.1e-16 (measured 1.9e-16 m).
  constexpr double kTol = 2e-15;  // m
  // the angle of a point 0.19 m from the centre known to 2e-15 m: 1e-14 rad, and w t
  // (< 13 rad) rounded to 1.8e-15 (measured 8.9e-15 rad)
  constexpr double kAngleTol = 3e-14;  // rad
  constexpr int kN = 2000;
  for (int i = 0; i <= kN; ++i) {
    const double t = 8.0 * i / kN;
    const Reference ref = vservo::reference_at(r, traj, t);
    const Vec3 p = vservo::forward_kinematics(r, ref.q).O3;
    INFO("t = " << t << "  q = " << ref.q.transpose() << "  O3 = " << p.transpose());
    const double dx = p.x() - cx, dy = p.y();
    CHECK(std::sqrt(dx * dx + dy * dy) == Approx(rad).margin(kTol));
    // on the circle at the angle w t
    // (the difference modulo 2 pi: +pi and -pi are the same direction)
    CHECK(std::abs(std::remainder(std::atan2(dy, dx) - kPi / 2 * t, 2 * kPi)) < kAngleTol);
    CHECK(ref.q[2] >= r.q3_min - kTol);
    CHECK(ref.q[2] <= r.q3_max + kTol);
    CHECK(ref.q[1] >= 0.0);  // positive elbow root
  }
}

TEST_CASE("TRAJ3 starts at full extension with the analytic limit of the elbow velocity",
          "[trajectory]") {
  // Near t = 0, with c = a1 + a2/2 and R = a2/2, the end point's distance from the base is
  // rho^2 = c^2 + R^2 + 2 c R cos wt = (a1 + a2)^2 - c R w^2 t^2 + O(t^4), and
  // cos q2 = (rho^2 - a1^2 - a2^2) / (2 a1 a2) = 1 - c R w^2 t^2 / (2 a1 a2), so
  // q2 = w t sqrt(c R / (a1 a2)) + O(t^3) and qd2(0+) = w sqrt((a1 + a2/2) / (2 a1)).
  const Robot r;
  const vservo::Traj3 p;
  const double w = p.angular_velocity;
  const double expected = w * std::sqrt((r.a1 + 0.5 * r.a2) / (2.0 * r.a1));
  const Reference ref = vservo::reference_at(r, p, 0.0);
  INFO("qd(0) = " << ref.qd.transpose() << "; analytic qd2(0+) = " << expected);
  // q = (0, 0, 0): cos q2 rounds to 1 (0 measured); two ulps below 1 give acos = 2.1e-8
  CHECK(ref.q.norm() == Approx(0.0).margin(3e-8));
  REQUIRE(std::isfinite(ref.qd[0]));
  REQUIRE(std::isfinite(ref.qd[1]));
  REQUIRE(std::isfinite(ref.qd[2]));
  // The engine takes the limit numerically, 1 us after t = 0. There 1 - cos q2 = 1.8e-12,
  // and each ulp (1.1e-16) of cos q2 moves sin q2 by 3e-5 relative (half of 1.1e-16 /
  // 1.8e-12); a few ulps of rounding in cos q2 give ~1e-4 (measured 4.3e-5 for qd2, 2.7e-5
  // for qd1). The O(t^2) correction is far smaller. A value taken on the singular Jacobian is
  // off by orders of magnitude or not finite.
  constexpr double kLimitRelTol = 2e-4;
  CHECK(ref.qd[1] == Approx(expected).epsilon(kLimitRelTol));
  // joint 1: at q = 0, y = a1 S1 + a2 S1-2 gives y' = (a1 + a2) qd1 - a2 qd2, and the
  // spiral's y' = R w cos 0 = (a2/2) w, so qd1(0+) = (a2 w / 2 + a2 qd2) / (a1 + a2).
  const double expected_qd1 = (0.5 * r.a2 * w + r.a2 * expected) / (r.a1 + r.a2);
  CHECK(ref.qd[0] == Approx(expected_qd1).epsilon(kLimitRelTol));
  CHECK(ref.qd[2] == p.z_velocity);  // q3 starts going down; a sign change only: exact
  // the velocity just after t = 0 agrees with the limit (continuity from the right): at
  // t = 1 ms the O(t^2) term is below (w t)^2 = 2.5e-6 relative, rounding ~1e-10 (measured
  // 8.6e-8)
  const Reference later = vservo::reference_at(r, p, 1e-3);
  CHECK(later.qd[1] == Approx(expected).epsilon(2.5e-6));
}
