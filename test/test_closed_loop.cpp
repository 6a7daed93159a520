// The closed loop against closed forms: the decoupled prismatic joint as a damped second-order
// system (with gravity, friction, a disturbance), the revolute pair linearised about a fixed
// pose and solved by its eigenvectors, and its quasi-static lag at constant velocity. The
// simulated joints must converge to the first two at the integrator's order as dt halves: an
// error in a gain, a mass or the step does not converge.

#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "io/scenario.hpp"
#include "sim/simulation.hpp"

#include "bodies.hpp"
#include "support.hpp"

namespace {

using vservo::Vec3;
using vservo::test::model_of;
using cplx = std::complex<double>;

constexpr double kPi = std::numbers::pi;
// Pixel size of both cameras, m: digitisation then moves a joint by < 1e-9 (see below).
constexpr double kFinePixel = 1e-9;

std::string set(const std::string& key, double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  std::string s = key;
  s.append("=").append(os.str());
  return s;
}

std::string set(const std::string& key, const Vec3& v) {
  std::ostringstream os;
  os.precision(17);
  os << "[" << v[0] << ", " << v[1] << ", " << v[2] << "]";
  std::string s = key;
  s.append("=").append(os.str());
  return s;
}

// A set-point: TRAJ1 at zero joint velocities holds q_des = (0, 0, q3_min) with qd_des = 0.
// Friction off unless asked, cameras of kFinePixel, edot = qd_des - qd.
vservo::Model setpoint(double dt, double duration, const Vec3& q0,
                       std::vector<std::string> extra = {}) {
  std::vector<std::string> sets = {"trajectory.joint_velocity=[0, 0, 0]",
                                   "robot.friction_enabled=false",
                                   set("cameras.overhead.pixel_size", kFinePixel),
                                   set("cameras.side.pixel_size", kFinePixel),
                                   "controller.edot=reference",
                                   set("simulation.step", dt),
                                   set("simulation.duration", duration),
                                   set("initial.q", q0),
                                   "initial.qd=[0, 0, 0]"};
  sets.insert(sets.end(), extra.begin(), extra.end());
  return model_of("traj1.yaml", sets);
}

struct Sample {
  double t;
  Vec3 q, qd, q_des;
};

std::vector<Sample> samples(const vservo::Model& m) {
  std::vector<Sample> out;
  const vservo::RunResult r = vservo::run(m, 1, [&](const vservo::State& s) {
    out.push_back({s.t, s.q, s.qd, s.ref.q});
  });
  REQUIRE_FALSE(r.diverged);
  REQUIRE(r.steps == vservo::step_count(m));
  return out;
}

// m x'' + c x' + k x = f0 + A cos(w t + phase), underdamped, from x(0) = x0, x'(0) = v0.
struct Oscillator {
  double m, c, k;
  double f0 = 0.0, A = 0.0, w = 0.0, phase = 0.0;
  double x0 = 0.0, v0 = 0.0;

  double sigma() const { return c / (2.0 * m); }
  double wd() const { return std::sqrt(k / m - sigma() * sigma()); }
  // steady response to the cosine, as a phasor: H A e^(i phase), H = 1 / (k - m w^2 + i c w)
  cplx forced() const { return A * std::polar(1.0, phase) / cplx(k - m * w * w, c * w); }
  double at(double t) const {
    const cplx z = forced() * std::polar(1.0, w * t);
    const double xp0 = f0 / k + forced().real(), vp0 = (cplx(0.0, w) * forced()).real();
    const double y0 = x0 - xp0, u0 = v0 - vp0, s = sigma(), d = wd();
    return f0 / k + z.real() +
           std::exp(-s * t) * (y0 * std::cos(d * t) + (u0 + s * y0) / d * std::sin(d * t));
  }
};

double max_error_q3(const std::vector<Sample>& rows, const Oscillator& x, double q_des) {
  double e = 0.0;
  for (const Sample& s : rows) e = std::max(e, std::abs(s.q[2] - (q_des + x.at(s.t))));
  return e;
}

}  // namespace

TEST_CASE("the prismatic joint answers a step as m3 x'' + kd3 x' + kp3 x = m3 g",
          "[closed_loop]") {
  // Joint 3 alone: M33 = m3, N3 = -g m3 (gravity along +q3), tau3 = kp3 e3 + kd3 (0 - qd3),
  // so x = q3 - q3_des obeys m3 x'' + kd3 x' + kp3 x = m3 g: it settles m3 g / kp3 below the
  // set-point, rings at wd = sqrt(kp3/m3 - sigma^2) and decays at sigma = kd3 / (2 m3).
  // The revolute joints start on their set-point and see no error: they stay at rest.
  constexpr double kStep = 5e-3;     // m, start this far above the set-point (q3 = -5 mm)
  constexpr double kDuration = 0.2;  // s, 8 decay times 1 / sigma
  constexpr double kDt = 1e-4;       // s
  const auto run = [&](double dt, std::vector<std::string> extra = {}) {
    return setpoint(dt, kDuration, Vec3(0.0, 0.0, -kStep), std::move(extra));
  };
  const vservo::Model m = run(kDt);
  const double m3 = m.robot.mass[2], kp = m.controller.kp[2], kd = m.controller.kd[2];
  const double g = m.robot.gravity;
  Oscillator x{m3, kd, kp};
  x.f0 = m3 * g;
  x.x0 = -kStep;
  // Digitisation: measured and desired q3 each off by <= p2 / 2, a force error <= kp p2 into
  // the loop, whose impulse response is bounded by e^(-sigma t) / (m3 wd): the position error
  // is <= kp p2 / (m3 wd sigma) = 2.5e-9 m, 1e-4 of the integrator's.
  REQUIRE(kp * kFinePixel / (m3 * x.wd() * x.sigma()) < 3e-9);
  // Semi-implicit Euler is first order: its first step moves x by a dt^2 instead of
  // a dt^2 / 2, as if it started with a velocity error a0 dt / 2; that rings with amplitude
  // ~ wn dt / 2 |x0 - x_ss| = 2.8e-5 m (measured 2.3e-5 m), and the error halves with dt.
  constexpr double kTol = 3e-5;  // m, at dt = 0.1 ms
  // The next order changes the dt/2 ratio by ~wn dt / 2 ~ 0.5 % (measured 0.07 - 0.11 %).
  constexpr double kRatioTol = 0.02;

  SECTION("frictionless: the damped step response, converging at first order") {
    const std::vector<Sample> a = samples(m), b = samples(run(kDt / 2));
    for (const Sample& s : a) REQUIRE(s.q.head<2>().isZero(0.0));
    const double ea = max_error_q3(a, x, 0.0), eb = max_error_q3(b, x, 0.0);
    INFO("error " << ea << " m at dt, " << eb << " m at dt/2");
    CHECK(ea < kTol);
    CHECK(ea / eb == Approx(2.0).margin(kRatioTol));
  }
  SECTION("with Coulomb friction: each swing about (m3 g -+ b3) / kp3 until it sticks") {
    // While qd3 keeps its sign s the friction force -b3 s is constant: every swing from rest is
    // the response above about x_eq = (m3 g - b3 s) / kp3 and lasts pi / wd (the velocity of a
    // damped oscillator released from rest vanishes there). It sticks once the spring and
    // gravity, |m3 g - kp3 x|, no longer overcome b3.
    const std::vector<std::string> fr = {"robot.friction_enabled=true"};
    const vservo::Model mf = run(kDt, fr);
    const double b3 = mf.robot.friction[2];
    const auto piecewise = [&](double t) {
      double x_at = -kStep, t0 = 0.0;
      const double half = kPi / x.wd();
      while (true) {
        const double push = m3 * g - kp * x_at;  // net static force at rest
        if (std::abs(push) <= b3) return x_at;   // stuck
        Oscillator swing{m3, kd, kp};
        swing.f0 = m3 * g - b3 * (push > 0.0 ? 1.0 : -1.0);
        swing.x0 = x_at;
        if (t < t0 + half) return swing.at(t - t0);
        x_at = swing.at(half);
        t0 += half;
      }
    };
    const std::vector<Sample> a = samples(mf), b = samples(run(kDt / 2, fr));
    double ea = 0.0, eb = 0.0, gap = 0.0;
    for (const Sample& s : a) {
      ea = std::max(ea, std::abs(s.q[2] - piecewise(s.t)));
      gap = std::max(gap, std::abs(x.at(s.t) - piecewise(s.t)));
    }
    for (const Sample& s : b) eb = std::max(eb, std::abs(s.q[2] - piecewise(s.t)));
    INFO("error " << ea << " m at dt, " << eb << " m at dt/2; friction moves x by " << gap);
    CHECK(ea < kTol);
    CHECK(ea / eb == Approx(2.0).margin(kRatioTol));
    CHECK(gap > 5.0 * kTol);  // not vacuous: friction's effect is well above the tolerance
  }
  SECTION("with a disturbance: the transient plus the steady forced response") {
    // tau_dist3 = A cos(w t + phase) adds to the right-hand side: the steady response is
    // Re(A e^(i (w t + phase)) / (kp3 - m3 w^2 + i kd3 w)), 1.2 mm here. The engine holds it
    // (and the PD torque) over each step: first order, for RK4 too.
    constexpr double kA = 20.0, kW = 60.0, kPhase = 0.4;  // N, rad/s (near wd), rad
    Oscillator xd = x;
    xd.A = kA, xd.w = kW, xd.phase = kPhase;
    REQUIRE(std::abs(xd.forced()) > 1e-3);
    const std::vector<std::string> dist = {set("errors.disturbance.amplitude", Vec3(0, 0, kA)),
                                           set("errors.disturbance.frequency", Vec3(1, 1, kW)),
                                           set("errors.disturbance.phase", Vec3(0, 0, kPhase))};
    // measured 2.7e-5 m (semi-implicit), 2.1e-5 m (RK4)
    constexpr double kDistTol = 3.5e-5;  // m
    for (const char* integrator : {"semi_implicit_euler", "rk4"}) {
      std::vector<std::string> e = dist;
      e.push_back(std::string("simulation.integrator=").append(integrator));
      const double ea = max_error_q3(samples(run(kDt, e)), xd, 0.0);
      const double eb = max_error_q3(samples(run(kDt / 2, e)), xd, 0.0);
      INFO(integrator << ": error " << ea << " m at dt, " << eb << " m at dt/2");
      CHECK(ea < kDistTol);
      CHECK(ea / eb == Approx(2.0).margin(kRatioTol));
    }
  }
}

namespace {

// The revolute pair linearised about a fixed pose q*: M(q*) x'' + Kd x' + Kp x = 0 for
// x = q - q* (friction off, qd_des = 0). In state form z' = A z, z = (x, x'), solved by the
// eigenvectors of A: z(t) = Re(V e^(L t) V^-1 z0). M from the bodies' geometry.
struct LinearPair {
  Eigen::Matrix4cd V, Vinv;
  Eigen::Vector4cd L;
  Eigen::Vector4cd c;  // V^-1 z0

  LinearPair(const vservo::Robot& r, const vservo::Controller& ctl, const Vec3& q_star,
             const Eigen::Vector4d& z0) {
    const Eigen::Matrix2d M = vservo::test::mass_matrix_of_bodies(r, q_star).topLeftCorner<2, 2>();
    const Eigen::Matrix2d Minv = M.inverse();
    Eigen::Matrix4d A = Eigen::Matrix4d::Zero();
    A.topRightCorner<2, 2>().setIdentity();
    A.bottomLeftCorner<2, 2>() = -Minv * ctl.kp.head<2>().asDiagonal();
    A.bottomRightCorner<2, 2>() = -Minv * ctl.kd.head<2>().asDiagonal();
    const Eigen::EigenSolver<Eigen::Matrix4d> es(A);
    REQUIRE(es.info() == Eigen::Success);
    V = es.eigenvectors();
    L = es.eigenvalues();
    Vinv = V.inverse();
    c = Vinv * z0.cast<cplx>();
    // the decomposition reproduces A to rounding
    REQUIRE((V * L.asDiagonal() * Vinv - A.cast<cplx>()).norm() < 1e-9 * A.norm());
  }
  Eigen::Vector2d at(double t) const {
    const Eigen::Vector4cd z = V * (c.array() * (L.array() * t).exp()).matrix();
    return z.head<2>().real();
  }
};

double max_error_q12(const std::vector<Sample>& rows, std::size_t from, const LinearPair& lin,
                     const Vec3& q_star) {
  double e = 0.0;
  for (std::size_t k = from; k < rows.size(); ++k) {
    const Eigen::Vector2d x = rows[k].q.head<2>() - q_star.head<2>();
    e = std::max(e, (x - lin.at(rows[k].t - rows[from].t)).cwiseAbs().maxCoeff());
  }
  return e;
}

}  // namespace

TEST_CASE("small revolute motions follow the linearised coupled loop M x'' + Kd x' + Kp x = 0",
          "[closed_loop]") {
  // Neglected: N ~ a1 a2 (m2 + 2 m3) S2 |qd|^2 and (M(q) - M(q*)) qdd ~ a1 a2 m |x2| |qdd|,
  // of second order in the motion: 4e-6 and 5e-6 of the peak PD torque in the two cases
  // (measured). Digitisation at 1e-9 m/px: < 3e-9 rad per joint. Both far below the
  // integrator's first-order error (~2e-3 of the motion), which must halve with dt (measured
  // ratios 2.002, 2.004).
  constexpr double kRatioTol = 0.02;
  SECTION("about full extension, from an offset of a few milliradians") {
    // Modes of M(0)^-1 Kp, M(0)^-1 Kd: -869 and -32 /s (overdamped), -10.9 +- 26.9i /s.
    constexpr double kDuration = 0.3;  // s
    constexpr double kDt = 1e-4;       // s
    const Vec3 q0(1e-3, -2e-3, 0.0);
    const auto error = [&](double dt) {
      const vservo::Model m = setpoint(dt, kDuration, q0);
      const Vec3 q_star = Vec3::Zero();
      const LinearPair lin(m.robot, m.controller, q_star, Eigen::Vector4d(q0[0], q0[1], 0, 0));
      return max_error_q12(samples(m), 0, lin, q_star);
    };
    const double ea = error(kDt), eb = error(kDt / 2);
    INFO("error " << ea << " rad at dt, " << eb << " rad at dt/2");
    // measured 3.7e-6 rad on a 2e-3 rad motion
    constexpr double kTol = 4.5e-6;  // rad
    CHECK(ea < kTol);
    CHECK(ea / eb == Approx(2.0).margin(kRatioTol));
  }
  SECTION("about a bent pose where a stop recovery freezes TRAJ2 at rest") {
    // TRAJ2 q_i = (w_i / n)(1 - cos n t) is at rest at t = pi / n, at q* = 2 w / n; a `stop`
    // recovery then holds that pose with qd_des = 0. The arm arrives with a tracking error of
    // ~4e-5 rad; from there on it follows the linear loop about q*, with M(q*) coupling the
    // joints through cos q2* = 0.70.
    constexpr double kN = 0.5;           // rad/s
    const Vec3 w(0.15, 0.2, 0.0);        // rad/s: q* = (0.6, 0.8)
    const double t_stop = kPi / kN;      // s
    constexpr double kAfter = 0.3;       // s
    constexpr double kDt = 2e-4;         // s
    const auto error = [&](double dt) {
      const vservo::Model m = model_of(
          "traj2.yaml",
          {"robot.friction_enabled=false", set("cameras.overhead.pixel_size", kFinePixel),
           set("cameras.side.pixel_size", kFinePixel), "controller.edot=reference",
           set("trajectory.peak_velocity", w), set("trajectory.frequency", Vec3(kN, kN, 1.0)),
           "recovery.policy=stop", set("recovery.time", t_stop), set("simulation.step", dt),
           set("simulation.duration", t_stop + kAfter)});
      const std::vector<Sample> rows = samples(m);
      std::size_t k0 = 0;
      while (rows[k0].t < t_stop) ++k0;  // the step the recovery starts in
      const Vec3 q_star = rows[k0].q_des;
      REQUIRE((q_star.head<2>() - 2.0 * w.head<2>() / kN).norm() < 1e-9);
      REQUIRE(rows.back().q_des == q_star);
      const Vec3 x0 = rows[k0].q - q_star, v0 = rows[k0].qd;
      INFO("x0 = " << x0.transpose() << ", v0 = " << v0.transpose());
      REQUIRE(x0.head<2>().cwiseAbs().maxCoeff() > 1e-5);  // a motion to compare
      const LinearPair lin(m.robot, m.controller, q_star,
                           Eigen::Vector4d(x0[0], x0[1], v0[0], v0[1]));
      return max_error_q12(rows, k0, lin, q_star);
    };
    const double ea = error(kDt), eb = error(kDt / 2);
    INFO("error " << ea << " rad at dt, " << eb << " rad at dt/2");
    // measured 1.0e-7 rad on a 4e-5 rad motion
    constexpr double kTol = 1.3e-7;  // rad
    CHECK(ea < kTol);
    CHECK(ea / eb == Approx(2.0).margin(kRatioTol));
  }
}

TEST_CASE("at constant joint velocities the revolute joints lag by Kp^-1 (N + F)",
          "[closed_loop]") {
  // TRAJ1 turns both revolute joints at w = 1 rad/s: qdd_des = 0, so with e = q_des - q
  //   -M e'' + N(q, w - e') + F = Kp e + Kd e'  =>  e = Kp^-1 (N(q_des, w) + F) - Kp^-1 Kd e'
  // up to terms of second order in the slowly varying e (M e'', N's change with e and e':
  // each ~1e-7 rad). N + F from the bodies' Lagrangian (bodies.hpp, Richardson-extrapolated),
  // e' of the leading term by a central difference. The thesis' "errors < 0.003 rad" at
  // negligible digitisation: 0.32 mrad, dominated by the Coriolis and centrifugal terms.
  constexpr double kFrom = 1.5, kDuration = 3.5;  // s: the start-up ringing is < 1e-9 rad
  const vservo::Model m = model_of(
      "traj1.yaml", {set("cameras.overhead.pixel_size", kFinePixel),
                     set("cameras.side.pixel_size", kFinePixel), "controller.edot=reference",
                     set("simulation.duration", kDuration)});
  const Vec3 w = std::get<vservo::Traj1>(m.trajectory).velocity;
  REQUIRE(w.head<2>() == Eigen::Vector2d(1.0, 1.0));
  const Eigen::Array2d kp = m.controller.kp.head<2>().array(), kd = m.controller.kd.head<2>().array();
  constexpr double kH = 1e-3;  // s, rad: the Lagrangian's step
  const auto quasi_static = [&](double t) {
    const Vec3 q(w[0] * t, w[1] * t, 0.0), v(w[0], w[1], 0.0);
    const Vec3 l1 = vservo::test::lagrange_tau(m.robot, q, v, Vec3::Zero(), kH);
    const Vec3 l2 = vservo::test::lagrange_tau(m.robot, q, v, Vec3::Zero(), kH / 2);
    return Eigen::Array2d(((4.0 * l2 - l1) / 3.0).head<2>().array() / kp);
  };
  constexpr double kDiff = 1e-3;  // s
  double worst = 0.0, worst_leading = 0.0, largest = 0.0;
  long k = 0;
  vservo::run(m, 1, [&](const vservo::State& s) {
    if (s.t < kFrom || k++ % 10 != 0) return;  // every millisecond
    const Eigen::Array2d e = (s.ref.q - s.q).head<2>().array();
    const Eigen::Array2d e0 = quasi_static(s.t);
    const Eigen::Array2d e0_dot = (quasi_static(s.t + kDiff) - quasi_static(s.t - kDiff)) / (2.0 * kDiff);
    worst = std::max(worst, (e - (e0 - kd * e0_dot / kp)).abs().maxCoeff());
    worst_leading = std::max(worst_leading, (e - e0).abs().maxCoeff());
    largest = std::max(largest, e.abs().maxCoeff());
  });
  INFO("error up to " << largest << " rad; off the quasi-static lag by " << worst
                      << " rad, by " << worst_leading << " without the Kd term");
  // measured 2.1e-7 rad (the same at dt / 2: not the integrator's)
  constexpr double kTol = 5e-7;  // rad
  CHECK(worst < kTol);
  CHECK(worst_leading > 10.0 * kTol);  // the damping term matters (measured 8.9e-6 rad)
  CHECK(largest > 1e-4);
}
