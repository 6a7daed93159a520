// The velocity laws and the inner joint loop (sim/control/): the inner loop's arithmetic,
// saturation and anti-windup by hand, its gravity feed-forward against the RNE; the joint law
// by hand; the Cartesian law on the PUMA 560 (J qd_ref = v_ref, feed-forward, the closed
// loop's exponential decay) and on the free body.

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "io/robot_description.hpp"
#include "sim/control/cartesian_velocity.hpp"
#include "sim/control/inner_loop.hpp"
#include "sim/control/joint_velocity.hpp"
#include "sim/robot/free_body.hpp"

using namespace vservo;

namespace {

std::shared_ptr<const KdlChainRobot> puma() {
  return load_urdf_robot(std::string(VSERVO_SOURCE_DIR) + "/configs/puma560.urdf");
}

// Every joint measured by its sensor, at (q, qd); the reference (q_des, qd_des).
Observation observe(const JointVec& q_des, const JointVec& qd_des, const JointVec& q,
                    const JointVec& qd) {
  Observation o;
  o.ref.q = q_des, o.ref.qd = qd_des;
  o.q_img = q, o.q_des_img = q_des, o.q_sens = q, o.qd_sens = qd, o.qd_vel = qd;
  o.source.fill(Source::sensor);
  return o;
}

using Vec6 = Eigen::Matrix<double, 6, 1>;

// The task error by a path of its own: the orientation's rotation vector from a quaternion.
Vec6 pose_error(const Pose& T_des, const Pose& T) {
  const Eigen::Quaterniond e(T_des.linear() * T.linear().transpose());
  const double s = e.vec().norm();
  const double sgn = e.w() < 0 ? -1.0 : 1.0;  // the angle in [0, pi]
  Vec6 err;
  err.head<3>() = T_des.translation() - T.translation();
  err.tail<3>() = s == 0 ? Vec3::Zero() : Vec3(2.0 * std::atan2(s, std::abs(e.w())) * sgn / s * e.vec());
  return err;
}

const JointVec kQ = joints(0.3, -0.6, 0.4, 0.5, 0.7, -0.2);  // a PUMA pose far from singular

double smallest_singular_value(const FrameJacobian& J, int rows) {
  return Eigen::JacobiSVD<Eigen::MatrixXd>(J.topRows(rows)).singularValues().minCoeff();
}

}  // namespace

TEST_CASE("inner loop PI with saturation and anti-windup by hand", "[laws]") {
  const InnerLoop c{joints(10.0, 20.0), joints(100.0, 200.0), false};
  ControlMemory mem;
  mem.qd_ref = joints(1.0, -0.5);
  mem.integral = joints(0.1, -0.2);
  const JointVec q = joints(0.0, 0.0), qd = joints(0.5, 0.0);
  const double dt = 0.01;
  Limits lim;  // torque limits off
  ControlMemory free = mem;
  inner_loop(c, nullptr, nullptr, lim, dt, q, qd, free);
  // e_v = (0.5, -0.5); integral = (0.105, -0.205);
  // tau = (10 * 0.5 + 100 * 0.105, 20 * -0.5 + 200 * -0.205) = (15.5, -51)
  // Tolerances: a few roundings of numbers <= 51: 1e-13.
  CHECK(free.integral[0] == Approx(0.105).margin(1e-15));
  CHECK(free.integral[1] == Approx(-0.205).margin(1e-15));
  CHECK(free.tau_cmd[0] == Approx(15.5).margin(1e-13));
  CHECK(free.tau_cmd[1] == Approx(-51.0).margin(1e-13));
  CHECK(free.tau == free.tau_cmd);

  lim.torque_enabled = true;
  lim.torque = joints(100.0, 40.0);  // joint 2's -51 saturates
  inner_loop(c, nullptr, nullptr, lim, dt, q, qd, mem);
  CHECK(mem.integral[0] == Approx(0.105).margin(1e-15));
  CHECK(mem.integral[1] == -0.2);  // frozen: not integrated while saturated
  CHECK(mem.tau_cmd[0] == Approx(15.5).margin(1e-13));
  CHECK(mem.tau_cmd[1] == Approx(-50.0).margin(1e-13));  // -10 + 200 * -0.2
  CHECK(mem.tau[0] == mem.tau_cmd[0]);
  CHECK(mem.tau[1] == -40.0);
  // Saturated for 100 more steps with the same error: the integral does not move.
  for (int k = 0; k < 100; ++k) inner_loop(c, nullptr, nullptr, lim, dt, q, qd, mem);
  CHECK(mem.integral[1] == -0.2);
  CHECK(mem.integral[0] == Approx(0.105 + 100 * 0.005).margin(1e-13));  // 101 steps of 0.005
}

namespace {

// The potential energy U(q) = -sum_s m_s g . c_s(q), c_s the COM of segment s in the world
// (KDL keeps a segment's inertia in its tip frame, the robot's frame s): forward kinematics
// only, no dynamics code.
double potential(const KdlChainRobot& r, RobotData& d, const JointVec& q) {
  double U = 0.0;
  for (unsigned s = 0; s < r.chain().getNrOfSegments(); ++s) {
    const KDL::RigidBodyInertia& I = r.chain().getSegment(s).getInertia();
    const Vec3 c(I.getCOG().x(), I.getCOG().y(), I.getCOG().z());
    U -= I.getMass() * r.gravity().dot(r.frame_pose(d, q, static_cast<int>(s)) * c);
  }
  return U;
}

}  // namespace

TEST_CASE("inner loop gravity feed-forward equals inverse_dynamics(q 0 0) and dU/dq", "[laws]") {
  const auto robot = puma();
  auto d = robot->make_data();
  const InnerLoop c{JointVec::Constant(6, 50.0), JointVec::Zero(6), true};
  std::mt19937_64 rng(20240612ULL);
  std::uniform_real_distribution<double> u(-2.5, 2.5);
  double worst_rne = 0.0, worst_grad = 0.0;
  for (int k = 0; k < 100; ++k) {
    JointVec q(6);
    for (int i = 0; i < 6; ++i) q[i] = u(rng);
    ControlMemory mem;
    mem.qd_ref = JointVec::Zero(6);
    inner_loop(c, robot.get(), d.get(), Limits{}, 1e-3, q, JointVec::Zero(6), mem);
    const JointVec rne = robot->inverse_dynamics(*d, q, JointVec::Zero(6), JointVec::Zero(6));
    worst_rne = std::max(worst_rne, (mem.tau_cmd - rne).norm());
    const double h = 1e-6;  // rad
    JointVec grad(6);
    for (int i = 0; i < 6; ++i) {
      JointVec qp = q, qm = q;
      qp[i] += h, qm[i] -= h;
      grad[i] = (potential(*robot, *d, qp) - potential(*robot, *d, qm)) / (2 * h);
    }
    worst_grad = std::max(worst_grad, (mem.tau_cmd - grad).norm());
  }
  // RNE: KDL's gravity term and its RNE are two computations of the same sums of 10-100 N m
  // terms; rounding 1e-13 (measured 0: this KDL's ChainDynParam gravity runs the RNE itself,
  // hence the gradient too). Central difference: truncation h^2 U''' / 6 ~ 1e-11, rounding
  // eps |U| / h ~ 1e-16 * 100 J / 1e-6 = 1e-8 N m; tolerance 1e-6 (measured in the INFO).
  INFO("largest |g - RNE(q, 0, 0)| = " << worst_rne << " N m, |g - dU/dq| = " << worst_grad << " N m");
  CHECK(worst_rne < 1e-11);
  CHECK(worst_grad < 1e-6);
}

TEST_CASE("joint velocity law by hand: camera and sensor errors and the clamp", "[laws]") {
  const JointVec q_des = joints(1.0, 2.0, 0.1), qd_des = joints(0.5, -0.25, 0.02);
  Observation o = observe(q_des, qd_des, joints(0.9, 2.5, 0.08), joints(0.4, 0.0, 0.01));
  o.source[0] = Source::camera;  // joint 1 from the images, which disagree with the sensor
  o.q_img[0] = 0.8, o.q_des_img[0] = 1.1, o.qd_vel[0] = 0.3;
  JointVelocityParams p{joints(2.0, 3.0, 4.0), joints(10.0, 1.0, 10.0), true};
  ControlMemory mem;
  JointVelocityLaw(p).control(o, 1e-3, mem);
  // e = (1.1 - 0.8, 2 - 2.5, 0.1 - 0.08) = (0.3, -0.5, 0.02); edot = (0.5 - 0.3, -0.25, 0.01);
  // qd_ref = (0.5 + 0.6, -0.25 - 1.5 -> clamped to -1, 0.02 + 0.08). One rounding each: 1e-15.
  CHECK(mem.e[0] == Approx(0.3).margin(1e-15));
  CHECK(mem.e[1] == Approx(-0.5).margin(1e-15));
  CHECK(mem.e[2] == Approx(0.02).margin(1e-15));
  CHECK(mem.edot[0] == Approx(0.2).margin(1e-15));
  CHECK(mem.edot[1] == Approx(-0.25).margin(1e-15));
  CHECK(mem.edot[2] == Approx(0.01).margin(1e-15));
  CHECK(mem.qd_ref[0] == Approx(1.1).margin(1e-15));
  CHECK(mem.qd_ref[1] == -1.0);
  CHECK(mem.qd_ref[2] == Approx(0.1).margin(1e-15));

  p.feed_forward = false;
  p.max_velocity = JointVec();  // no bound
  JointVelocityLaw(p).control(o, 1e-3, mem);
  CHECK(mem.qd_ref[0] == Approx(0.6).margin(1e-15));
  CHECK(mem.qd_ref[1] == Approx(-1.5).margin(1e-15));
  CHECK(mem.qd_ref[2] == Approx(0.08).margin(1e-15));
}

TEST_CASE("Cartesian law on the PUMA 560: J qd_ref equals v_ref for the pose task", "[laws]") {
  const auto robot = puma();
  const int tool = robot->frame_index("tool");
  REQUIRE(tool >= 0);
  auto d = robot->make_data();
  const JointVec q_des = kQ + joints(0.05, -0.04, 0.03, -0.06, 0.02, 0.05);
  const JointVec qd_des = joints(0.2, -0.1, 0.3, 0.4, -0.2, 0.1);
  REQUIRE(smallest_singular_value(robot->frame_jacobian(*d, kQ, tool), 6) > 0.05);
  const double lambda = 3.0;
  const CartesianVelocityLaw law(robot, {tool, CartesianTask::pose, lambda, 0.0, true});
  ControlMemory mem;
  law.control(observe(q_des, qd_des, kQ, JointVec::Zero(6)), 1e-3, mem);
  const Vec6 v_ref = robot->frame_jacobian(*d, q_des, tool) * qd_des +
                     lambda * pose_error(robot->frame_pose(*d, q_des, tool), robot->frame_pose(*d, kQ, tool));
  const Vec6 v = robot->frame_jacobian(*d, kQ, tool) * mem.qd_ref;
  // a 6 x 6 solve with cond(J) < 100 (sigma_min > 0.05) on |v| ~ 1: 1e-13 (measured 2e-16)
  INFO("|J qd_ref - v_ref| = " << (v - v_ref).norm() << ", |v_ref| = " << v_ref.norm());
  CHECK((v - v_ref).norm() < 1e-10);
  CHECK(mem.e == q_des - kQ);  // the joint error, logged

  // damping -> 0 tends to the pseudo-inverse: the damped solve's bias is ~ (d / sigma)^2
  const CartesianVelocityLaw damped(robot, {tool, CartesianTask::pose, lambda, 1e-6, true});
  ControlMemory mem_d;
  damped.control(observe(q_des, qd_des, kQ, JointVec::Zero(6)), 1e-3, mem_d);
  CHECK((mem_d.qd_ref - mem.qd_ref).norm() < 1e-8);
}

TEST_CASE("Cartesian law on the 3-joint locked PUMA: J qd_ref equals v_ref for the position task", "[laws]") {
  const auto robot = puma()->locked({{3, 0.5}, {4, 0.7}, {5, -0.2}});
  REQUIRE(robot->dof() == 3);
  const int tool = robot->frame_index("tool");
  auto d = robot->make_data();
  const JointVec q = kQ.head(3), q_des = q + joints(0.05, -0.04, 0.03), qd_des = joints(0.2, -0.1, 0.3);
  REQUIRE(smallest_singular_value(robot->frame_jacobian(*d, q, tool), 3) > 0.05);
  const double lambda = 3.0;
  const CartesianVelocityLaw law(robot, {tool, CartesianTask::position, lambda, 0.0, true});
  ControlMemory mem;
  law.control(observe(q_des, qd_des, q, JointVec::Zero(3)), 1e-3, mem);
  const Vec3 v_ref = (robot->frame_jacobian(*d, q_des, tool) * qd_des).head<3>() +
                     lambda * (robot->frame_pose(*d, q_des, tool).translation() -
                               robot->frame_pose(*d, q, tool).translation());
  const Vec3 v = (robot->frame_jacobian(*d, q, tool) * mem.qd_ref).head<3>();
  // a 3 x 3 solve, cond(J) < 20: rounding 1e-14 (measured below 1e-16)
  INFO("|J qd_ref - v_ref| = " << (v - v_ref).norm());
  CHECK((v - v_ref).norm() < 1e-10);
}

TEST_CASE("Cartesian law feed-forward: at q = q_des it returns qd_des", "[laws]") {
  const auto robot = puma();
  const int tool = robot->frame_index("tool");
  const JointVec qd_des = joints(0.2, -0.1, 0.3, 0.4, -0.2, 0.1);
  const CartesianVelocityLaw law(robot, {tool, CartesianTask::pose, 5.0, 0.0, true});
  ControlMemory mem;
  law.control(observe(kQ, qd_des, kQ, JointVec::Zero(6)), 1e-3, mem);
  // err = 0 exactly (same pose twice); J^-1 J qd_des: cond(J) eps |qd| ~ 1e-14 (measured 1e-16)
  INFO("|qd_ref - qd_des| = " << (mem.qd_ref - qd_des).norm());
  CHECK((mem.qd_ref - qd_des).norm() < 1e-10);
}

TEST_CASE("Cartesian law closed loop on the PUMA: the task error decays as exp(-lambda t)", "[laws]") {
  const auto robot = puma();
  const int tool = robot->frame_index("tool");
  auto d = robot->make_data();
  const double lambda = 2.0, dt = 1e-3, T = 1.0;
  const int steps = static_cast<int>(std::lround(T / dt));
  const CartesianVelocityLaw law(robot, {tool, CartesianTask::pose, lambda, 0.0, true});
  const JointVec q_des = kQ, zero = JointVec::Zero(6);
  JointVec q = kQ + joints(0.04, -0.03, 0.05, -0.05, 0.04, 0.03);
  const Pose T_des = robot->frame_pose(*d, q_des, tool);
  const Vec6 e0 = pose_error(T_des, robot->frame_pose(*d, q, tool));
  ControlMemory mem;
  for (int k = 0; k < steps; ++k) {
    law.control(observe(q_des, zero, q, zero), dt, mem);
    q += dt * mem.qd_ref;  // a kinematic arm, explicit Euler
  }
  const Vec6 e = pose_error(T_des, robot->frame_pose(*d, q, tool));
  const double rp = e.head<3>().norm() / e0.head<3>().norm();
  const double rw = e.tail<3>().norm() / e0.tail<3>().norm();
  const double expected = std::exp(-lambda * T);
  // Euler: J dq = lambda dt err exactly, so to first order err <- (1 - lambda dt) err, and
  // (1 - lambda dt)^N = exp(-lambda T) (1 - lambda^2 T dt / 2 + ...): -2e-3 relative (measured
  // -2.0e-3 for both). The kinematics' curvature adds O(|dq|^2) a step, relative to the
  // error lambda^2 dt^2 |e| |d2p/dq2| / sigma^2, over the run <= lambda^2 T dt |e0| ~ 2e-4 with
  // |e0| ~ 0.05 (measured 1.5e-5 position, 7e-6 orientation against (1 - lambda dt)^N).
  const double euler = std::pow(1.0 - lambda * dt, steps);
  INFO("position ratio / exp(-lambda T) - 1 = " << rp / expected - 1.0 << ", orientation "
       << rw / expected - 1.0 << "; against (1 - lambda dt)^N: " << rp / euler - 1.0 << ", "
       << rw / euler - 1.0);
  CHECK(std::abs(rp / euler - 1.0) < 2e-4);
  CHECK(std::abs(rw / euler - 1.0) < 2e-4);
  CHECK(std::abs(rp / expected - 1.0) < lambda * lambda * T * dt / 2 + 2e-4);
  CHECK(std::abs(rw / expected - 1.0) < lambda * lambda * T * dt / 2 + 2e-4);
}

TEST_CASE("Cartesian law drives the free body to its reference as exp(-lambda t)", "[laws]") {
  const auto body = std::make_shared<const FreeBody>();
  auto d = body->make_data();
  const double lambda = 2.0, dt = 1e-3, T = 1.5;
  const int steps = static_cast<int>(std::lround(T / dt));
  const CartesianVelocityLaw law(body, {0, CartesianTask::pose, lambda, 0.0, true});
  JointVec q_des(6), q(6);
  q_des << 0.2, -0.1, 0.5, Vec3(0.3, -0.8, 1.2);
  q << 0.5, 0.3, 0.2, Vec3(-0.4, 0.2, 0.9);  // 0.58 m and 1.2 rad away
  const JointVec zero = JointVec::Zero(6);
  const Pose T_des = body->frame_pose(*d, q_des, 0);
  const Vec6 e0 = pose_error(T_des, body->frame_pose(*d, q, 0));
  ControlMemory mem;
  for (int k = 0; k < steps; ++k) {
    law.control(observe(q_des, zero, q, zero), dt, mem);
    q = body->integrate(q, mem.qd_ref, dt);
  }
  const Vec6 e = pose_error(T_des, body->frame_pose(*d, q, 0));
  const double rp = e.head<3>().norm() / e0.head<3>().norm();
  const double rw = e.tail<3>().norm() / e0.tail<3>().norm();
  const double euler = std::pow(1.0 - lambda * dt, steps), expected = std::exp(-lambda * T);
  // J = I: the world angular velocity lambda theta u is held over the step (a rotation about
  // the error's own axis), so theta <- (1 - lambda dt) theta exactly: rw = (1 - lambda dt)^N to
  // rounding (measured 4e-14). The origin moves by V(w dt) v dt, v = lambda e: V's B term turns
  // e (across it: O(dt^4) in its norm a step), its C term (w dt)^2 / 6 shortens it by a further
  // lambda dt (w dt)^2 / 6 relative, over the run <= lambda w0^2 T dt^2 / 6 = 3e-6 with w0 =
  // lambda theta0 = 2.4 rad/s (measured 4.8e-7). Both ratios are exp(-lambda T) (1 - lambda^2 T
  // dt / 2 + ...): -3e-3 relative (measured -3.0e-3).
  INFO("position ratio / (1 - lambda dt)^N - 1 = " << rp / euler - 1.0 << ", orientation "
       << rw / euler - 1.0 << "; against exp(-lambda T): " << rp / expected - 1.0 << ", "
       << rw / expected - 1.0);
  CHECK(std::abs(rw / euler - 1.0) < 1e-11);
  CHECK(std::abs(rp / euler - 1.0) < 1e-5);
  CHECK(std::abs(rp / expected - 1.0) < lambda * lambda * T * dt);
  CHECK(std::abs(rw / expected - 1.0) < lambda * lambda * T * dt);
}

TEST_CASE("computed-torque inner loop: each joint's velocity error decays alone, as (1 - kv dt)^k", "[laws]") {
  // The nominal robot is the true one: M a + b through the forward dynamics gives qdd = a
  // exactly, so with ki = 0 each joint's error shrinks by (1 - kv dt) a semi-implicit Euler
  // step whatever the coupling, gravity and Coriolis forces of the arm.
  const auto robot = puma();
  auto d = robot->make_data();
  InnerLoop in;
  in.type = InnerLoopType::computed_torque;
  in.kv = JointVec::Constant(6, 20.0);
  in.ki = JointVec::Zero(6);
  const Limits lim;
  const double dt = 1e-4;
  JointVec q = kQ, qd = JointVec::Zero(6);
  ControlMemory mem;
  mem.qd_ref = joints(0.2, -0.1, 0.15, 0.3, -0.25, 0.4);
  const JointVec e0 = mem.qd_ref - qd;
  const int steps = 2000;
  for (int k = 0; k < steps; ++k) {
    inner_loop(in, robot.get(), d.get(), lim, dt, q, qd, mem);
    qd += dt * robot->forward_dynamics(*d, q, qd, mem.tau);
    q += dt * qd;
  }
  const double ratio = std::pow(1.0 - 20.0 * dt, steps);
  for (int i = 0; i < 6; ++i) {
    INFO("joint " << i + 1);
    CHECK((mem.qd_ref[i] - qd[i]) / e0[i] == Approx(ratio).epsilon(1e-9));
  }
}
