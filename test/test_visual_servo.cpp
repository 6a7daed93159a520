// The classical schemes (sim/control/visual_servo.*, sim/vs/pose.*) against what their
// equations imply: the error's decay rate, PBVS's straight camera path, the 2.5D scheme's
// points in the image, eye-to-hand equal to eye-in-hand, the pose estimator's exactness and
// optimality, the pseudo-inverse against an SVD.

#include <catch2/catch.hpp>

#include <Eigen/SVD>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "io/scenario.hpp"
#include "sim/camera/pinhole_model.hpp"
#include "sim/control/visual_servo.hpp"
#include "sim/simulation.hpp"
#include "sim/vs/pose.hpp"
#include "support.hpp"

namespace vservo {
namespace {

struct Row {
  double t, e_norm, gain;
  long iteration;
  vs::Vec6 v;
  ServoVec e, s, s_des;
  Pose camera;
  std::vector<FeatureImage> image;
};

struct Trace {
  std::vector<Row> rows;
  RunResult result;
};

Trace run_rows(const Model& m) {
  Trace tr;
  tr.result = run(m, 1, [&](const State& s) {
    tr.rows.push_back({s.t, s.servo.e_norm, s.servo.gain, s.servo.iteration, s.servo.v, s.servo.e, s.servo.s,
                       s.servo.s_des, s.servo_camera, s.images.empty() ? CameraImage{} : s.images[0]});
  });
  return tr;
}

Trace shipped_rows(const std::string& name, const std::vector<std::string>& sets = {}) {
  return run_rows(test::model_of("vs/" + name, sets));
}

// A free-flying camera and the canonical square's four points (a world target), as YAML.
const std::string kEyeInHandSquare = R"(
robot: {type: free_body}
cameras:
  - {name: cam, mount: {frame: body}}
scene:
  - {name: p1, point: [-0.1, -0.1, 0]}
  - {name: p2, point: [0.1, -0.1, 0]}
  - {name: p3, point: [0.1, 0.1, 0]}
  - {name: p4, point: [-0.1, 0.1, 0]}
)";

// The classical point interaction matrix, written out here (Chaumette & Hutchinson 2006, eq. 11).
Eigen::Matrix<double, 2, 6> point_L(double x, double y, double Z) {
  Eigen::Matrix<double, 2, 6> L;
  L << -1 / Z, 0, x / Z, x * y, -(1 + x * x), y, 0, -1 / Z, y / Z, 1 + y * y, -x * y, -x;
  return L;
}

}  // namespace

TEST_CASE("kinematic IBVS: |e| shrinks by (1 - lambda dt) each period, to second order in lambda dt", "[visual_servo]") {
  const Trace tr = shipped_rows("ibvs_4points.yaml");
  const double dt = 0.04, lambda = 0.5;
  REQUIRE(tr.result.metrics.servo.converged);
  REQUIRE(tr.rows.back().e_norm < 1e-3);
  REQUIRE(tr.rows.size() > 200);
  double worst = 0.0;
  for (std::size_t k = 1; k < tr.rows.size(); ++k) {
    const double r = tr.rows[k].e_norm / tr.rows[k - 1].e_norm;
    worst = std::max(worst, std::abs(r - (1 - lambda * dt)));
    CHECK(tr.rows[k].iteration == static_cast<long>(k));
  }
  // held over a period, the twist's error is second order: (lambda dt)^2 / 2 = 2e-4
  CHECK(worst <= 0.5 * lambda * dt * lambda * dt);
  const double k = static_cast<double>(tr.rows.size() - 1);
  const double ratio = tr.rows.back().e_norm / tr.rows.front().e_norm;
  CHECK(std::abs(ratio / std::pow(1 - lambda * dt, k) - 1) < k * 0.5 * lambda * dt * lambda * dt);
  // The summary's count: the converged update's index, k twists commanded before it; the run
  // ends at the first update below the threshold.
  CHECK(tr.result.metrics.servo.iterations == static_cast<long>(k));
  CHECK(tr.rows[tr.rows.size() - 2].e_norm >= 1e-3);
  // the image path metric: the rows' pixels (a frame a row here), summed
  double path = 0.0;
  for (std::size_t k = 1; k < tr.rows.size(); ++k)
    for (std::size_t i = 0; i < 4; ++i)
      path += std::hypot(tr.rows[k].image[i].value[0] - tr.rows[k - 1].image[i].value[0],
                         tr.rows[k].image[i].value[1] - tr.rows[k - 1].image[i].value[1]);
  CHECK(tr.result.metrics.servo.image_path == Approx(path).epsilon(1e-12));
  CHECK(tr.result.metrics.servo.t_converged == Approx(k * dt).epsilon(1e-12));
}

// L+ e of a row of the 4-point IBVS with L at the current features, by an SVD of L written here.
vs::Vec6 pinv_e(const Row& r) {
  Eigen::Matrix<double, 8, 6> L;
  for (int i = 0; i < 4; ++i)
    L.middleRows<2>(2 * i) = point_L(r.s[2 * i], r.s[2 * i + 1], r.image[static_cast<std::size_t>(i)].depth);
  const Eigen::JacobiSVD<Eigen::Matrix<double, 8, 6>> svd(L, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Matrix<double, 8, 1> e = r.e;
  return svd.solve(e);
}

TEST_CASE("adaptive gain: ViSP's lambda(|L+ e|_inf) and the rate it gives each period", "[visual_servo]") {
  const Trace tr = shipped_rows("ibvs_4points_adaptive.yaml");
  REQUIRE(tr.result.metrics.servo.converged);
  const double dt = 0.04;
  for (std::size_t k = 0; k < tr.rows.size(); ++k) {
    const Row& r = tr.rows[k];
    const double x = pinv_e(r).lpNorm<Eigen::Infinity>();
    const double lambda = 3.6 * std::exp(-30.0 / 3.6 * x) + 0.4;  // (4 - 0.4) exp(-30 x / 3.6) + 0.4
    REQUIRE(r.gain == Approx(lambda).epsilon(1e-12));
    if (k + 1 < tr.rows.size()) {
      const double ratio = tr.rows[k + 1].e_norm / r.e_norm;
      CHECK(std::abs(ratio - (1 - lambda * dt)) <= 0.5 * lambda * dt * lambda * dt);
    }
  }
  // faster than the constant 0.5 near the goal
  CHECK(tr.rows.size() < shipped_rows("ibvs_4points.yaml").rows.size() / 2);
}

TEST_CASE("smooth start: the first twist is zero, then the law's", "[visual_servo]") {
  const Trace tr = shipped_rows("ibvs_4points_smooth.yaml");
  const Trace plain = shipped_rows("ibvs_4points.yaml");
  REQUIRE(tr.result.metrics.servo.converged);
  CHECK(tr.rows[0].v.norm() < 1e-15);
  CHECK(plain.rows[0].v.norm() > 0.05);
  // v = -lambda (w - exp(-mu t) w0) with w0 = L+(0) e(0) = -v_plain(0) / lambda
  const vs::Vec6 w0 = -plain.rows[0].v / 0.5;
  const Row& r = tr.rows[5];
  const double decay = std::exp(-4.0 * r.t);
  // the plain law's twist at the same features would be v - lambda decay w0
  CHECK((r.v - 0.5 * decay * w0).norm() > 0.0);
  CHECK(tr.rows[1].v.norm() < plain.rows[1].v.norm());
}

TEST_CASE("the law's pseudo-inverse and interaction choices equal an SVD of L written here", "[visual_servo]") {
  for (const char* at : {"current", "desired", "mean"}) {
    const Trace tr = shipped_rows("ibvs_4points.yaml", {std::string("controller.interaction=") + at,
                                                        "controller.stop.iterations=3"});
    const Row& r = tr.rows[0];
    // the goal's depth: every point at 0.75 m; the current depths delivered with the image
    Eigen::Matrix<double, 8, 6> Lc, Ld;
    for (int i = 0; i < 4; ++i) {
      Lc.middleRows<2>(2 * i) = point_L(r.s[2 * i], r.s[2 * i + 1], r.image[static_cast<std::size_t>(i)].depth);
      Ld.middleRows<2>(2 * i) = point_L(r.s_des[2 * i], r.s_des[2 * i + 1], 0.75);
    }
    const std::string a = at;
    const Eigen::Matrix<double, 8, 6> L = a == "current" ? Lc : a == "desired" ? Ld : Eigen::Matrix<double, 8, 6>(0.5 * (Lc + Ld));
    const Eigen::JacobiSVD<Eigen::Matrix<double, 8, 6>> svd(L, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Eigen::Matrix<double, 8, 1> e = r.e;
    const vs::Vec6 v = -0.5 * svd.solve(e);
    INFO(at);
    CHECK((r.v - v).norm() <= 1e-12 * v.norm());
  }
}

TEST_CASE("depth from the pose estimate equals the delivered depth for exact images", "[visual_servo]") {
  const Trace cur = shipped_rows("ibvs_4points.yaml");
  const Trace est = shipped_rows("ibvs_4points.yaml", {"controller.depth=estimated"});
  REQUIRE(cur.rows.size() == est.rows.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < cur.rows.size(); ++k)
    worst = std::max(worst, std::abs(est.rows[k].e_norm / cur.rows[k].e_norm - 1));
  CHECK(worst < 1e-9);
  // a depth scale slows the decay: L's translation columns scale by 1 / 2, the rate does not
  const Trace far = shipped_rows("ibvs_4points.yaml", {"controller.depth_scale=2"});
  CHECK(far.result.metrics.servo.converged);
  CHECK(far.rows.size() > cur.rows.size());
}

TEST_CASE("PBVS: the camera's origin moves along the straight line to the goal", "[visual_servo]") {
  const Trace tr = shipped_rows("pbvs_4points.yaml");
  REQUIRE(tr.result.metrics.servo.converged);
  // camera positions in the target frame (the target sits where initial.camera_to_target put it)
  const Model m = test::model_of("vs/pbvs_4points.yaml");
  const Pose w_T_o = m.vision->scene()[0].target.pose0;
  const Eigen::Vector3d goal = m.servo.goal.inverse(Eigen::Isometry).translation();
  const Eigen::Vector3d start = (w_T_o.inverse(Eigen::Isometry) * tr.rows[0].camera).translation();
  const Eigen::Vector3d dir = (goal - start).normalized();
  // A twist held over dt bends the path by at most |w| |v| dt^2 (1/2 + |w| dt / 6) a period
  // (the SE(3) exponential's V = I + B [w dt]x + C [w dt]x^2); the offsets add up at most.
  double bound = 0.0, worst = 0.0;
  const double dt = 0.04;
  for (const Row& r : tr.rows) {
    const Eigen::Vector3d p = (w_T_o.inverse(Eigen::Isometry) * r.camera).translation() - start;
    worst = std::max(worst, (p - p.dot(dir) * dir).norm());
    const double w = r.v.tail<3>().norm(), v = r.v.head<3>().norm();
    bound += w * v * dt * dt * (0.5 + w * dt / 6);
  }
  CHECK(worst <= bound);
  CHECK(worst < 2e-3 * (goal - start).norm());
  // the camera path metric: the line's length, plus at most twice the bend
  const double path = tr.result.metrics.servo.camera_path;
  const double line = ((w_T_o.inverse(Eigen::Isometry) * tr.rows.back().camera).translation() - start).norm();
  CHECK(path >= line - 1e-12);
  CHECK(path <= line + 2 * bound);
  // IBVS's camera leaves the line by centimetres
  const Trace ibvs = shipped_rows("ibvs_4points.yaml");
  double ibvs_worst = 0.0;
  for (const Row& r : ibvs.rows) {
    const Eigen::Vector3d p = (w_T_o.inverse(Eigen::Isometry) * r.camera).translation() - start;
    ibvs_worst = std::max(ibvs_worst, (p - p.dot(dir) * dir).norm());
  }
  CHECK(ibvs_worst > 10 * worst);
}

TEST_CASE("2.5D: every point stays in the image, the reference point's image moves straight", "[visual_servo]") {
  const Trace tr = shipped_rows("ibvs25d_4points.yaml");
  REQUIRE(tr.result.metrics.servo.converged);
  CHECK(tr.result.metrics.servo.min_margin > 0.0);
  double margin = 1e300;
  for (const Row& r : tr.rows)
    for (const FeatureImage& f : r.image) {
      REQUIRE(f.visible);
      margin = std::min({margin, f.value[0], 640 - f.value[0], f.value[1], 480 - f.value[1]});
    }
  CHECK(tr.result.metrics.servo.min_margin == margin);
  // the (x, y) rows decay as e(k) (1 - lambda dt) to first order: their direction stays that of
  // e(0), bent at most (lambda dt)^2 / 2 |e(k)| a period, lambda dt / 2 |e(0)| in all
  const Eigen::Vector2d e0 = tr.rows[0].e.head<2>().normalized();
  for (const Row& r : tr.rows) {
    const Eigen::Vector2d e = r.e.head<2>();
    CHECK(std::abs(e.x() * e0.y() - e.y() * e0.x()) <= 0.5 * 0.5 * 0.04 * tr.rows[0].e.head<2>().norm());
  }
  // the rotation rows decay likewise: theta u keeps its axis
  const Eigen::Vector3d u0 = tr.rows[0].e.tail<3>().normalized();
  for (const Row& r : tr.rows) CHECK(r.e.tail<3>().cross(u0).norm() <= 0.01 * tr.rows[0].e.tail<3>().norm());
}

TEST_CASE("eye-to-hand: a fixed camera moving the target gives eye-in-hand's errors", "[visual_servo]") {
  const std::string yaml = R"(
robot: {type: free_body}
cameras:
  - {name: cam, size: [640, 480], focal_length: [800, 800]}
scene:
  - {name: p1, frame: body, point: [-0.1, -0.1, 0]}
  - {name: p2, frame: body, point: [0.1, -0.1, 0]}
  - {name: p3, frame: body, point: [0.1, 0.1, 0]}
  - {name: p4, frame: body, point: [-0.1, 0.1, 0]}
controller:
  type: visual_servo
  gain: 0.5
  goal: {translation: [0, 0, 0.75]}
  stop: {e_norm: 1.0e-3}
initial:
  q: [0.15, -0.1, 1.0, 0.17453292519943295, -0.17453292519943295, 0.8726646259971648]
simulation: {step: 0.04, duration: 40}
)";
  const Trace fixed = run_rows(scenario_from_text(yaml, "eye_to_hand.yaml").model);
  const Trace hand = shipped_rows("ibvs_4points.yaml");
  REQUIRE(fixed.result.metrics.servo.converged);
  REQUIRE(fixed.rows.size() == hand.rows.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < hand.rows.size(); ++k)
    worst = std::max(worst, (fixed.rows[k].e - hand.rows[k].e).norm() / hand.rows[0].e_norm);
  CHECK(worst < 1e-10);
}

TEST_CASE("a secondary task moves the camera in the task's null space only", "[visual_servo]") {
  // one point: 2 rows, 4 free directions; the secondary twist pushes along the optical axis
  const std::string yaml = R"(
robot: {type: free_body}
cameras:
  - {name: cam, mount: {frame: body}}
scene:
  - {name: p1, point: [-0.1, -0.1, 0]}
controller:
  type: visual_servo
  features: [{of: p1}]
  gain: 0.5
  goal: {translation: [0, 0, 0.75]}
  stop: {iterations: 100}
initial:
  camera_to_target: {translation: [0.15, -0.1, 1.0], rotation: [0.17, -0.17, 0.87]}
simulation: {step: 0.04, duration: 40}
)";
  const Trace one = run_rows(scenario_from_text(yaml, "one.yaml").model);
  const Trace pushed = run_rows(scenario_from_text(yaml, "one.yaml", {"controller.secondary=[0, 0, 0.05, 0, 0, 0]"}).model);
  REQUIRE(one.rows.size() == pushed.rows.size());
  const double dt = 0.04, lambda = 0.5;
  for (std::size_t k = 1; k < pushed.rows.size(); ++k) {
    const double r = pushed.rows[k].e_norm / pushed.rows[k - 1].e_norm;
    CHECK(std::abs(r - (1 - lambda * dt)) <= lambda * dt * lambda * dt);
  }
  // the camera went on along its axis: 100 periods of 0.05 m/s less the part the task takes
  const Eigen::Vector3d d = pushed.rows.back().camera.translation() - one.rows.back().camera.translation();
  CHECK(d.norm() > 0.05);
}

TEST_CASE("IBVS on lines and on segments: the square's edges converge at the points' rate", "[visual_servo]") {
  const std::string scene = kEyeInHandSquare + R"(  - {name: l1, type: line, point: [0, -0.1, 0], direction: [1, 0, 0]}
  - {name: l2, type: line, point: [0.1, 0, 0], direction: [0, 1, 0]}
  - {name: l3, type: line, point: [0, 0.1, 0], direction: [1, 0, 0]}
  - {name: l4, type: line, point: [-0.1, 0, 0], direction: [0, 1, 0]}
  - {name: s1, type: segment, a: [-0.1, -0.1, 0], b: [0.1, -0.1, 0]}
  - {name: s2, type: segment, a: [0.1, -0.1, 0], b: [0.1, 0.1, 0]}
  - {name: s3, type: segment, a: [0.1, 0.1, 0], b: [-0.1, 0.1, 0]}
  - {name: s4, type: segment, a: [-0.1, 0.1, 0], b: [-0.1, -0.1, 0]}
controller:
  type: visual_servo
  gain: 0.5
  goal: {translation: [0, 0, 0.75]}
  stop: {e_norm: 1.0e-4, iterations: 2000}
initial:
  camera_to_target: {translation: [0.05, -0.03, 0.9], rotation: [0.1, -0.1, 0.4]}
simulation: {step: 0.04, duration: 80}
)";
  const double dt = 0.04, lambda = 0.5;
  for (const char* features : {"[{of: l1, type: line}, {of: l2, type: line}, {of: l3, type: line}, {of: l4, type: line}]",
                               "[{of: s1, type: segment}, {of: s2, type: segment}, {of: s3, type: segment}, {of: s4, type: segment}]"}) {
    INFO(features);
    // depths from the pose: a segment's current depth is its centre's, for both ends
    const std::vector<std::string> sets = {std::string("controller.features=") + features, "controller.depth=estimated"};
    const Trace tr = run_rows(scenario_from_text(scene, "edges.yaml", sets).model);
    REQUIRE_FALSE(tr.result.failed);
    CHECK(tr.result.metrics.servo.converged);
    CHECK(tr.result.metrics.servo.position_error() < 1e-4);
    // the first twist: -lambda L+ e with L by central differences of the features under camera
    // twists at the true pose (the images are exact, so the estimate is the true pose)
    const Model m = scenario_from_text(scene, "edges.yaml", sets).model;
    const auto& law = dynamic_cast<const VisualServoLaw&>(*m.law);
    const Pose c_T_o = tr.rows[0].camera.inverse(Eigen::Isometry) * m.vision->scene()[0].target.pose0;
    const auto value = [&](const Pose& T) {
      Eigen::Matrix<double, 16, 1> out = Eigen::Matrix<double, 16, 1>::Zero();
      int r = 0;
      for (const ServoFeature& f : law.params().features) {
        const auto& shape = m.vision->scene()[static_cast<std::size_t>(f.scene)].shape;
        if (f.type == ServoFeatureType::line) {
          const auto& l = std::get<SceneLine>(shape);
          out.segment<2>(r) = vs::line_value(T * l.point, T.linear() * l.direction, tr.rows[0].s[r + 1]);
        } else {
          const auto& g = std::get<SceneSegment>(shape);
          out.segment<4>(r) = vs::segment_value(T * g.a, T * g.b);
        }
        r += f.rows();
      }
      return out;
    };
    const int rows = law.rows();
    Eigen::MatrixXd L(rows, 6);
    for (int j = 0; j < 6; ++j) {
      vs::Vec6 xi = vs::Vec6::Zero();
      xi[j] = 1e-6;
      L.col(j) = (value(vs::se3_exp(xi).inverse(Eigen::Isometry) * c_T_o) -
                  value(vs::se3_exp(-xi).inverse(Eigen::Isometry) * c_T_o)).head(rows) / 2e-6;
    }
    const Eigen::VectorXd e = tr.rows[0].e;
    const vs::Vec6 v = -lambda * L.jacobiSvd(Eigen::ComputeThinU | Eigen::ComputeThinV).solve(e);
    CHECK((tr.rows[0].v - v).norm() <= 1e-6 * v.norm());
    // the last half of the run, near the goal: the linearised loop's rate
    for (std::size_t k = tr.rows.size() / 2; k < tr.rows.size(); ++k)
      CHECK(std::abs(tr.rows[k].e_norm / tr.rows[k - 1].e_norm - (1 - lambda * dt)) <= lambda * dt * lambda * dt);
  }
}

TEST_CASE("a point leaving the image stops the run with the reason", "[visual_servo]") {
  const Model m = test::model_of("vs/ibvs_4points.yaml", {"cameras.0.size=[200, 150]", "cameras.0.center=[100, 75]"});
  const Trace tr = run_rows(m);
  CHECK(tr.result.failed);
  CHECK(tr.result.message.find("feature p") != std::string::npos);
  CHECK(tr.result.message.find("outside the image of camera cam") != std::string::npos);
}

TEST_CASE("the PUMA 560 through its dynamics: each scheme converges near the goal pose", "[visual_servo]") {
  for (const char* name : {"puma_ibvs_4points.yaml", "puma_pbvs_4points.yaml", "puma_ibvs25d_4points.yaml"}) {
    INFO(name);
    const RunResult r = run(test::model_of(std::string("vs/") + name), 1000, nullptr);
    REQUIRE_FALSE(r.failed);
    CHECK(r.metrics.servo.converged);
    // Half a pixel at 0.75 m and f = 800 px: 0.47 mm sideways, about 2 mm in depth (4 points
    // 0.2 m apart: Z^2 / (f 0.2 m) per pixel)
    CHECK(r.metrics.servo.position_error() < 3e-3);
    CHECK(r.metrics.servo.min_margin > 0.0);
  }
}

TEST_CASE("pose estimator: exact from a linear start, optimal under noise", "[vs_pose]") {
  std::mt19937_64 g(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const vs::GaussNewtonPose est;
  const auto random_pose = [&] {
    const Eigen::Vector3d axis = Eigen::Vector3d(u(g), u(g), u(g)).normalized();
    vs::Pose3 T = vs::Pose3::Identity();
    T.linear() = Eigen::AngleAxisd(0.8 * u(g), axis).toRotationMatrix();
    T.translation() = Eigen::Vector3d(0.2 * u(g), 0.2 * u(g), 1.0 + 0.5 * u(g));
    return T;
  };
  for (int trial = 0; trial < 200; ++trial) {
    const bool planar = trial % 2 == 0;
    std::vector<Eigen::Vector3d> P;
    for (int i = 0; i < (planar ? 4 : 8); ++i)
      P.push_back(Eigen::Vector3d(0.15 * u(g), 0.15 * u(g), planar ? 0.0 : 0.1 * u(g)));
    const vs::Pose3 T = random_pose();
    std::vector<Eigen::Vector2d> x;
    for (const auto& p : P) x.push_back((T * p).hnormalized());
    vs::Pose3 E;
    REQUIRE(est.estimate(P.data(), x.data(), static_cast<int>(P.size()), nullptr, E));
    CHECK((E.translation() - T.translation()).norm() < 1e-9);
    CHECK(Eigen::AngleAxisd(E.linear().transpose() * T.linear()).angle() < 1e-9);
    // noisy: the estimate makes the reprojection error orthogonal to its derivative (the
    // normal equations), the derivative here by central differences of the pose
    std::vector<Eigen::Vector2d> xn = x;
    for (auto& xi : xn) xi += 1e-3 * Eigen::Vector2d(u(g), u(g));
    REQUIRE(est.estimate(P.data(), xn.data(), static_cast<int>(P.size()), &T, E));
    const auto residual = [&](const vs::Pose3& Q) {
      Eigen::VectorXd r(2 * static_cast<Eigen::Index>(P.size()));
      for (std::size_t i = 0; i < P.size(); ++i) r.segment<2>(2 * static_cast<Eigen::Index>(i)) = (Q * P[i]).hnormalized() - xn[i];
      return r;
    };
    const Eigen::VectorXd r0 = residual(E);
    for (int j = 0; j < 6; ++j) {
      vs::Vec6 d = vs::Vec6::Zero();
      d[j] = 1e-6;
      const Eigen::VectorXd col = (residual(vs::se3_exp(d) * E) - residual(vs::se3_exp(-d) * E)) / 2e-6;
      // the differences carry 1e-16 / 1e-6 of |r| each: 1e-6 of |col| |r| is far above that
      // and far below a pose off its minimum (1e-3 and more)
      CHECK(std::abs(col.dot(r0)) < 1e-6 * col.norm() * r0.norm());
    }
  }
  std::vector<Eigen::Vector3d> three(3, Eigen::Vector3d::Zero());
  std::vector<Eigen::Vector2d> img(3, Eigen::Vector2d::Zero());
  vs::Pose3 E;
  CHECK_FALSE(est.estimate(three.data(), img.data(), 3, nullptr, E));
}

TEST_CASE("visual_servo: bad scenarios get one line naming the key", "[visual_servo]") {
  const std::string base = kEyeInHandSquare + R"(controller:
  type: visual_servo
)";
  CHECK(test::error_of(base).find("fixture.yaml:11: controller.goal: missing") != std::string::npos);
  const std::string ok = base + "  goal: {translation: [0, 0, 0.75]}\n";
  CHECK(test::error_of(ok).empty());
  CHECK(test::error_of(ok + "trajectory: {type: joints}\n").find("trajectory: a visual_servo law's goal") != std::string::npos);
  CHECK(test::error_of(ok + "  scheme: ibvs\n  features: [{of: p1}]\n").find("controller.scheme: give a scheme or a features list") !=
        std::string::npos);
  CHECK(test::error_of(ok + "  features: [{of: p9}]\n").find("controller.features[0].of: no scene feature 'p9'") !=
        std::string::npos);
  CHECK(test::error_of(ok + "  features: [{of: p1}, {of: p1}]\n").find("is taken") != std::string::npos);
  CHECK(test::error_of(ok + "  camera: eye\n").find("controller.camera: no camera 'eye'") != std::string::npos);
  CHECK(test::error_of(ok + "  gain: {at_zero: 4, at_infinty: 0.4}\n").find("controller.gain.at_infinty: unknown key") !=
        std::string::npos);
  CHECK(test::error_of(ok + "  scheme: 2.5d\n  depth: desired\n").find("controller.type") != std::string::npos);
  CHECK(test::error_of(ok, {"controller.type=cartesian_velocity", "initial.camera_to_target.translation=[0, 0, 1]"})
            .find("initial.camera_to_target places a visual_servo law's target") != std::string::npos);
}

}  // namespace vservo

namespace vservo {

// The goal the viewer draws and the trace's _des columns hold: each point of s* (normalised)
// through the nominal camera's intrinsics, K [x y 1]^T, on a distortion-free camera with skew.
TEST_CASE("a visual servo's desired image is its s* in pixels, the whole run", "[visual_servo][output]") {
  for (const char* name : {"ibvs_4points.yaml", "pbvs_4points.yaml", "ibvs25d_4points.yaml"}) {
    INFO(name);
    const Model m = test::model_of(std::string("vs/") + name, {"cameras.0.skew=3.5", "simulation.duration=1"});
    const auto* pin = dynamic_cast<const PinholeModel*>(m.vision->cameras()[0].nominal.get());
    REQUIRE(pin);
    const PinholeIntrinsics k = pin->intrinsics();
    const auto* law = dynamic_cast<const VisualServoLaw*>(m.law.get());
    REQUIRE(law);
    // s* of every point from the goal pose, written here: x = X / Z, y = Y / Z in the goal frame
    const auto& scene = m.vision->scene();
    long rows = 0;
    run(m, 10, [&](const State& s) {
      const CameraImage& des = s.images_des[0];
      REQUIRE(des.size() == scene.size());
      for (std::size_t f = 0; f < scene.size(); ++f) {
        const Eigen::Vector3d P = law->params().cd_T_o * std::get<ScenePoint>(scene[f].shape).p;
        const double x = P.x() / P.z(), y = P.y() / P.z();
        CHECK(des[f].visible);
        // |u| < 1e3 px: 1e-9 px is a few ulps of the projection's arithmetic
        CHECK(des[f].value[0] == Approx(k.fx * x + k.skew * y + k.cx).margin(1e-9));
        CHECK(des[f].value[1] == Approx(k.fy * y + k.cy).margin(1e-9));
      }
      ++rows;
    });
    CHECK(rows > 2);
  }
}

}  // namespace vservo
