#include "sim/control/visual_servo.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/QR>

#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "sim/camera/pinhole_model.hpp"
#include "sim/control/twist.hpp"

namespace vservo {

namespace {
using TaskMatrix = Eigen::Matrix<double, Eigen::Dynamic, 6, 0, kMaxTaskRows, 6>;
constexpr int kMaxPosePoints = 64;

const char* why_text(Visibility w) {
  switch (w) {
    case Visibility::seen: return "seen";
    case Visibility::behind: return "behind the camera";
    case Visibility::outside: return "outside the image";
    case Visibility::degenerate: return "through the optical centre";
  }
  return "not seen";
}

template <class Shape>
const Shape& shape_of(const FeatureVision& v, int i) {
  return std::get<Shape>(v.scene()[static_cast<std::size_t>(i)].shape);
}
}  // namespace

int ServoFeature::rows() const {
  switch (type) {
    case ServoFeatureType::point:
    case ServoFeatureType::line: return 2;
    case ServoFeatureType::segment: return 4;
    case ServoFeatureType::point3d: return 3;
    case ServoFeatureType::pose:
    case ServoFeatureType::hybrid: return 6;
  }
  return 0;
}

namespace {
// Each feature's components and their units, in row order.
std::vector<std::pair<std::string, std::string>> component_table(ServoFeatureType t) {
  switch (t) {
    case ServoFeatureType::point: return {{"x", "1"}, {"y", "1"}};
    case ServoFeatureType::line: return {{"rho", "1"}, {"theta", "rad"}};
    case ServoFeatureType::segment: return {{"xc", "1"}, {"yc", "1"}, {"l", "1"}, {"alpha", "rad"}};
    case ServoFeatureType::point3d: return {{"x", "m"}, {"y", "m"}, {"z", "m"}};
    case ServoFeatureType::pose:
      return {{"tx", "m"}, {"ty", "m"}, {"tz", "m"}, {"tux", "rad"}, {"tuy", "rad"}, {"tuz", "rad"}};
    case ServoFeatureType::hybrid:
      return {{"x", "1"}, {"y", "1"}, {"logz", "1"}, {"tux", "rad"}, {"tuy", "rad"}, {"tuz", "rad"}};
  }
  return {};
}
}  // namespace

std::vector<std::string> ServoFeature::components() const {
  std::vector<std::string> out;
  for (const auto& c : component_table(type)) out.push_back(c.first);
  return out;
}

std::vector<std::string> ServoFeature::units() const {
  std::vector<std::string> out;
  for (const auto& c : component_table(type)) out.push_back(c.second);
  return out;
}

double AdaptiveGain::operator()(double x) const {
  const double a = at_zero - at_infinity;
  if (a == 0.0) return at_infinity;
  return a * std::exp(-slope_at_zero / a * x) + at_infinity;
}

VisualServoLaw::VisualServoLaw(std::shared_ptr<const RobotModel> nominal,
                               std::shared_ptr<const FeatureVision> vision, VisualServoParams p,
                               std::shared_ptr<const vs::PoseEstimator> estimator)
    : nominal_(std::move(nominal)), vision_(std::move(vision)), p_(std::move(p)),
      estimator_(std::move(estimator)) {
  if (!nominal_ || !vision_) throw std::invalid_argument("visual_servo: needs a robot and cameras");
  if (p_.camera < 0 || p_.camera >= static_cast<int>(vision_->cameras().size()))
    throw std::invalid_argument("visual_servo: no camera " + std::to_string(p_.camera));
  const CameraSpec& cam = vision_->cameras()[static_cast<std::size_t>(p_.camera)];
  const auto* pin = dynamic_cast<const PinholeModel*>(cam.nominal.get());
  if (!pin) throw std::invalid_argument("visual_servo: camera '" + cam.name + "' is not a pinhole camera");
  k_ = pin->intrinsics();
  distorted_ = k_.k1 != 0.0 || k_.k2 != 0.0 || k_.k3 != 0.0 || k_.p1 != 0.0 || k_.p2 != 0.0;
  mount_ = cam.mount_nominal.frame_T_camera;
  for (int i = 0; i < nominal_->dof(); ++i) limits_.push_back(nominal_->joint_limits(i));
  if (p_.frame < 0 || p_.frame >= static_cast<int>(nominal_->frame_names().size()))
    throw std::invalid_argument("visual_servo: no robot frame " + std::to_string(p_.frame));
  const auto& scene = vision_->scene();
  const auto holds = [&](int i, auto tag) {
    return i >= 0 && i < static_cast<int>(scene.size()) &&
           std::holds_alternative<decltype(tag)>(scene[static_cast<std::size_t>(i)].shape);
  };
  for (const ServoFeature& f : p_.features) {
    bool ok = true;
    switch (f.type) {
      case ServoFeatureType::point: ok = holds(f.scene, ScenePoint{}); break;
      case ServoFeatureType::point3d: ok = holds(f.scene, ScenePoint{}), needs_pose_ = true; break;
      case ServoFeatureType::hybrid:
        ok = holds(f.scene, ScenePoint{}) && p_.depth != DepthFrom::desired, needs_pose_ = true;
        break;
      case ServoFeatureType::line:
        ok = holds(f.scene, SceneLine{});
        needs_pose_ = needs_pose_ || p_.interaction != InteractionAt::desired;
        break;
      case ServoFeatureType::segment:
        ok = holds(f.scene, SceneSegment{});
        needs_pose_ = needs_pose_ || p_.depth == DepthFrom::estimated;
        break;
      case ServoFeatureType::pose: needs_pose_ = true; break;
    }
    if (!ok) throw std::invalid_argument("visual_servo: feature '" + f.name + "' has no scene feature of its kind");
    rows_ += f.rows();
  }
  if (p_.depth == DepthFrom::estimated) needs_pose_ = true;
  if (rows_ == 0 || rows_ > kMaxTaskRows)
    throw std::invalid_argument("visual_servo: " + std::to_string(rows_) + " task rows (1 to " +
                                std::to_string(kMaxTaskRows) + ")");
  if (needs_pose_) {
    if (!estimator_) throw std::invalid_argument("visual_servo: the features need a pose estimator");
    for (int i : p_.pose_points)
      if (!holds(i, ScenePoint{})) throw std::invalid_argument("visual_servo: pose point " + std::to_string(i) + " is not a point");
    if (p_.pose_points.size() < 4 || p_.pose_points.size() > kMaxPosePoints)
      throw std::invalid_argument("visual_servo: the pose needs 4 to 64 of the target's points");
  }
}

std::shared_ptr<RobotData> VisualServoLaw::make_data() const {
  return std::shared_ptr<RobotData>(nominal_->make_data());
}

void VisualServoLaw::update(const CameraImage& image, double t, ServoMemory& sv) const {
  const FeatureVision& vis = *vision_;
  const CameraSpec& cam = vis.cameras()[static_cast<std::size_t>(p_.camera)];
  const auto normalise = [&](double u, double v) {
    const Eigen::Vector2d x = normalised_from_pixel(k_, Eigen::Vector2d(u, v));
    return distorted_ ? undistort(k_, x) : x;
  };
  const auto seen = [&](const ServoFeature& f) -> const FeatureImage& {
    const FeatureImage& fi = image[static_cast<std::size_t>(f.scene)];
    if (!fi.visible)
      throw ModelFailure("feature " + f.name + " is " + why_text(fi.why) + " of camera " + cam.name);
    return fi;
  };

  vs::Pose3 T = vs::Pose3::Identity();  // c_T_o, estimated
  if (needs_pose_) {
    std::array<Eigen::Vector3d, kMaxPosePoints> P;
    std::array<Eigen::Vector2d, kMaxPosePoints> x;
    int n = 0;
    for (int i : p_.pose_points) {
      const FeatureImage& fi = image[static_cast<std::size_t>(i)];
      if (!fi.visible) continue;
      P[n] = shape_of<ScenePoint>(vis, i).p;
      x[n] = normalise(fi.value[0], fi.value[1]);
      ++n;
    }
    if (n < 4)
      throw ModelFailure("the pose needs 4 of the target's points, camera " + cam.name + " sees " + std::to_string(n));
    if (!estimator_->estimate(P.data(), x.data(), n, sv.has_estimate ? &sv.estimate : nullptr, T))
      throw ModelFailure("the pose estimator found no pose of the target in camera " + cam.name);
    sv.estimate = T;
    sv.has_estimate = true;
  }

  const vs::Pose3& cd = p_.cd_T_o;
  const double ks = p_.depth_scale;
  const bool want_c = p_.interaction != InteractionAt::desired, want_d = p_.interaction != InteractionAt::current;
  const bool prev = sv.s.size() == rows_;  // the previous update's s: line angles stay continuous
  ServoVec s(rows_), sd(rows_);
  TaskMatrix Lc(rows_, 6), Ld(rows_, 6);
  int r = 0;
  for (const ServoFeature& f : p_.features) {
    switch (f.type) {
      case ServoFeatureType::point: {
        const FeatureImage& fi = seen(f);
        const Eigen::Vector3d& P = shape_of<ScenePoint>(vis, f.scene).p;
        const Eigen::Vector2d x = normalise(fi.value[0], fi.value[1]);
        const Eigen::Vector3d Pd = cd * P;
        const double Z = p_.depth == DepthFrom::current ? fi.depth
                       : p_.depth == DepthFrom::desired ? Pd.z() : (T * P).z();
        s.segment<2>(r) = x;
        sd.segment<2>(r) = vs::point_value(Pd);
        if (want_c) Lc.middleRows<2>(r) = vs::point_interaction(x.x(), x.y(), ks * Z);
        if (want_d) Ld.middleRows<2>(r) = vs::point_interaction(sd[r], sd[r + 1], ks * Pd.z());
        break;
      }
      case ServoFeatureType::line: {
        const FeatureImage& fi = seen(f);
        const SceneLine& l = shape_of<SceneLine>(vis, f.scene);
        // u cos + v sin = rho (px) => x (fx cos) + y (skew cos + fy sin) = rho - cx cos - cy sin
        const double c = std::cos(fi.value[1]), sn = std::sin(fi.value[1]);
        const double a = k_.fx * c, b = k_.skew * c + k_.fy * sn;
        const double nrm = std::hypot(a, b);
        double rho = (fi.value[0] - k_.cx * c - k_.cy * sn) / nrm, th = std::atan2(b, a);
        const double hint = prev ? sv.s[r + 1] : vs::line_value(cd * l.point, cd.linear() * l.direction)[1];
        if (std::abs(vs::angle_difference(th, hint)) > 0.5 * M_PI) rho = -rho, th = vs::angle_difference(th + M_PI, 0.0);
        s[r] = rho, s[r + 1] = th;
        const Eigen::Vector3d P0d = cd * l.point, dd = cd.linear() * l.direction;
        sd.segment<2>(r) = vs::line_value(P0d, dd, th);
        vs::Plane pd = vs::line_plane(P0d, dd);
        pd.D *= ks;
        Ld.middleRows<2>(r) = vs::line_interaction(sd[r], sd[r + 1], pd);
        if (needs_pose_) {
          vs::Plane pc = vs::line_plane(T * l.point, T.linear() * l.direction);
          pc.D *= ks;
          Lc.middleRows<2>(r) = vs::line_interaction(rho, th, pc);
        } else {
          Lc.middleRows<2>(r) = Ld.middleRows<2>(r);
        }
        break;
      }
      case ServoFeatureType::segment: {
        const FeatureImage& fi = seen(f);
        const SceneSegment& g = shape_of<SceneSegment>(vis, f.scene);
        const Eigen::Vector2d half = 0.5 * fi.value[2] * Eigen::Vector2d(std::cos(fi.value[3]), std::sin(fi.value[3]));
        const Eigen::Vector2d x1 = normalise(fi.value[0] - half.x(), fi.value[1] - half.y());
        const Eigen::Vector2d x2 = normalise(fi.value[0] + half.x(), fi.value[1] + half.y());
        const Eigen::Vector3d Ad = cd * g.a, Bd = cd * g.b;
        double Z1 = fi.depth, Z2 = fi.depth;  // current: the centre's depth for both ends
        if (p_.depth == DepthFrom::desired) Z1 = Ad.z(), Z2 = Bd.z();
        if (p_.depth == DepthFrom::estimated) Z1 = (T * g.a).z(), Z2 = (T * g.b).z();
        s[r] = 0.5 * (x1.x() + x2.x()), s[r + 1] = 0.5 * (x1.y() + x2.y());
        s[r + 2] = (x2 - x1).norm(), s[r + 3] = std::atan2(x2.y() - x1.y(), x2.x() - x1.x());
        sd.segment<4>(r) = vs::segment_value(Ad, Bd);
        Lc.middleRows<4>(r) = vs::segment_interaction(x1.x(), x1.y(), ks * Z1, x2.x(), x2.y(), ks * Z2);
        Ld.middleRows<4>(r) = vs::segment_interaction(Ad.x() / Ad.z(), Ad.y() / Ad.z(), ks * Ad.z(),
                                                      Bd.x() / Bd.z(), Bd.y() / Bd.z(), ks * Bd.z());
        break;
      }
      case ServoFeatureType::point3d: {
        const Eigen::Vector3d& P = shape_of<ScenePoint>(vis, f.scene).p;
        s.segment<3>(r) = T * P;
        sd.segment<3>(r) = cd * P;
        Lc.middleRows<3>(r) = vs::point3d_interaction(T * P);
        Ld.middleRows<3>(r) = vs::point3d_interaction(cd * P);
        break;
      }
      case ServoFeatureType::pose:
        s.segment<6>(r) = vs::pose_value(f.translation, T, cd);
        sd.segment<6>(r) = vs::pose_desired(f.translation, cd);
        Lc.middleRows<6>(r) = vs::pose_interaction(f.translation, T, cd);
        Ld.middleRows<6>(r) = vs::pose_interaction(f.translation, cd, cd);
        break;
      case ServoFeatureType::hybrid: {
        const FeatureImage& fi = seen(f);
        const Eigen::Vector3d& P = shape_of<ScenePoint>(vis, f.scene).p;
        const Eigen::Vector2d x = normalise(fi.value[0], fi.value[1]);
        const Eigen::Vector3d Pd = cd * P;
        const double Z = p_.depth == DepthFrom::current ? fi.depth : (T * P).z();
        const Eigen::Matrix3d cd_R_c = cd.linear() * T.linear().transpose();
        s.segment<6>(r) = vs::hybrid_value(Eigen::Vector3d(x.x() * Z, x.y() * Z, Z), Pd.z(), cd_R_c);
        sd.segment<6>(r) << Pd.x() / Pd.z(), Pd.y() / Pd.z(), 0, 0, 0, 0;
        Lc.middleRows<6>(r) = vs::hybrid_interaction(x.x(), x.y(), ks * Z, s.segment<3>(r + 3));
        Ld.middleRows<6>(r) = vs::hybrid_interaction(sd[r], sd[r + 1], ks * Pd.z(), Eigen::Vector3d::Zero());
        break;
      }
    }
    r += f.rows();
  }

  ServoVec e = s - sd;
  r = 0;
  for (const ServoFeature& f : p_.features) {  // angles: the shortest way round
    if (f.type == ServoFeatureType::line) e[r + 1] = vs::angle_difference(s[r + 1], sd[r + 1]);
    if (f.type == ServoFeatureType::segment) e[r + 3] = vs::angle_difference(s[r + 3], sd[r + 3]);
    r += f.rows();
  }
  if (p_.interaction == InteractionAt::mean) Lc = 0.5 * (Lc + Ld);
  const TaskMatrix& L = p_.interaction == InteractionAt::desired ? Ld : Lc;

  // w = L+ e: normal equations when L has 6 rows or more and is well conditioned, the
  // minimum-norm solution otherwise
  vs::Vec6 w;
  bool solved = false;
  if (rows_ >= 6) {
    // coefficient-wise products: at these sizes Eigen's blocked GEMM costs more than the sums
    vs::Mat6 N;
    N.noalias() = L.transpose().lazyProduct(L);
    const Eigen::LLT<vs::Mat6> llt(N);
    if (llt.info() == Eigen::Success) {
      const auto d = llt.matrixLLT().diagonal();
      if (d.minCoeff() > 1e-7 * d.maxCoeff()) {
        vs::Vec6 b;
        b.noalias() = L.transpose().lazyProduct(e);
        w = llt.solve(b), solved = true;
      }
    }
  }
  const bool project = !p_.secondary.isZero(0.0);
  Eigen::CompleteOrthogonalDecomposition<TaskMatrix> cod;
  if (!solved || project) {
    cod.compute(L);
    if (!solved) w = cod.solve(e);
  }

  sv.gain = p_.adaptive ? p_.adaptive_gain(w.lpNorm<Eigen::Infinity>()) : p_.gain;  // ViSP: |L+ e|_inf
  if (sv.iteration < 0) sv.v0 = w, sv.t0 = t;
  vs::Vec6 v = -sv.gain * w;
  if (p_.mu > 0.0) v += sv.gain * std::exp(-p_.mu * (t - sv.t0)) * sv.v0;
  if (project) {
    const vs::Mat6 Pn = vs::Mat6::Identity() - cod.pseudoInverse() * L;
    v += Pn * p_.secondary;
  }
  sv.s = s, sv.s_des = sd, sv.e = e;
  sv.e_norm = e.norm();
  sv.v = v;
  ++sv.iteration;
  sv.converged = p_.stop_e_norm > 0.0 && sv.e_norm < p_.stop_e_norm;
  sv.stop = (sv.converged && p_.stop_at_convergence) ||
            (p_.max_iterations > 0 && sv.iteration >= p_.max_iterations);
}

void VisualServoLaw::twist_to_joints(RobotData& d, const vs::Vec6& v, const JointVec& q,
                                     JointVec& qd_ref) const {
  // The moving body's twist at the camera origin, world axes: the camera's own (eye-in-hand),
  // or minus it for the body carrying the features past a fixed camera (eye-to-hand).
  const Pose T_wf = nominal_->frame_pose(d, q, p_.frame);
  const Pose T_wc = p_.eye_in_hand ? Pose(T_wf * mount_) : mount_;
  const double sign = p_.eye_in_hand ? 1.0 : -1.0;
  Eigen::Matrix<double, 6, 1> xi;
  xi.tail<3>() = sign * (T_wc.linear() * v.tail<3>());
  xi.head<3>() = sign * (T_wc.linear() * v.head<3>()) +
                 xi.tail<3>().cross(T_wf.translation() - T_wc.translation());
  frame_twist_to_joints(*nominal_, d, p_.frame, xi, q, p_.damping, qd_ref);
}

bool VisualServoLaw::goal_image(int c, CameraImage& out) const {
  if (c != p_.camera) return false;
  vision_->image_from(c, p_.cd_T_o, out);
  std::vector<char> used(out.size(), 0);
  for (const ServoFeature& f : p_.features)
    if (f.scene >= 0) used[static_cast<std::size_t>(f.scene)] = 1;
  for (int i : p_.pose_points) used[static_cast<std::size_t>(i)] = 1;
  for (std::size_t i = 0; i < out.size(); ++i)
    if (!used[i]) out[i].visible = false;
  return true;
}

void VisualServoLaw::control(const Observation& o, double, ControlMemory& mem) const {
  if (!mem.law_data) mem.law_data = make_data();
  ServoMemory& sv = mem.servo;
  const std::size_t c = static_cast<std::size_t>(p_.camera);
  if (sv.iteration < 0 || o.image_frame[c] != sv.frame) {
    update(o.images[c], o.t, sv);
    sv.frame = o.image_frame[c];
  }
  JointVec q, qd;
  measured_joints(o, q, qd);
  check_joint_ranges(limits_, q);
  mem.e.setZero(o.dof());
  mem.edot.setZero(o.dof());
  twist_to_joints(*mem.law_data, sv.v, q, mem.qd_ref);
}

}  // namespace vservo
