// Rendered camera images and the measurement of the marks from their pixels (vision/).

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <opencv2/core.hpp>
#include <random>
#include <stdexcept>
#include <vector>

#include "sim/camera.hpp"
#include "sim/kinematics.hpp"
#include "sim/measurement.hpp"
#include "vision/render.hpp"

using Catch::Matchers::Contains;
using vservo::Cameras;
using vservo::ImagePoints;
using vservo::JointOrigins;
using vservo::Robot;
using vservo::Vec3;
using vservo::vision::RenderConfig;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr unsigned long long kSeed = 20010601ULL;
// Noiseless extraction of the marks, drawn 8x supersampled, px: the overhead discs within
// 0.0022 px over 1000 poses (0.0030 px blurred), the side ring within 0.014 px (measured).
constexpr double kDiscTol = 0.006;
constexpr double kRingTol = 0.03;
// Either mark (the ring's bound), where a check takes the worst coordinate.
constexpr double kCentreTol = kRingTol;
// With grey-level noise of sigma 10 (of 155 between grey and white) each edge pixel's weight
// is off by ~0.06 at random; over a mark's ~100 edge pixels that is ~0.05 px (measured worst
// 0.049 px over 40 poses; 0.075 px with blur 1.5 as well).
constexpr double kNoisyCentreTol = 0.15;
// Floating-point slack on an analytic bound (a few atan2 and subtractions of O(1) values).
constexpr double kSlack = 1e-12;

// The 2048 px overhead image holds the arm's 0.8 m reach (800 px at 1 mm/px) about its centre:
// the base axis at (1024, 1024), the default.
Cameras cameras() {
  Cameras c;
  c.overhead.I0 = 1024.0;
  c.overhead.J0 = 1024.0;
  return c;
}

// The analytic projection without quantisation: what a perfect extraction returns.
ImagePoints analytic(const Cameras& c, const JointOrigins& o) {
  const double p = c.overhead.pixel_size, p2 = c.side.pixel_size;
  return {c.overhead.I0 + o.O1.x() / p, c.overhead.J0 + o.O1.y() / p, c.overhead.I0 + o.O2.x() / p,
          c.overhead.J0 + o.O2.y() / p, c.side.K0 + o.O3.z() / p2};
}

double disc_diff(const ImagePoints& a, const ImagePoints& b) {
  return std::max({std::abs(a.I1 - b.I1), std::abs(a.J1 - b.J1), std::abs(a.I2 - b.I2),
                   std::abs(a.J2 - b.J2)});
}

double max_abs_diff(const ImagePoints& a, const ImagePoints& b) {
  return std::max({std::abs(a.I1 - b.I1), std::abs(a.J1 - b.J1), std::abs(a.I2 - b.I2),
                   std::abs(a.J2 - b.J2), std::abs(a.K - b.K)});
}

ImagePoints shifted(ImagePoints p, double di, double dj, double dk) {
  p.I1 += di, p.J1 += dj, p.I2 -= dj, p.J2 += di, p.K += dk;
  return p;
}

// Random static poses: q1 in (-pi, pi], |q2| in (0.1, pi - 0.1) with both signs (joint 2 is
// not restricted), q3 over the stroke.
std::vector<Vec3> random_poses(int n, unsigned long long seed) {
  const Robot r;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u1(-kPi, kPi), u2(0.1, kPi - 0.1), u3(r.q3_min, r.q3_max);
  std::vector<Vec3> q;
  for (int i = 0; i < n; ++i) {
    const double q1 = u1(rng), q2 = u2(rng), q3 = u3(rng);
    q.emplace_back(q1, i % 2 ? -q2 : q2, q3);
  }
  return q;
}

// The poses where telling O1 from O2 is hardest: links collinear (q2 = 0, +-pi: both marks
// on the line of link 1) and |O2| = a1 (q2 = +-acos(-a2 / (2 a1)): both marks at O1's
// distance from the base axis).
std::vector<Vec3> special_poses() {
  const Robot r;
  const double same_radius = std::acos(-r.a2 / (2.0 * r.a1));
  return {Vec3(0.3, 0.0, 0.05),       Vec3(-2.0, kPi, 0.2),         Vec3(1.0, -kPi, 0.0),
          Vec3(2.5, kPi - 0.02, 0.1), Vec3(0.7, same_radius, 0.13), Vec3(-0.4, -same_radius, 0.07),
          Vec3(kPi, 0.5, 0.19)};
}

}  // namespace

TEST_CASE("rendered images: sizes, grey levels, marks where the camera model puts them",
          "[vision]") {
  const Robot r;
  const Cameras c = cameras();
  const RenderConfig cfg;
  const Vec3 q(0.3, 0.7, 0.0537);
  const JointOrigins o = vservo::forward_kinematics(r, q);
  const ImagePoints a = analytic(c, o);
  const cv::Mat top = vservo::vision::render_overhead(c, cfg, r, o, kSeed);
  const cv::Mat side = vservo::vision::render_side(c, cfg, r, o, kSeed);
  REQUIRE(top.type() == CV_8UC1);
  REQUIRE(side.type() == CV_8UC1);
  CHECK(top.cols == cfg.overhead_width);
  CHECK(top.rows == cfg.overhead_height);
  CHECK(side.cols == cfg.side_width);
  CHECK(side.rows == cfg.side_height);
  const auto at = [](const cv::Mat& m, double u, double v) {
    return static_cast<int>(
        m.at<std::uint8_t>(static_cast<int>(std::lround(v)), static_cast<int>(std::lround(u))));
  };
  // marks white, base and links grey, background dark
  CHECK(at(top, a.I1, a.J1) == 255);
  CHECK(at(top, a.I2, a.J2) == 255);
  CHECK(at(top, c.overhead.I0, c.overhead.J0) == 100);
  CHECK(at(top, 0.5 * (c.overhead.I0 + a.I1), 0.5 * (c.overhead.J0 + a.J1)) == 100);
  CHECK(at(top, 0.5 * (a.I1 + a.I2), 0.5 * (a.J1 + a.J2)) == 100);
  CHECK(at(top, 5.0, 5.0) == 0);
  // side: the ring at row K on the middle column, grey cylinder above and below it
  const double mid = 0.5 * (cfg.side_width - 1);
  const double ring_px = cfg.ring_width / c.side.pixel_size;
  CHECK(at(side, mid, a.K) == 255);
  CHECK(at(side, mid, a.K - ring_px) == 100);
  CHECK(at(side, mid, a.K + ring_px) == 100);
  CHECK(at(side, 2.0, a.K) == 0);
}

TEST_CASE("rendered-and-extracted centres match the analytic projection over 1000 poses",
          "[vision]") {
  const Robot r;
  const Cameras c = cameras();
  const RenderConfig cfg;  // no noise, blur or distortion
  REQUIRE(vservo::vision::check(cfg, c, r).empty());
  // The joints recovered from the extracted centres: an error of d px per coordinate moves a
  // point by sqrt(2) d p in the plane (as the digitisation bound of test_camera.cpp, whose
  // d = 0.5 px), so
  //   q1: asin(sqrt(2) d p / a1),  q2: that + asin(2 sqrt(2) d p / a2),  q3: d p2,
  // with d = kDiscTol overhead, kRingTol on the side (measured 4.0e-6, 9.0e-6 rad, 7.1e-6 m:
  // 0.2, 0.14, 0.47 of these bounds).
  const double p = c.overhead.pixel_size;
  const double b1 = std::asin(std::sqrt(2.0) * kDiscTol * p / r.a1);
  const double b2 = b1 + std::asin(2.0 * std::sqrt(2.0) * kDiscTol * p / r.a2);
  const double b3 = kRingTol * c.side.pixel_size;
  std::vector<Vec3> poses = random_poses(1000, kSeed);
  // Marks never overlap: O1 and O2 are always a2 / p = 375 px apart (2 x 15 px radius), and
  // the base axis, which O2 nears to (a1 - a2) / p = 50 px when folded, carries no mark.
  for (const Vec3& q : special_poses()) poses.push_back(q);
  double worst_disc = 0.0, worst_ring = 0.0;
  Vec3 worst_q = Vec3::Zero();
  int n = 0;
  for (const Vec3& q : poses) {
    const JointOrigins o = vservo::forward_kinematics(r, q);
    const ImagePoints a = analytic(c, o);
    const ImagePoints predicted = vservo::project(c, o);  // the quantised model: <= 0.5 px off
    const ImagePoints m = vservo::vision::measure_rendered(c, cfg, r, o, &predicted, kSeed + n++);
    worst_disc = std::max(worst_disc, disc_diff(m, a));
    worst_ring = std::max(worst_ring, std::abs(m.K - a.K));
    const Vec3 qm = vservo::joints_from_image(r, c, m, q);
    const Vec3 e = (qm - q).cwiseAbs();
    worst_q = worst_q.cwiseMax(e);
  }
  INFO("worst centre errors " << worst_disc << " px (discs), " << worst_ring
                              << " px (ring); worst joint errors " << worst_q.transpose()
                              << "; bounds " << b1 << ", " << b2 << ", " << b3);
  CHECK(worst_disc <= kDiscTol);
  CHECK(worst_ring <= kRingTol);
  CHECK(worst_q[0] <= b1 + kSlack);
  CHECK(worst_q[1] <= b2 + kSlack);
  CHECK(worst_q[2] <= b3 + kSlack);
}

TEST_CASE("windowed measurement equals the whole-image one, from any nearby prediction",
          "[vision]") {
  const Robot r;
  const Cameras c = cameras();
  RenderConfig plain;
  RenderConfig rough;  // blur and noise: the windows must see exactly the whole image's pixels
  rough.blur_sigma = 1.5;
  rough.pixel_noise = 10.0;
  std::vector<Vec3> poses = special_poses();
  for (const Vec3& q : random_poses(6, kSeed + 1)) poses.push_back(q);
  struct Case {
    RenderConfig cfg;
    std::size_t poses;
  };
  // the rough images cost ~70 ms a whole-image search (noise on 4 Mpx): fewer poses
  for (const Case& k : {Case{plain, poses.size()}, Case{rough, 4}}) {
    const RenderConfig& cfg = k.cfg;
    for (std::size_t i = 0; i < k.poses; ++i) {
      const Vec3& q = poses[i];
      INFO("q = " << q.transpose() << ", blur " << cfg.blur_sigma << ", noise " << cfg.pixel_noise);
      const JointOrigins o = vservo::forward_kinematics(r, q);
      const ImagePoints a = analytic(c, o);
      const ImagePoints whole = vservo::vision::measure_rendered(c, cfg, r, o, nullptr, kSeed);
      // the whole-image search told O1 from O2 (and found them where they are)
      CHECK(max_abs_diff(whole, a) <= (cfg.pixel_noise > 0.0 ? kNoisyCentreTol : kCentreTol));
      // predictions: exact, a few px off each way, and 60 px off (beyond the first window's
      // reach of 33 px: the window has to grow)
      for (const ImagePoints& pred : {a, shifted(a, 6.0, -5.0, 6.0), shifted(a, -7.0, 4.0, -5.0),
                                      shifted(a, 60.0, -60.0, 60.0)}) {
        const ImagePoints w = vservo::vision::measure_rendered(c, cfg, r, o, &pred, kSeed);
        // the same pixels summed in the same order: identical bits
        CHECK(max_abs_diff(w, whole) == 0.0);
      }
    }
  }
}

TEST_CASE("a mark that cannot be measured throws, naming the mark and where it was looked for",
          "[vision]") {
  const Robot r;
  Cameras c;  // I0 = J0 = 512: the 2048 px image misses part of the reach
  c.overhead.I0 = c.overhead.J0 = 512.0;
  const RenderConfig cfg;
  SECTION("off the image") {
    // q1 = pi, q2 = 0.3: O1 at I = 512 - 425 = 87 px, O2 at I = 512 - 783 = -271 px
    const JointOrigins o = vservo::forward_kinematics(r, Vec3(kPi, 0.3, 0.1));
    const ImagePoints a = analytic(c, o);
    CHECK_THROWS_AS(vservo::vision::measure_rendered(c, cfg, r, o, nullptr, kSeed),
                    std::runtime_error);
    CHECK_THROWS_WITH(vservo::vision::measure_rendered(c, cfg, r, o, nullptr, kSeed),
                      Contains("mark O2 not found") && Contains("whole image"));
    CHECK_THROWS_WITH(vservo::vision::measure_rendered(c, cfg, r, o, &a, kSeed),
                      Contains("mark O2 not found") && Contains("(I2, J2) = (-271"));
  }
  SECTION("partly off the image") {
    // q1 = pi, cos q2 = 0.0820 / 0.375: O2 at I = 512 - 507 = 5 px, its 15 px disc cut off
    const double q2 = std::acos((0.507 - r.a1) / r.a2);
    const JointOrigins o = vservo::forward_kinematics(r, Vec3(kPi, q2, 0.1));
    const ImagePoints a = analytic(c, o);
    REQUIRE(a.I2 == Approx(5.0).margin(1e-9));
    CHECK_THROWS_WITH(vservo::vision::measure_rendered(c, cfg, r, o, nullptr, kSeed),
                      Contains("mark O2") && Contains("partly outside"));
    CHECK_THROWS_WITH(vservo::vision::measure_rendered(c, cfg, r, o, &a, kSeed),
                      Contains("mark O2") && Contains("partly outside"));
  }
  SECTION("a non-finite prediction is a caller's error") {
    const JointOrigins o = vservo::forward_kinematics(r, Vec3(0.1, 0.2, 0.1));
    ImagePoints bad = vservo::project(cameras(), o);
    bad.K = std::nan("");
    CHECK_THROWS_AS(vservo::vision::measure_rendered(cameras(), cfg, r, o, &bad, kSeed),
                    std::invalid_argument);
  }
}

TEST_CASE("blur and pixel noise: bounded centre errors, deterministic noise", "[vision]") {
  const Robot r;
  const Cameras c = cameras();
  const std::vector<Vec3> poses = random_poses(40, kSeed + 2);
  SECTION("blur shifts no centre by more than a few hundredths of a pixel") {
    // a symmetric blur moves a symmetric mark's centroid only through the pixel grid
    // (measured shift 0.0083 px, error 0.013 px)
    RenderConfig blurred;
    blurred.blur_sigma = 1.5;  // px
    double worst_shift = 0.0, worst = 0.0;
    for (const Vec3& q : poses) {
      const JointOrigins o = vservo::forward_kinematics(r, q);
      const ImagePoints a = analytic(c, o);
      const ImagePoints sharp =
          vservo::vision::measure_rendered(c, RenderConfig{}, r, o, &a, kSeed);
      const ImagePoints soft = vservo::vision::measure_rendered(c, blurred, r, o, &a, kSeed);
      worst_shift = std::max(worst_shift, max_abs_diff(soft, sharp));
      worst = std::max(worst, max_abs_diff(soft, a));
    }
    INFO("worst shift by blur " << worst_shift << " px, worst error " << worst << " px");
    CHECK(worst_shift <= kCentreTol);
    CHECK(worst <= kCentreTol);
  }
  SECTION("noise of sigma 10 grey levels keeps centres within 0.15 px") {
    RenderConfig noisy;
    noisy.pixel_noise = 10.0;
    double worst = 0.0;
    std::uint64_t seed = kSeed;
    for (const Vec3& q : poses) {
      const JointOrigins o = vservo::forward_kinematics(r, q);
      const ImagePoints a = analytic(c, o);
      worst = std::max(
          worst, max_abs_diff(vservo::vision::measure_rendered(c, noisy, r, o, &a, ++seed), a));
    }
    INFO("worst error with noise " << worst << " px");
    CHECK(worst <= kNoisyCentreTol);
  }
  SECTION("the same seed gives the same image, another seed another image") {
    RenderConfig noisy;
    noisy.pixel_noise = 10.0;
    noisy.blur_sigma = 1.0;
    const JointOrigins o = vservo::forward_kinematics(r, poses[0]);
    const cv::Mat a = vservo::vision::render_overhead(c, noisy, r, o, 42);
    const cv::Mat b = vservo::vision::render_overhead(c, noisy, r, o, 42);
    const cv::Mat d = vservo::vision::render_overhead(c, noisy, r, o, 43);
    CHECK(cv::norm(a, b, cv::NORM_L1) == 0.0);
    CHECK(cv::norm(a, d, cv::NORM_L1) > 0.0);
    const cv::Mat sa = vservo::vision::render_side(c, noisy, r, o, 42);
    const cv::Mat sb = vservo::vision::render_side(c, noisy, r, o, 42);
    const cv::Mat sd = vservo::vision::render_side(c, noisy, r, o, 43);
    CHECK(cv::norm(sa, sb, cv::NORM_L1) == 0.0);
    CHECK(cv::norm(sa, sd, cv::NORM_L1) > 0.0);
    // and the noise is really there: the two overhead images differ in most pixels
    CHECK(cv::countNonZero(a != d) > static_cast<int>(a.total() / 2));
  }
}

TEST_CASE("radial distortion moves a mark by R k1 (R/f)^2", "[vision]") {
  const Robot r;
  const Cameras c = cameras();
  RenderConfig cfg;
  cfg.k1 = 0.05;
  REQUIRE(vservo::vision::check(cfg, c, r).empty());
  // about the image centre ((w - 1)/2, (h - 1)/2); f = distance / pixel size
  const double f_top = vservo::vision::kOverheadDistance / c.overhead.pixel_size;  // 1000 px
  const double f_side = vservo::vision::kSideDistance / c.side.pixel_size;         // 1000 px
  const double ci = 0.5 * (cfg.overhead_width - 1), cj = 0.5 * (cfg.overhead_height - 1);
  const double ck = 0.5 * (cfg.side_height - 1);
  std::vector<Vec3> poses = random_poses(30, kSeed + 3);
  poses.emplace_back(0.0, 0.0, 0.0);  // O2 at full reach, R ~ 800 px
  poses.emplace_back(0.0, 0.0, 0.2);  // the ring at the other end of the stroke
  double worst = 0.0, largest_move = 0.0;
  const auto check_point = [&](double u, double v, double mu, double mv, double cu, double cv_,
                               double f) {
    const double du = u - cu, dv = v - cv_, R = std::hypot(du, dv);
    const double move = R * cfg.k1 * (R / f) * (R / f);  // analytic radial displacement, px
    const double mr = std::hypot(mu - cu, mv - cv_);     // measured radius
    worst = std::max(
        {worst, std::abs((mr - R) - move),
         std::hypot(mu - (cu + du * (1.0 + move / R)), mv - (cv_ + dv * (1.0 + move / R)))});
    largest_move = std::max(largest_move, move);
  };
  for (const Vec3& q : poses) {
    const JointOrigins o = vservo::forward_kinematics(r, q);
    const ImagePoints a = analytic(c, o);
    const ImagePoints m = vservo::vision::measure_rendered(c, cfg, r, o, &a, kSeed);
    check_point(a.I1, a.J1, m.I1, m.J1, ci, cj, f_top);
    check_point(a.I2, a.J2, m.I2, m.J2, ci, cj, f_top);
    check_point(0.0, a.K, 0.0, m.K, 0.0, ck, f_side);  // the ring moves along its column
  }
  INFO("worst deviation from the analytic displacement " << worst << " px; largest displacement "
                                                         << largest_move << " px");
  CHECK(worst <= kCentreTol);  // measured 0.012 px
  // not vacuous: the farthest mark moves by tens of pixels (R = 800 px: 25.6 px)
  CHECK(largest_move > 20.0);
}

TEST_CASE("check() names the bad field of a RenderConfig", "[vision]") {
  using vservo::vision::check;
  CHECK(check(RenderConfig{}).empty());
  const auto with = [](auto set) {
    RenderConfig c;
    set(c);
    return check(c);
  };
  CHECK(with([](RenderConfig& c) { c.overhead_width = 0; }) == "overhead_width must be > 0");
  CHECK(with([](RenderConfig& c) { c.overhead_height = -5; }) == "overhead_height must be > 0");
  CHECK(with([](RenderConfig& c) { c.side_width = 0; }) == "side_width must be > 0");
  CHECK(with([](RenderConfig& c) { c.side_height = 0; }) == "side_height must be > 0");
  CHECK(with([](RenderConfig& c) { c.marker_radius = -0.01; }) == "marker_radius must be > 0");
  CHECK(with([](RenderConfig& c) { c.marker_radius = std::nan(""); }) ==
        "marker_radius must be > 0");
  CHECK(with([](RenderConfig& c) { c.link_width = -1.0; }) == "link_width must be >= 0");
  CHECK(with([](RenderConfig& c) { c.ring_width = 0.0; }) == "ring_width must be > 0");
  CHECK(with([](RenderConfig& c) { c.blur_sigma = -1.0; }) == "blur_sigma must be within [0, 10]");
  CHECK(with([](RenderConfig& c) { c.pixel_noise = 100.0; }) ==
        "pixel_noise must be within [0, 40]");
  CHECK(with([](RenderConfig& c) { c.k1 = 1.5; }) == "k1 must be within [-1, 1]");
  CHECK(with([](RenderConfig& c) { c.k1 = -1.01; }) == "k1 must be within [-1, 1]");
  CHECK(with([](RenderConfig& c) { c.k2 = 2.0; }) == "k2 must be within [-1, 1]");
  CHECK(with([](RenderConfig& c) { c.k1 = 1.0; }).empty());  // the bounds are included
  // rendering refuses a bad config
  const Robot r;
  const JointOrigins o = vservo::forward_kinematics(r, Vec3(0.1, 0.2, 0.1));
  RenderConfig bad;
  bad.overhead_width = 0;
  CHECK_THROWS_AS(vservo::vision::render_overhead(cameras(), bad, r, o, 1), std::invalid_argument);
  CHECK_THROWS_AS(vservo::vision::measure_rendered(cameras(), bad, r, o, nullptr, 1),
                  std::invalid_argument);
  // against the cameras: the default cameras' I0 = J0 = 512 px does not fit the reach
  Cameras off_centre;
  off_centre.overhead.I0 = off_centre.overhead.J0 = 512.0;  // the reach leaves the image
  CHECK_THAT(check(RenderConfig{}, off_centre, r), Contains("overhead image") && Contains("reach"));
  CHECK(check(RenderConfig{}, cameras(), r).empty());
  Cameras coarse = cameras();
  coarse.overhead.pixel_size = 0.01;  // 1.5 px marks
  CHECK_THAT(check(RenderConfig{}, coarse, r), Contains("marker_radius"));
  Cameras low = cameras();
  low.side.K0 = 500.0;  // the ring would be at rows 1854 .. 2254 of 2048
  CHECK_THAT(check(RenderConfig{}, low, r), Contains("side image") && Contains("stroke"));
}
