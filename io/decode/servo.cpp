// controller.type: visual_servo, the classical schemes (docs/scenario-schema.md#visual-servo):
//   scheme     ibvs | pbvs | 2.5d   (a feature list; or `features` given one by one)
//   feature    point | line | segment | point3d | pose | hybrid
//   estimator  gauss_newton          (the target's pose from its points)
#include "io/decode/components.hpp"

#include "sim/control/visual_servo.hpp"
#include "sim/simulation.hpp"
#include "sim/vision/feature_vision.hpp"

namespace vservo::decode {

namespace {

// The scene feature called `name` (its index), or a one-line error at `at`.
int scene_index(const FeatureVision& v, const std::string& name, const Node& at, const std::string& key) {
  for (std::size_t i = 0; i < v.scene().size(); ++i)
    if (v.scene()[i].name == name) return static_cast<int>(i);
  std::string valid;
  for (const SceneFeature& f : v.scene()) valid += (valid.empty() ? "" : ", ") + f.name;
  cfg::fail(at, key, "no scene feature " + cfg::quote(name) + " (scene: " + valid + ")");
}

ServoFeature read_feature_entry(Reader& r, const FeatureVision& v, std::set<std::string>& names) {
  ServoFeature f;
  f.type = r.choice("type", ServoFeatureType::point,
                    {{"point", ServoFeatureType::point}, {"line", ServoFeatureType::line},
                     {"segment", ServoFeatureType::segment}, {"point3d", ServoFeatureType::point3d},
                     {"pose", ServoFeatureType::pose}, {"hybrid", ServoFeatureType::hybrid}});
  std::string def;
  if (f.type != ServoFeatureType::pose) {
    const std::string scene = r.text("of", "");
    const Node* at = r.node("of");
    if (!at) cfg::fail(r.anchor(), r.sub("of"), "missing: the scene feature this feature is made of");
    f.scene = scene_index(v, scene, *at, r.sub("of"));
    def = scene + (f.type == ServoFeatureType::point3d ? "_3d" : f.type == ServoFeatureType::hybrid ? "_h" : "");
  } else {
    def = "pose";
    f.translation = r.choice("translation", f.translation,
                             {{"desired_to_current", vs::PoseTranslation::desired_to_current},
                              {"camera_to_target", vs::PoseTranslation::camera_to_target}});
  }
  f.name = r.text("name", def);
  const Node* at = r.node("name") ? r.node("name") : &r.anchor();
  const bool plain = plain_name(f.name);
  if (!plain) cfg::fail(*at, r.sub("name"), "expected a name of letters, digits and '_', up to 64");
  if (!names.insert(f.name).second)
    cfg::fail(*at, r.sub("name"), "the feature name " + cfg::quote(f.name) + " is taken: give each a `name`");
  r.finish();
  return f;
}

}  // namespace

StopRule read_stop(Reader st) {
  StopRule s;
  s.e_norm = st.number("e_norm", s.e_norm, kNonNegative);
  s.iterations = st.integer("iterations", s.iterations, 0, kMaxSteps);
  s.at_convergence = st.boolean("at_convergence", s.at_convergence);
  st.finish();
  return s;
}

void read_visual_servo(Reader& r, Model& m, const Pose* camera_to_target) {
  const Node* type_node = r.node("type");
  const Node& at = type_node ? *type_node : r.anchor();
  if (!m.vision)
    cfg::fail(at, r.sub("type"), "visual_servo needs a camera list and a scene (cameras, scene)");
  const std::shared_ptr<const FeatureVision> given = m.vision;  // v stays valid if the target moves
  const FeatureVision& v = *given;
  VisualServoParams p;
  {
    const std::string name = r.text("camera", v.cameras().front().name);
    p.camera = -1;
    for (std::size_t c = 0; c < v.cameras().size(); ++c)
      if (v.cameras()[c].name == name) p.camera = static_cast<int>(c);
    if (p.camera < 0) cfg::fail(*r.node("camera"), r.sub("camera"), "no camera " + cfg::quote(name) + " in cameras");
  }
  const CameraSpec& cam = v.cameras()[static_cast<std::size_t>(p.camera)];
  const Node& cam_at = r.node("camera") ? *r.node("camera") : at;
  if (cam.nominal->type() != "pinhole")
    cfg::fail(cam_at, r.sub("camera"), "camera " + cfg::quote(cam.name) + " is " + std::string(cam.nominal->type()) +
                                           ": visual_servo needs a pinhole camera");

  enum class Scheme { ibvs, pbvs, hybrid };
  const Scheme scheme = r.choice("scheme", Scheme::ibvs,
                                 {{"ibvs", Scheme::ibvs}, {"pbvs", Scheme::pbvs}, {"2.5d", Scheme::hybrid}});
  // The target: the points on the frame of the first scene point (eye-in-hand: a world target;
  // eye-to-hand: a robot frame past the fixed camera).
  int first = -1;
  for (std::size_t i = 0; i < v.scene().size() && first < 0; ++i)
    if (std::holds_alternative<ScenePoint>(v.scene()[i].shape)) first = static_cast<int>(i);
  const int target_frame = first >= 0 ? v.scene()[static_cast<std::size_t>(first)].frame : -1;
  for (std::size_t i = 0; i < v.scene().size(); ++i)
    if (std::holds_alternative<ScenePoint>(v.scene()[i].shape) && v.scene()[i].frame == target_frame)
      p.pose_points.push_back(static_cast<int>(i));

  std::set<std::string> names;
  const Node* list = r.node("features");
  if (list) {
    for (Reader& f : r.items("features")) p.features.push_back(read_feature_entry(f, v, names));
    if (p.features.empty()) cfg::fail(*list, r.sub("features"), "expected at least one feature");
    if (r.has("scheme")) cfg::fail(*r.node("scheme"), r.sub("scheme"), "give a scheme or a features list, not both");
  } else {
    if (first < 0) cfg::fail(at, r.sub("scheme"), "the scheme servos on the scene's points: the scene has none");
    switch (scheme) {
      case Scheme::ibvs:
        for (int i : p.pose_points) {
          ServoFeature f;
          f.scene = i;
          f.name = v.scene()[static_cast<std::size_t>(i)].name;
          p.features.push_back(f);
        }
        break;
      case Scheme::pbvs: {
        ServoFeature f;
        f.type = ServoFeatureType::pose;
        f.name = "pose";
        f.translation = r.choice("translation", f.translation,
                                 {{"desired_to_current", vs::PoseTranslation::desired_to_current},
                                  {"camera_to_target", vs::PoseTranslation::camera_to_target}});
        p.features.push_back(f);
        break;
      }
      case Scheme::hybrid: {
        ServoFeature f;
        f.type = ServoFeatureType::hybrid;
        const std::string name = r.text("reference_point", v.scene()[static_cast<std::size_t>(first)].name);
        f.scene = r.node("reference_point") ? scene_index(v, name, *r.node("reference_point"), r.sub("reference_point"))
                                            : first;
        f.name = "h";
        p.features.push_back(f);
        break;
      }
    }
  }
  // One target: every feature on the frame the camera does not move with.
  const bool eye_in_hand = cam.mount_nominal.frame >= 0;
  for (std::size_t k = 0; k < p.features.size(); ++k) {
    const ServoFeature& f = p.features[k];
    if (f.scene < 0) continue;
    const int fr = v.scene()[static_cast<std::size_t>(f.scene)].frame;
    const Node& fat = list ? list->seq[k] : at;
    const std::string key = list ? r.sub("features") + "[" + std::to_string(k) + "]" : r.sub("scheme");
    if (fr != target_frame)
      cfg::fail(fat, key, "feature " + cfg::quote(f.name) + " is not on the target's frame (the first scene point's)");
  }
  if (eye_in_hand && target_frame >= 0)
    cfg::fail(cam_at, r.sub("camera"), "camera " + cfg::quote(cam.name) +
                                           " is on a robot frame and so are the target's points: put the target in the world (eye-in-hand) or the camera in the world (eye-to-hand)");
  if (!eye_in_hand && target_frame < 0)
    cfg::fail(cam_at, r.sub("camera"), "camera " + cfg::quote(cam.name) +
                                           " is fixed in the world and so is the target: mount the camera on the robot (eye-in-hand) or the target's points on a robot frame (eye-to-hand)");
  p.eye_in_hand = eye_in_hand;
  p.frame = eye_in_hand ? cam.mount_nominal.frame : target_frame;

  if (camera_to_target) {
    if (!eye_in_hand)
      cfg::fail(at, "initial.camera_to_target", "the target is on the robot (eye-to-hand): place the robot with initial.q");
    // the true robot and mount: where the target really is relative to the camera
    const auto arm = m.arm_offsets.empty() ? m.arm : m.arm->with_offsets(m.arm_offsets);
    const auto data = arm->make_data();
    const Pose w_T_c = v.camera_pose(p.camera, arm.get(), data.get(), m.sim.q0, true);
    std::vector<SceneFeature> scene = v.scene();
    for (SceneFeature& f : scene)
      if (f.frame < 0) f.target.pose0 = w_T_c * *camera_to_target * f.target.pose0;
    m.vision = std::make_shared<FeatureVision>(v.cameras(), std::move(scene));
  }
  p.cd_T_o = read_pose(r.section("goal"));
  if (!(p.cd_T_o.translation().norm() > 0.0))
    cfg::fail(r.node("goal") ? *r.node("goal") : at, r.sub("goal"),
              "missing: the desired camera-to-target pose (translation m, rotation theta-u rad)");
  p.interaction = r.choice("interaction", p.interaction,
                           {{"current", InteractionAt::current}, {"desired", InteractionAt::desired},
                            {"mean", InteractionAt::mean}});
  p.depth = r.choice("depth", p.depth,
                     {{"current", DepthFrom::current}, {"desired", DepthFrom::desired},
                      {"estimated", DepthFrom::estimated}});
  p.depth_scale = r.number("depth_scale", p.depth_scale, kPositive);
  const Node* gain = r.node("gain");
  if (gain && gain->kind == Kind::map) {
    Reader g = r.section("gain");
    p.adaptive = true;
    p.adaptive_gain.at_zero = g.number("at_zero", p.adaptive_gain.at_zero, kPositive);
    p.adaptive_gain.at_infinity = g.number("at_infinity", p.adaptive_gain.at_infinity, kPositive);
    p.adaptive_gain.slope_at_zero = g.number("slope_at_zero", p.adaptive_gain.slope_at_zero, kNonNegative);
    g.finish();
  } else {
    p.gain = r.number("gain", p.gain, kPositive);
  }
  p.mu = r.number("smooth_start", 0.0, kNonNegative);
  p.secondary = r.vector<6>("secondary", vs::Vec6::Zero());
  {
    const StopRule st = read_stop(r.section("stop"));
    p.stop_e_norm = st.e_norm, p.max_iterations = st.iterations, p.stop_at_convergence = st.at_convergence;
  }
  p.damping = r.number("damping", p.damping, kNonNegative);
  r.choice("pose_estimator", 0, {{"gauss_newton", 0}});
  const auto estimator = std::make_shared<vs::GaussNewtonPose>();
  try {
    m.law = std::make_shared<VisualServoLaw>(m.arm, m.vision, std::move(p), estimator);
  } catch (const std::invalid_argument& e) {
    cfg::fail(at, r.sub("type"), e.what());
  }
  const auto& law = static_cast<const VisualServoLaw&>(*m.law);
  m.servo.camera = law.params().camera;
  m.servo.goal = law.params().cd_T_o;
  m.servo.target = law.params().features.front().scene >= 0 ? law.params().features.front().scene
                                                             : law.params().pose_points.front();
}

}  // namespace vservo::decode
