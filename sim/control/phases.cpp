#include "sim/control/phases.hpp"

#include <Eigen/Geometry>
#include <Eigen/QR>

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "sim/camera/pinhole_model.hpp"
#include "sim/control/twist.hpp"

namespace vservo {

const char* failure_name(GraspFailure f) {
  switch (f) {
    case GraspFailure::none: return "none";
    case GraspFailure::features_lost: return "features_lost";
    case GraspFailure::wrong_estimate: return "wrong_estimate";
    case GraspFailure::ik_excursion: return "ik_excursion";
    case GraspFailure::orientation: return "orientation";
    case GraspFailure::no_contact: return "no_contact";
    case GraspFailure::slipped: return "slipped";
    case GraspFailure::timeout: return "timeout";
  }
  return "none";
}

PhasedLaw::PhasedLaw(std::shared_ptr<const RobotModel> nominal, std::shared_ptr<const FeatureVision> vision,
                     PhasedParams p)
    : nominal_(std::move(nominal)), vision_(std::move(vision)), p_(std::move(p)) {
  if (!nominal_ || !vision_) throw std::invalid_argument("phases: needs a robot and cameras");
  if (p_.phases.empty()) throw std::invalid_argument("phases: no phase");
  if (p_.camera < 0 || p_.camera >= static_cast<int>(vision_->cameras().size()))
    throw std::invalid_argument("phases: no camera " + std::to_string(p_.camera));
  const CameraSpec& cam = vision_->cameras()[static_cast<std::size_t>(p_.camera)];
  const auto* pin = dynamic_cast<const PinholeModel*>(cam.nominal.get());
  if (!pin) throw std::invalid_argument("phases: camera '" + cam.name + "' is not a pinhole camera");
  k_ = pin->intrinsics();
  if (cam.mount_nominal.frame != p_.frame)
    throw std::invalid_argument("phases: camera '" + cam.name + "' is not on the hand's frame");
  mount_ = cam.mount_nominal.frame_T_camera;
  if (p_.frame < 0 || p_.frame >= static_cast<int>(nominal_->frame_names().size()))
    throw std::invalid_argument("phases: no robot frame " + std::to_string(p_.frame));
  if (!(p_.period > 0.0)) throw std::invalid_argument("phases: the period must be positive");
  for (int i = 0; i < nominal_->dof(); ++i) limits_.push_back(nominal_->joint_limits(i));
}

std::shared_ptr<RobotData> PhasedLaw::make_data() const { return nominal_->make_data(); }

void PhasedLaw::fail(PhaseMemory& m, GraspFailure f, const std::string& why) const {
  m.failure = f;
  throw ModelFailure(why);
}

namespace {

bool guard_holds(const PhaseGuard& g, const PhaseMemory& m, double t) {
  bool any = false, all = true;
  const auto need = [&](bool given, bool holds) {
    if (!given) return;
    any = true;
    all = all && holds;
  };
  need(!std::isnan(g.e_below), m.good >= g.updates);
  need(!std::isnan(g.travelled), m.travelled >= g.travelled);
  need(!std::isnan(g.force_above), m.force > g.force_above);
  need(!std::isnan(g.after), t - m.t_enter >= g.after);
  return any && all;
}

}  // namespace

void PhasedLaw::control(const Observation& o, double dt, ControlMemory& mem) const {
  PhaseMemory& m = mem.phases;
  RobotData& d = *mem.law_data;
  JointVec q, qd;
  measured_joints(o, q, qd);
  if (p_.motion == JointMotion::jacobian) {
    // the inverse kinematics keeps its answers within the ranges; the Jacobian law does not
    try {
      check_joint_ranges(limits_, q);
    } catch (const ModelFailure&) {
      m.failure = GraspFailure::ik_excursion;
      throw;
    }
  }
  const Pose flange = nominal_->frame_pose(d, q, p_.frame);
  phases::Context c{o, o.t, p_.period, flange * mount_, flange * p_.frame_T_tcp, k_};
  const double slack = 1e-6 * dt;  // k dt and n period may differ in the last bit
  const bool update = !m.done && o.t + slack >= m.t_next;
  if (update) {
    m.t_next = static_cast<double>(++m.updates) * p_.period;
    m.force = o.force;
    const auto point = [&](const Phase& ph) {
      return ph.behaviour->camera_travel() ? c.camera.translation() : c.tcp.translation();
    };
    const auto enter = [&](int i) {
      const Phase& ph = p_.phases[static_cast<std::size_t>(i)];
      m.phase = i, m.t_enter = o.t, m.good = 0, m.travelled = 0.0, m.e = kNaN;
      m.enter_point = point(ph);
      m.enter_camera = c.camera;
      ph.behaviour->enter(c, m);
    };
    if (m.phase < 0) enter(0);
    for (;;) {
      const Phase& ph = p_.phases[static_cast<std::size_t>(m.phase)];
      m.travelled = (point(ph) - m.enter_point).norm();
      if (ph.behaviour->tracks(m) && o.tracked.lost) {
        char msg[256];
        std::snprintf(msg, sizeof msg, "features lost in phase %s: %d of %zu tracks left (at least %d needed)",
                      ph.name.c_str(), o.tracked.alive, o.tracked.tracks.size(), o.tracked.needed);
        std::string why = msg;
        // how the others went, by cause
        for (const TrackLoss kind : {TrackLoss::outside, TrackLoss::border, TrackLoss::behind, TrackLoss::occluded, TrackLoss::random}) {
          int count = 0;
          for (const Track& tr : o.tracked.tracks) count += !tr.alive && tr.lost == kind;
          if (count > 0) why += ", " + std::to_string(count) + " " + loss_text(kind);
        }
        if (m.max_excursion > p_.excursion) {
          std::snprintf(msg, sizeof msg, ", after an inverse-kinematics excursion (a joint step of %.3g rad)", m.max_excursion);
          why += msg;
        }
        fail(m, GraspFailure::features_lost, why);
      }
      phases::Motion mo;
      ph.behaviour->update(c, m, mo);
      if (!std::isnan(ph.until.e_below)) m.good = m.e < ph.until.e_below ? m.good + 1 : 0;
      if (!guard_holds(ph.until, m, o.t)) {
        char msg[200];
        if (ph.timeout > 0.0 && o.t - m.t_enter >= ph.timeout) {
          std::snprintf(msg, sizeof msg, "phase %s timed out after %.3g s (error %.3g)", ph.name.c_str(), ph.timeout, m.e);
          fail(m, ph.on_limit, msg);
        }
        if (ph.max_travel > 0.0 && m.travelled >= ph.max_travel) {
          std::snprintf(msg, sizeof msg, "phase %s travelled its limit of %.3g m without its guard", ph.name.c_str(), ph.max_travel);
          fail(m, ph.on_limit, msg);
        }
        m.motion << mo.v, mo.w;
        break;
      }
      ph.behaviour->leave(c, m);
      if (m.phase + 1 == static_cast<int>(p_.phases.size())) {
        m.phase = static_cast<int>(p_.phases.size());
        m.done = true;
        mem.servo.stop = true;
        m.motion.setZero();
        break;
      }
      enter(m.phase + 1);
    }
  }
  joints_from_motion(d, c, q, mem, update);
  mem.e.setZero();
  mem.edot.setZero();
}

void PhasedLaw::joints_from_motion(RobotData& d, const phases::Context& c, const JointVec& q, ControlMemory& mem,
                                   bool update) const {
  PhaseMemory& m = mem.phases;
  const Eigen::Vector3d v = m.motion.head<3>(), w = m.motion.tail<3>();
  if (m.done) {
    mem.qd_ref.setZero(q.size());
    return;
  }
  if (p_.motion == JointMotion::jacobian) {
    // the flange's twist: the TCP's velocity moved to the flange's origin
    const Eigen::Vector3d r = c.tcp.translation() - (c.tcp * p_.frame_T_tcp.inverse()).translation();
    Eigen::Matrix<double, 6, 1> xi;
    xi << v - w.cross(r), w;
    frame_twist_to_joints(*nominal_, d, p_.frame, xi, q, p_.damping, mem.qd_ref);
    return;
  }
  if (!update) return;  // the joint velocity of the update held over the period
  Pose tcp_next = c.tcp;
  const double angle = w.norm() * p_.period;
  if (angle > 0.0) tcp_next.linear() = Eigen::AngleAxisd(angle, w.normalized()).toRotationMatrix() * c.tcp.linear();
  tcp_next.translation() = c.tcp.translation() + p_.period * v;
  const Pose target = tcp_next * p_.frame_T_tcp.inverse();
  JointVec seed = p_.ik_seed_current ? q : p_.ik_seed;
  if (p_.ik_seed_current && p_.centering > 0.0) {
    // toward the middle of the ranges in the null space of the hand's Jacobian
    const FrameJacobian J = nominal_->frame_jacobian(d, q, p_.frame);
    JointVec pull = JointVec::Zero(q.size());
    for (int i = 0; i < q.size(); ++i) {
      const JointLimits& l = limits_[static_cast<std::size_t>(i)];
      if (std::isfinite(l.lower) && std::isfinite(l.upper)) pull[i] = p_.centering * (0.5 * (l.lower + l.upper) - q[i]);
    }
    const Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(J);
    seed = q + pull - cod.solve(J * pull);
  }
  JointVec q_ik;
  RobotModel::IkResidual res;
  if (!nominal_->inverse_kinematics(d, p_.frame, target, seed, q_ik, res)) {
    char msg[200];
    std::snprintf(msg, sizeof msg, "inverse kinematics: no joints for the hand's next pose (residual %.3g m, %.3g rad)",
                  res.position, res.rotation);
    fail(m, GraspFailure::ik_excursion, msg);
  }
  const JointVec step = q_ik - q;
  m.excursion = step.cwiseAbs().maxCoeff();
  m.max_excursion = std::max(m.max_excursion, m.excursion);
  mem.qd_ref = step / p_.period;
  double scale = 1.0;  // the joint servo's speed limits: every joint slowed alike
  for (int i = 0; i < q.size(); ++i)
    if (std::isfinite(limits_[static_cast<std::size_t>(i)].velocity))
      scale = std::max(scale, std::abs(mem.qd_ref[i]) / limits_[static_cast<std::size_t>(i)].velocity);
  mem.qd_ref /= scale;
}

}  // namespace vservo
