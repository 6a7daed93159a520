#include "sim/control/stereo_skill.hpp"

#include <algorithm>
#include <Eigen/QR>

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "sim/camera/pinhole_model.hpp"
#include "sim/control/twist.hpp"

namespace vservo {

namespace {

using Vec6 = Eigen::Matrix<double, 6, 1>;
using TaskMatrix = Eigen::Matrix<double, Eigen::Dynamic, 6, 0, kMaxTaskRows, 6>;

const char* why_text(Visibility w) {
  switch (w) {
    case Visibility::seen: return "seen";
    case Visibility::behind: return "behind the camera";
    case Visibility::outside: return "outside the image";
    case Visibility::degenerate: return "degenerate";
  }
  return "not seen";
}

}  // namespace

skills::StereoView StereoSkillLaw::View::view() const {
  skills::StereoView v;
  v.x[0] = x[0], v.x[1] = x[1];
  v.X = X;
  v.ray_angle = ray_angle;
  return v;
}

StereoSkillLaw::StereoSkillLaw(std::shared_ptr<const RobotModel> nominal, std::shared_ptr<const FeatureVision> vision,
                               StereoSkillParams p)
    : nominal_(std::move(nominal)), vision_(std::move(vision)), p_(std::move(p)) {
  if (!nominal_ || !vision_) throw std::invalid_argument("stereo_skill: needs a robot and cameras");
  if (p_.frame < 0 || p_.frame >= static_cast<int>(nominal_->frame_names().size()))
    throw std::invalid_argument("stereo_skill: no robot frame " + std::to_string(p_.frame));
  const auto& cams = vision_->cameras();
  for (int i = 0; i < 2; ++i) {
    const int c = p_.cameras[i];
    if (c < 0 || c >= static_cast<int>(cams.size())) throw std::invalid_argument("stereo_skill: no camera " + std::to_string(c));
    const CameraSpec& cam = cams[static_cast<std::size_t>(c)];
    const auto* pin = dynamic_cast<const PinholeModel*>(cam.nominal.get());
    if (!pin) throw std::invalid_argument("stereo_skill: camera '" + cam.name + "' is not a pinhole camera");
    if (cam.mount_nominal.frame >= 0)
      throw std::invalid_argument("stereo_skill: camera '" + cam.name + "' is on the robot; the skills need fixed cameras");
    k_[i] = pin->intrinsics();
    const Pose& T = cam.mount_nominal.frame_T_camera;  // world_T_camera
    rig_.cam[i].R = T.linear().transpose();
    rig_.cam[i].c = T.translation();
  }
  if (p_.cameras[0] == p_.cameras[1]) throw std::invalid_argument("stereo_skill: the two cameras are the same");
  const CameraTiming& t0 = cams[static_cast<std::size_t>(p_.cameras[0])].timing;
  const CameraTiming& t1 = cams[static_cast<std::size_t>(p_.cameras[1])].timing;
  if (t0.frame_rate != t1.frame_rate || t0.latency != t1.latency)
    throw std::invalid_argument("stereo_skill: the two cameras need the same frame_rate and latency");

  const auto& scene = vision_->scene();
  names_.resize(scene.size());
  tool_local_.assign(scene.size(), skills::Vec3::Zero());
  for (std::size_t i = 0; i < scene.size(); ++i) names_[i] = scene[i].name;
  std::vector<bool> used(scene.size(), false);
  const auto point = [&](int i, bool on_tool, const std::string& what) {
    if (i < 0 || i >= static_cast<int>(scene.size()) ||
        !std::holds_alternative<ScenePoint>(scene[static_cast<std::size_t>(i)].shape))
      throw std::invalid_argument("stereo_skill: " + what + " is not a scene point");
    const SceneFeature& f = scene[static_cast<std::size_t>(i)];
    if (on_tool && f.frame != p_.frame)
      throw std::invalid_argument("stereo_skill: " + what + " '" + f.name + "' is not on the tool's frame");
    if (!on_tool && f.frame >= 0)
      throw std::invalid_argument("stereo_skill: " + what + " '" + f.name + "' is on the robot, not on the target");
    if (on_tool) tool_local_[static_cast<std::size_t>(i)] = std::get<ScenePoint>(f.shape).p;
    used[static_cast<std::size_t>(i)] = true;
  };
  const auto operand = [&](const skills::Operand& o, bool on_tool, const std::string& what) {
    point(o.a, on_tool, what);
    if (o.line()) point(o.b, on_tool, what);
  };
  for (const SkillEntry& e : p_.skills) {
    if (!e.skill) throw std::invalid_argument("stereo_skill: an empty skill");
    operand(e.skill->tool(), true, e.name + "'s tool operand");
    operand(e.skill->target(), false, e.name + "'s target operand");
    rows_ += e.skill->rows();
  }
  if (p_.centre >= 0) point(p_.centre, true, "the rotation centre");
  if (p_.approach.enabled) {
    point(p_.approach.from, false, "the approach axis"), point(p_.approach.to, false, "the approach axis");
    point(p_.approach.tool, true, "the approach's tool point"), point(p_.approach.target, false, "the approach's target point");
  }
  for (std::size_t i = 0; i < used.size(); ++i)
    if (used[i]) points_.push_back(static_cast<int>(i));
  // the position-based comparator has 3 rows a skill
  if (p_.feedback == SkillFeedback::position) rows_ = 3 * static_cast<int>(p_.skills.size());
  if (rows_ == 0 || rows_ > kMaxTaskRows)
    throw std::invalid_argument("stereo_skill: " + std::to_string(rows_) + " error rows (1 to " +
                                std::to_string(kMaxTaskRows) + ")");
  for (int i = 0; i < nominal_->dof(); ++i) limits_.push_back(nominal_->joint_limits(i));
}

std::vector<int> StereoSkillLaw::goal_features() const {
  std::vector<int> out;
  for (const SkillEntry& e : p_.skills)
    for (int i : {e.skill->target().a, e.skill->target().b})
      if (i >= 0 && std::find(out.begin(), out.end(), i) == out.end()) out.push_back(i);
  return out;
}

std::shared_ptr<RobotData> StereoSkillLaw::make_data() const {
  return std::shared_ptr<RobotData>(nominal_->make_data());
}

void StereoSkillLaw::make_view(const CameraImage& left, const CameraImage& right, View& v) const {
  const std::size_t n = vision_->scene().size();
  for (auto& x : v.x) x.assign(n, skills::Vec2::Zero());
  v.X.assign(n, skills::Vec3::Zero());
  v.ray_angle.assign(n, 0.0);
  const CameraImage* img[2] = {&left, &right};
  for (int p : points_) {
    const auto i = static_cast<std::size_t>(p);
    for (int c = 0; c < 2; ++c) {
      const FeatureImage& f = (*img[c])[i];
      if (!f.visible) {
        const std::string cam = vision_->cameras()[static_cast<std::size_t>(p_.cameras[c])].name;
        throw ModelFailure("point " + names_[i] + " is " + why_text(f.why) + " of camera " + cam);
      }
      const PinholeIntrinsics& k = k_[c];
      Eigen::Vector2d x = normalised_from_pixel(k, Eigen::Vector2d(f.value[0], f.value[1]));
      if (k.k1 != 0.0 || k.k2 != 0.0 || k.k3 != 0.0 || k.p1 != 0.0 || k.p2 != 0.0) x = undistort(k, x);
      v.x[c][i] = x;
    }
    const skills::Triangulation t = skills::triangulate(rig_, v.x[0][i], v.x[1][i]);
    v.X[i] = t.point, v.ray_angle[i] = t.ray_angle;
  }
}

skills::Vec3 StereoSkillLaw::centre(const View& v) const {
  return p_.centre >= 0 ? v.X[static_cast<std::size_t>(p_.centre)] : skills::Vec3::Zero();
}

void StereoSkillLaw::update(const CameraImage& left, const CameraImage& right, RobotData& d, const JointVec& q,
                            ServoMemory& sv) const {
  View view;
  make_view(left, right, view);
  skills::StereoView sview = view.view();
  sview.rig = &rig_;
  // the tool's points where the robot's kinematics put them (the position-based comparator)
  std::vector<skills::Vec3> tool_world;
  if (p_.feedback == SkillFeedback::position) {
    const Pose T_wf = nominal_->frame_pose(d, q, p_.frame);
    tool_world.assign(view.X.size(), skills::Vec3::Zero());
    for (std::size_t i = 0; i < tool_world.size(); ++i) tool_world[i] = T_wf * tool_local_[i];
  }
  // Jacobian at the estimates: the centre's estimate, or the kinematic centre for position feedback
  skills::Vec3 O = centre(view);
  if (p_.feedback == SkillFeedback::position && p_.centre >= 0) O = tool_world[static_cast<std::size_t>(p_.centre)];

  ServoVec e;
  TaskMatrix J;
  e.resize(rows_), J.resize(rows_, 6);
  int r = 0;
  skills::Rows es;
  skills::RowsJ Js;
  for (const SkillEntry& s : p_.skills) {
    if (p_.feedback == SkillFeedback::image) {
      const std::string why = s.skill->singular(sview, p_.singular_angle, names_);
      if (!why.empty()) throw ModelFailure("singular configuration for " + s.name + ": " + why);
      s.skill->image_error(sview, O, es, Js);
    } else {
      s.skill->position_error(sview, tool_world, O, es, Js);
    }
    e.segment(r, es.size()) = es;
    J.middleRows(r, Js.rows()) = Js;
    r += static_cast<int>(es.size());
  }
  if (p_.motion == SkillMotion::translation) J.rightCols<3>().setZero();

  const Eigen::CompleteOrthogonalDecomposition<TaskMatrix> cod(J);
  Vec6 u = -p_.gain * cod.solve(e);
  // the superimposed motion, in the directions the constraint leaves free
  Vec6 extra = p_.secondary;
  sv.approach = 0.0;
  if (p_.approach.enabled) {
    const Approach& a = p_.approach;
    const auto X = [&](int i) { return view.X[static_cast<std::size_t>(i)]; };
    const skills::Vec3 dir = (X(a.to) - X(a.from)).normalized();
    sv.approach = (X(a.target) - X(a.tool)).dot(dir);
    if (a.when_e_below <= 0.0 || e.norm() < a.when_e_below)
      extra.head<3>() += std::clamp(a.gain * sv.approach, -a.speed, a.speed) * dir;
  }
  if (p_.motion == SkillMotion::translation) extra.tail<3>().setZero();
  if (!extra.isZero(0.0)) u += extra - cod.pseudoInverse() * (J * extra);

  sv.e = e;
  sv.s.resize(0), sv.s_des.resize(0);
  sv.e_norm = e.norm();
  sv.gain = p_.gain;
  sv.v = u;
  ++sv.iteration;
  const bool approached = !p_.approach.enabled || std::abs(sv.approach) < p_.approach.tolerance;
  sv.converged = p_.stop_e_norm > 0.0 && sv.e_norm < p_.stop_e_norm && approached;
  sv.stop = (sv.converged && p_.stop_at_convergence) || (p_.max_iterations > 0 && sv.iteration >= p_.max_iterations);
}

Vec6 StereoSkillLaw::frame_twist(const Pose& T_wf, const skills::Vec3& O, const Vec6& u) const {
  Vec6 xi = u;
  xi.head<3>() += u.tail<3>().cross(T_wf.translation() - O);
  return xi;
}

void StereoSkillLaw::control(const Observation& o, double dt, ControlMemory& mem) const {
  if (!mem.law_data) mem.law_data = make_data();
  ServoMemory& sv = mem.servo;
  JointVec q, qd;
  measured_joints(o, q, qd);
  check_joint_ranges(limits_, q);
  const auto c0 = static_cast<std::size_t>(p_.cameras[0]), c1 = static_cast<std::size_t>(p_.cameras[1]);
  if (sv.iteration < 0 || o.image_frame[c0] != sv.frame) {
    update(o.images[c0], o.images[c1], *mem.law_data, q, sv);
    sv.frame = o.image_frame[c0];
    if (sv.delayed.full()) throw ModelFailure("stereo_skill: more than 256 commands in flight (delay too long)");
    sv.delayed.push(o.t + p_.delay, sv.v);
  }
  sv.delayed.advance(o.t, 0.5 * dt);
  // the screw acting now, about the centre where the robot's kinematics put it
  Vec6 u = sv.delayed.applied;
  const Pose T_wf = nominal_->frame_pose(*mem.law_data, q, p_.frame);
  const skills::Vec3 O = p_.centre >= 0 ? skills::Vec3(T_wf * tool_local_[static_cast<std::size_t>(p_.centre)])
                                        : skills::Vec3::Zero();
  Vec6 xi = frame_twist(T_wf, O, u);
  if (p_.max_speed > 0.0) {
    const double speed = xi.head<3>().norm();
    if (speed > p_.max_speed) xi *= p_.max_speed / speed;
  }
  mem.e.setZero(o.dof());
  mem.edot.setZero(o.dof());
  frame_twist_to_joints(*nominal_, *mem.law_data, p_.frame, xi, q, p_.damping, mem.qd_ref);
}

}  // namespace vservo
