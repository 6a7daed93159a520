// Forward/inverse kinematics and the Jacobian of the SCARA arm (docs/model.md, section 1).

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <random>

#include "sim/kinematics.hpp"

using vservo::Mat3;
using vservo::Robot;
using vservo::Vec3;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kSamples = 2000;
constexpr unsigned long long kSeed = 20010901ULL;

// Joint round trip: IK(FK(q)) goes through acos near the fold limits, whose condition
// number is 1/sin(q2); sampling q2 in [0.01, pi - 0.01] bounds it by 100, so an error of a
// few eps (1e-16) in cos q2 gives at most ~1e-13 rad (measured 7.7e-14 rad). A wrong sign or
// elbow convention gives errors of order 0.1 rad.
constexpr double kJointTol = 3e-13;
// Cartesian round trip FK(IK(p)): lengths below 1 m, ~10 roundings of 1.1e-16: 1e-15 m;
// measured 6.4e-16 m.
constexpr double kPointTol = 3e-15;
// Keep q2 away from the singular ends (0, pi) by this much, rad (see kJointTol).
constexpr double kFoldMargin = 0.01;

// A joint vector in the workspace: q1 in (-pi, pi], q2 in (0, pi) (positive elbow root),
// q3 in the stroke.
Vec3 random_q(const Robot& r, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u1(-kPi, kPi);
  std::uniform_real_distribution<double> u2(kFoldMargin, kPi - kFoldMargin);
  std::uniform_real_distribution<double> u3(r.q3_min, r.q3_max);
  double q1 = u1(rng);
  if (q1 == -kPi) q1 = kPi;  // (-pi, pi]: atan2's range
  return Vec3(q1, u2(rng), u3(rng));
}

// The smallest |a - b + 2 pi k|: angles equal modulo 2 pi.
double angle_diff(double a, double b) { return std::remainder(a - b, 2.0 * kPi); }

}  // namespace

TEST_CASE("forward kinematics places the joint origins on the arm geometry",
          "[kinematics]") {
  // Independent check at hand-computed poses: link 2 at absolute angle q1 - q2.
  const Robot r;
  // a few roundings (half an ulp, 5.6e-17) of lengths < 1 m; cos(pi/2) = 6e-17 (measured
  // 5.6e-17)
  constexpr double kTol = 5e-16;
  SECTION("full extension along +x") {
    const auto o = vservo::forward_kinematics(r, Vec3(0.0, 0.0, 0.1));
    CHECK(o.O1.x() == Approx(r.a1).margin(kTol));
    CHECK(o.O1.y() == Approx(0.0).margin(kTol));
    CHECK(o.O2.x() == Approx(r.a1 + r.a2).margin(kTol));
    CHECK(o.O2.z() == Approx(r.d1).margin(kTol));
    CHECK(o.O3.z() == Approx(r.d1 - 0.1).margin(kTol));  // q3 > 0 moves the tool down
  }
  SECTION("shoulder at +90 deg and elbow at +90 deg puts link 2 along +x") {
    const auto o = vservo::forward_kinematics(r, Vec3(kPi / 2, kPi / 2, 0.0));
    CHECK(o.O1.x() == Approx(0.0).margin(kTol));
    CHECK(o.O1.y() == Approx(r.a1).margin(kTol));
    CHECK(o.O2.x() == Approx(r.a2).margin(kTol));
    CHECK(o.O2.y() == Approx(r.a1).margin(kTol));
  }
}

TEST_CASE("inverse kinematics inverts forward kinematics over the workspace",
          "[kinematics]") {
  const Robot r;
  std::mt19937_64 rng(kSeed);
  for (int i = 0; i < kSamples; ++i) {
    const Vec3 q = random_q(r, rng);
    const Vec3 p = vservo::forward_kinematics(r, q).O3;
    Vec3 back;
    REQUIRE(vservo::inverse_kinematics(r, p, back));
    INFO("q = " << q.transpose() << "  IK(FK(q)) = " << back.transpose());
    CHECK(std::abs(angle_diff(back[0], q[0])) < kJointTol);
    CHECK(std::abs(back[1] - q[1]) < kJointTol);
    CHECK(std::abs(back[2] - q[2]) < kJointTol);
    // atan2's range: q1 comes back in (-pi, pi]
    CHECK(back[0] > -kPi);
    CHECK(back[0] <= kPi);
  }
}

TEST_CASE("forward kinematics of the inverse kinematics returns the point", "[kinematics]") {
  const Robot r;
  std::mt19937_64 rng(kSeed + 1);
  // Reachable points: radius in the annulus [|a1 - a2|, a1 + a2], any direction, any z in
  // the stroke. Sampled independently of the joint parametrisation.
  const double rmin = std::abs(r.a1 - r.a2), rmax = r.a1 + r.a2;
  std::uniform_real_distribution<double> ur(rmin, rmax);
  std::uniform_real_distribution<double> ua(-kPi, kPi);
  std::uniform_real_distribution<double> uz(r.d1 - r.q3_max, r.d1 - r.q3_min);
  for (int i = 0; i < kSamples; ++i) {
    const double rad = ur(rng), ang = ua(rng);
    const Vec3 p(rad * std::cos(ang), rad * std::sin(ang), uz(rng));
    Vec3 q;
    REQUIRE(vservo::inverse_kinematics(r, p, q));
    CHECK(q[1] >= 0.0);  // positive elbow root
    CHECK(q[1] <= kPi);
    const Vec3 back = vservo::forward_kinematics(r, q).O3;
    INFO("p = " << p.transpose() << "  FK(IK(p)) = " << back.transpose());
    // Near the ends of the annulus acos loses precision in q2 (an error eps in cos q2 moves
    // q2 by eps / sin q2), but the point moves by a1 a2 sin q2 dq2 / |p| ~ eps: the same
    // bound holds there (measured 5.0e-16 m within 1 mm of the boundary).
    CHECK((back - p).norm() < kPointTol);
  }
}

TEST_CASE("inverse kinematics rejects a point out of reach", "[kinematics]") {
  const Robot r;
  Vec3 q(0.5, 0.5, 0.5);
  const double rmax = r.a1 + r.a2, rmin = std::abs(r.a1 - r.a2);
  constexpr double kBeyond = 1e-6;  // m past the boundary: far above the IK's 1e-12 slack
  CHECK_FALSE(vservo::inverse_kinematics(r, Vec3(rmax + kBeyond, 0.0, r.d1), q));
  CHECK_FALSE(vservo::inverse_kinematics(r, Vec3(0.0, -(rmax + 0.1), r.d1), q));
  CHECK_FALSE(vservo::inverse_kinematics(r, Vec3(0.6, 0.6, r.d1), q));  // radius 0.85 > 0.8
  // inside the inner hole of the annulus (|a1 - a2| = 0.05 m)
  CHECK_FALSE(vservo::inverse_kinematics(r, Vec3(rmin - kBeyond, 0.0, r.d1), q));
  CHECK_FALSE(vservo::inverse_kinematics(r, Vec3(0.0, 0.0, r.d1), q));
  // and accepts the boundary itself
  CHECK(vservo::inverse_kinematics(r, Vec3(rmax, 0.0, r.d1), q));
  // cos q2 rounds to 1 here (q2 = 0 measured); two ulps below 1 would give
  // acos(1 - 2.2e-16) = 2.1e-8
  CHECK(q[1] == Approx(0.0).margin(3e-8));
}

TEST_CASE("the Jacobian equals a central finite difference of the end point",
          "[kinematics]") {
  const Robot r;
  std::mt19937_64 rng(kSeed + 2);
  // Central difference step: truncation h^2/6 |O3'''| ~ 1e-13 m/rad (|O3'''| < a1 + a2),
  // rounding eps |O3| / h ~ 1e-10 per component (measured 1.8e-10 for the column's norm).
  // A wrong sign or a missing term is of order a2 ~ 0.4.
  constexpr double kStep = 1e-6;
  constexpr double kJacTol = 1e-9;
  for (int i = 0; i < 200; ++i) {
    const Vec3 q = random_q(r, rng);
    const Mat3 J = vservo::jacobian(r, q);
    for (int k = 0; k < 3; ++k) {
      Vec3 qp = q, qm = q;
      qp[k] += kStep;
      qm[k] -= kStep;
      const Vec3 col = (vservo::forward_kinematics(r, qp).O3 -
                        vservo::forward_kinematics(r, qm).O3) / (2.0 * kStep);
      INFO("q = " << q.transpose() << " column " << k << ": J = " << J.col(k).transpose()
                  << "  FD = " << col.transpose());
      CHECK((J.col(k) - col).norm() < kJacTol);
    }
  }
}
