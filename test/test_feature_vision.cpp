// The camera list and its scene (sim/vision/feature_vision.hpp): the two camera models, mounts
// in the world and on robot frames, calibration errors, targets, digitisation, noise, and the
// thesis' two cameras as a camera list (docs/cameras.md).

#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <numbers>
#include <random>

#include "io/robot_description.hpp"
#include "sim/camera.hpp"
#include "sim/camera/orthographic.hpp"
#include "sim/camera/pinhole_model.hpp"
#include "sim/kinematics.hpp"
#include "sim/robot/scara.hpp"
#include "sim/vision/feature_vision.hpp"

using Eigen::Matrix3d;
using Eigen::Vector2d;
using Eigen::Vector3d;
using vservo::CameraImage;
using vservo::CameraModel;
using vservo::CameraSpec;
using vservo::FeatureVision;
using vservo::JointVec;
using vservo::OrthographicIntrinsics;
using vservo::PinholeIntrinsics;
using vservo::PinholeModel;
using vservo::Pose;
using vservo::Rng;
using vservo::SceneFeature;
using vservo::ScenePoint;
using vservo::ScaledOrthographicModel;
using vservo::Visibility;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr unsigned long long kSeed = 20240612ULL;

Pose pose(const Eigen::AngleAxisd& r, const Vector3d& t) {
  Pose p = Pose::Identity();
  p.linear() = r.toRotationMatrix();
  p.translation() = t;
  return p;
}

PinholeIntrinsics lens() {  // distorted, skewed, unequal focal lengths: every term in play
  PinholeIntrinsics k;
  k.fx = 810.0, k.fy = 790.0, k.cx = 331.0, k.cy = 236.0, k.skew = 0.7;
  k.k1 = -0.28, k.k2 = 0.07, k.k3 = -0.01, k.p1 = 1e-3, k.p2 = -5e-4;
  return k;
}

PinholeIntrinsics plain() {  // no distortion, no skew, fx = fy
  PinholeIntrinsics k;
  k.fx = k.fy = 800.0;
  return k;
}

CameraSpec spec(std::shared_ptr<const CameraModel> m, const Pose& world_T_camera = Pose::Identity()) {
  CameraSpec c;
  c.name = "cam";
  c.nominal = c.actual = std::move(m);
  c.mount_nominal.frame_T_camera = c.mount_actual.frame_T_camera = world_T_camera;
  return c;
}

SceneFeature world_point(const Vector3d& p) { return {.name = "p", .shape = ScenePoint{p}, .frame = -1, .target = {}}; }

SceneFeature mark(int frame, const Vector3d& p) {
  SceneFeature f = world_point(p);
  f.frame = frame;
  return f;
}

// one world-camera image of a world-only scene, no noise
CameraImage capture(const FeatureVision& v, int c = 0) {
  Rng rng;
  CameraImage out;
  v.capture(c, nullptr, nullptr, JointVec(), 0.0, rng, out);
  return out;
}

Vector2d px(const vservo::FeatureImage& f) { return {f.value[0], f.value[1]}; }

// the undistorted pinhole by hand: u = fx X/Z + skew Y/Z + cx, v = fy Y/Z + cy
Vector2d hand_pinhole(const PinholeIntrinsics& k, const Vector3d& p) {
  return {k.fx * p.x() / p.z() + k.skew * p.y() / p.z() + k.cx, k.fy * p.y() / p.z() + k.cy};
}

Matrix3d cross(const Vector3d& w) {
  Matrix3d m;
  m << 0.0, -w.z(), w.y(), w.z(), 0.0, -w.x(), -w.y(), w.x(), 0.0;
  return m;
}

// max over entries of |a - b| relative to b's largest entry
template <class A, class B>
double relative(const A& a, const B& b) {
  return (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff();
}

std::shared_ptr<const vservo::KdlChainRobot> puma() {
  static const auto r = vservo::load_urdf_robot(std::string(VSERVO_SOURCE_DIR) + "/configs/puma560.urdf");
  return r;
}

}  // namespace

TEST_CASE("camera model Jacobians equal central differences of their projections",
          "[feature-vision]") {
  const PinholeModel pin(lens());
  const ScaledOrthographicModel ortho(OrthographicIntrinsics{0.0013, 1000.0, 900.0, 2048, 2048});
  std::mt19937_64 g(kSeed);
  std::uniform_real_distribution<double> uz(0.5, 2.0), uxy(-0.35, 0.35);
  // h = 1e-6 m: truncation h^2/6 |d3u| ~ 1e-9 px/m, rounding eps |u| / h ~ 1e-7 px/m, against
  // entries ~1e3 px/m: ~1e-10 relative. Measured max 2.2e-10 (pinhole), 1.0e-10 (orthographic).
  constexpr double h = 1e-6, kTol = 1e-6;
  double worst_pin = 0.0, worst_ortho = 0.0;
  for (int i = 0; i < 500; ++i) {
    const double z = uz(g);
    const Vector3d p(uxy(g) * z, uxy(g) * z, z);
    for (const CameraModel* m : {static_cast<const CameraModel*>(&pin), static_cast<const CameraModel*>(&ortho)}) {
      vservo::Matrix23d fd;
      for (int j = 0; j < 3; ++j) {
        const Vector3d e = h * Vector3d::Unit(j);
        fd.col(j) = (m->project(p + e).px - m->project(p - e).px) / (2.0 * h);
      }
      const double r = relative(fd, m->jacobian(p));
      (m == &pin ? worst_pin : worst_ortho) = std::max(m == &pin ? worst_pin : worst_ortho, r);
    }
  }
  CHECK(worst_pin <= kTol);
  CHECK(worst_ortho <= kTol);
  // the orthographic Jacobian by hand
  CHECK(ortho.jacobian(Vector3d(0.1, 0.2, 0.3)).isApprox(
      (vservo::Matrix23d() << 1.0 / 0.0013, 0, 0, 0, 1.0 / 0.0013, 0).finished(), 0.0));
}

TEST_CASE("the pinhole model sees what project of a PinholeCamera sees", "[feature-vision]") {
  const PinholeIntrinsics k = lens();
  const Pose cam_pose = pose(Eigen::AngleAxisd(2.6, Vector3d(0.3, -1.0, 0.4).normalized()), Vector3d(0.2, -0.1, 1.3));
  std::mt19937_64 g(kSeed);
  std::uniform_real_distribution<double> uz(0.3, 2.0), uxy(-0.5, 0.5);
  for (const bool digitise : {false, true}) {
    vservo::PinholeCamera cam;
    cam.k = k;
    cam.world_T_camera = cam_pose;
    cam.digitise = digitise;
    std::vector<SceneFeature> scene;
    for (int i = 0; i < 300; ++i) {
      const double z = uz(g);
      scene.push_back(world_point(cam_pose * Vector3d(uxy(g) * z, uxy(g) * z, z)));
    }
    CameraSpec s = spec(std::make_shared<PinholeModel>(k), cam_pose);
    s.digitise = digitise;
    const CameraImage img = capture(FeatureVision({s}, scene));
    for (std::size_t i = 0; i < scene.size(); ++i) {
      const vservo::ImagePoint ip = vservo::project(cam, std::get<ScenePoint>(scene[i].shape).p);
      // the same operations in the same order: bitwise
      REQUIRE(px(img[i]) == ip.px);
      REQUIRE(img[i].depth == ip.depth);
      REQUIRE(img[i].why == ip.why);
      REQUIRE(img[i].size == 2);
    }
  }
}

TEST_CASE("visibility: pinhole behind outside seen, orthographic sees any depth", "[feature-vision]") {
  const PinholeModel pin(plain(), 0.01);
  CHECK(pin.project(Vector3d(0.0, 0.0, 0.01)).why == Visibility::behind);  // Z = near
  CHECK(pin.project(Vector3d(0.0, 0.0, -1.0)).why == Visibility::behind);
  CHECK(pin.project(Vector3d(0.0, 0.0, 0.0101)).why == Visibility::seen);
  // u = 800 * 0.4 + 320 = 640 = width: just outside; 0.399: u = 639.2, seen
  CHECK(pin.project(Vector3d(0.4, 0.0, 1.0)).why == Visibility::outside);
  CHECK(pin.project(Vector3d(0.399, 0.0, 1.0)).why == Visibility::seen);
  CHECK(pin.project(Vector3d(0.0, -0.301, 1.0)).why == Visibility::outside);  // v < 0
  CHECK_FALSE(pin.project(Vector3d(0.4, 0.0, 1.0)).visible);
  const ScaledOrthographicModel ortho(OrthographicIntrinsics{0.001, 1024.0, 1024.0, 2048, 2048});
  const vservo::ImagePoint neg = ortho.project(Vector3d(0.1, -0.2, -5.0));
  CHECK(neg.visible);
  CHECK(neg.depth == -5.0);
  CHECK(neg.px.isApprox(Vector2d(1124.0, 824.0), 1e-15));
  CHECK(ortho.project(Vector3d(1.0245, 0.0, 1.0)).why == Visibility::outside);  // u = 2048.5
  CHECK(ortho.project(Vector3d(-1.0241, 0.0, 1.0)).why == Visibility::outside);
  // a segment is seen when both ends are; its why is the first unseen end's
  SceneFeature seg;
  seg.shape = vservo::SceneSegment{Vector3d(0.0, 0.0, 1.0), Vector3d(0.0, 0.0, -1.0)};
  const CameraImage img = capture(FeatureVision({spec(std::make_shared<PinholeModel>(plain()))}, {seg}));
  CHECK_FALSE(img[0].visible);
  CHECK(img[0].why == Visibility::behind);
  CHECK(img[0].depth == 0.0);  // the centre's Z
}

TEST_CASE("an eye-in-hand camera on the PUMA's tool sees a world point as by hand",
          "[feature-vision]") {
  const auto robot = puma();
  auto data = robot->make_data();
  const int tool = static_cast<int>(robot->frame_names().size()) - 1;
  const PinholeIntrinsics k = plain();
  CameraSpec s = spec(std::make_shared<PinholeModel>(k));
  s.mount_nominal.frame = s.mount_actual.frame = tool;
  s.mount_nominal.frame_T_camera = s.mount_actual.frame_T_camera =
      pose(Eigen::AngleAxisd(0.3, Vector3d(1, 1, 0).normalized()), Vector3d(0.02, -0.01, 0.05));
  const Pose tool_T_cam = s.mount_actual.frame_T_camera;
  JointVec q = vservo::joints(0.3, -0.4, 0.6, 0.2, -0.5, 0.7);
  const Pose cam0 = robot->frame_pose(*data, q, tool) * tool_T_cam;
  const Vector3d P = cam0 * Vector3d(0.05, -0.04, 0.6);  // in front of the camera at q
  const FeatureVision v({s}, {world_point(P)});
  Rng rng;
  CameraImage out;
  const auto pixel = [&](const JointVec& qq) {
    v.capture(0, robot.get(), data.get(), qq, 0.0, rng, out);
    return px(out[0]);
  };
  // the hand computation: camera = tool pose * frame_T_camera, then the pinhole
  const Pose cam = robot->frame_pose(*data, q, tool) * tool_T_cam;
  const Vector3d pc = cam.inverse() * P;
  // pixels ~400 px through two poses: a few 1e-13 px (measured 0: the same operations)
  CHECK((pixel(q) - hand_pinhole(k, pc)).norm() <= 1e-9);
  CHECK(out[0].depth == Approx(0.6).epsilon(1e-12));
  // the pixel velocity: central differences of q along qd against pixel_jacobian * dp_c/dt,
  // dp_c/dt = R_c^T (-w x (P - o_c) - v_c), v_c = v_tool + w x (R_tool t), from the frame
  // Jacobian. h = 1e-6: truncation ~1e-10, rounding eps 400 px / h ~ 4e-8 px/s against
  // |expected| = 1372 px/s; measured relative 2.0e-11.
  const JointVec qd = vservo::joints(0.4, -0.3, 0.5, 0.9, -0.7, 0.6);
  constexpr double h = 1e-6;
  const Vector2d fd = (pixel(q + h * qd) - pixel(q - h * qd)) / (2.0 * h);
  const vservo::FrameJacobian J = robot->frame_jacobian(*data, q, tool);
  const Vector3d vt = J.topRows<3>() * qd, w = J.bottomRows<3>() * qd;
  const Pose tp = robot->frame_pose(*data, q, tool);
  const Vector3d vc = vt + w.cross(tp.linear() * tool_T_cam.translation());
  const Vector3d dpc = cam.linear().transpose() * (-w.cross(P - cam.translation()) - vc);
  const Vector2d expected = vservo::pixel_jacobian(k, pc) * dpc;
  INFO("fd " << fd.transpose() << " expected " << expected.transpose());
  CHECK(expected.norm() > 10.0);  // the arm really moves the image
  CHECK(relative(fd, expected) <= 1e-6);
}

TEST_CASE("a mark on a PUMA frame seen by a world camera moves with the arm", "[feature-vision]") {
  const auto robot = puma();
  auto data = robot->make_data();
  const int frame = robot->frame_index("link4");
  REQUIRE(frame >= 0);
  const Vector3d local(0.02, 0.01, 0.03);
  JointVec q = vservo::joints(-0.2, 0.5, -0.3, 0.4, 0.6, -0.1);
  const Vector3d M = robot->frame_pose(*data, q, frame) * local;
  const Eigen::AngleAxisd rc(2.8, Vector3d(0.2, 1.0, -0.3).normalized());
  Pose world_T_cam = pose(rc, Vector3d::Zero());
  world_T_cam.translation() = M - rc.toRotationMatrix() * Vector3d(0.03, 0.02, 1.1);
  const PinholeIntrinsics k = plain();
  const FeatureVision v({spec(std::make_shared<PinholeModel>(k), world_T_cam)}, {mark(frame, local)});
  Rng rng;
  CameraImage out;
  const auto pixel = [&](const JointVec& qq) {
    v.capture(0, robot.get(), data.get(), qq, 0.0, rng, out);
    return px(out[0]);
  };
  const Vector3d pc = world_T_cam.inverse() * (robot->frame_pose(*data, q, frame) * local);
  CHECK((pixel(q) - hand_pinhole(k, pc)).norm() <= 1e-9);  // as above (measured 0)
  CHECK(out[0].visible);
  // dM/dt = v_f + w x (R_f local), dp_c/dt = R_c^T dM/dt; tolerance as above; |expected| = 83
  // px/s, measured relative 3.1e-10
  const JointVec qd = vservo::joints(0.5, 0.4, -0.6, 0.3, 0.8, -0.9);
  constexpr double h = 1e-6;
  const Vector2d fd = (pixel(q + h * qd) - pixel(q - h * qd)) / (2.0 * h);
  const vservo::FrameJacobian J = robot->frame_jacobian(*data, q, frame);
  const Vector3d w = J.bottomRows<3>() * qd;
  const Vector3d dM = J.topRows<3>() * qd + w.cross(robot->frame_pose(*data, q, frame).linear() * local);
  const Vector2d expected = vservo::pixel_jacobian(k, pc) * (world_T_cam.linear().transpose() * dM);
  CHECK(expected.norm() > 10.0);
  CHECK(relative(fd, expected) <= 1e-6);
}

TEST_CASE("calibration error: an fx offset and a mount roll about the optical axis",
          "[feature-vision]") {
  const PinholeIntrinsics k = plain();
  const auto nominal = std::make_shared<PinholeModel>(k);
  const Vector3d p(0.13, -0.07, 0.9);
  SECTION("fx offset by d: du = d X / Z, dv = 0") {
    constexpr double d = 7.5;
    CameraSpec s = spec(nominal);
    s.actual = nominal->with_offsets({{"fx", d}});
    const FeatureVision v({s}, {world_point(p)});
    CameraImage des;
    v.desired(0, nullptr, nullptr, JointVec(), 0.0, des);
    const Vector2d off = px(capture(v)[0]) - px(des[0]);
    // two pixels ~400 px subtracted: 2 ulp = 1.2e-13; measured 3.8e-14 (du = 1.08 px) and 0
    CHECK(off.x() == Approx(d * p.x() / p.z()).margin(1e-12));
    CHECK(off.y() == Approx(0.0).margin(1e-12));
    CHECK_THROWS_AS(nominal->with_offsets({{"f", 1.0}}), std::invalid_argument);
    CHECK(nominal->parameter_names().size() == 10);
  }
  SECTION("mount rolled by a about its z: the image turns by -a about the principal point") {
    constexpr double a = 0.01;
    CameraSpec s = spec(nominal);
    s.mount_actual.frame_T_camera = s.mount_nominal.frame_T_camera *
                                    pose(Eigen::AngleAxisd(a, Vector3d::UnitZ()), Vector3d::Zero());
    const FeatureVision v({s}, {world_point(p)});
    CameraImage des;
    v.desired(0, nullptr, nullptr, JointVec(), 0.0, des);
    // by hand: p_true = Rz(a)^T p, so (u - cx, v - cy) turns by -a (fx = fy, no skew)
    const Vector2d c(k.cx, k.cy), r = px(des[0]) - c;
    const Vector2d expected(std::cos(a) * r.x() + std::sin(a) * r.y(),
                            -std::sin(a) * r.x() + std::cos(a) * r.y());
    CHECK((px(capture(v)[0]) - c - expected).norm() <= 1e-12);  // as above; measured 1.4e-14
    CHECK((px(capture(v)[0]) - px(des[0])).norm() > 0.5);        // the roll shows
  }
}

TEST_CASE("Target::at moves with constant velocity and angular velocity", "[feature-vision]") {
  vservo::Target tg;
  tg.pose0 = pose(Eigen::AngleAxisd(0.4, Vector3d(1, 2, 3).normalized()), Vector3d(0.1, -0.2, 0.3));
  tg.velocity = Vector3d(0.05, 0.02, -0.01);
  const Matrix3d R0 = tg.pose0.linear();
  constexpr double t = 1.7;
  SECTION("about z: Rz(wz t) R0") {
    tg.angular_velocity = Vector3d(0.0, 0.0, 0.6);
    const double c = std::cos(0.6 * t), s = std::sin(0.6 * t);
    Matrix3d Rz;
    Rz << c, -s, 0, s, c, 0, 0, 0, 1;
    const Pose P = tg.at(t);
    CHECK((P.linear() - Rz * R0).norm() <= 1e-15);  // entries <= 1, a few products
    CHECK((P.translation() - Vector3d(0.1 + 0.05 * t, -0.2 + 0.02 * t, 0.3 - 0.01 * t)).norm() <= 1e-15);
  }
  SECTION("any axis: Rodrigues by hand, R = I + sin(th) K + (1 - cos(th)) K^2") {
    tg.angular_velocity = Vector3d(0.3, -0.5, 0.2);
    const double th = tg.angular_velocity.norm() * t;
    const Matrix3d K = cross(tg.angular_velocity.normalized());
    const Matrix3d R = Matrix3d::Identity() + std::sin(th) * K + (1.0 - std::cos(th)) * K * K;
    CHECK((tg.at(t).linear() - R * R0).norm() <= 1e-14);
    // a target point seen by an orthographic camera follows it
    SceneFeature f = world_point(Vector3d(0.01, 0.02, 0.03));
    f.target = tg;
    CameraSpec s = spec(std::make_shared<ScaledOrthographicModel>(OrthographicIntrinsics{}));
    Rng rng;
    CameraImage out;
    FeatureVision({s}, {f}).capture(0, nullptr, nullptr, JointVec(), t, rng, out);
    const Vector3d pw = R * R0 * Vector3d(0.01, 0.02, 0.03) + tg.pose0.translation() + t * tg.velocity;
    CHECK((px(out[0]) - Vector2d(1024.0 + pw.x() / 0.001, 1024.0 + pw.y() / 0.001)).norm() <= 1e-10);
  }
  CHECK(tg.at(0.0).isApprox(tg.pose0, 0.0));
}

TEST_CASE("digitisation moves a pixel by at most half a pixel (nearest) or into its cell (floor)",
          "[feature-vision]") {
  std::mt19937_64 g(kSeed);
  std::uniform_real_distribution<double> uz(0.5, 2.0), uxy(-0.35, 0.35);
  std::vector<SceneFeature> scene;
  for (int i = 0; i < 500; ++i) {
    const double z = uz(g);
    scene.push_back(world_point(Vector3d(uxy(g) * z, uxy(g) * z, z)));
  }
  const auto model = std::make_shared<PinholeModel>(lens());
  CameraSpec analog = spec(model), nearest = analog, floor = analog;
  nearest.digitise = floor.digitise = true;
  floor.rounding = vservo::Rounding::floor;
  const FeatureVision v({analog, nearest, floor}, scene);
  const CameraImage a = capture(v, 0), n = capture(v, 1), f = capture(v, 2);
  CameraImage d;
  v.desired(1, nullptr, nullptr, JointVec(), 0.0, d);
  CHECK(d == n);  // desired is digitised like the true camera
  for (std::size_t i = 0; i < scene.size(); ++i)
    for (int j = 0; j < 2; ++j) {
      const auto ju = static_cast<std::size_t>(j);
      REQUIRE(n[i].value[ju] == std::round(n[i].value[ju]));
      REQUIRE(std::abs(n[i].value[ju] - a[i].value[ju]) <= 0.5);
      REQUIRE(a[i].value[ju] - f[i].value[ju] >= 0.0);
      REQUIRE(a[i].value[ju] - f[i].value[ju] < 1.0);
    }
}

TEST_CASE("image noise: clipped, one draw per coordinate in scene order, reproducible",
          "[feature-vision]") {
  std::vector<SceneFeature> scene;
  for (int i = 0; i < 400; ++i) scene.push_back(world_point(Vector3d(0.001 * i - 0.2, 0.1, 1.0)));
  SceneFeature seg;
  seg.shape = vservo::SceneSegment{Vector3d(0.0, 0.0, 1.0), Vector3d(0.05, 0.02, 1.0)};
  scene.push_back(seg);
  CameraSpec s = spec(std::make_shared<PinholeModel>(plain()));
  s.noise_sigma = 2.0;
  s.noise_max = 3.0;  // 1.5 sigma: ~13 % of the draws clipped
  const FeatureVision v({s}, scene);
  CameraImage clean;
  v.desired(0, nullptr, nullptr, JointVec(), 0.0, clean);
  Rng rng(kSeed, vservo::Stream::image_noise), ref = rng;
  CameraImage out;
  v.capture(0, nullptr, nullptr, JointVec(), 0.0, rng, out);
  int clipped = 0;
  double worst = 0.0;
  for (std::size_t i = 0; i + 1 < scene.size(); ++i)
    for (std::size_t j = 0; j < 2; ++j) {
      const double n = out[i].value[j] - clean[i].value[j];
      // the documented order: u then v, feature after feature; adding to ~400 px rounds by 6e-14
      REQUIRE(n == Approx(ref.clipped_normal(2.0, 3.0)).margin(1e-12));
      worst = std::max(worst, std::abs(n));
      clipped += std::abs(std::abs(n) - 3.0) <= 1e-12 ? 1 : 0;
    }
  CHECK(worst <= 3.0 + 1e-12);
  CHECK(clipped > 40);  // of 800 draws, ~107 expected; measured 115, the largest |n| exactly 3
  // the segment's ends: a.u, a.v, b.u, b.v
  Vector2d na, nb;
  na.x() = ref.clipped_normal(2.0, 3.0), na.y() = ref.clipped_normal(2.0, 3.0);
  nb.x() = ref.clipped_normal(2.0, 3.0), nb.y() = ref.clipped_normal(2.0, 3.0);
  const auto& sn = out.back();
  CHECK((Vector2d(sn.value[0], sn.value[1]) - Vector2d(clean.back().value[0], clean.back().value[1]) -
         0.5 * (na + nb)).norm() <= 1e-12);
  CHECK(sn.size == 4);
  // same seed, same bytes; another seed, other bytes
  const auto bytes = [&](std::uint64_t seed) {
    Rng r(seed, vservo::Stream::image_noise);
    CameraImage o;
    v.capture(0, nullptr, nullptr, JointVec(), 0.0, r, o);
    std::vector<double> b;
    for (const auto& f : o) b.insert(b.end(), f.value.begin(), f.value.end());
    return b;
  };
  const std::vector<double> b1 = bytes(kSeed), b2 = bytes(kSeed), b3 = bytes(kSeed + 1);
  CHECK(std::memcmp(b1.data(), b2.data(), b1.size() * sizeof(double)) == 0);
  CHECK(std::memcmp(b1.data(), b3.data(), b1.size() * sizeof(double)) != 0);
}

TEST_CASE("a line needs a pinhole camera, lines and segments have the documented layout",
          "[feature-vision]") {
  SceneFeature line;
  line.name = "edge";
  line.shape = vservo::SceneLine{Vector3d(0.0, 0.1, 1.0), Vector3d(1.0, 0.0, 0.0)};
  const auto ortho = std::make_shared<ScaledOrthographicModel>(OrthographicIntrinsics{});
  CHECK_THROWS_AS(FeatureVision({spec(ortho)}, {line}), std::invalid_argument);
  CameraSpec mixed = spec(std::make_shared<PinholeModel>(plain()));
  mixed.actual = ortho;
  CHECK_THROWS_AS(FeatureVision({mixed}, {line}), std::invalid_argument);
  CHECK_THROWS_AS(FeatureVision({spec(nullptr)}, {}), std::invalid_argument);
  CameraSpec bad = spec(ortho);
  bad.mount_actual.frame = -2;
  CHECK_THROWS_AS(FeatureVision({bad}, {}), std::invalid_argument);
  // the horizontal line y = 0.1 at Z = 1: v = 800 * 0.1 + 240 = 320, so theta = pi/2, rho = 320
  const CameraImage img = capture(FeatureVision({spec(std::make_shared<PinholeModel>(plain()))}, {line}));
  CHECK(img[0].size == 2);
  CHECK(img[0].visible);
  CHECK(img[0].value[0] == Approx(320.0).epsilon(1e-12));
  CHECK(img[0].value[1] == Approx(kPi / 2).epsilon(1e-12));
  // a segment from (0, 0, 1) to (0.1, 0.1, 1): centre (360, 280), length 80 sqrt 2, angle pi/4
  SceneFeature seg;
  seg.shape = vservo::SceneSegment{Vector3d(0.0, 0.0, 1.0), Vector3d(0.1, 0.1, 1.0)};
  const CameraImage si = capture(FeatureVision({spec(std::make_shared<PinholeModel>(plain()))}, {seg}));
  CHECK(si[0].value[0] == Approx(360.0).epsilon(1e-12));
  CHECK(si[0].value[1] == Approx(280.0).epsilon(1e-12));
  CHECK(si[0].value[2] == Approx(80.0 * std::sqrt(2.0)).epsilon(1e-12));
  CHECK(si[0].value[3] == Approx(kPi / 4).epsilon(1e-12));
  CHECK(si[0].depth == 1.0);
  // out keeps its storage once it has the scene's size
  Rng rng;
  CameraImage out(1);
  const auto* storage = out.data();
  FeatureVision({spec(std::make_shared<PinholeModel>(plain()))}, {seg}).capture(0, nullptr, nullptr, JointVec(), 0.0, rng, out);
  CHECK(out.data() == storage);
}

// The thesis' cameras as a camera list. Overhead camera: I = I0 + Q(x / p), J = J0 + Q(y / p)
// is the orthographic model (u0, v0) = (I0, J0) with the camera frame the base frame (identity
// mount: camera x, y = base x, y, so it looks up along base z, the mirror image of a camera
// above the arm, as the thesis' image axes are aligned with base x, y). Side camera:
// K = K0 + Q(z / p2) is the model's v with v0 = K0 and the camera's y axis along base z
// (looking along base -y); its u is not used. The identity and the axis-permutation mounts
// move coordinates exactly (products by 0 and 1), so the camera-frame point is the thesis' x,
// y, z to the bit.
//
// Why the digitised values agree bitwise, and when they would not: the side camera's analog
// v = K0 + z / p2 is the thesis' formula; the overhead camera's x / p differs from the
// thesis' x * (1 / p) by at most an ulp, and Q(I0 + a) = I0 + Q(a) for a whole I0 except
// when a is within an ulp (~1e-13 px) of a rounding boundary (or exactly on a negative tie,
// which nearest rounds away from zero). A fractional centre shifts the thesis' grid (I0 +
// whole) off this model's pixel grid: only whole centres can agree. So bitwise equality is
// not guaranteed by construction; the test measures it over 1000 poses, together with the
// smallest distance of an analog coordinate to a boundary (far above an ulp: the equality is
// not by luck of a coordinate missing a boundary by a hair), and bounds the analog difference.
TEST_CASE("the thesis' two scaled orthographic cameras as a camera list: bitwise the same pixels",
          "[feature-vision]") {
  const vservo::Robot params;
  const vservo::ScaraRobot robot(params);
  auto data = robot.make_data();
  std::vector<SceneFeature> scene = {mark(robot.frame_index("link1"), Vector3d::Zero()),
                                     mark(robot.frame_index("link2"), Vector3d::Zero()),
                                     mark(robot.frame_index("tool"), Vector3d::Zero())};
  struct Case {
    double p, I0, J0, p2, K0;
    vservo::Rounding r;
  };
  const Case cases[] = {{0.001, 1024.0, 1024.0, 0.0005, 0.0, vservo::Rounding::nearest},
                        {0.0013, 1000.0, 900.0, 0.00071, 37.0, vservo::Rounding::nearest},
                        {0.0013, 1000.0, 900.0, 0.00071, 37.0, vservo::Rounding::floor}};
  for (const Case& cs : cases) {
    vservo::Cameras cams;
    cams.overhead.pixel_size = cs.p, cams.overhead.I0 = cs.I0, cams.overhead.J0 = cs.J0;
    cams.side.pixel_size = cs.p2, cams.side.K0 = cs.K0;
    cams.overhead.rounding = cams.side.rounding = cs.r;
    CameraSpec over = spec(std::make_shared<ScaledOrthographicModel>(
        OrthographicIntrinsics{cs.p, cs.I0, cs.J0, 2048, 2048}));
    Matrix3d side_axes;  // columns: camera x, y, z in base axes
    side_axes << 1, 0, 0, 0, 0, -1, 0, 1, 0;
    Pose side_mount = Pose::Identity();
    side_mount.linear() = side_axes;
    CameraSpec side = spec(std::make_shared<ScaledOrthographicModel>(
                               OrthographicIntrinsics{cs.p2, 2048.0, cs.K0, 4096, 4096}),
                           side_mount);
    for (CameraSpec* c : {&over, &side}) c->digitise = true, c->rounding = cs.r;
    const FeatureVision v({over, side}, scene);
    const FeatureVision analog = [&] {
      CameraSpec o = over, s = side;
      o.digitise = s.digitise = false;
      return FeatureVision({o, s}, scene);
    }();

    std::mt19937_64 g(kSeed);
    std::uniform_real_distribution<double> uq(-kPi, kPi), u3(params.q3_min, params.q3_max);
    Rng rng;
    CameraImage a, b, aa, ba;
    double margin = 1.0, analog_diff = 0.0;
    for (int i = 0; i < 1000; ++i) {
      const vservo::Vec3 q3(uq(g), uq(g), u3(g));
      const JointVec q(q3);
      v.capture(0, &robot, data.get(), q, 0.0, rng, a);
      v.capture(1, &robot, data.get(), q, 0.0, rng, b);
      const vservo::ImagePoints t = vservo::project(cams, vservo::forward_kinematics(params, q3));
      const vservo::ImagePoints mine{a[0].value[0], a[0].value[1], a[1].value[0], a[1].value[1], b[2].value[1]};
      INFO("pose " << i << " q " << q3.transpose());
      REQUIRE(mine == t);
      REQUIRE((a[0].visible && a[1].visible && b[2].visible));
      // the analog coordinates: distance to the nearest boundary, difference to the thesis'
      analog.capture(0, &robot, data.get(), q, 0.0, rng, aa);
      analog.capture(1, &robot, data.get(), q, 0.0, rng, ba);
      const vservo::JointOrigins o = vservo::forward_kinematics(params, q3);
      const double thesis[] = {cs.I0 + o.O1.x() * (1.0 / cs.p), cs.J0 + o.O1.y() * (1.0 / cs.p),
                               cs.I0 + o.O2.x() * (1.0 / cs.p), cs.J0 + o.O2.y() * (1.0 / cs.p),
                               cs.K0 + o.O3.z() / cs.p2};
      const double ours[] = {aa[0].value[0], aa[0].value[1], aa[1].value[0], aa[1].value[1], ba[2].value[1]};
      const double offset = cs.r == vservo::Rounding::nearest ? 0.5 : 0.0;
      for (int j = 0; j < 5; ++j) {
        const double x = ours[j] + offset;
        margin = std::min(margin, std::abs(x - std::round(x)));
        analog_diff = std::max(analog_diff, std::abs(ours[j] - thesis[j]));
      }
    }
    // measured: smallest margins 9.7e-5, 3.9e-5, 3.9e-5 px for the three cases (5000 uniform
    // fractions: ~1e-4 expected); analog difference at most 2.27e-13 = 2^-42, one ulp of a
    // coordinate in [1024, 2048): asserted within 2^-41
    INFO("smallest distance to a boundary " << margin << " px; analog difference " << analog_diff);
    CHECK(margin > 1e-9);
    CHECK(analog_diff <= std::ldexp(1.0, -41));
  }
}

// With noise. draw_image_noise (sim/errors.cpp) draws I1, J1, I2, J2, K: five draws. The camera
// list draws per camera, per scene feature, u then v: the overhead camera's O1 u, v, O2 u, v,
// O3 u, v, then the side camera's six, of which the thesis uses O3's v as K. The same seed so
// gives other noise than the thesis'; mapped draw for draw, the pixels agree bitwise.
TEST_CASE("the thesis' cameras with noise: the thesis' formula with the camera list's draws",
          "[feature-vision]") {
  const vservo::Robot params;
  const vservo::ScaraRobot robot(params);
  auto data = robot.make_data();
  const vservo::Cameras cams;
  CameraSpec over = spec(std::make_shared<ScaledOrthographicModel>(OrthographicIntrinsics{0.001, 1024.0, 1024.0, 2048, 2048}));
  Pose side_mount = Pose::Identity();
  side_mount.linear() << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  CameraSpec side = spec(std::make_shared<ScaledOrthographicModel>(OrthographicIntrinsics{0.0005, 2048.0, 0.0, 4096, 4096}), side_mount);
  for (CameraSpec* c : {&over, &side}) c->digitise = true, c->noise_sigma = 0.5 / 3.0, c->noise_max = 0.5;
  const FeatureVision v({over, side}, {mark(1, Vector3d::Zero()), mark(2, Vector3d::Zero()), mark(3, Vector3d::Zero())});
  std::mt19937_64 g(kSeed);
  std::uniform_real_distribution<double> uq(-kPi, kPi), u3(params.q3_min, params.q3_max);
  Rng rng(kSeed, vservo::Stream::image_noise);
  CameraImage a, b;
  for (int i = 0; i < 1000; ++i) {
    const vservo::Vec3 q3(uq(g), uq(g), u3(g));
    Rng ref = rng;
    v.capture(0, &robot, data.get(), JointVec(q3), 0.0, rng, a);
    v.capture(1, &robot, data.get(), JointVec(q3), 0.0, rng, b);
    double n[12];
    for (double& x : n) x = ref.clipped_normal(0.5 / 3.0, 0.5);
    const vservo::ImagePoints noise{n[0], n[1], n[2], n[3], n[11]};
    const vservo::ImagePoints t = vservo::project(cams, vservo::forward_kinematics(params, q3), &noise);
    REQUIRE(vservo::ImagePoints{a[0].value[0], a[0].value[1], a[1].value[0], a[1].value[1], b[2].value[1]} == t);
  }
}
