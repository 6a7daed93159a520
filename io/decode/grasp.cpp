// The grasping scene (docs/scenario-schema.md#grasping): table, objects, hand, contact, force
// sensor, and the tracker on a listed camera; and the phased law (controller.type phases) with
// its registry of behaviours (docs/phases.md):
//   center    the centering P law
//   lateral   the sideways move and the depth from its disparity
//   approach  Koch's hybrid approach with the excitation and the triangulation
//   move      a straight move of the TCP (the guarded descent, the lift)
//   gripper   close or open the hand
#include "io/decode/components.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <set>

#include "sim/control/phases.hpp"
#include "sim/control/phases/behaviours.hpp"
#include "sim/grasp/objects.hpp"
#include "sim/vision/tracker.hpp"

namespace vservo::decode {

namespace {

constexpr Range kUnit{0.0, 1.0, true};  // (0, 1]

int robot_frame(Reader& r, const char* key, const RobotModel& arm) {
  const std::string name = r.text(key, arm.frame_names().back());
  const int f = arm.frame_index(name);
  if (f < 0) {
    std::string valid;
    for (const std::string& n : arm.frame_names()) valid += (valid.empty() ? "" : ", ") + n;
    cfg::fail(r.node(key) ? *r.node(key) : r.anchor(), r.sub(key),
              "no frame " + cfg::quote(name) + " in the robot (frames: " + valid + ")");
  }
  return f;
}

Vec3 unit_vector(Reader& r, const char* key, const Vec3& def) {
  const Vec3 v = r.vector<3>(key, def);
  if (!(v.norm() > 1e-12)) cfg::fail(*r.node(key), r.sub(key), "expected a non-zero direction");
  return v.normalized();
}

GraspFailure read_failure(Reader& r, const char* key, GraspFailure def) {
  return r.choice(key, def,
                  {{"features_lost", GraspFailure::features_lost},
                   {"wrong_estimate", GraspFailure::wrong_estimate},
                   {"ik_excursion", GraspFailure::ik_excursion},
                   {"orientation", GraspFailure::orientation},
                   {"no_contact", GraspFailure::no_contact},
                   {"slipped", GraspFailure::slipped},
                   {"timeout", GraspFailure::timeout}});
}

}  // namespace

std::vector<SceneFeature> read_grasp_objects(Reader& top, Model& m) {
  std::vector<SceneFeature> features;
  if (!top.has("objects")) return features;
  GraspTask& g = m.grasp;
  g.enabled = true;
  {
    Reader t = top.section("table");
    g.table = t.number("height", g.table);
    t.finish();
  }
  std::set<std::string> names;
  for (Reader& o : top.items("objects")) {
    grasp::Object ob;
    ob.name = o.text("name", "");
    if (!plain_name(ob.name))
      cfg::fail(o.node("name") ? *o.node("name") : o.anchor(), o.sub("name"),
                "expected a name of 1 to 64 letters, digits and '_', got " + cfg::quote(ob.name));
    if (!names.insert(ob.name).second) cfg::fail(*o.node("name"), o.sub("name"), "a second object " + cfg::quote(ob.name));
    ob.shape = o.choice("shape", ob.shape,
                        {{"box", grasp::Shape::box}, {"sphere", grasp::Shape::sphere}, {"cylinder", grasp::Shape::cylinder}});
    ob.label = o.text("label", ob.shape == grasp::Shape::box ? "box" : ob.shape == grasp::Shape::sphere ? "sphere" : "cylinder");
    // extents along the object's x, y, z: a sphere's all its diameter, a lying cylinder's
    // [diameter, length, diameter]
    ob.size = o.vector<3>("size", ob.size, kPositive);
    if (ob.shape == grasp::Shape::sphere && !(ob.size.y() == ob.size.x() && ob.size.z() == ob.size.x()))
      cfg::fail(*o.node("size"), o.sub("size"), "a sphere's size is [d, d, d]");
    if (ob.shape == grasp::Shape::cylinder && ob.size.z() != ob.size.x())
      cfg::fail(*o.node("size"), o.sub("size"), "a lying cylinder's size is [diameter, length, diameter]");
    ob.position = o.vector<2>("position", ob.position);
    ob.yaw = o.number("yaw", ob.yaw);
    ob.mass = o.number("mass", ob.mass, kNonNegative);
    const long count = o.integer("features", 8, 2, 64);
    if (count % 2 != 0) cfg::fail(*o.node("features"), o.sub("features"), "expected an even count (the features are symmetric)");
    o.finish();
    const Pose pose = ob.pose(g.table);
    const std::vector<Vec3> pts = grasp::surface_features(ob, static_cast<int>(count));
    for (std::size_t i = 0; i < pts.size(); ++i) {
      SceneFeature f;
      f.name = ob.name + "_f" + std::to_string(i + 1);
      f.shape = ScenePoint{pts[i]};
      f.frame = -1;
      f.target.pose0 = pose;
      features.push_back(std::move(f));
    }
    g.objects.push_back(std::move(ob));
  }
  if (g.objects.empty()) cfg::fail(*top.node("objects"), "objects", "expected at least one object");
  return features;
}

void read_grasp_rest(Reader& top, Model& m) {
  GraspTask& g = m.grasp;
  const Node& root = top.anchor();
  if (!g.enabled) {
    for (const char* k : {"hand", "tracker", "contact", "force_sensor", "table"})
      if (top.has(k)) cfg::fail(*top.node(k), k, "needs objects (the grasping scene)");
    return;
  }
  if (!top.has("hand")) cfg::fail(root, "hand", "missing: a grasping scene needs the hand");
  {
    Reader h = top.section("hand");
    grasp::Hand& hand = g.hand;
    hand.frame = robot_frame(h, "frame", *m.arm);
    if (h.has("tcp")) hand.frame_T_tcp = read_pose(h.section("tcp"));
    hand.opening = h.number("opening", hand.opening, kPositive);
    hand.finger_length = h.number("finger_length", hand.finger_length, kPositive);
    hand.finger_width = h.number("finger_width", hand.finger_width, kPositive);
    hand.palm_size = h.number("palm_size", hand.palm_size, kPositive);
    hand.grip_force = h.number("grip_force", hand.grip_force, kNonNegative);
    hand.friction = h.number("friction", hand.friction, kNonNegative);
    g.lifted = h.number("lifted", g.lifted, kPositive);
    h.finish();
  }
  {
    Reader c = top.section("contact");
    g.contact.stiffness = c.number("stiffness", g.contact.stiffness, kPositive);
    g.contact.damping = c.number("damping", g.contact.damping, kNonNegative);
    c.finish();
  }
  {
    Reader f = top.section("force_sensor");
    g.force_noise = f.number("noise", g.force_noise, kNonNegative);
    f.finish();
  }
  g.gravity = m.robot.gravity;
  if (!top.has("tracker")) cfg::fail(root, "tracker", "missing: the grasping scene's object is seen through a tracker");
  Reader t = top.section("tracker");
  TrackerParams p;
  const FeatureVision& v = *m.vision;
  const std::string cam = t.text("camera", v.cameras().front().name);
  p.camera = -1;
  for (std::size_t c = 0; c < v.cameras().size(); ++c)
    if (v.cameras()[c].name == cam) p.camera = static_cast<int>(c);
  if (p.camera < 0) cfg::fail(t.node("camera") ? *t.node("camera") : t.anchor(), t.sub("camera"), "no camera " + cfg::quote(cam));
  const std::string object = t.text("object", g.objects.front().name);
  g.target = -1;
  for (std::size_t k = 0; k < g.objects.size(); ++k)
    if (g.objects[k].name == object) g.target = static_cast<int>(k);
  if (g.target < 0) cfg::fail(t.node("object") ? *t.node("object") : t.anchor(), t.sub("object"), "no object " + cfg::quote(object));
  const std::string prefix = object + "_f";
  Vec3 centroid = Vec3::Zero();
  for (std::size_t f = 0; f < v.scene().size(); ++f)
    if (v.scene()[f].name.rfind(prefix, 0) == 0 && v.scene()[f].frame < 0 && v.scene()[f].name.size() > prefix.size() &&
        v.scene()[f].name.find_first_not_of("0123456789", prefix.size()) == std::string::npos) {
      p.features.push_back(static_cast<int>(f));
      centroid += std::get<ScenePoint>(v.scene()[f].shape).p;
    }
  g.reference = centroid / static_cast<double>(p.features.size());
  p.drift = t.number("drift", p.drift, kNonNegative);
  p.loss_rate = t.number("loss_rate", p.loss_rate, kNonNegative);
  p.border = t.number("border", p.border, kNonNegative);
  if (const Node* occ = t.node("occluded")) {
    if (occ->kind != Kind::sequence) cfg::fail(*occ, t.sub("occluded"), "expected a list of [u0, v0, u1, v1] rectangles (px)");
    for (std::size_t i = 0; i < occ->seq.size(); ++i) {
      const Node& r = occ->seq[i];
      const std::string path = t.sub("occluded") + "[" + std::to_string(i) + "]";
      if (r.kind != Kind::sequence || r.seq.size() != 4) cfg::fail(r, path, "expected [u0, v0, u1, v1] (px)");
      Eigen::Vector4d box;
      for (int k = 0; k < 4; ++k) {
        double x = 0;
        if (r.seq[static_cast<std::size_t>(k)].kind != Kind::scalar || !parse_double(r.seq[static_cast<std::size_t>(k)].scalar, x) || !std::isfinite(x))
          cfg::fail(r.seq[static_cast<std::size_t>(k)], path + "[" + std::to_string(k) + "]", "expected a number (px)");
        box[k] = x;
      }
      if (!(box[2] > box[0] && box[3] > box[1])) cfg::fail(r, path, "expected u1 > u0 and v1 > v0");
      p.occluded.push_back(box);
    }
    std::vector<std::vector<double>> rec;
    for (const auto& b : p.occluded) rec.push_back({b[0], b[1], b[2], b[3]});
    t.record("occluded", rec);
  }
  p.min_features = static_cast<int>(t.integer("min_features", 3, 1, static_cast<long>(p.features.size())));
  for (Reader& j : t.items("jumps")) {
    TrackerParams::Jump jump;
    jump.time = j.number("time", 0.0, kNonNegative);
    jump.shift = j.vector<2>("shift", Eigen::Vector2d::Zero());
    if (!p.jumps.empty() && jump.time < p.jumps.back().time)
      cfg::fail(j.node("time") ? *j.node("time") : j.anchor(), j.sub("time"), "expected the jumps in time order");
    j.finish();
    p.jumps.push_back(jump);
  }
  t.finish();
  const CameraSpec& spec = v.cameras()[static_cast<std::size_t>(p.camera)];
  g.camera = p.camera;
  m.tracker = std::make_shared<Tracker>(std::move(p), spec.nominal->width(), spec.nominal->height());
}

void read_phased_law(Reader& r, Model& m) {
  const Node& at = r.anchor();
  if (!m.tracker) cfg::fail(at, r.sub("type"), "a phases law works on a tracker's selection: give objects, hand and tracker");
  PhasedParams p;
  p.camera = m.tracker->params().camera;
  p.frame = m.grasp.hand.frame;
  p.frame_T_tcp = m.grasp.hand.frame_T_tcp;
  const CameraSpec& cam = m.vision->cameras()[static_cast<std::size_t>(p.camera)];
  if (cam.mount_nominal.frame != p.frame)
    cfg::fail(at, r.sub("type"), "the tracker's camera " + cfg::quote(cam.name) + " must be mounted on the hand's frame " +
                                     cfg::quote(m.arm->frame_names()[static_cast<std::size_t>(p.frame)]));
  const double rate = cam.timing.frame_rate;
  p.period = r.number("period", rate > 0.0 ? 1.0 / rate : p.period, kPositive);
  p.motion = r.choice("motion", p.motion,
                      {{"inverse_kinematics", JointMotion::inverse_kinematics}, {"jacobian", JointMotion::jacobian}});
  if (const Node* seed = r.node("ik_seed"); seed && seed->kind == Kind::sequence) {
    p.ik_seed_current = false;
    p.ik_seed = r.joint_vector("ik_seed", JointVec(), m.dof());
  } else {
    r.choice("ik_seed", true, {{"current", true}});
  }
  p.centering = r.number("centering", p.centering, Range{0.0, 1.0});
  p.excursion = r.number("excursion", p.excursion, kPositive);
  p.damping = r.number("damping", p.damping, kNonNegative);
  const phases::RaysOf rays_of = r.choice("rays", phases::RaysOf::features,
                                          {{"features", phases::RaysOf::features}, {"centre", phases::RaysOf::centre}});
  const Node* list = r.node("phases");
  if (!list || list->kind != Kind::sequence || list->seq.empty())
    cfg::fail(list ? *list : at, r.sub("phases"), "expected a list of phases");
  std::set<std::string> names;
  int index = 0;
  for (Reader& ph : r.items("phases")) {
    Phase phase;
    phase.name = ph.text("name", "");
    if (!plain_name(phase.name))
      cfg::fail(ph.node("name") ? *ph.node("name") : ph.anchor(), ph.sub("name"),
                "expected a name of 1 to 64 letters, digits and '_', got " + cfg::quote(phase.name));
    if (!names.insert(phase.name).second) cfg::fail(*ph.node("name"), ph.sub("name"), "a second phase " + cfg::quote(phase.name));
    enum class Do { center, lateral, approach, move, gripper };
    if (!ph.has("do")) cfg::fail(ph.anchor(), ph.sub("do"), "missing: the phase's behaviour (center, lateral, approach, move, gripper)");
    const Do what = ph.choice("do", Do::center,
                              {{"center", Do::center}, {"lateral", Do::lateral}, {"approach", Do::approach},
                               {"move", Do::move}, {"gripper", Do::gripper}});
    double default_travel = kNaN;
    switch (what) {
      case Do::center: {
        phases::CenterParams c;
        c.gain = ph.number("gain", c.gain, kPositive);
        phase.behaviour = phases::make_center(c);
        break;
      }
      case Do::lateral: {
        phases::LateralParams l;
        l.baseline = ph.number("baseline", l.baseline, kPositive);
        l.speed = ph.number("speed", l.speed, kPositive);
        l.axis = ph.choice("axis", 0, {{"x", 0}, {"y", 1}});
        l.sign = ph.number("sign", 1.0);
        if (l.sign != 1.0 && l.sign != -1.0) cfg::fail(*ph.node("sign"), ph.sub("sign"), "expected 1 or -1");
        l.min_disparity = ph.number("min_disparity", l.min_disparity, kPositive);
        l.rays = rays_of;
        default_travel = l.baseline;
        phase.behaviour = phases::make_lateral(l);
        break;
      }
      case Do::approach: {
        phases::ApproachParams a;
        a.gain = ph.number("gain", a.gain, kUnit);
        a.offset = ph.vector<3>("offset", a.offset);
        a.max_speed = ph.number("max_speed", a.max_speed, kPositive);
        a.rotation_gain = ph.number("rotation_gain", a.rotation_gain, kNonNegative);
        {
          Reader e = ph.section("excitation");
          a.excitation_gain = e.number("gain", a.excitation_gain, kNonNegative);
          a.excitation_max = e.number("max", a.excitation_max, kNonNegative);
          a.excitation_frequency = e.number("frequency", a.excitation_frequency, kNonNegative);
          e.finish();
        }
        {
          Reader t = ph.section("triangulation");
          a.method = t.choice("method", a.method,
                              {{"least_squares", phases::Triangulation::least_squares},
                               {"midpoint", phases::Triangulation::midpoint}});
          a.window = static_cast<int>(t.integer("window", a.window, 0, 100000));
          a.min_angle = t.number("min_angle", a.min_angle, kNonNegative);
          t.finish();
        }
        a.freeze_within = ph.number("freeze_within", a.freeze_within, kNonNegative);
        a.rays = rays_of;
        if (m.grasp.approach_phase < 0) m.grasp.approach_phase = index, m.grasp.approach_offset = a.offset;
        phase.behaviour = phases::make_approach(a);
        break;
      }
      case Do::move: {
        phases::MoveParams mv;
        mv.direction = unit_vector(ph, "direction", mv.direction);
        mv.speed = ph.number("speed", mv.speed, kPositive);
        phase.behaviour = phases::make_move(mv);
        break;
      }
      case Do::gripper: {
        phases::GripperParams gp;
        gp.close = ph.choice("close", true, {{"true", true}, {"false", false}});
        phase.behaviour = phases::make_gripper(gp);
        break;
      }
    }
    {
      Reader u = ph.section("until");
      PhaseGuard& g = phase.until;
      g.e_below = u.optional_number("e_below", kNaN, kPositive);
      g.updates = static_cast<int>(u.integer("updates", 1, 1, 1000000));
      g.travelled = u.optional_number("travelled", default_travel, kPositive);
      g.force_above = u.optional_number("force_above", kNaN, kNonNegative);
      g.after = u.optional_number("after", kNaN, kNonNegative);
      u.finish();
      if (std::isnan(g.e_below) && std::isnan(g.travelled) && std::isnan(g.force_above) && std::isnan(g.after))
        cfg::fail(ph.node("until") ? *ph.node("until") : ph.anchor(), ph.sub("until"),
                  "missing: what ends the phase (e_below, travelled, force_above or after)");
      if (!std::isnan(g.force_above) && m.grasp.descent_phase < 0)
        m.grasp.descent_phase = index, m.grasp.force_threshold = g.force_above;
    }
    phase.timeout = ph.number("timeout", 0.0, kNonNegative);
    phase.max_travel = ph.number("max_travel", 0.0, kNonNegative);
    phase.on_limit = read_failure(ph, "on_limit", GraspFailure::timeout);
    ph.finish();
    m.grasp.phase_names.push_back(phase.name);
    p.phases.push_back(std::move(phase));
    ++index;
  }
  try {
    m.law = std::make_shared<PhasedLaw>(m.arm, m.vision, std::move(p));
  } catch (const std::exception& e) {
    cfg::fail(at, r.path(), e.what());
  }
}

}  // namespace vservo::decode
