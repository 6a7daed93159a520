#include "sim/robot/kdl_chain.hpp"

#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/chainiksolverpos_nr_jl.hpp>
#include <kdl/chainiksolvervel_pinv.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/jntspaceinertiamatrix.hpp>

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace vservo {

namespace {

KDL::Vector to_kdl(const Eigen::Vector3d& v) { return KDL::Vector(v.x(), v.y(), v.z()); }

bool is_prismatic(KDL::Joint::JointType t) {
  return t == KDL::Joint::TransAxis || t == KDL::Joint::TransX || t == KDL::Joint::TransY ||
         t == KDL::Joint::TransZ;
}

// Inertia about the COM (KDL keeps it about the segment frame's origin): parallel axis.
Eigen::Matrix3d inertia_about_com(const KDL::RigidBodyInertia& I) {
  const KDL::RotationalInertia Io = I.getRotationalInertia();
  Eigen::Matrix3d R = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(Io.data);
  const KDL::Vector c = I.getCOG();
  const Eigen::Vector3d ce(c.x(), c.y(), c.z());
  return R - I.getMass() * (ce.squaredNorm() * Eigen::Matrix3d::Identity() - ce * ce.transpose());
}

KDL::RigidBodyInertia make_inertia(double m, const Eigen::Vector3d& com, const Eigen::Matrix3d& Ic) {
  return KDL::RigidBodyInertia(
      m, to_kdl(com), KDL::RotationalInertia(Ic(0, 0), Ic(1, 1), Ic(2, 2), Ic(0, 1), Ic(0, 2), Ic(1, 2)));
}

// The inverse-kinematics solver of the chain up to one frame, made when first asked for.
// LMA first; Newton-Raphson with the joints clamped to their ranges (NR_JL) when LMA's answer
// leaves them.
struct IkSolver {
  IkSolver(KDL::Chain c, const KDL::JntArray& lo, const KDL::JntArray& hi)
      : chain(std::move(c)), lma(chain, Eigen::Matrix<double, 6, 1>::Ones(), 1e-12, 500, 1e-15), fk(chain),
        vel(chain), nr_jl(chain, lo, hi, fk, vel, 500, 1e-12), lower(lo), upper(hi), seed(chain.getNrOfJoints()),
        out(chain.getNrOfJoints()) {}
  KDL::Chain chain;
  KDL::ChainIkSolverPos_LMA lma;
  KDL::ChainFkSolverPos_recursive fk;
  KDL::ChainIkSolverVel_pinv vel;
  KDL::ChainIkSolverPos_NR_JL nr_jl;
  KDL::JntArray lower, upper, seed, out;
};

// Solvers and scratch of one run. The solvers keep a reference to the chain: the data holds
// its own copy, so it stays valid whatever happens to the model.
struct KdlChainData final : RobotData {
  explicit KdlChainData(const KDL::Chain& c, const Eigen::Vector3d& g)
      : chain(c),
        fk(chain),
        jac_solver(chain),
        dyn(chain, to_kdl(g)),
        rne(chain, to_kdl(g)),
        q(chain.getNrOfJoints()),
        qd(chain.getNrOfJoints()),
        qdd(chain.getNrOfJoints()),
        out(chain.getNrOfJoints()),
        out2(chain.getNrOfJoints()),
        M(chain.getNrOfJoints()),
        J(chain.getNrOfJoints()),
        f_ext(chain.getNrOfSegments(), KDL::Wrench::Zero()),
        ldlt(static_cast<Eigen::Index>(chain.getNrOfJoints())) {}
  KDL::Chain chain;
  KDL::ChainFkSolverPos_recursive fk;
  KDL::ChainJntToJacSolver jac_solver;
  KDL::ChainDynParam dyn;
  KDL::ChainIdSolver_RNE rne;
  KDL::JntArray q, qd, qdd, out, out2;
  KDL::JntSpaceInertiaMatrix M;
  KDL::Jacobian J;
  KDL::Wrenches f_ext;
  KDL::Frame frame;
  Eigen::LDLT<JointMat> ldlt;
  std::vector<std::unique_ptr<IkSolver>> ik;  // per frame
};

// The angle of a rotation, accurate near zero (acos of the trace is not: ~1e-8 there).
double rotation_angle(const Eigen::Matrix3d& R) {
  const Eigen::Vector3d v(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));
  return std::atan2(0.5 * v.norm(), 0.5 * (R.trace() - 1.0));
}

KdlChainData& data_of(RobotData& d) { return static_cast<KdlChainData&>(d); }

void check(int rc, const char* what) {
  if (rc < 0) throw std::runtime_error(std::string("kdl_chain: ") + what + " failed (KDL error " +
                                       std::to_string(rc) + ")");
}

JointVec to_joint_vec(const KDL::JntArray& a) { return a.data; }

// "segment.field" => (segment index, field); -1 when the segment is unknown.
std::pair<int, std::string> split_parameter(const KDL::Chain& c, std::string_view name) {
  const auto dot = name.rfind('.');
  if (dot == std::string_view::npos) return {-1, ""};
  const std::string seg(name.substr(0, dot));
  for (unsigned s = 0; s < c.getNrOfSegments(); ++s)
    if (c.getSegment(s).getName() == seg) return {static_cast<int>(s), std::string(name.substr(dot + 1))};
  return {-1, ""};
}

}  // namespace

KdlChainRobot::KdlChainRobot(KDL::Chain chain, std::vector<JointLimits> limits,
                             std::vector<double> friction, const Eigen::Vector3d& gravity)
    : chain_(std::move(chain)), limits_(std::move(limits)), friction_(std::move(friction)),
      gravity_(gravity) {
  const int n = static_cast<int>(chain_.getNrOfJoints());
  if (n < 1 || n > kMaxJoints)
    throw std::invalid_argument("kdl_chain: " + std::to_string(n) + " joints (1 to " +
                                std::to_string(kMaxJoints) + " supported)");
  if (limits_.empty()) limits_.resize(n);
  if (friction_.empty()) friction_.assign(n, 0.0);
  if (static_cast<int>(limits_.size()) != n || static_cast<int>(friction_.size()) != n)
    throw std::invalid_argument("kdl_chain: limits and friction need one entry per joint");
  for (unsigned s = 0; s < chain_.getNrOfSegments(); ++s) {
    const KDL::Segment& seg = chain_.getSegment(s);
    const std::string& name = seg.getName();
    frames_.push_back(name);
    const auto type = seg.getJoint().getType();
    if (type != KDL::Joint::Fixed)
      kinds_.push_back(is_prismatic(type) ? JointKind::prismatic : JointKind::revolute);
    for (const char* f : {".mass", ".com_x", ".com_y", ".com_z"}) params_.push_back(name + f);
    if (seg.getFrameToTip().p.Norm() > 0.0) params_.push_back(name + ".length");
  }
}

std::string KdlChainRobot::joint_name(int i) const {
  int j = 0;
  for (unsigned s = 0; s < chain_.getNrOfSegments(); ++s) {
    const KDL::Joint& joint = chain_.getSegment(s).getJoint();
    if (joint.getType() == KDL::Joint::Fixed) continue;
    if (j++ == i) return joint.getName();
  }
  throw std::out_of_range("kdl_chain: no joint " + std::to_string(i));
}

std::unique_ptr<RobotData> KdlChainRobot::make_data() const {
  return std::make_unique<KdlChainData>(chain_, gravity_);
}

Pose KdlChainRobot::frame_pose(RobotData& rd, const JointVec& q, int frame) const {
  KdlChainData& d = data_of(rd);
  d.q.data = q;
  check(d.fk.JntToCart(d.q, d.frame, frame + 1), "forward kinematics");
  Pose p = Pose::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) p.linear()(r, c) = d.frame.M(r, c);
    p.translation()[r] = d.frame.p[r];
  }
  return p;
}

bool KdlChainRobot::inverse_kinematics(RobotData& rd, int frame, const Pose& target, const JointVec& seed,
                                       JointVec& q, IkResidual& residual) const {
  KdlChainData& d = data_of(rd);
  if (frame < 0 || frame >= static_cast<int>(frames_.size()))
    throw std::out_of_range("kdl_chain: no frame " + std::to_string(frame));
  if (d.ik.size() < frames_.size()) d.ik.resize(frames_.size());
  auto& solver = d.ik[static_cast<std::size_t>(frame)];
  if (!solver) {
    KDL::Chain sub;
    for (int s = 0; s <= frame; ++s) sub.addSegment(chain_.getSegment(static_cast<unsigned>(s)));
    KDL::JntArray lo(sub.getNrOfJoints()), hi(sub.getNrOfJoints());
    for (unsigned i = 0; i < sub.getNrOfJoints(); ++i) {
      const JointLimits& l = limits_[i];
      lo(i) = std::isfinite(l.lower) ? l.lower : -1e6;  // NR_JL wants numbers
      hi(i) = std::isfinite(l.upper) ? l.upper : 1e6;
    }
    solver = std::make_unique<IkSolver>(sub, lo, hi);
  }
  const int m = static_cast<int>(solver->chain.getNrOfJoints());
  q = seed;
  if (m == 0) {
    const Pose p = frame_pose(rd, q, frame);
    residual = {(p.translation() - target.translation()).norm(), rotation_angle(p.linear().transpose() * target.linear())};
    return residual.position < 1e-6 && residual.rotation < 1e-6;
  }
  solver->seed.data = seed.head(m);
  KDL::Frame goal;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) goal.M(r, c) = target.linear()(r, c);
    goal.p[r] = target.translation()[r];
  }
  solver->lma.CartToJnt(solver->seed, goal, solver->out);  // its code: converged or not, checked below
  bool inside = true;
  for (int i = 0; i < m; ++i)
    inside = inside && solver->out(static_cast<unsigned>(i)) >= solver->lower(static_cast<unsigned>(i)) &&
             solver->out(static_cast<unsigned>(i)) <= solver->upper(static_cast<unsigned>(i));
  if (!inside) {
    for (int i = 0; i < m; ++i) {
      const auto k = static_cast<unsigned>(i);
      solver->seed(k) = std::clamp(solver->seed(k), solver->lower(k), solver->upper(k));
    }
    solver->nr_jl.CartToJnt(solver->seed, goal, solver->out);
  }
  q.head(m) = solver->out.data;
  const Pose p = frame_pose(rd, q, frame);
  residual = {(p.translation() - target.translation()).norm(), rotation_angle(p.linear().transpose() * target.linear())};
  return residual.position < 1e-6 && residual.rotation < 1e-6;
}

FrameJacobian KdlChainRobot::frame_jacobian(RobotData& rd, const JointVec& q, int frame) const {
  KdlChainData& d = data_of(rd);
  d.q.data = q;
  // KDL: reference point at the frame's origin, base (world) axes, rows (v; w); joints after
  // the frame get zero columns.
  check(d.jac_solver.JntToJac(d.q, d.J, frame + 1), "Jacobian");
  return d.J.data;
}

JointMat KdlChainRobot::mass_matrix(RobotData& rd, const JointVec& q) const {
  KdlChainData& d = data_of(rd);
  d.q.data = q;
  check(d.dyn.JntToMass(d.q, d.M), "mass matrix");
  return d.M.data;
}

JointVec KdlChainRobot::bias_forces(RobotData& rd, const JointVec& q, const JointVec& qd) const {
  KdlChainData& d = data_of(rd);
  d.q.data = q;
  d.qd.data = qd;
  // JntToCoriolis: C(q, qd) qd; JntToGravity: the torque that holds the arm against gravity,
  // g(q) in tau = M qdd + C qd + g.
  check(d.dyn.JntToCoriolis(d.q, d.qd, d.out), "Coriolis terms");
  check(d.dyn.JntToGravity(d.q, d.out2), "gravity terms");
  return d.out.data + d.out2.data;
}

JointVec KdlChainRobot::friction_forces(const JointVec& qd) const {
  JointVec f(qd.size());
  for (Eigen::Index i = 0; i < qd.size(); ++i)
    f[i] = friction_[static_cast<std::size_t>(i)] * static_cast<double>((qd[i] > 0.0) - (qd[i] < 0.0));
  return f;
}

JointVec KdlChainRobot::forward_dynamics(RobotData& rd, const JointVec& q, const JointVec& qd,
                                         const JointVec& tau) const {
  KdlChainData& d = data_of(rd);
  const JointVec rhs = tau - bias_forces(rd, q, qd) - friction_forces(qd);
  check(d.dyn.JntToMass(d.q, d.M), "mass matrix");  // d.q set by bias_forces
  d.ldlt.compute(JointMat(d.M.data));
  return d.ldlt.solve(rhs);
}

JointVec KdlChainRobot::inverse_dynamics(RobotData& rd, const JointVec& q, const JointVec& qd,
                                         const JointVec& qdd) const {
  KdlChainData& d = data_of(rd);
  d.q.data = q;
  d.qd.data = qd;
  d.qdd.data = qdd;
  check(d.rne.CartToJnt(d.q, d.qd, d.qdd, d.f_ext, d.out), "inverse dynamics");
  return to_joint_vec(d.out) + friction_forces(qd);
}

double KdlChainRobot::parameter(std::string_view name) const {
  const auto [s, field] = split_parameter(chain_, name);
  if (s >= 0) {
    const KDL::Segment& seg = chain_.getSegment(static_cast<unsigned>(s));
    const KDL::Vector c = seg.getInertia().getCOG();
    if (field == "mass") return seg.getInertia().getMass();
    if (field == "com_x") return c.x();
    if (field == "com_y") return c.y();
    if (field == "com_z") return c.z();
    if (field == "length" && seg.getFrameToTip().p.Norm() > 0.0) return seg.getFrameToTip().p.Norm();
  }
  throw std::invalid_argument("kdl_chain: unknown parameter '" + std::string(name) + "'");
}

std::shared_ptr<const RobotModel> KdlChainRobot::with_offsets(
    const std::vector<ParameterOffset>& offsets) const {
  const unsigned ns = chain_.getNrOfSegments();
  std::vector<double> dmass(ns, 0.0), dlength(ns, 0.0);
  std::vector<Eigen::Vector3d> dcom(ns, Eigen::Vector3d::Zero());
  for (const ParameterOffset& o : offsets) {
    parameter(o.name);  // throws naming an unknown one
    const auto [s, field] = split_parameter(chain_, o.name);
    if (field == "mass") dmass[s] += o.delta;
    else if (field == "length") dlength[s] += o.delta;
    else dcom[s][field.back() - 'x'] += o.delta;
  }
  KDL::Chain out;
  for (unsigned s = 0; s < ns; ++s) {
    const KDL::Segment& seg = chain_.getSegment(s);
    const KDL::RigidBodyInertia& I = seg.getInertia();
    const double m = I.getMass() + dmass[s];
    if (m < 0.0)
      throw std::invalid_argument("kdl_chain: " + seg.getName() + ".mass offset makes the mass negative");
    const KDL::Vector c = I.getCOG();
    const Eigen::Vector3d com = Eigen::Vector3d(c.x(), c.y(), c.z()) + dcom[s];
    KDL::Frame tip = seg.getFrameToTip();
    KDL::Joint joint = seg.getJoint();
    if (dlength[s] != 0.0) {
      const KDL::Vector old = tip.p;
      tip.p = old * ((old.Norm() + dlength[s]) / old.Norm());
      const auto t = joint.getType();
      // A joint at the tip (kdl_parser's placement) moves with it; one at the base stays.
      if ((t == KDL::Joint::RotAxis || t == KDL::Joint::TransAxis) &&
          (joint.JointOrigin() - old).Norm() < 1e-12)
        joint = KDL::Joint(joint.getName(), tip.p, joint.JointAxis(), t, 1.0, 0.0,
                           joint.getInertia(), joint.getDamping(), joint.getStiffness());
    }
    out.addSegment(KDL::Segment(seg.getName(), joint, tip, make_inertia(m, com, inertia_about_com(I))));
  }
  return std::make_shared<KdlChainRobot>(out, limits_, friction_, gravity_);
}

std::shared_ptr<const KdlChainRobot> KdlChainRobot::locked(
    const std::vector<std::pair<int, double>>& joints) const {
  std::vector<double> value(static_cast<std::size_t>(dof()), std::numeric_limits<double>::quiet_NaN());
  for (const auto& [i, v] : joints) {
    if (i < 0 || i >= dof()) throw std::invalid_argument("kdl_chain: no joint " + std::to_string(i + 1) + " to lock");
    value[static_cast<std::size_t>(i)] = v;
  }
  KDL::Chain out;
  std::vector<JointLimits> limits;
  std::vector<double> friction;
  int j = 0;  // joint index along the chain
  for (unsigned s = 0; s < chain_.getNrOfSegments(); ++s) {
    const KDL::Segment& seg = chain_.getSegment(s);
    if (seg.getJoint().getType() == KDL::Joint::None) {
      out.addSegment(seg);
      continue;
    }
    const double v = value[static_cast<std::size_t>(j)];
    if (std::isnan(v)) {
      out.addSegment(seg);
      limits.push_back(limits_[static_cast<std::size_t>(j)]);
      friction.push_back(friction_[static_cast<std::size_t>(j)]);
    } else {
      // Segment pose(q) = joint pose(q) * tip: held at v it is a fixed frame; the inertia is
      // in the segment's tip frame, which does not move relative to it.
      out.addSegment(KDL::Segment(seg.getName(), KDL::Joint(seg.getJoint().getName(), KDL::Joint::None),
                                  seg.pose(v), seg.getInertia()));
    }
    ++j;
  }
  if (limits.empty()) throw std::invalid_argument("kdl_chain: every joint locked");
  return std::make_shared<KdlChainRobot>(out, limits, friction, gravity_);
}

std::shared_ptr<const KdlChainRobot> make_dh_robot(const std::vector<DhJoint>& joints,
                                                   DhConvention convention,
                                                   const Eigen::Vector3d& gravity) {
  KDL::Chain chain;
  std::vector<JointLimits> limits;
  std::vector<double> friction;
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const DhJoint& j = joints[i];
    const std::string n = std::to_string(i + 1);
    const bool prismatic = j.kind == JointKind::prismatic;
    KDL::Joint joint;
    KDL::Frame tip;
    if (convention == DhConvention::standard) {
      // Rz(q) (or Tz(q)) first, then the fixed Rz(theta) Tz(d) Tx(a) Rx(alpha).
      tip = KDL::Frame::DH(j.a, j.alpha, j.d, j.theta);
      joint = KDL::Joint("joint" + n, prismatic ? KDL::Joint::TransZ : KDL::Joint::RotZ);
    } else {
      // Rx(alpha) Tx(a) Rz(theta) Tz(d), then the joint about the new z: an axis through the
      // tip's origin, as kdl_parser places a URDF joint.
      tip = KDL::Frame::DH_Craig1989(j.a, j.alpha, j.d, j.theta);
      joint = KDL::Joint("joint" + n, tip.p, tip.M * KDL::Vector(0, 0, 1),
                         prismatic ? KDL::Joint::TransAxis : KDL::Joint::RotAxis);
    }
    chain.addSegment(KDL::Segment(j.name.empty() ? "link" + n : j.name, joint, tip,
                                  make_inertia(j.mass, j.com, j.inertia)));
    limits.push_back(j.limits);
    friction.push_back(j.friction);
  }
  return std::make_shared<KdlChainRobot>(chain, limits, friction, gravity);
}

}  // namespace vservo
