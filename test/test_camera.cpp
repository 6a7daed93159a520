// Cameras, digitisation and joint recovery from the image (docs/model.md, section 3).

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "sim/camera.hpp"
#include "sim/kinematics.hpp"
#include "sim/measurement.hpp"

using vservo::Cameras;
using vservo::Robot;
using vservo::Rounding;
using vservo::Vec3;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2.0 * kPi;
constexpr unsigned long long kSeed = 1646600ULL;
constexpr int kSamples = 3000;
// Floating-point slack on an analytic bound: the recovered angles pass through one atan2
// and a subtraction of O(1) values, so a few eps (1e-15); 1e-12 is still six orders below
// the bounds (1e-3 rad, 2.5e-4 m) it pads.
constexpr double kSlack = 1e-12;

// Digitisation bounds, derived from the geometry (pixel units, p = object-space pixel size).
// Each overhead coordinate is quantised independently with an error in an interval of
// width 1 px: [-1/2, 1/2] (nearest) or (-1, 0] (floor). So an image point is within
// d = sqrt(2)/2 px (nearest) or sqrt(2) px (floor) of the true one, and the difference of
// two image points is off by less than 1 px per component, i.e. sqrt(2) px, either way.
//  q1: seen from the base axis, which projects exactly to (I0, J0), O1 is at radius
//      r1 = a1/p px; a displacement of at most d turns its direction by at most asin(d / r1).
//  q2 = theta1 - phi, phi the direction of O2 - O1 (length a2/p px, off by <= sqrt(2) px):
//      |q2 error| <= asin(d p / a1) + asin(sqrt(2) p / a2).
//  q3: the side camera quantises z / p2: |z error| <= p2/2 (nearest), in [0, p2) (floor).
struct Bounds {
  double q1, q2, q3;
};

Bounds digitisation_bounds(const Robot& r, const Cameras& c, Rounding rounding) {
  const double d = rounding == Rounding::nearest ? 0.5 * std::sqrt(2.0) : std::sqrt(2.0);
  const double p = c.overhead.pixel_size;
  const double b1 = std::asin(d * p / r.a1);
  const double b2 = b1 + std::asin(std::sqrt(2.0) * p / r.a2);
  const double b3 = rounding == Rounding::nearest ? 0.5 * c.side.pixel_size : c.side.pixel_size;
  return {b1, b2, b3};
}

Cameras cameras_with(Rounding rounding, double p = 0.001, double p2 = 0.0005) {
  Cameras c;
  c.overhead.rounding = rounding;
  c.side.rounding = rounding;
  c.overhead.pixel_size = p;
  c.side.pixel_size = p2;
  c.overhead.I0 = c.overhead.J0 = 512.0;  // the hand computations below use this centre
  c.side.K0 = 0.0;
  return c;
}

}  // namespace

TEST_CASE("quantisation rounds to the nearest pixel or floors", "[camera]") {
  using vservo::quantise;
  CHECK(quantise(2.4, Rounding::nearest) == 2.0);
  CHECK(quantise(2.6, Rounding::nearest) == 3.0);
  CHECK(quantise(2.6, Rounding::floor) == 2.0);
  CHECK(quantise(2.4, Rounding::floor) == 2.0);
  CHECK(quantise(7.0, Rounding::nearest) == 7.0);
  CHECK(quantise(7.0, Rounding::floor) == 7.0);
  // negatives: floor goes down, nearest goes to the closer integer
  CHECK(quantise(-0.2, Rounding::floor) == -1.0);
  CHECK(quantise(-0.2, Rounding::nearest) == 0.0);
  CHECK(quantise(-0.7, Rounding::nearest) == -1.0);
  CHECK(quantise(-0.7, Rounding::floor) == -1.0);
  CHECK(quantise(-20.436, Rounding::nearest) == -20.0);
  CHECK(quantise(-20.436, Rounding::floor) == -21.0);
  // exact halves: ties away from zero, as camera.hpp documents
  CHECK(quantise(2.5, Rounding::nearest) == 3.0);
  CHECK(quantise(-2.5, Rounding::nearest) == -3.0);
  CHECK(quantise(-2.5, Rounding::floor) == -3.0);
  // a property over many values: nearest is within half a pixel, floor within [0, 1) below
  std::mt19937_64 rng(kSeed);
  std::uniform_real_distribution<double> u(-2000.0, 2000.0);
  for (int i = 0; i < 1000; ++i) {
    const double x = u(rng);
    const double n = quantise(x, Rounding::nearest), f = quantise(x, Rounding::floor);
    CHECK(n == std::round(n));
    CHECK(std::abs(x - n) <= 0.5);
    CHECK(f == std::round(f));
    CHECK(x - f >= 0.0);
    CHECK(x - f < 1.0);
  }
}

TEST_CASE("projection of a known pose gives the hand-computed pixels", "[camera]") {
  // q = (0.3, 0.7, 0.0537), by hand: cos 0.3 = 0.9553365, sin 0.3 = 0.2955202,
  // cos(-0.4) = 0.9210610, sin(-0.4) = -0.3894183.
  //   O1 = (0.425 * 0.9553365, 0.425 * 0.2955202) = (0.4060180, 0.1255961) m
  //   O2 = O1 + 0.375 (0.9210610, -0.3894183)     = (0.7514159, -0.0204358) m
  //   z(O3) = 0.877 - 0.0537 = 0.8233 m
  // With p = 0.001 m/px, p2 = 0.0005 m/px, I0 = J0 = 512, K0 = 0:
  //   x/p: 406.018, 125.596, 751.416, -20.436; z/p2 = 1646.6
  //   nearest: I1 = 918, J1 = 638, I2 = 1263, J2 = 492, K = 1647
  //   floor:   I1 = 918, J1 = 637, I2 = 1263, J2 = 491, K = 1646
  // (every fraction is >= 0.018 px from a rounding boundary: no rounding ambiguity).
  const Robot r;
  const auto o = vservo::forward_kinematics(r, Vec3(0.3, 0.7, 0.0537));
  SECTION("round to nearest") {
    const auto ip = vservo::project(cameras_with(Rounding::nearest), o);
    CHECK(ip.I1 == 918.0);
    CHECK(ip.J1 == 638.0);
    CHECK(ip.I2 == 1263.0);
    CHECK(ip.J2 == 492.0);
    CHECK(ip.K == 1647.0);
  }
  SECTION("floor") {
    const auto ip = vservo::project(cameras_with(Rounding::floor), o);
    CHECK(ip.I1 == 918.0);
    CHECK(ip.J1 == 637.0);
    CHECK(ip.I2 == 1263.0);
    CHECK(ip.J2 == 491.0);
    CHECK(ip.K == 1646.0);
  }
  SECTION("camera centres shift the image") {
    Cameras c = cameras_with(Rounding::nearest);
    c.overhead.I0 = 100.0;
    c.overhead.J0 = -40.0;
    c.side.K0 = 7.0;
    const auto ip = vservo::project(c, o);
    CHECK(ip.I1 == 100.0 + 406.0);
    CHECK(ip.J1 == -40.0 + 126.0);
    CHECK(ip.I2 == 100.0 + 751.0);
    CHECK(ip.J2 == -40.0 - 20.0);
    CHECK(ip.K == 7.0 + 1647.0);
  }
}

TEST_CASE("joints recovered from the image are within the digitisation bound", "[camera]") {
  const Robot r;
  struct Case {
    Rounding rounding;
    double p, p2;
  };
  // the default cameras, floor rounding, and the coarse 0.002 m/px camera of Fig 5.2-5
  for (const Case& cs : {Case{Rounding::nearest, 0.001, 0.0005},
                         Case{Rounding::floor, 0.001, 0.0005},
                         Case{Rounding::nearest, 0.002, 0.001}}) {
    const Cameras cams = cameras_with(cs.rounding, cs.p, cs.p2);
    const Bounds b = digitisation_bounds(r, cams, cs.rounding);
    INFO("rounding " << (cs.rounding == Rounding::nearest ? "nearest" : "floor") << ", p = "
                     << cs.p << " m/px; bounds " << b.q1 << " rad, " << b.q2 << " rad, " << b.q3
                     << " m");
    std::mt19937_64 rng(kSeed + 1);
    std::uniform_real_distribution<double> ua(-kPi, kPi), u3(r.q3_min, r.q3_max);
    Vec3 worst = Vec3::Zero();
    double q3_min_err = 1.0, q3_max_err = -1.0;
    for (int i = 0; i < kSamples; ++i) {
      const Vec3 q(ua(rng), ua(rng), u3(rng));
      const auto ip = vservo::project(cams, vservo::forward_kinematics(r, q));
      const Vec3 qi = vservo::joints_from_image(r, cams, ip, q);
      const Vec3 err = qi - q;
      worst = worst.cwiseMax(err.cwiseAbs());
      q3_min_err = std::min(q3_min_err, err[2]);
      q3_max_err = std::max(q3_max_err, err[2]);
    }
    INFO("worst errors " << worst.transpose() << "; q3 error in [" << q3_min_err << ", "
                         << q3_max_err << "]");
    CHECK(worst[0] <= b.q1 + kSlack);
    CHECK(worst[1] <= b.q2 + kSlack);
    CHECK(worst[2] <= b.q3 + kSlack);
    if (cs.rounding == Rounding::floor) {
      // z_img <= z, so q3_img = d1 - z_img >= q3
      CHECK(q3_min_err >= -kSlack);
    }
    // The bounds are not vacuous: the quantisation really acts at the pixel size given.
    // Over 3000 uniform samples the worst case comes within 1% of the q3 bound and within
    // ~25% of the angular ones (reached only for a diagonal offset across the radius);
    // ignoring the pixel size or the rounding mode would miss these by a factor >= 2.
    constexpr double kAngleReached = 0.6;
    constexpr double kLengthReached = 0.9;
    CHECK(worst[0] > kAngleReached * b.q1);
    CHECK(worst[1] > kAngleReached * b.q2);
    CHECK(worst[2] > kLengthReached * b.q3);
  }
}

TEST_CASE("unwrap picks the branch of the angle nearest the previous value", "[camera]") {
  using vservo::unwrap;
  constexpr double kTol = 1e-12;  // rad: one addition of 2 pi k, |k| <= 10
  CHECK(unwrap(1.0, 1.2) == Approx(1.0).margin(kTol));
  CHECK(unwrap(0.1, kTwoPi) == Approx(0.1 + kTwoPi).margin(kTol));
  CHECK(unwrap(-3.1, 3.1) == Approx(-3.1 + kTwoPi).margin(kTol));  // across +pi
  CHECK(unwrap(3.1, -3.1) == Approx(3.1 - kTwoPi).margin(kTol));   // across -pi
  CHECK(unwrap(0.5, 20.0) == Approx(0.5 + 3.0 * kTwoPi).margin(kTol));
  CHECK(unwrap(0.5, -20.0) == Approx(0.5 - 3.0 * kTwoPi).margin(kTol));
  std::mt19937_64 rng(kSeed + 2);
  std::uniform_real_distribution<double> ua(-kPi, kPi), un(-60.0, 60.0);
  for (int i = 0; i < 1000; ++i) {
    const double a = ua(rng), near = un(rng);
    const double u = unwrap(a, near);
    const double turns = (u - a) / kTwoPi;
    CHECK(std::abs(turns - std::round(turns)) < kTol);  // same angle
    CHECK(std::abs(u - near) <= kPi + kTol);             // nearest branch
  }
}

TEST_CASE("joints recovered along a turning motion stay continuous past plus and minus pi",
          "[camera]") {
  // Both revolute joints turn from 0 through +8 rad (TRAJ1's 8 rad), in 0.01 rad steps;
  // each measurement is unwrapped with the previous recovered value, as the simulator does.
  const Robot r;
  const Cameras cams = cameras_with(Rounding::nearest);
  const Bounds b = digitisation_bounds(r, cams, Rounding::nearest);
  constexpr double kStep = 0.01;  // rad per pose: far below pi, so unwrapping is unambiguous
  constexpr double kEnd = 8.0;    // rad
  Vec3 prev = Vec3(0.0, 0.0, 0.1);
  bool crossed_pi = false;
  const long n = std::lround(kEnd / kStep);
  for (long k = 0; k <= n; ++k) {
    const double a = static_cast<double>(k) * kStep;
    const Vec3 q(a, -0.5 * a, 0.1);  // q2 turns too, in the other direction
    const auto ip = vservo::project(cams, vservo::forward_kinematics(r, q));
    const Vec3 qi = vservo::joints_from_image(r, cams, ip, prev);
    INFO("q = " << q.transpose() << "  recovered " << qi.transpose());
    REQUIRE(std::abs(qi[0] - q[0]) <= b.q1 + kSlack);
    REQUIRE(std::abs(qi[1] - q[1]) <= b.q2 + kSlack);
    // never a jump of 2 pi: consecutive values differ by the step plus digitisation
    REQUIRE(std::abs(qi[0] - prev[0]) <= kStep + 2.0 * b.q1 + kSlack);
    REQUIRE(std::abs(qi[1] - prev[1]) <= 0.5 * kStep + 2.0 * b.q2 + kSlack);
    if (qi[0] > kPi + 0.5) crossed_pi = true;
    prev = qi;
  }
  CHECK(crossed_pi);
  CHECK(prev[0] == Approx(kEnd).margin(b.q1));
  CHECK(prev[1] == Approx(-0.5 * kEnd).margin(b.q2));
}

TEST_CASE("each coordinate carries its own noise draw and each camera its own rounding",
          "[camera]") {
  // The pose of the hand computation above: x/p = 406.018, 125.596, 751.416, -20.436 and
  // z/p2 = 1646.6. Noise (px) per coordinate, then rounding: overhead nearest, side floor.
  const auto o = vservo::forward_kinematics(Robot{}, Vec3(0.3, 0.7, 0.0537));
  Cameras c = cameras_with(Rounding::nearest);
  c.side.rounding = Rounding::floor;
  vservo::ImagePoints n;
  n.I1 = 0.3, n.J1 = -0.4, n.I2 = -0.6, n.J2 = 0.6, n.K = 0.3;
  const auto ip = vservo::project(c, o, &n);
  CHECK(ip.I1 == 512.0 + 406.0);   // 406.318
  CHECK(ip.J1 == 512.0 + 125.0);   // 125.196
  CHECK(ip.I2 == 512.0 + 751.0);   // 750.816
  CHECK(ip.J2 == 512.0 - 20.0);    // -19.836
  CHECK(ip.K == 1646.0);           // floor(1646.9)
  const auto clean = vservo::project(c, o);
  CHECK(clean.K == 1646.0);        // floor(1646.6); nearest would give 1647
  c.side.rounding = Rounding::nearest;
  CHECK(vservo::project(c, o).K == 1647.0);
}

TEST_CASE("the recovered joints do not depend on where the image centres are", "[camera]") {
  // Moving a camera's centre shifts every coordinate by the same whole number of pixels, so
  // the joints recovered with that centre are the same numbers, for both joint-2 methods.
  // Centres off the diagonal (I0 != J0) and a side centre away from 0 catch a coordinate
  // measured from the wrong centre.
  const Robot r;
  std::mt19937_64 rng(kSeed + 2);
  std::uniform_real_distribution<double> ua(-kPi, kPi), u2(0.2, 2.9), u3(r.q3_min, r.q3_max);
  for (auto method : {vservo::Joint2From::directions, vservo::Joint2From::inverse_kinematics}) {
    Cameras base = cameras_with(Rounding::nearest);
    base.overhead.I0 = base.overhead.J0 = 0.0;
    base.joint2 = method;
    Cameras moved = base;
    moved.overhead.I0 = 300.0;
    moved.overhead.J0 = -170.0;
    moved.side.K0 = 45.0;
    for (int i = 0; i < 200; ++i) {
      const Vec3 q(ua(rng), u2(rng), u3(rng));
      const auto o = vservo::forward_kinematics(r, q);
      const Vec3 a = vservo::joints_from_image(r, base, vservo::project(base, o), q);
      const Vec3 b = vservo::joints_from_image(r, moved, vservo::project(moved, o), q);
      REQUIRE(a == b);
      // And both are the joints, within half a side pixel for q3.
      REQUIRE(std::abs(b[2] - q[2]) <= 0.5 * base.side.pixel_size + kSlack);
    }
  }
}
