// Koch 2010's grasping pipeline (docs/grasping.md): the ray geometry against exact projections
// and independent formulas, the tracker's drift and losses, the contact model's force and
// penetration bound, the phase sequencer's guards, and the shipped batch: exact without
// errors, the estimate refined with the default errors, a poor start recovered, the failure
// modes produced by their causes.
#include <catch2/catch.hpp>

#include <Eigen/Geometry>

#include <cmath>
#include <string>
#include <vector>

#include "io/csv_writer.hpp"
#include "io/scenario.hpp"
#include "io/sweep.hpp"
#include "sim/estimators/rays.hpp"
#include "sim/grasp/objects.hpp"
#include "sim/grasp/world.hpp"
#include "sim/random.hpp"
#include "sim/simulation.hpp"
#include "sim/vision/tracker.hpp"
#include "support.hpp"

namespace vservo {

namespace {

using Vec3 = Eigen::Vector3d;

Pose random_pose(Rng& rng) {
  Vec3 w(rng.normal(), rng.normal(), rng.normal());
  Pose p = Pose::Identity();
  p.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
  p.translation() = Vec3(rng.normal(), rng.normal(), rng.normal());
  return p;
}

// the normalised image of a world point seen from a camera pose
Eigen::Vector2d image_of(const Pose& camera, const Vec3& p) {
  const Vec3 c = camera.inverse() * p;
  return {c.x() / c.z(), c.y() / c.z()};
}

const std::vector<std::string> kExact = {"tracker.drift=0", "cameras.0.noise.sigma=0", "cameras.0.digitise=false",
                                         "force_sensor.noise=0", "sensors.noise=[0, 0, 0, 0, 0, 0, 0]"};

// A free camera (its twist applied exactly) over a box, the phases law's list left to add.
const std::string kFreeScene = R"(robot: {type: free_body}
cameras:
  - {name: eye, size: [640, 480], focal_length: [525, 525], mount: {frame: body}, frame_rate: 30}
objects:
  - {name: box, shape: box, size: [0.06, 0.05, 0.05], position: [0.03, -0.02], yaw: 0.2}
hand: {frame: body}
tracker: {camera: eye, object: box}
initial: {q: [0, 0, 0.4, 3.141592653589793, 0, 0]}
controller:
  type: phases
  motion: jacobian
  phases:
)";

// Every trial of scenarios/koch/trials.yaml with `sets`.
std::vector<RunResult> batch(const std::vector<std::string>& sets) {
  SweepSpec spec = load_sweep_file(std::string(VSERVO_SOURCE_DIR) + "/scenarios/koch/trials.yaml");
  spec.sets.insert(spec.sets.end(), sets.begin(), sets.end());
  const Sweep sweep(spec);
  std::vector<RunResult> out;
  for (std::size_t i = 0; i < sweep.runs().size(); ++i) out.push_back(run(sweep.scenario_of(i).model, 1 << 30, nullptr));
  return out;
}

}  // namespace

TEST_CASE("Depth from a sideways move and back-projection are exact on exact projections", "[grasp]") {
  Rng rng(7, Stream::scene);
  double worst_depth = 0.0, worst_point = 0.0;
  for (int k = 0; k < 200; ++k) {
    const Pose c0 = random_pose(rng);
    const double f = 300.0 + 900.0 * rng.uniform(), b = 0.01 + 0.2 * rng.uniform();
    const Vec3 pc(rng.normal() * 0.2, rng.normal() * 0.2, 0.2 + 2.0 * rng.uniform());  // camera frame
    const Vec3 p = c0 * pc;
    Pose c1 = c0;
    c1.translation() += b * c0.linear().col(0);  // along its own x, same orientation
    const double u0 = f * image_of(c0, p).x(), u1 = f * image_of(c1, p).x();
    const double z = rays::depth_from_disparity(b, f, u0 - u1);
    worst_depth = std::max(worst_depth, std::abs(z - pc.z()) / pc.z());
    const Vec3 back = rays::back_project(c1, image_of(c1, p), z);
    worst_point = std::max(worst_point, (back - p).norm() / pc.z());
  }
  INFO("depth " << worst_depth << ", point " << worst_point);
  CHECK(worst_depth < 1e-9);
  CHECK(worst_point < 1e-9);
}

TEST_CASE("Triangulation: exact for rays through a point, midpoint and least squares agree on two rays", "[grasp]") {
  Rng rng(11, Stream::scene);
  double exact_mid = 0.0, exact_ls = 0.0, agree = 0.0, perpendicular = 0.0, gradient = 0.0;
  for (int k = 0; k < 200; ++k) {
    const Vec3 p(rng.normal(), rng.normal(), rng.normal());
    std::vector<rays::Ray> through;
    for (int i = 0; i < 5; ++i) {
      const Pose c = random_pose(rng);
      if ((c.inverse() * p).z() <= 0.1) continue;
      through.push_back(rays::viewing_ray(c, image_of(c, p)));
    }
    if (through.size() < 2) continue;
    const double scale = 1.0 + p.norm();
    exact_mid = std::max(exact_mid, (rays::closest_point(through[0], through[1]).midpoint - p).norm() / scale);
    const rays::LeastSquares ls = rays::least_squares_point(through);
    REQUIRE(ls.ok);
    exact_ls = std::max(exact_ls, (ls.point - p).norm() / scale);
    // two skew rays: the least-squares point is the common perpendicular's midpoint, and that
    // perpendicular is normal to both directions
    rays::Ray a{Vec3(rng.normal(), rng.normal(), rng.normal()), Vec3(rng.normal(), rng.normal(), rng.normal()).normalized()};
    rays::Ray b{Vec3(rng.normal(), rng.normal(), rng.normal()), Vec3(rng.normal(), rng.normal(), rng.normal()).normalized()};
    const rays::Closest cl = rays::closest_point(a, b);
    const rays::LeastSquares two = rays::least_squares_point({a, b});
    agree = std::max(agree, (cl.midpoint - two.point).norm());
    // the feet of the perpendicular: midpoint -/+ half the gap along the normal
    const Vec3 n = a.direction.cross(b.direction).normalized();
    const Vec3 foot_a = cl.midpoint - 0.5 * cl.gap * n, foot_b = cl.midpoint + 0.5 * cl.gap * n;
    const auto off_line = [](const rays::Ray& r, const Vec3& x) {
      const Vec3 v = x - r.origin;
      return (v - r.direction * r.direction.dot(v)).norm();
    };
    perpendicular = std::max(perpendicular, std::min(off_line(a, foot_a) + off_line(b, foot_b), off_line(a, foot_b) + off_line(b, foot_a)));
    // the least-squares point of three noisy rays: the summed squared distance is stationary
    std::vector<rays::Ray> noisy = through;
    for (rays::Ray& r : noisy) r.direction = (r.direction + 0.01 * Vec3(rng.normal(), rng.normal(), rng.normal())).normalized();
    const rays::LeastSquares nl = rays::least_squares_point(noisy);
    const auto cost = [&](const Vec3& x) {
      double s = 0.0;
      for (const rays::Ray& r : noisy) s += std::pow(off_line(r, x), 2);
      return s;
    };
    const double h = 1e-5;
    for (int ax = 0; ax < 3; ++ax) {
      const Vec3 e = h * Vec3::Unit(ax);
      gradient = std::max(gradient, std::abs(cost(nl.point + e) - cost(nl.point - e)) / (2 * h));
    }
  }
  INFO("midpoint " << exact_mid << ", least squares " << exact_ls << ", agree " << agree << ", perpendicular " << perpendicular
                   << ", gradient " << gradient);
  CHECK(exact_mid < 1e-9);
  CHECK(exact_ls < 1e-9);
  CHECK(agree < 1e-9);
  CHECK(perpendicular < 1e-9);
  CHECK(gradient < 1e-8);
  // parallel rays determine no point
  const rays::Ray r0{Vec3::Zero(), Vec3::UnitZ()}, r1{Vec3::UnitX(), Vec3::UnitZ()};
  CHECK(rays::closest_point(r0, r1).parallel);
  CHECK_FALSE(rays::least_squares_point({r0, r1}).ok);
}

TEST_CASE("The tracker: drift as its documented draws, losses for good, the selection's centre", "[grasp]") {
  TrackerParams p;
  for (int i = 0; i < 4; ++i) p.features.push_back(i);
  p.drift = 2.0;
  p.border = 5.0;
  p.occluded = {Eigen::Vector4d(0, 0, 640, 40)};
  p.min_features = 2;
  const Tracker tracker(p, 640, 480);
  CameraImage img(4);
  const auto put = [&](int i, double u, double v, bool seen = true) {
    img[static_cast<std::size_t>(i)].value = {u, v, 0, 0};
    img[static_cast<std::size_t>(i)].visible = seen;
    img[static_cast<std::size_t>(i)].why = seen ? Visibility::seen : Visibility::outside;
  };
  for (int i = 0; i < 4; ++i) put(i, 300 + 10 * i, 200);
  Rng rng(3, Stream::tracker), mirror(3, Stream::tracker);
  TrackedSelection sel;
  tracker.update(img, 0, 0.0, rng, sel);
  // the first frame: no time has passed, the normals drawn but scaled by sqrt(0)
  for (int i = 0; i < 8; ++i) mirror.normal();
  CHECK(sel.alive == 4);
  CHECK(sel.centre.x() == Approx(315.0).epsilon(1e-15));
  tracker.update(img, 1, 0.25, rng, sel);
  for (int i = 0; i < 4; ++i) {
    const double du = mirror.normal(), dv = mirror.normal();
    CHECK(sel.tracks[static_cast<std::size_t>(i)].drift.x() == 2.0 * std::sqrt(0.25) * du);
    CHECK(sel.tracks[static_cast<std::size_t>(i)].drift.y() == 2.0 * std::sqrt(0.25) * dv);
  }
  // one leaves the image, one is hidden by the hand, one reaches the border
  put(0, 700, 200, false);
  put(1, 320, 20);
  put(2, 637, 300);
  tracker.update(img, 2, 0.5, rng, sel);
  CHECK(sel.tracks[0].lost == TrackLoss::outside);
  CHECK(sel.tracks[1].lost == TrackLoss::occluded);
  CHECK(sel.tracks[2].lost == TrackLoss::border);
  CHECK(sel.alive == 1);
  CHECK(sel.lost);  // fewer than min_features
  CHECK(sel.centre == sel.tracks[3].px);
  // back in view: still lost (the selection cannot be made again)
  for (int i = 0; i < 4; ++i) put(i, 300 + 10 * i, 200);
  tracker.update(img, 3, 0.75, rng, sel);
  CHECK(sel.alive == 1);
}

TEST_CASE("The tracker's random loss follows its rate", "[grasp]") {
  TrackerParams p;
  const int n = 2000;
  for (int i = 0; i < n; ++i) p.features.push_back(i);
  p.loss_rate = 0.5;  // 1/s
  p.min_features = 1;
  const Tracker tracker(p, 640, 480);
  CameraImage img(static_cast<std::size_t>(n));
  for (auto& f : img) f.value = {320, 240, 0, 0}, f.visible = true, f.why = Visibility::seen;
  Rng rng(5, Stream::tracker);
  TrackedSelection sel;
  for (int k = 0; k <= 60; ++k) tracker.update(img, k, k / 30.0, rng, sel);
  // after 2 s each track survives with exp(-1); binomial spread sqrt(n p (1 - p))
  const double p_live = std::exp(-1.0), sd = std::sqrt(n * p_live * (1 - p_live));
  INFO("alive " << sel.alive << ", expected " << n * p_live);
  CHECK(std::abs(sel.alive - n * p_live) < 4.0 * sd);
}

TEST_CASE("Objects: surfaces, features symmetric about the top, extents, capture", "[grasp]") {
  using namespace grasp;
  Object box{"b", "box", Shape::box, Vec3(0.06, 0.04, 0.05), Eigen::Vector2d(0.5, 0.1), 0.3, 0.2};
  const Pose pose = box.pose(0.02);
  CHECK(pose.translation().z() == Approx(0.045));
  CHECK(surface_height(box, pose, 0.5, 0.1) == Approx(0.07));
  CHECK(std::isinf(surface_height(box, pose, 0.6, 0.1)));
  for (const Object& o : {box, Object{"s", "sphere", Shape::sphere, Vec3::Constant(0.05), {}, 0.0, 0.1},
                          Object{"c", "bottle", Shape::cylinder, Vec3(0.05, 0.15, 0.05), {}, 0.7, 0.3}}) {
    const std::vector<Vec3> f = surface_features(o, 8);
    Vec3 mean = Vec3::Zero();
    for (const Vec3& x : f) mean += x;
    mean /= 8.0;
    CHECK(mean.head<2>().norm() < 1e-15);
    const Pose op = o.pose(0.0);
    for (const Vec3& x : f) {  // on the surface: the height at the feature's place is its own
      const Vec3 w = op * x;
      CHECK(surface_height(o, op, w.x(), w.y()) == Approx(w.z()).margin(1e-12));
    }
  }
  // a box turned by yaw: its extent along x is |a cos| + |b sin|
  CHECK(box.extent(Eigen::Vector2d(1, 0)) == Approx(0.06 * std::cos(0.3) + 0.04 * std::sin(0.3)));
  Hand h;
  Pose tcp = Pose::Identity();
  tcp.linear() = Eigen::AngleAxisd(M_PI, Vec3::UnitX()).toRotationMatrix();  // pointing down
  tcp.translation() = Vec3(0.5, 0.1, 0.03);
  CHECK(check_capture(h, tcp, box, pose).result == Capture::caught);
  tcp.translation().x() += 0.03;  // a fingertip over the box
  CHECK(check_capture(h, tcp, box, pose).result == Capture::missed);
  tcp.translation() = Vec3(0.5, 0.1, 0.06);  // above its middle
  CHECK(check_capture(h, tcp, box, pose).result == Capture::too_high);
  Object wide = box;
  wide.size.x() = 0.12;
  tcp.translation() = Vec3(0.5, 0.1, 0.03);
  CHECK(check_capture(h, tcp, wide, wide.pose(0.02)).result == Capture::too_wide);
  CHECK(holds(h, box, 9.81));
  Object heavy = box;
  heavy.mass = 2.0 * h.friction * h.grip_force / 9.81 * 1.01;
  CHECK_FALSE(holds(h, heavy, 9.81));
}

TEST_CASE("The contact's joint torques do the contact forces' virtual work", "[grasp]") {
  // the Panda through its dynamics, the hand pressed 2 mm into the table beside the box
  Model m = test::model_of("koch/grasp.yaml", {"robot.kinematic=false", "controller.inner.kv=[10, 10, 10, 10, 10, 10, 10]"});
  REQUIRE_FALSE(m.arm->kinematic());
  State s = initial_state(m);
  auto d = m.arm->make_data();
  Pose target = m.arm->frame_pose(*d, s.q, m.grasp.hand.frame) * m.grasp.hand.frame_T_tcp;
  target.linear() = Eigen::AngleAxisd(M_PI, Vec3::UnitX()).toRotationMatrix();
  target.translation() = Vec3(0.45, -0.1, -0.002);
  RobotModel::IkResidual res;
  REQUIRE(m.arm->inverse_kinematics(*d, m.grasp.hand.frame, target * m.grasp.hand.frame_T_tcp.inverse(), s.q, s.q, res));
  s.qd = JointVec::Constant(m.dof(), 0.01);
  update_world(m, s);
  REQUIRE(s.world.contact.force > 0.0);
  // tau_j = sum_i F_i . d p_i / d q_j, the points' derivatives by central differences
  const auto local = m.grasp.hand.contact_points();
  const double h = 1e-7;
  for (int j = 0; j < m.dof(); ++j) {
    JointVec qp = s.q, qm = s.q;
    qp[j] += h, qm[j] -= h;
    const Pose tp = m.arm->frame_pose(*d, qp, m.grasp.hand.frame) * m.grasp.hand.frame_T_tcp;
    const Pose tm = m.arm->frame_pose(*d, qm, m.grasp.hand.frame) * m.grasp.hand.frame_T_tcp;
    double work = 0.0;
    for (std::size_t i = 0; i < local.size(); ++i)
      work += s.world.contact.point_forces.col(static_cast<Eigen::Index>(i)).dot((tp * local[i] - tm * local[i]) / (2 * h));
    CHECK(s.tau_contact[j] == Approx(work).epsilon(1e-6).margin(1e-7));
  }
}

TEST_CASE("The guarded descent stops within a control period, the penetration within its bound", "[grasp]") {
  // noise-free force sensor, one contact stiffness and speed: the force crosses the threshold
  // at a penetration of at most (F - c v) / k (one point touching; more touch sooner) and the
  // hand moves on for at most one period T at v
  const double k = 2000.0, c = 20.0, v = 0.02, F = 3.0;
  const Scenario sc = test::shipped("koch/grasp.yaml", {"force_sensor.noise=0", "contact.stiffness=2000", "contact.damping=20"});
  const RunResult r = run(sc.model, 1 << 30, nullptr);
  const GraspMetrics& g = r.metrics.grasp;
  REQUIRE(g.success);
  const double T = 1.0 / 30.0, dt = sc.model.sim.dt;
  INFO("crossed " << g.t_force_cross << " s, stopped " << g.t_descent_end << " s, penetration " << g.penetration_max);
  CHECK(g.t_descent_end >= g.t_force_cross);
  CHECK(g.t_descent_end - g.t_force_cross <= T + dt);
  const double bound = std::max(0.0, (F - c * v) / k) + v * (T + dt);
  CHECK(g.penetration_max <= bound);
  // the palm's five points touch the box's flat top together: the crossing is at (F/5 - c v)/k,
  // the stop at most v T later
  CHECK(g.penetration_max >= std::max(0.0, (F / 5.0 - c * v) / k));
  // the force is in the trace
  const auto cols = csv_columns(sc.model);
  const auto has = [&](const char* n) {
    return std::any_of(cols.begin(), cols.end(), [&](const Column& col) { return col.name == n && col.unit == "N"; });
  };
  CHECK(has("force"));
  CHECK(has("force_true"));
}

TEST_CASE("The depth of the sideways move is exact on a free camera without errors", "[grasp]") {
  // a free body carrying the camera (its twist applied exactly: the move a pure translation)
  const std::string yaml = kFreeScene + R"(    - {name: center, do: center, gain: 3.0, until: {e_below: 0.5, updates: 3}}
    - {name: depth, do: lateral, baseline: 0.05, speed: 0.03}
simulation: {step: 0.001, duration: 10}
)";
  for (const char* rays_of : {"features", "centre"}) {
    const Scenario sc = scenario_from_text(yaml, "fixture.yaml", {std::string("controller.rays=") + rays_of});
    const RunResult r = run(sc.model, 1 << 30, nullptr);
    const GraspMetrics& g = r.metrics.grasp;
    REQUIRE(g.done);
    INFO(rays_of << ": initial estimate error " << g.est_error_initial);
    if (std::string(rays_of) == "features")
      CHECK(g.est_error_initial / 0.35 < 1e-9);  // the points' depths exact
    else
      CHECK(g.est_error_initial > 1e-6);  // the centre of several images is the image of no one point
  }
}

TEST_CASE("Koch's batch without noise, drift or loss: every trial grasped, the 3-D error below 1 mm", "[grasp]") {
  const std::vector<RunResult> rs = batch(kExact);
  REQUIRE(rs.size() == 20);
  for (std::size_t i = 0; i < rs.size(); ++i) {
    const GraspMetrics& g = rs[i].metrics.grasp;
    INFO("trial " << i + 1 << ": " << g.reason);
    CHECK(g.success);
    CHECK(g.error_3d < 1e-3);
    CHECK(g.est_error_final < 1e-9);
  }
}

TEST_CASE("Koch's batch with the default errors: the estimate error ends below where it began", "[grasp]") {
  const std::vector<RunResult> rs = batch({});
  REQUIRE(rs.size() == 20);
  int successes = 0;
  for (std::size_t i = 0; i < rs.size(); ++i) {
    const GraspMetrics& g = rs[i].metrics.grasp;
    if (!g.success) continue;
    ++successes;
    INFO("trial " << i + 1 << ": initial " << g.est_error_initial << " m, final " << g.est_error_final << " m");
    CHECK(g.est_error_final < g.est_error_initial);
  }
  CHECK(successes > 0);
}

TEST_CASE("A 15 cm initial depth error is recovered by the approach (Koch's trial 16)", "[grasp]") {
  const RunResult r = run(test::model_of("koch/recovery.yaml"), 1 << 30, nullptr);
  const GraspMetrics& g = r.metrics.grasp;
  INFO("initial " << g.est_error_initial << " m, final " << g.est_error_final << " m");
  CHECK(g.est_error_initial > 0.12);
  CHECK(g.est_error_final < 0.005);
  CHECK(g.success);
}

TEST_CASE("Failure modes come from their causes", "[grasp]") {
  // the inverse kinematics seeded far from the arm: its answer on another branch, the joints
  // swing, the features leave the image: "features lost", a stop with the reason, not a crash
  const Model lost = test::model_of("koch/failures/features_lost.yaml");
  const RunResult r = run(lost, 1 << 30, nullptr);
  CHECK(r.failed);
  CHECK(r.metrics.grasp.failure == GraspFailure::features_lost);
  CHECK_FALSE(r.metrics.grasp.success);
  CHECK(r.metrics.grasp.max_excursion > 1.0);
  CHECK_THAT(r.message, Catch::Contains("features lost") && Catch::Contains("inverse-kinematics excursion"));
  // the swing toward the far solution within the joints' speed limits
  double worst = 0.0;
  run(lost, 1, [&](const State& st) {
    for (int i = 0; i < st.dof(); ++i) worst = std::max(worst, std::abs(st.qd[i]) / lost.arm->joint_limits(i).velocity);
  });
  CHECK(worst > 0.5);
  CHECK(worst <= 1.0 + 1e-12);
  // seeded from the arm itself, the same scene is grasped
  const RunResult fine = run(test::model_of("koch/failures/features_lost.yaml", {"controller.ik_seed=current"}), 1 << 30, nullptr);
  CHECK(fine.metrics.grasp.success);
  CHECK(fine.metrics.grasp.max_excursion < 0.2);
  const auto outcome = [](const std::string& file) { return run(test::model_of(file), 1 << 30, nullptr).metrics.grasp; };
  const GraspMetrics o = outcome("koch/failures/orientation.yaml");
  CHECK(o.failure == GraspFailure::orientation);
  CHECK(o.capture.width > 0.08);
  CHECK(outcome("koch/failures/slipped.yaml").failure == GraspFailure::slipped);
  const GraspMetrics w = outcome("koch/failures/wrong_estimate.yaml");
  CHECK(w.failure == GraspFailure::wrong_estimate);
  CHECK(w.est_error_final > 0.05);
}

TEST_CASE("A phase's guard holds only at its consecutive updates", "[grasp]") {
  // noise-free, the centering's error falls monotonically below its bound: asking for k more
  // updates below it ends the phase k periods later
  const auto centred_at = [](long updates) {
    std::vector<std::string> sets = kExact;
    sets.push_back("controller.phases.0.until.updates=" + std::to_string(updates));
    double t_end = -1.0;
    run(test::model_of("koch/grasp.yaml", sets), 1, [&](const State& st) {
      if (t_end < 0 && st.phases.phase == 1) t_end = st.t;
    });
    return t_end;
  };
  const double t1 = centred_at(1), t5 = centred_at(5);
  INFO("1 update: " << t1 << " s, 5 updates: " << t5 << " s");
  CHECK(t5 - t1 == Approx(4.0 / 30.0).margin(1.5e-3));
}

TEST_CASE("Phase limits fail the run with their reason", "[grasp]") {
  // a descent limited to 1 cm of travel feels nothing
  const std::vector<std::string> sets = {"controller.phases.3.max_travel=0.01"};
  const RunResult r = run(test::model_of("koch/grasp.yaml", sets), 1 << 30, nullptr);
  CHECK(r.failed);
  CHECK(r.metrics.grasp.failure == GraspFailure::no_contact);
  CHECK_THAT(r.message, Catch::Contains("phase descend travelled its limit of 0.01 m"));
  // a centering that must reach 0.01 px in 0.5 s times out
  const RunResult t = run(test::model_of("koch/grasp.yaml", {"controller.phases.0.until.e_below=0.01", "controller.phases.0.timeout=0.5"}),
                          1 << 30, nullptr);
  CHECK(t.failed);
  CHECK(t.metrics.grasp.failure == GraspFailure::features_lost);  // grasp.yaml's on_limit for the centering
  CHECK_THAT(t.message, Catch::Contains("phase center timed out after 0.5 s"));
}

TEST_CASE("Grasping bad input: one line naming the file, line and key", "[grasp]") {
  const std::string base = kFreeScene + "    - {name: center, do: center, until: {e_below: 1}}\n";
  REQUIRE(test::error_of(base).empty());
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"controller.phases.0.do=dance"}, "controller.phases[0].do: expected one of center, lateral, approach, move, gripper"},
      {{"controller.phases.0.until={}"}, "controller.phases[0].until: missing: what ends the phase"},
      {{"controller.phases.0.name=a-b"}, "controller.phases[0].name: expected a name"},
      {{"controller.phases=[]"}, "controller.phases: expected a list of phases"},
      {{"controller.rays=corners"}, "controller.rays: expected one of features, centre"},
      {{"controller.phases.0.on_limit=bored"}, "controller.phases[0].on_limit: expected one of features_lost"},
      {{"tracker.object=cup"}, "tracker.object: no object 'cup'"},
      {{"tracker.camera=nose"}, "tracker.camera: no camera 'nose'"},
      {{"tracker.occluded=[[10, 10, 5, 20]]"}, "tracker.occluded[0]: expected u1 > u0 and v1 > v0"},
      {{"tracker.min_features=9"}, "tracker.min_features: expected a whole number in [1, 8]"},
      {{"tracker.jumps=[{time: 2, shift: [1, 0]}, {time: 1, shift: [1, 0]}]"}, "tracker.jumps[1].time: expected the jumps in time order"},
      {{"objects.0.shape=sphere"}, "objects[0].size: a sphere's size is [d, d, d]"},
      {{"objects.0.features=7"}, "objects[0].features: expected an even count"},
      {{"objects.0.name=box", "objects=[{name: box}, {name: box}]"}, "objects[1].name: a second object 'box'"},
      {{"hand.frame=wrist"}, "hand.frame: no frame 'wrist' in the robot"},
      {{"controller.ik_seed=nearest"}, "controller.ik_seed: expected one of current"},
      {{"trajectory.type=traj1"}, "trajectory: a phases law's goal is its phases, not a trajectory"},
  };
  for (const auto& [sets, want] : cases) {
    const std::string e = test::error_of(base, sets);
    INFO(sets.front() << " => " << e);
    CHECK_THAT(e, Catch::Contains(want));
    CHECK(e.find('\n') == std::string::npos);
    CHECK((e.rfind("fixture.yaml:", 0) == 0 || e.rfind("--set ", 0) == 0));
  }
  // a grasping scene without its hand, a tracker-less phases law
  std::string no_hand = base;
  no_hand.replace(no_hand.find("hand: {frame: body}\n"), 20, "");
  CHECK_THAT(test::error_of(no_hand), Catch::Contains("hand: missing: a grasping scene needs the hand"));
  CHECK_THAT(test::error_of("robot: {type: scara, kinematic: true}\n"), Catch::Contains("robot.kinematic: the thesis SCARA runs through its dynamics"));
  // an unreachable start pose: the inverse kinematics' residual named
  try {
    test::shipped("koch/grasp.yaml", {"initial.camera_pose.position=[3, 0, 0.3]"});
    FAIL("an unreachable start pose loaded");
  } catch (const cfg::ConfigError& e) {
    CHECK_THAT(e.what(), Catch::Contains("grasp.yaml:") && Catch::Contains("initial.camera_pose: unreachable: the inverse kinematics from the seed ends"));
  }
}

}  // namespace vservo
