// The KDL serial-chain backend (sim/robot/kdl_chain.hpp) and the shipped URDFs: the thesis
// SCARA against its analytic model, the PUMA 560 and the Panda against energy conservation,
// the RNE against the mass-matrix path, Jacobians against finite differences, the PUMA's
// URDF against its DH table, and its gravity against a potential-energy gradient.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

#include <sys/stat.h>

#include "io/robot_description.hpp"
#include "sim/dynamics.hpp"
#include "sim/kinematics.hpp"
#include "sim/robot/kdl_chain.hpp"
#include "sim/robot/kinematic_arm.hpp"

#include "support.hpp"

using vservo::JointMat;
using vservo::JointVec;
using vservo::KdlChainRobot;
using vservo::Pose;
using vservo::Robot;
using vservo::Vec3;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr unsigned long long kSeed = 20240611ULL;

std::string config(const std::string& name) {
  return std::string(VSERVO_SOURCE_DIR) + "/configs/" + name;
}

std::shared_ptr<const KdlChainRobot> shipped(const std::string& name,
                                              const Eigen::Vector3d& g = Eigen::Vector3d(0, 0, -9.81)) {
  return vservo::load_urdf_robot(config(name), {}, g);
}

// The same chain and gravity, no friction.
std::shared_ptr<const KdlChainRobot> frictionless(const KdlChainRobot& r) {
  std::vector<vservo::JointLimits> limits;
  for (int i = 0; i < r.dof(); ++i) limits.push_back(r.joint_limits(i));
  return std::make_shared<const KdlChainRobot>(r.chain(), limits, std::vector<double>{}, r.gravity());
}

template <class A, class B>
double rel(const A& a, const B& b) {
  return (a - b).norm() / std::max(b.norm(), 1e-300);
}

// Uniform in the joint limits (clipped to +-pi where a joint has none).
JointVec random_q(const vservo::RobotModel& r, std::mt19937_64& rng) {
  JointVec q(r.dof());
  for (int i = 0; i < r.dof(); ++i) {
    const auto l = r.joint_limits(i);
    std::uniform_real_distribution<double> u(std::max(l.lower, -kPi), std::min(l.upper, kPi));
    q[i] = u(rng);
  }
  return q;
}

JointVec random_vec(int n, double max, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-max, max);
  JointVec v(n);
  for (int i = 0; i < n; ++i) v[i] = u(rng);
  return v;
}

Vec3 scara_q(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> ua(-kPi, kPi), u3(0.0, 0.2);  // the stroke
  return Vec3(ua(rng), ua(rng), u3(rng));
}

}  // namespace

TEST_CASE("KDL SCARA from configs/scara.urdf equals the analytic thin-rod model", "[robot][kdl]") {
  const auto urdf = shipped("scara.urdf");
  const auto kdl = frictionless(*urdf);
  Robot r;  // the URDF's numbers are these defaults
  r.friction_enabled = false;
  REQUIRE(kdl->dof() == 3);
  CHECK(kdl->joint_kind(2) == vservo::JointKind::prismatic);
  auto d = kdl->make_data();
  std::mt19937_64 rng(kSeed);
  std::uniform_real_distribution<double> uw(-6.0, 6.0), uv(-1.5, 1.5), ut(-300.0, 300.0);
  double worst_m = 0.0, worst_b = 0.0, worst_fd = 0.0, worst_fd_friction = 0.0;
  Robot rf = r;
  rf.friction_enabled = true;
  for (int k = 0; k < 1000; ++k) {
    const Vec3 q = scara_q(rng), qd(uw(rng), uw(rng), uv(rng)), tau(ut(rng), ut(rng), ut(rng));
    worst_m = std::max(worst_m, rel(kdl->mass_matrix(*d, q), vservo::mass_matrix(r, q)));
    worst_b = std::max(worst_b, rel(kdl->bias_forces(*d, q, qd), vservo::bias_forces(r, q, qd)));
    worst_fd = std::max(worst_fd, rel(kdl->forward_dynamics(*d, q, qd, tau),
                                      vservo::forward_dynamics(r, q, qd, tau)));
    worst_fd_friction = std::max(worst_fd_friction, rel(urdf->forward_dynamics(*d, q, qd, tau),
                                                        vservo::forward_dynamics(rf, q, qd, tau)));
  }
  // Both are exact in their own arithmetic: what is left is rounding (M's entries are sums of
  // terms ~1 kg m^2 over ~20 flops, 1e-15), far below 1e-10; M's condition number (at most
  // 42 for the heavy set, from its eigenvalues over q2) bounds what the solve adds.
  INFO("max relative difference: M " << worst_m << ", bias " << worst_b << ", qdd " << worst_fd
                                     << ", qdd with friction " << worst_fd_friction);
  CHECK(worst_m < 1e-10);
  CHECK(worst_b < 1e-10);
  CHECK(worst_fd < 1e-10);
  CHECK(worst_fd_friction < 1e-10);
}

TEST_CASE("KDL SCARA friction and limits come from the URDF", "[robot][kdl]") {
  const auto kdl = shipped("scara.urdf");
  Robot r;  // friction on: b = 0.15, 0.15, 2.5
  std::mt19937_64 rng(kSeed + 1);
  for (int k = 0; k < 100; ++k) {
    Vec3 qd = random_vec(3, 5.0, rng);
    qd[k % 3] = 0.0;  // sgn 0 = 0
    CHECK((kdl->friction_forces(qd) - JointVec(vservo::friction_forces(r, qd))).norm() == 0.0);
  }
  CHECK(kdl->joint_limits(2).lower == r.q3_min);
  CHECK(kdl->joint_limits(2).upper == r.q3_max);
  CHECK(std::isinf(kdl->joint_limits(0).upper));  // continuous
}

TEST_CASE("KDL SCARA tool Jacobian equals the analytic one", "[robot][kdl]") {
  const auto kdl = shipped("scara.urdf");
  auto d = kdl->make_data();
  const Robot r;
  const int tool = static_cast<int>(kdl->frame_names().size()) - 1;
  std::mt19937_64 rng(kSeed + 2);
  for (int k = 0; k < 100; ++k) {
    const Vec3 q = scara_q(rng);
    const auto J = kdl->frame_jacobian(*d, q, tool);
    // Rounding of sums of ~1 m terms.
    CHECK((J.topRows<3>() - vservo::jacobian(r, q)).norm() < 1e-14);
    CHECK((kdl->frame_pose(*d, q, tool).translation() - vservo::forward_kinematics(r, q).O3).norm() < 1e-14);
    // Both revolute axes point along +-z, the slide turns nothing.
    CHECK((J.bottomRows<3>().col(0) - Eigen::Vector3d(0, 0, 1)).norm() < 1e-15);
    CHECK((J.bottomRows<3>().col(1) - Eigen::Vector3d(0, 0, -1)).norm() < 1e-15);
    CHECK(J.bottomRows<3>().col(2).norm() < 1e-15);
  }
}

namespace {

// Zero torque, no friction, no gravity: RK4 over forward_dynamics; returns the largest
// |T(t) - T(0)| / T(0) over `duration`.
double energy_drift(const KdlChainRobot& robot, const JointVec& q0, const JointVec& qd0, double dt,
                    double duration) {
  auto d = robot.make_data();
  const int n = robot.dof();
  const JointVec zero = JointVec::Zero(n);
  auto acc = [&](const JointVec& q, const JointVec& qd) { return robot.forward_dynamics(*d, q, qd, zero); };
  auto energy = [&](const JointVec& q, const JointVec& qd) {
    return 0.5 * qd.dot(robot.mass_matrix(*d, q) * qd);
  };
  JointVec q = q0, qd = qd0;
  const double t0 = energy(q, qd);
  double worst = 0.0;
  const long steps = std::lround(duration / dt);
  for (long s = 0; s < steps; ++s) {
    const JointVec k1q = qd, k1v = acc(q, qd);
    const JointVec k2q = qd + 0.5 * dt * k1v, k2v = acc(q + 0.5 * dt * k1q, k2q);
    const JointVec k3q = qd + 0.5 * dt * k2v, k3v = acc(q + 0.5 * dt * k2q, k3q);
    const JointVec k4q = qd + dt * k3v, k4v = acc(q + dt * k3q, k4q);
    q += dt / 6.0 * (k1q + 2.0 * k2q + 2.0 * k3q + k4q);
    qd += dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    worst = std::max(worst, std::abs(energy(q, qd) - t0) / t0);
  }
  return worst;
}

}  // namespace

TEST_CASE("free PUMA 560 and Panda keep their kinetic energy under RK4", "[robot][kdl]") {
  for (const char* file : {"puma560.urdf", "panda.urdf"}) {
    const auto robot = frictionless(*shipped(file, Eigen::Vector3d::Zero()));
    std::mt19937_64 rng(kSeed + 3);
    const JointVec q0 = random_q(*robot, rng), qd0 = random_vec(robot->dof(), 1.0, rng);
    // RK4's energy error grows as dt^4: halving dt must divide the drift by about 16 while
    // it is truncation, not rounding (measured: the ratio is printed). dt = 1e-3 s gives a
    // drift below 1e-10 over 2 s for joint rates up to 1 rad/s and the wrist's small inertias;
    // 1e-8 leaves two orders of margin.
    const double coarse = energy_drift(*robot, q0, qd0, 2e-3, 2.0);
    const double fine = energy_drift(*robot, q0, qd0, 1e-3, 2.0);
    INFO(file << ": relative energy drift over 2 s: " << fine << " at dt = 1e-3 s, " << coarse
              << " at 2e-3 s (ratio " << coarse / fine << ")");
    CHECK(fine < 1e-8);
    CHECK(fine < coarse);  // the drift is the integrator's, and shrinks with dt
  }
}

TEST_CASE("RNE inverse dynamics equals M qdd + bias + friction", "[robot][kdl]") {
  for (const char* file : {"puma560.urdf", "panda.urdf", "scara.urdf"}) {
    const auto robot = shipped(file);
    auto d = robot->make_data();
    std::mt19937_64 rng(kSeed + 4);
    double worst = 0.0;
    for (int k = 0; k < 500; ++k) {
      const JointVec q = random_q(*robot, rng), qd = random_vec(robot->dof(), 3.0, rng),
                     qdd = random_vec(robot->dof(), 10.0, rng);
      const JointVec path = robot->mass_matrix(*d, q) * qdd + robot->bias_forces(*d, q, qd) +
                            robot->friction_forces(qd);
      worst = std::max(worst, rel(robot->inverse_dynamics(*d, q, qd, qdd), path));
    }
    // Two recursions over the same chain, rounding only (~1e-15 of the terms; gravity and
    // inertial terms cancel partly, which costs at most a few digits).
    INFO(file << ": max relative difference RNE vs mass-matrix path " << worst);
    CHECK(worst < 1e-9);
  }
}

namespace {

// Rotation vector of R (world axes): the angle-axis log.
Eigen::Vector3d rotation_log(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

}  // namespace

TEST_CASE("frame Jacobians equal central differences of the frame poses", "[robot][kdl]") {
  for (const char* file : {"puma560.urdf", "panda.urdf", "scara.urdf"}) {
    const auto robot = shipped(file);
    auto d = robot->make_data();
    std::mt19937_64 rng(kSeed + 5);
    double worst = 0.0;
    for (int k = 0; k < 20; ++k) {
      const JointVec q = random_q(*robot, rng);
      for (int f = 0; f < static_cast<int>(robot->frame_names().size()); ++f) {
        const auto J = robot->frame_jacobian(*d, q, f);
        for (int j = 0; j < robot->dof(); ++j) {
          // Truncation h^2/6 |x'''| ~ 2e-13 (reach ~1 m, unit rates); rounding eps |x| / h ~
          // 2e-10: the difference is good to ~1e-9.
          constexpr double h = 1e-6;
          JointVec qp = q, qm = q;
          qp[j] += h;
          qm[j] -= h;
          const Pose pp = robot->frame_pose(*d, qp, f), pm = robot->frame_pose(*d, qm, f);
          const Eigen::Vector3d v = (pp.translation() - pm.translation()) / (2.0 * h);
          // R(q + h) R(q - h)^T = exp([w] 2h) with w in world axes.
          const Eigen::Vector3d w = rotation_log(pp.linear() * pm.linear().transpose()) / (2.0 * h);
          worst = std::max({worst, (J.col(j).head<3>() - v).norm(), (J.col(j).tail<3>() - w).norm()});
        }
      }
    }
    INFO(file << ": max |J - finite difference| " << worst);
    CHECK(worst < 1e-8);
  }
}

namespace {

// Corke's standard DH table of the PUMA 560 (models/mdl_puma560.m), written again here: the
// URDF's joint frames were derived from it.
struct PumaRow {
  double d, a, alpha, m;
  Eigen::Vector3d r, I;  // COM in DH frame i; Ixx, Iyy, Izz about it
};
const PumaRow kPuma[6] = {
    {0.0, 0.0, kPi / 2, 0.0, {0, 0, 0}, {0, 0.35, 0}},
    {0.0, 0.4318, 0.0, 17.4, {-0.3638, 0.006, 0.2275}, {0.13, 0.524, 0.539}},
    {0.15005, 0.0203, -kPi / 2, 4.8, {-0.0203, -0.0141, 0.070}, {0.066, 0.086, 0.0125}},
    {0.4318, 0.0, kPi / 2, 0.82, {0, 0.019, 0}, {1.8e-3, 1.3e-3, 1.8e-3}},
    {0.0, 0.0, -kPi / 2, 0.34, {0, 0, 0}, {0.3e-3, 0.4e-3, 0.3e-3}},
    {0.0, 0.0, 0.0, 0.09, {0, 0, 0.032}, {0.15e-3, 0.15e-3, 0.04e-3}},
};

std::shared_ptr<const KdlChainRobot> puma_from_dh() {
  std::vector<vservo::DhJoint> rows;
  for (const PumaRow& p : kPuma) {
    vservo::DhJoint j;
    j.d = p.d;
    j.a = p.a;
    j.alpha = p.alpha;
    j.mass = p.m;
    j.com = p.r;
    j.inertia = p.I.asDiagonal();
    rows.push_back(j);
  }
  return vservo::make_dh_robot(rows, vservo::DhConvention::standard);
}

// The fixed part Tz(d) Tx(a) Rx(alpha) of row i, and the whole DH transform of joint value q.
Eigen::Isometry3d dh_fixed(const PumaRow& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translate(Eigen::Vector3d(p.a, 0, p.d));
  T.rotate(Eigen::AngleAxisd(p.alpha, Eigen::Vector3d::UnitX()));
  return T;
}
Eigen::Isometry3d dh(const PumaRow& p, double q) {
  return Eigen::Isometry3d(Eigen::AngleAxisd(q, Eigen::Vector3d::UnitZ())) * dh_fixed(p);
}

// Potential energy sum m_i g z_com_i, from the table alone.
double puma_potential(const JointVec& q, double g) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  double V = 0.0;
  for (int i = 0; i < 6; ++i) {
    T = T * dh(kPuma[i], q[i]);
    V += kPuma[i].m * g * (T * kPuma[i].r).z();
  }
  return V;
}

}  // namespace

TEST_CASE("PUMA 560 from its URDF equals the PUMA built from the DH table", "[robot][kdl]") {
  const auto urdf = shipped("puma560.urdf");
  const auto dh_robot = puma_from_dh();
  REQUIRE(urdf->dof() == 6);
  auto du = urdf->make_data();
  auto dd = dh_robot->make_data();
  std::mt19937_64 rng(kSeed + 6);
  double worst_pose = 0.0, worst_m = 0.0;
  for (int k = 0; k < 200; ++k) {
    const JointVec q = random_q(*urdf, rng);
    // URDF link i sits at DH frame i-1 turned by q_i: its fixed DH part makes DH frame i.
    for (int i = 0; i < 6; ++i) {
      const Pose from_urdf = urdf->frame_pose(*du, q, urdf->frame_index("link" + std::to_string(i + 1))) *
                             dh_fixed(kPuma[i]);
      const Pose from_dh = dh_robot->frame_pose(*dd, q, i);
      worst_pose = std::max(worst_pose, (from_urdf.matrix() - from_dh.matrix()).norm());
    }
    const Pose tool = urdf->frame_pose(*du, q, urdf->frame_index("tool"));
    worst_pose = std::max(worst_pose, (tool.matrix() - dh_robot->frame_pose(*dd, q, 5).matrix()).norm());
    worst_m = std::max(worst_m, rel(urdf->mass_matrix(*du, q), dh_robot->mass_matrix(*dd, q)));
  }
  // Rounding of a product of six transforms of ~1 m: ~1e-15; the URDF's numbers are the
  // shortest decimals that read back the same doubles.
  INFO("max |T_urdf - T_dh| " << worst_pose << ", max relative M difference " << worst_m);
  CHECK(worst_pose < 1e-12);
  CHECK(worst_m < 1e-12);
}

TEST_CASE("PUMA 560 gravity torques are the gradient of its potential energy", "[robot][kdl]") {
  const auto robot = shipped("puma560.urdf");
  auto d = robot->make_data();
  std::mt19937_64 rng(kSeed + 7);
  std::vector<JointVec> poses;
  JointVec qn(6), qz = JointVec::Zero(6);
  qn << 0.0, kPi / 4, kPi, 0.0, kPi / 4, 0.0;  // Corke's nominal pose qn
  poses = {qn, qz};
  for (int k = 0; k < 20; ++k) poses.push_back(random_q(*robot, rng));
  for (const JointVec& q : poses) {
    const JointVec g = robot->bias_forces(*d, q, JointVec::Zero(6));
    JointVec grad(6);
    for (int j = 0; j < 6; ++j) {
      // Central difference: truncation h^2/6 |V'''| ~ 4e-11 N m (V ~ 200 J over ~1 m),
      // rounding eps V / h ~ 5e-8 N m at h = 1e-6.
      constexpr double h = 1e-6;
      JointVec qp = q, qm = q;
      qp[j] += h;
      qm[j] -= h;
      grad[j] = (puma_potential(qp, 9.81) - puma_potential(qm, 9.81)) / (2.0 * h);
    }
    INFO("q = " << q.transpose() << "\ng = " << g.transpose() << "\ndV/dq = " << grad.transpose());
    CHECK((g - grad).cwiseAbs().maxCoeff() < 1e-6);
  }
  // The values P. Corke's Robotics, Vision and Control (Springer 2011, ch. 9) prints for
  // p560.gravload(qz) and gravload(qn), to its 4 decimals (half a unit of the last: 5e-5).
  const JointVec gz = robot->bias_forces(*d, qz, JointVec::Zero(6));
  const JointVec gn = robot->bias_forces(*d, qn, JointVec::Zero(6));
  CHECK(gz[1] == Approx(37.4837).margin(5e-5));
  CHECK(gz[2] == Approx(0.2489).margin(5e-5));
  CHECK(gn[1] == Approx(31.6399).margin(5e-5));
  CHECK(gn[2] == Approx(6.0351).margin(5e-5));
  CHECK(gn[4] == Approx(0.0283).margin(5e-5));
  // At qn joint 1's axis is vertical: gravity does no work on it.
  CHECK(std::abs(robot->bias_forces(*d, qn, JointVec::Zero(6))[0]) < 1e-12);
}

TEST_CASE("with_offsets moves the tool by a length offset, and names an unknown parameter", "[robot][kdl]") {
  const auto nominal = shipped("scara.urdf");
  const Robot r;
  // The URDF loader's segments (as kdl_parser makes them): "link2" carries the offset from link 1's frame to link 2's (a1),
  // "link3" the one to link 3's (a2).
  CHECK(nominal->parameter("link2.length") == Approx(r.a1).epsilon(1e-15));
  CHECK(nominal->parameter("link3.length") == Approx(r.a2).epsilon(1e-15));
  CHECK(nominal->parameter("link3.mass") == r.mass[2]);
  constexpr double delta = 0.002;  // m, the thesis' link-length error bound
  const auto longer = nominal->with_offsets({{"link3.length", delta}});
  const auto heavier = nominal->with_offsets({{"link3.mass", 0.5}});
  Robot heavier_analytic = r;  // m3 a point mass at O2 in both
  heavier_analytic.mass[2] += 0.5;
  auto dn = nominal->make_data();
  auto dl = longer->make_data();
  auto dh = heavier->make_data();
  const int tool = longer->frame_index("link3");
  std::mt19937_64 rng(kSeed + 8);
  for (int k = 0; k < 50; ++k) {
    const Vec3 q = scara_q(rng);
    const Eigen::Vector3d moved =
        longer->frame_pose(*dl, q, tool).translation() - nominal->frame_pose(*dn, q, tool).translation();
    // Along link 2, which points at q1 - q2; rounding of ~1 m coordinates. (Only the frame
    // moves: link 2's rod keeps its COM and inertia, unlike the analytic model's a2.)
    const Eigen::Vector3d along(std::cos(q[0] - q[1]), std::sin(q[0] - q[1]), 0.0);
    CHECK((moved - delta * along).norm() < 1e-15);
    CHECK(rel(heavier->mass_matrix(*dh, q), vservo::mass_matrix(heavier_analytic, q)) < 1e-10);
  }
  CHECK(heavier->parameter("link3.mass") == r.mass[2] + 0.5);
  try {
    nominal->with_offsets({{"link9.length", 0.1}});
    FAIL("no exception");
  } catch (const std::invalid_argument& e) {
    CHECK(std::string(e.what()).find("link9.length") != std::string::npos);
  }
  CHECK_THROWS_AS(nominal->parameter("link1.colour"), std::invalid_argument);
}

TEST_CASE("URDF errors name the file", "[robot][kdl]") {
  const vservo::test::TempDir dir;
  auto message = [](const std::filesystem::path& p, const vservo::ChainSelection& s = {}) {
    try {
      vservo::load_urdf_robot(p, s);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const auto missing = dir.path / "missing.urdf";
  CHECK(message(missing).find(missing.string()) != std::string::npos);
  const auto bad = dir.write("bad.urdf", "<robot name='x'><link name='a'/><joint name='j'");
  const std::string m_bad = message(bad);
  CHECK(m_bad.find(bad.string()) != std::string::npos);
  CHECK(m_bad.find('\n') == std::string::npos);
  // Two leaves and no tip: the message names them.
  const auto branched = dir.write("branched.urdf", R"(<robot name="y"><link name="b"/>
    <link name="l1"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
    <link name="l2"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
    <joint name="j1" type="continuous"><parent link="b"/><child link="l1"/></joint>
    <joint name="j2" type="continuous"><parent link="b"/><child link="l2"/></joint></robot>)");
  const std::string m_branch = message(branched);
  CHECK(m_branch.find(branched.string()) != std::string::npos);
  CHECK(m_branch.find("l1, l2") != std::string::npos);
  CHECK(vservo::load_urdf_robot(branched, {"", "l2"})->dof() == 1);
  CHECK(message(config("scara.urdf"), {"", "nowhere"}).find("'nowhere'") != std::string::npos);
  // Read as a scenario is: a device, a FIFO or a folder is refused at once, never read (without
  // a writer a FIFO would block, /dev/zero would fill the memory).
  const auto fifo = dir.path / "fifo.urdf";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  CHECK(message(fifo) == fifo.string() + ": is not a regular file (a device, FIFO or socket)");
  CHECK(message("/dev/zero") == "/dev/zero: is not a regular file (a device, FIFO or socket)");
  CHECK(message(dir.path) == dir.path.string() + ": is a directory, not a file");
}

TEST_CASE("KDL's inverse kinematics: the pose reached, within the ranges, or said unreachable", "[robot]") {
  const auto panda = vservo::load_urdf_robot(std::string(VSERVO_SOURCE_DIR) + "/configs/panda.urdf");
  auto d = panda->make_data();
  const int tool = panda->dof() - 1 + 1;  // the flange: the frame after the last joint
  REQUIRE(panda->frame_names()[static_cast<std::size_t>(tool)] == "panda_link8");
  std::mt19937_64 rng(3);
  int solved = 0;
  for (int k = 0; k < 50; ++k) {
    // a pose the arm reaches (forward kinematics of joints within the ranges), sought from a
    // seed nearby: the forward kinematics of the answer is that pose
    vservo::JointVec q_true(panda->dof()), seed(panda->dof());
    for (int i = 0; i < panda->dof(); ++i) {
      const vservo::JointLimits l = panda->joint_limits(i);
      std::uniform_real_distribution<double> u(l.lower + 0.3, l.upper - 0.3);
      q_true[i] = u(rng);
      seed[i] = std::clamp(q_true[i] + 0.2 * (std::uniform_real_distribution<double>(-1, 1)(rng)), l.lower, l.upper);
    }
    const vservo::Pose target = panda->frame_pose(*d, q_true, tool);
    vservo::JointVec q;
    vservo::RobotModel::IkResidual res;
    if (!panda->inverse_kinematics(*d, tool, target, seed, q, res)) continue;
    ++solved;
    const vservo::Pose got = panda->frame_pose(*d, q, tool);
    CHECK((got.translation() - target.translation()).norm() < 1e-8);
    CHECK(Eigen::AngleAxisd(got.linear().transpose() * target.linear()).angle() < 2e-6);
    CHECK((got.translation() - target.translation()).norm() == Approx(res.position).margin(1e-12));
    for (int i = 0; i < panda->dof(); ++i) {
      CHECK(q[i] >= panda->joint_limits(i).lower - 1e-9);
      CHECK(q[i] <= panda->joint_limits(i).upper + 1e-9);
    }
  }
  CHECK(solved >= 45);
  // beyond the arm's reach: no answer, the residual its distance at least
  vservo::Pose far = vservo::Pose::Identity();
  far.translation() = vservo::Vec3(2.0, 0.0, 0.5);
  vservo::JointVec q;
  vservo::RobotModel::IkResidual res;
  CHECK_FALSE(panda->inverse_kinematics(*d, tool, far, vservo::JointVec::Zero(panda->dof()), q, res));
  CHECK(res.position > 0.9);
  // a kinematic arm answers as its chain, and has no dynamics
  const vservo::KinematicArm k(panda);
  vservo::JointVec qk;
  vservo::RobotModel::IkResidual rk;
  auto dk = k.make_data();
  const vservo::Pose target = panda->frame_pose(*d, vservo::JointVec::Constant(7, 0.1), tool);
  CHECK(k.inverse_kinematics(*dk, tool, target, vservo::JointVec::Zero(7), qk, rk) ==
        panda->inverse_kinematics(*d, tool, target, vservo::JointVec::Zero(7), q, res));
  CHECK(qk == q);
  CHECK(k.kinematic());
  CHECK_THROWS_AS(k.mass_matrix(*dk, q), std::logic_error);
  CHECK(k.integrate(q, vservo::JointVec::Constant(7, 2.0), 0.5) == q + vservo::JointVec::Constant(7, 1.0));
}
