// controller.type: stereo_skill, Hager's positioning skills (docs/scenario-schema.md#stereo-skill):
//   skill      point_to_point | point_to_line | line_to_point      (primitives, sim/skills/)
//              alignment | positioned_alignment | rigid_link        (compositions of them)
//   feedback   image | position;  motion  screw | translation;  centre  base | a tool point
#include "io/decode/components.hpp"

#include "sim/control/stereo_skill.hpp"
#include "sim/simulation.hpp"
#include "sim/vision/feature_vision.hpp"

namespace vservo::decode {

namespace {

using skills::Operand;
using skills::SkillType;

// The scene point called `n.scalar`, or a one-line error.
int scene_point(const FeatureVision& v, const Node& n, const std::string& key) {
  if (n.kind != Kind::scalar) cfg::fail(n, key, "expected the name of a scene point, got " + show(n));
  for (std::size_t i = 0; i < v.scene().size(); ++i)
    if (v.scene()[i].name == n.scalar) {
      if (!std::holds_alternative<ScenePoint>(v.scene()[i].shape))
        cfg::fail(n, key, "scene feature " + cfg::quote(n.scalar) + " is not a point (the skills' operands are points)");
      return static_cast<int>(i);
    }
  std::string valid;
  for (const SceneFeature& f : v.scene())
    if (std::holds_alternative<ScenePoint>(f.shape)) valid += (valid.empty() ? "" : ", ") + f.name;
  cfg::fail(n, key, "no scene point " + cfg::quote(n.scalar) + " (points: " + valid + ")");
}

// A list of `count` scene points (a line: 2), each a name.
std::vector<int> point_list(const FeatureVision& v, const Node& n, const std::string& key, std::size_t count,
                            const char* what) {
  if (n.kind != Kind::sequence || n.seq.size() != count)
    cfg::fail(n, key, std::string("expected ") + what + ", got " + show(n));
  std::vector<int> out;
  for (std::size_t i = 0; i < count; ++i) out.push_back(scene_point(v, n.seq[i], key + "[" + std::to_string(i) + "]"));
  if (count == 2 && out[0] == out[1]) cfg::fail(n, key, "a line needs two different points");
  return out;
}

Operand line_of(const std::vector<int>& p) { return {p[0], p[1]}; }

struct Entry {
  SkillType type;
  Operand tool, target;
};

// One entry of `skills`: a primitive, or a composition expanded into primitives (Hager IV-B).
// An operand as written: a point's name, or lists of them (the resolved scenario reads back).
nlohmann::json names_of(const Node& n) {
  if (n.kind != Kind::sequence) return n.scalar;
  nlohmann::json a = nlohmann::json::array();
  for (const Node& item : n.seq) a.push_back(names_of(item));
  return a;
}

// Every point of an operand on the tool's frame (tool) or in the world (target).
void check_side(const FeatureVision& v, const Operand& o, int frame, bool tool, const Node& at, const std::string& key) {
  for (int i : {o.a, o.b}) {
    if (i < 0) continue;
    const SceneFeature& f = v.scene()[static_cast<std::size_t>(i)];
    if (tool && f.frame != frame)
      cfg::fail(at, key, "scene point " + cfg::quote(f.name) + " is not on the tool's frame: the tool's operands move with the robot");
    if (!tool && f.frame >= 0)
      cfg::fail(at, key, "scene point " + cfg::quote(f.name) + " is on the robot: the target's operands are fixed in the world");
  }
}

SkillGroup read_skill(Reader& r, const FeatureVision& v, int frame, std::size_t index, std::vector<Entry>& out,
                      std::set<std::string>& names) {
  enum class T { pp, pl, lp, alignment, positioned, rigid };
  const T t = r.choice("type", T::pp,
                       {{"point_to_point", T::pp}, {"point_to_line", T::pl}, {"line_to_point", T::lp},
                        {"alignment", T::alignment}, {"positioned_alignment", T::positioned},
                        {"rigid_link", T::rigid}});
  static constexpr const char* kAbbr[] = {"pp", "pl", "lp", "al", "pa", "rl"};
  static constexpr const char* kType[] = {"point_to_point", "point_to_line", "line_to_point",
                                          "alignment", "positioned_alignment", "rigid_link"};
  static constexpr int kDegree[] = {3, 2, 2, 4, 5, 6};
  const int ti = static_cast<int>(t);
  const Node* tool = r.node("tool");
  const Node* target = r.node("target");
  if (!tool) cfg::fail(r.anchor(), r.sub("tool"), "missing: the tool's operand (scene points on the robot)");
  if (!target) cfg::fail(r.anchor(), r.sub("target"), "missing: the target's operand (scene points in the world)");
  const std::string tk = r.sub("tool"), gk = r.sub("target");
  r.record("tool", names_of(*tool));
  r.record("target", names_of(*target));
  const std::size_t first = out.size();
  switch (t) {
    case T::pp: out.push_back({SkillType::point_to_point, {scene_point(v, *tool, tk)}, {scene_point(v, *target, gk)}}); break;
    case T::pl:
      out.push_back({SkillType::point_to_line, {scene_point(v, *tool, tk)},
                     line_of(point_list(v, *target, gk, 2, "a line: two scene points [P, Q]"))});
      break;
    case T::lp:
      out.push_back({SkillType::line_to_point, line_of(point_list(v, *tool, tk, 2, "a line: two scene points [A, B]")),
                     {scene_point(v, *target, gk)}});
      break;
    case T::alignment: {  // the tool line through both target points
      const Operand L = line_of(point_list(v, *tool, tk, 2, "the tool's line: two scene points [A, B]"));
      const auto st = point_list(v, *target, gk, 2, "the target's two points [S, T]");
      out.push_back({SkillType::line_to_point, L, {st[0]}});
      out.push_back({SkillType::line_to_point, L, {st[1]}});
      break;
    }
    case T::positioned: {  // tool S onto P, tool T onto the line P-Q
      const auto st = point_list(v, *tool, tk, 2, "the tool's two points [S, T]");
      const auto pq = point_list(v, *target, gk, 2, "the target's point and line [P, Q]");
      out.push_back({SkillType::point_to_point, {st[0]}, {pq[0]}});
      out.push_back({SkillType::point_to_line, {st[1]}, line_of(pq)});
      break;
    }
    case T::rigid: {  // P and S on the tool line L, T on the tool line M
      if (tool->kind != Kind::sequence || tool->seq.size() != 2)
        cfg::fail(*tool, tk, "expected the tool's two lines [[A, B], [C, D]], got " + show(*tool));
      const Operand L = line_of(point_list(v, tool->seq[0], tk + "[0]", 2, "a line: two scene points [A, B]"));
      const Operand M = line_of(point_list(v, tool->seq[1], tk + "[1]", 2, "a line: two scene points [C, D]"));
      const auto pst = point_list(v, *target, gk, 3, "the target's three points [P, S, T]");
      out.push_back({SkillType::line_to_point, L, {pst[0]}});
      out.push_back({SkillType::line_to_point, L, {pst[1]}});
      out.push_back({SkillType::line_to_point, M, {pst[2]}});
      break;
    }
  }
  for (std::size_t k = first; k < out.size(); ++k) {
    check_side(v, out[k].tool, frame, true, *tool, tk);
    check_side(v, out[k].target, frame, false, *target, gk);
  }
  SkillGroup g;
  g.type = kType[ti];
  g.name = r.text("name", std::string(kAbbr[ti]) + std::to_string(index + 1));
  const Node* nn = r.node("name") ? r.node("name") : &r.anchor();
  if (!plain_name(g.name)) cfg::fail(*nn, r.sub("name"), "expected a name of letters, digits and '_', up to 64");
  if (!names.insert(g.name).second) cfg::fail(*nn, r.sub("name"), "the skill name " + cfg::quote(g.name) + " is taken");
  g.first = static_cast<int>(first);
  g.count = static_cast<int>(out.size() - first);
  g.degree = kDegree[ti];
  r.finish();
  return g;
}

int camera_named(const FeatureVision& v, const Node& n, const std::string& key) {
  if (n.kind == Kind::scalar)
    for (std::size_t c = 0; c < v.cameras().size(); ++c)
      if (v.cameras()[c].name == n.scalar) return static_cast<int>(c);
  cfg::fail(n, key, "no camera " + show(n) + " in cameras");
}

}  // namespace

void read_stereo_skill(Reader& r, Model& m) {
  const Node* type_node = r.node("type");
  const Node& at = type_node ? *type_node : r.anchor();
  if (!m.vision) cfg::fail(at, r.sub("type"), "stereo_skill needs two cameras and a scene (cameras, scene)");
  const FeatureVision& v = *m.vision;
  StereoSkillParams p;
  if (const Node* cams = r.node("cameras")) {
    if (cams->kind != Kind::sequence || cams->seq.size() != 2)
      cfg::fail(*cams, r.sub("cameras"), "expected the two cameras' names [left, right], got " + show(*cams));
    for (int i = 0; i < 2; ++i)
      p.cameras[i] = camera_named(v, cams->seq[static_cast<std::size_t>(i)], r.sub("cameras") + "[" + std::to_string(i) + "]");
    r.record("cameras", nlohmann::json::array({v.cameras()[static_cast<std::size_t>(p.cameras[0])].name,
                                               v.cameras()[static_cast<std::size_t>(p.cameras[1])].name}));
  } else if (v.cameras().size() < 2) {
    cfg::fail(at, r.sub("cameras"), "stereo_skill needs two cameras: the list has one");
  }
  {
    const std::string last = m.arm->frame_names().back();
    const std::string frame = r.text("frame", last);
    p.frame = m.arm->frame_index(frame);
    if (p.frame < 0) cfg::fail(*r.node("frame"), r.sub("frame"), "no frame " + cfg::quote(frame) + " in the robot");
  }
  std::vector<Entry> entries;
  std::set<std::string> names;
  const Node* list = r.node("skills");
  if (!list) cfg::fail(at, r.sub("skills"), "missing: the skills to stack (a list of {type, tool, target})");
  std::size_t k = 0;
  for (Reader& s : r.items("skills")) p.groups.push_back(read_skill(s, v, p.frame, k++, entries, names));
  if (p.groups.empty()) cfg::fail(*list, r.sub("skills"), "expected at least one skill");
  for (const SkillGroup& g : p.groups)
    for (int j = 0; j < g.count; ++j) {
      const Entry& e = entries[static_cast<std::size_t>(g.first + j)];
      SkillEntry se;
      se.name = g.count == 1 ? g.name : g.name + "_" + std::to_string(j + 1);
      se.skill = skills::make_skill(e.type, e.tool, e.target);
      p.skills.push_back(std::move(se));
    }
  p.feedback = r.choice("feedback", p.feedback, {{"image", SkillFeedback::image}, {"position", SkillFeedback::position}});
  p.motion = r.choice("motion", p.motion, {{"screw", SkillMotion::screw}, {"translation", SkillMotion::translation}});
  if (const Node* c = r.node("centre"); c && !(c->kind == Kind::scalar && c->scalar == "base")) {
    p.centre = scene_point(v, *c, r.sub("centre"));
    check_side(v, {p.centre}, p.frame, true, *c, r.sub("centre"));
    r.record("centre", c->scalar);
  } else {
    r.text("centre", "base");
  }
  p.gain = r.number("gain", p.gain, kPositive);
  p.delay = r.number("delay", p.delay, kNonNegative);
  p.max_speed = r.number("max_speed", p.max_speed, kNonNegative);
  p.secondary = r.vector<6>("secondary", p.secondary);
  if (r.has("approach")) {
    Reader a = r.section("approach");
    Approach& ap = p.approach;
    ap.enabled = true;
    const Node* axis = a.node("axis");
    if (!axis) cfg::fail(a.anchor(), a.sub("axis"), "missing: the approach axis, two target points [from, to]");
    const auto ft = point_list(v, *axis, a.sub("axis"), 2, "the axis: two scene points [from, to]");
    a.record("axis", names_of(*axis));
    ap.from = ft[0], ap.to = ft[1];
    check_side(v, {ap.from, ap.to}, p.frame, false, *axis, a.sub("axis"));
    for (const char* key : {"tool", "target"}) {
      const Node* n = a.node(key);
      if (!n) cfg::fail(a.anchor(), a.sub(key), "missing: the approach's distance is from a tool point to a target point");
      int& i = std::string(key) == "tool" ? ap.tool : ap.target;
      i = scene_point(v, *n, a.sub(key));
      check_side(v, {i}, p.frame, std::string(key) == "tool", *n, a.sub(key));
      a.record(key, n->scalar);
    }
    ap.speed = a.number("speed", ap.speed, kPositive);
    ap.gain = a.number("gain", ap.gain, kPositive);
    ap.when_e_below = a.number("when_e_below", ap.when_e_below, kNonNegative);
    ap.tolerance = a.number("tolerance", ap.tolerance, kPositive);
    a.finish();
  }
  p.singular_angle = r.number("singular_angle", p.singular_angle, Range{0.0, 1.5});
  {
    const StopRule st = read_stop(r.section("stop"));
    p.stop_e_norm = st.e_norm, p.max_iterations = st.iterations, p.stop_at_convergence = st.at_convergence;
  }
  p.damping = r.number("damping", p.damping, kNonNegative);
  std::shared_ptr<const StereoSkillLaw> law;
  try {
    law = std::make_shared<StereoSkillLaw>(m.arm, m.vision, std::move(p));
  } catch (const std::invalid_argument& e) {
    cfg::fail(at, r.sub("type"), e.what());
  }
  m.law = law;
  SkillTask& task = m.skill;
  task.enabled = true;
  task.frame = law->params().frame;
  for (const SkillEntry& e : law->params().skills) task.names.push_back(e.name), task.skills.push_back(e.skill);
  task.cameras[0] = law->params().cameras[0], task.cameras[1] = law->params().cameras[1];
  // depth: along the mean of the true cameras' optical axes
  Vec3 axis = Vec3::Zero();
  for (int c : task.cameras) axis += v.cameras()[static_cast<std::size_t>(c)].mount_actual.frame_T_camera.linear().col(2);
  task.depth_axis = axis.normalized();
  for (int i = 0; i < 2; ++i) {
    const CameraSpec& cam = v.cameras()[static_cast<std::size_t>(task.cameras[i])];
    const Pose d = cam.mount_nominal.frame_T_camera.inverse(Eigen::Isometry) * cam.mount_actual.frame_T_camera;
    task.calibration_rotation[i] = Eigen::AngleAxisd(d.linear()).angle();
    task.calibration_translation[i] = d.translation().norm();
  }
}

}  // namespace vservo::decode
