#include "io/csv_writer.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string_view>

#include "sim/control/law.hpp"
#include "sim/control/phases.hpp"
#include "sim/control/stereo_skill.hpp"
#include "sim/control/visual_servo.hpp"

namespace vservo {

namespace {

// A column, or with `per_joint` one column per joint named prefix1 .. prefixN, each reading
// joint i. Units: a joint's own (revolute rad-based, prismatic m-based) unless fixed. Columns
// of the thesis cameras and the SCARA's marks (`thesis`) only where the model has them.
struct ColumnSpec {
  const char* name;
  bool per_joint;
  JointQuantity quantity;  // the joint's unit, where fixed_unit is null
  const char* fixed_unit;
  const char* what;
  double (*get)(const State&, int);
  const char* group;  // output.columns' name for a set of columns
  bool thesis = false;
  Needs need = Needs::nothing;  // what a run must have for the column in its default trace
};

#define VS_JOINT_COLUMN(group, need, prefix, unit, what, expr) \
  ColumnSpec { prefix, true, JointQuantity::unit, nullptr, what, [](const State& s, int i) { return expr; }, group, false, need }
#define VS_JOINT_FLAG(group, need, prefix, what, expr) \
  ColumnSpec { prefix, true, JointQuantity::position, "1", what, [](const State& s, int i) { return expr; }, group, false, need }
#define VS_COLUMN(group, name, unit, what, expr) \
  ColumnSpec { name, false, JointQuantity::position, unit, what, [](const State& s, int) { return expr; }, group }
#define VS_THESIS_COLUMN(group, name, unit, what, expr) \
  ColumnSpec { name, false, JointQuantity::position, unit, what, [](const State& s, int) { return expr; }, group, true }

constexpr const char *kState = "state", *kReference = "reference", *kTorques = "torques",
                      *kErrors = "errors", *kImage = "image", *kSensors = "sensors",
                      *kRobot = "robot", *kCartesian = "cartesian", *kServo = "servo", *kSkill = "skill", *kGrasp = "grasp";

using N = Needs;
const ColumnSpec kColumns[] = {
    VS_COLUMN(kState, "t", "s", "time", s.t),
    VS_JOINT_COLUMN(kReference, N::reference, "q_des", position, "desired joint value", s.ref.q[i]),
    VS_JOINT_COLUMN(kReference, N::reference, "qd_des", velocity, "desired joint velocity", s.ref.qd[i]),
    VS_JOINT_COLUMN(kState, N::nothing, "q", position, "joint value", s.q[i]),
    VS_JOINT_COLUMN(kState, N::nothing, "qd", velocity, "joint velocity", s.qd[i]),
    VS_JOINT_COLUMN(kState, N::dynamics, "qdd", acceleration, "joint acceleration produced by tau at (q, qd)", s.qdd[i]),
    VS_JOINT_COLUMN(kTorques, N::dynamics, "tau", force, "torque/force applied over the next step (saturated)", s.tau[i]),
    VS_JOINT_COLUMN(kTorques, N::dynamics, "tau_dist", force, "disturbance added to tau over the next step", s.tau_dist[i]),
    VS_JOINT_FLAG(kTorques, N::dynamics, "sat", "1 if the PD output was above the torque limit, else 0",
                  s.tau_cmd[i] != s.tau[i] ? 1.0 : 0.0),
    VS_JOINT_COLUMN(kErrors, N::reference, "e", position, "image-space error q_des_img - q_img", s.e[i]),
    VS_JOINT_COLUMN(kErrors, N::reference, "edot", velocity, "error rate used by the PD law", s.edot[i]),
    VS_JOINT_COLUMN(kErrors, N::reference, "e_true", position, "true joint error q_des - q", s.ref.q[i] - s.q[i]),
    VS_JOINT_COLUMN(kImage, N::image_joints, "q_img", position, "joint value recovered from the image", s.q_img[i]),
    VS_JOINT_COLUMN(kImage, N::image_joints, "q_des_img", position, "desired joint value through the cameras", s.q_des_img[i]),
    VS_JOINT_COLUMN(kSensors, N::nothing, "q_sens", position, "joint sensor reading", s.q_sens[i]),
    VS_JOINT_FLAG(kSensors, N::image_joints, "src", "source of the joint's error: 0 camera, 1 joint sensor",
                  s.source[static_cast<std::size_t>(i)] == Source::sensor ? 1.0 : 0.0),
    VS_JOINT_FLAG(kSensors, N::faults, "fault", "1 while a sensor fault is active on the joint",
                  s.faulty[static_cast<std::size_t>(i)] ? 1.0 : 0.0),
    VS_JOINT_COLUMN(kSensors, N::image_joints, "residual", position, "|q_sens - q_img|, the fault detector's input",
                    std::abs(s.q_sens[i] - s.q_img[i])),
    VS_THESIS_COLUMN(kImage, "frame_overhead", "1", "index of the overhead frame the measurement came from",
                     static_cast<double>(s.frame_overhead)),
    VS_THESIS_COLUMN(kImage, "frame_side", "1", "index of the side frame the measurement came from",
                     static_cast<double>(s.frame_side)),
    VS_THESIS_COLUMN(kImage, "I1", "px", "O1 column, overhead camera", s.img.I1),
    VS_THESIS_COLUMN(kImage, "J1", "px", "O1 row, overhead camera", s.img.J1),
    VS_THESIS_COLUMN(kImage, "I2", "px", "O2 column, overhead camera", s.img.I2),
    VS_THESIS_COLUMN(kImage, "J2", "px", "O2 row, overhead camera", s.img.J2),
    VS_THESIS_COLUMN(kImage, "K", "px", "ring mark, side camera", s.img.K),
    VS_THESIS_COLUMN(kImage, "I1_des", "px", "desired O1 column", s.img_des.I1),
    VS_THESIS_COLUMN(kImage, "J1_des", "px", "desired O1 row", s.img_des.J1),
    VS_THESIS_COLUMN(kImage, "I2_des", "px", "desired O2 column", s.img_des.I2),
    VS_THESIS_COLUMN(kImage, "J2_des", "px", "desired O2 row", s.img_des.J2),
    VS_THESIS_COLUMN(kImage, "K_des", "px", "desired ring mark", s.img_des.K),
    VS_THESIS_COLUMN(kRobot, "a1_true", "m", "true link 1 length (link-length error)", s.robot.a1),
    VS_THESIS_COLUMN(kRobot, "a2_true", "m", "true link 2 length (link-length error)", s.robot.a2),
    VS_THESIS_COLUMN(kCartesian, "x", "m", "end point O3, base frame", s.origins.O3.x()),
    VS_THESIS_COLUMN(kCartesian, "y", "m", "end point O3, base frame", s.origins.O3.y()),
    VS_THESIS_COLUMN(kCartesian, "z", "m", "end point O3, base frame", s.origins.O3.z()),
    VS_THESIS_COLUMN(kCartesian, "x_des", "m", "desired end point", s.origins_des.O3.x()),
    VS_THESIS_COLUMN(kCartesian, "y_des", "m", "desired end point", s.origins_des.O3.y()),
    VS_THESIS_COLUMN(kCartesian, "z_des", "m", "desired end point", s.origins_des.O3.z()),
};

#undef VS_JOINT_COLUMN
#undef VS_JOINT_FLAG
#undef VS_COLUMN
#undef VS_THESIS_COLUMN

}  // namespace

const char* joint_unit(JointKind k, JointQuantity q) {
  const bool rev = k == JointKind::revolute;
  switch (q) {
    case JointQuantity::position: return rev ? "rad" : "m";
    case JointQuantity::velocity: return rev ? "rad/s" : "m/s";
    case JointQuantity::acceleration: return rev ? "rad/s^2" : "m/s^2";
    case JointQuantity::force: return rev ? "N m" : "N";
  }
  return "";
}

namespace {

// A listed camera's column: camera c, feature f, entry k of its value (kSeen: visibility),
// of the delivered image or (kDesired) of the desired one, packed into Column::joint.
constexpr int kSeen = 4, kDesired = 8;
int image_key(std::size_t c, std::size_t f, int k) {
  return static_cast<int>(c << 20 | f << 4) | k;
}
double image_value(const State& s, int key) {
  const auto c = static_cast<std::size_t>(key >> 20);
  const auto f = static_cast<std::size_t>((key >> 4) & 0xffff);
  const int k = key & 0xf;
  const FeatureImage& im = (k & kDesired ? s.images_des : s.images)[c][f];
  if ((k & ~kDesired) == kSeen) return im.visible ? 1.0 : 0.0;
  return im.value[static_cast<std::size_t>(k & 3)];
}

// desired[c]: camera c with the `_des` columns of its desired image: the nominal robot's at the
// reference, or the law's goal image (a visual servo's s* in pixels).
void add_image_columns(const FeatureVision& v, const std::vector<char>& desired, std::vector<Column>& cols) {
  struct Entry {
    const char* suffix;
    const char* unit;
    const char* what;
  };
  static constexpr Entry kPoint[] = {{"u", "px", "point's column"}, {"v", "px", "point's row"}};
  static constexpr Entry kSegment[] = {{"u", "px", "segment centre's column"},
                                       {"v", "px", "segment centre's row"},
                                       {"length", "px", "segment's image length"},
                                       {"angle", "rad", "segment's image direction atan2(dv, du)"}};
  static constexpr Entry kLine[] = {{"rho", "px", "line's distance from the image origin"},
                                    {"theta", "rad", "line's normal direction"}};
  for (std::size_t c = 0; c < v.cameras().size(); ++c)
    for (std::size_t f = 0; f < v.scene().size(); ++f) {
      const std::string stem = v.cameras()[c].name + "_" + v.scene()[f].name + "_";
      const std::size_t shape = v.scene()[f].shape.index();
      const Entry* e = shape == 0 ? kPoint : shape == 1 ? kSegment : kLine;
      const int n = shape == 1 ? 4 : 2;
      for (int k = 0; k < n; ++k) {
        cols.push_back({stem + e[k].suffix, e[k].unit, e[k].what, image_value, image_key(c, f, k), kImage, {}});
        if (desired[c])
          cols.push_back({stem + e[k].suffix + "_des", e[k].unit, e[k].what, image_value,
                          image_key(c, f, k | kDesired), kImage, {}});
      }
      cols.push_back({stem + "seen", "1", "1 if the camera sees the feature, else 0", image_value,
                      image_key(c, f, kSeen), kImage, {}});
    }
}

// A visual-servo law's columns: task row k of s (kind 0), s* (1) or e (2), packed into
// Column::joint; the twist and the camera's pose by index.
double task_value(const State& s, int key) {
  const int k = key & 0xff;
  switch (key >> 8) {
    case 0: return k < s.servo.s.size() ? s.servo.s[k] : 0.0;
    case 1: return k < s.servo.s_des.size() ? s.servo.s_des[k] : 0.0;
    default: return k < s.servo.e.size() ? s.servo.e[k] : 0.0;
  }
}
double camera_value(const State& s, int k) {
  if (k < 3) return s.servo_camera.translation()[k];
  return vs::theta_u(s.servo_camera.linear())[k - 3];
}

void add_servo_columns(const VisualServoLaw& law, std::vector<Column>& cols) {
  const auto scalar = [&](const char* name, const char* unit, const char* what, double (*get)(const State&, int), int key = 0) {
    cols.push_back({name, unit, what, get, key, kServo, {}});
  };
  scalar("iteration", "1", "index k of the control update this row's twist comes from",
         [](const State& s, int) { return static_cast<double>(s.servo.iteration); });
  scalar("e_norm", "1", "|e|, Euclidean norm of the stacked feature error (the features' units)",
         [](const State& s, int) { return s.servo.e_norm; });
  scalar("gain", "1/s", "lambda of the update", [](const State& s, int) { return s.servo.gain; });
  static constexpr const char* kKind[] = {"s_", "sd_", "e_"};
  static constexpr const char* kWhat[] = {"feature", "desired feature", "feature error s - s*"};
  for (int kind = 0; kind < 3; ++kind) {
    int row = 0;
    for (const ServoFeature& f : law.params().features) {
      const auto comps = f.components();
      const auto units = f.units();
      for (std::size_t c = 0; c < comps.size(); ++c, ++row)
        cols.push_back({kKind[kind] + f.name + "_" + comps[c], units[c], kWhat[kind], task_value, kind << 8 | row, kServo, {}});
    }
  }
  static constexpr const char* kTwist[] = {"v_x", "v_y", "v_z", "w_x", "w_y", "w_z"};
  for (int k = 0; k < 6; ++k)
    cols.push_back({kTwist[k], k < 3 ? "m/s" : "rad/s", "commanded camera twist, camera frame",
                    [](const State& s, int i) { return s.servo.v[i]; }, k, kServo, {}});
  static constexpr const char* kPose[] = {"camera_x", "camera_y", "camera_z", "camera_tux", "camera_tuy", "camera_tuz"};
  for (int k = 0; k < 6; ++k)
    cols.push_back({kPose[k], k < 3 ? "m" : "rad", k < 3 ? "servo camera's true position, world" : "servo camera's true orientation, theta-u, world",
                    camera_value, k, kServo, {}});
}

// A stereo-skill law's columns: error row k (e), true task row k, the screw, the tool's pose.
void add_skill_columns(const StereoSkillLaw& law, std::vector<Column>& cols) {
  const auto add = [&](std::string name, const char* unit, const char* what, double (*get)(const State&, int), int key = 0) {
    cols.push_back({std::move(name), unit, what, get, key, kSkill, {}});
  };
  add("iteration", "1", "index k of the control update this row's screw comes from",
      [](const State& s, int) { return static_cast<double>(s.servo.iteration); });
  add("e_norm", law.params().feedback == SkillFeedback::position ? "m" : "1",
      "|e|, Euclidean norm of the stacked error (image: normalised units; position-based: m)",
      [](const State& s, int) { return s.servo.e_norm; });
  int row = 0;
  const bool position = law.params().feedback == SkillFeedback::position;  // 3 rows a skill, m
  for (const SkillEntry& e : law.params().skills)
    for (const std::string& c : position ? std::vector<std::string>{"x", "y", "z"} : e.skill->components())
      add("e_" + e.name + "_" + c, position ? "m" : "1",
          position      ? "the position-based error, world axes (the tool from the kinematics, the target triangulated)"
          : c[0] == 'd' ? "signed point-line distance in camera 0 or 1 (normalised units)"
                        : "tool minus target image coordinate, camera 0 or 1 (normalised units)",
          [](const State& s, int k) { return k < s.servo.e.size() ? s.servo.e[k] : 0.0; }, row++);
  static constexpr const char* kAxis[] = {"_x", "_y", "_z"};
  for (std::size_t k = 0; k < law.params().skills.size(); ++k)
    for (int a = 0; a < 3; ++a)
      add("task_" + law.params().skills[k].name + kAxis[a], "m",
          law.params().skills[k].skill->type() == skills::SkillType::point_to_point
              ? "true task error S - P, world axes"
              : "true task error: the point's perpendicular offset from the line, world axes",
          [](const State& s, int i) { return i < s.task_true.size() ? s.task_true[i] : 0.0; }, 3 * static_cast<int>(k) + a);
  static constexpr const char* kScrew[] = {"v_x", "v_y", "v_z", "w_x", "w_y", "w_z"};
  for (int k = 0; k < 6; ++k)
    add(kScrew[k], k < 3 ? "m/s" : "rad/s", k < 3 ? "commanded screw: velocity of the rotation centre, world axes"
                                                  : "commanded screw: angular velocity, world axes",
        [](const State& s, int i) { return s.servo.v[i]; }, k);
  if (law.params().approach.enabled)
    add("approach", "m", "the approach's estimated distance left along its axis",
        [](const State& s, int) { return s.servo.approach; });
  static constexpr const char* kPose[] = {"tool_x", "tool_y", "tool_z", "tool_tux", "tool_tuy", "tool_tuz"};
  for (int k = 0; k < 6; ++k)
    add(kPose[k], k < 3 ? "m" : "rad", k < 3 ? "tool frame's true position, world" : "tool frame's true orientation, theta-u, world",
        [](const State& s, int i) {
          return i < 3 ? s.tool_pose.translation()[i] : vs::theta_u(s.tool_pose.linear())[i - 3];
        }, k);
}

// A phased grasp's columns: the law's phase and estimate, the tracker, the true world.
void add_grasp_columns(std::vector<Column>& cols) {
  const auto add = [&](const char* name, const char* unit, const char* what, double (*get)(const State&, int), int key = 0) {
    cols.push_back({name, unit, what, get, key, kGrasp, {}});
  };
  add("phase", "1", "the running phase's index in controller.phases (= their count: all done)",
      [](const State& s, int) { return static_cast<double>(s.phases.phase); });
  add("phase_error", "px or m", "the running phase's error: center px, lateral and approach m, move travelled m",
      [](const State& s, int) { return s.phases.e; });
  add("tracks", "1", "the tracker's live tracks", [](const State& s, int) { return static_cast<double>(s.tracked.alive); });
  add("centre_u", "px", "the selection's centre as tracked (nan: no live track)", [](const State& s, int) { return s.tracked.centre.x(); });
  add("centre_v", "px", "the same, v", [](const State& s, int) { return s.tracked.centre.y(); });
  add("true_centre_u", "px", "the selected features' centre projected without noise or drift",
      [](const State& s, int) { return s.world.true_centre.x(); });
  add("true_centre_v", "px", "the same, v", [](const State& s, int) { return s.world.true_centre.y(); });
  static constexpr const char* kEst[] = {"estimate_x", "estimate_y", "estimate_z"};
  for (int k = 0; k < 3; ++k)
    add(kEst[k], "m", "the law's estimate of the object's tracked point, world (nan: none yet)",
        [](const State& s, int i) { return s.phases.has_estimate ? s.phases.estimate[i] : kNaN; }, k);
  add("estimate_error", "m", "|estimate - the true tracked point| (nan: no estimate yet)",
      [](const State& s, int) { return s.phases.has_estimate ? (s.phases.estimate - s.world.point).norm() : kNaN; });
  static constexpr const char* kPoint[] = {"point_x", "point_y", "point_z"};
  for (int k = 0; k < 3; ++k)
    add(kPoint[k], "m", "the true tracked point: the centroid of the target's tracked features, world",
        [](const State& s, int i) { return s.world.point[i]; }, k);
  static constexpr const char* kTarget[] = {"target_x", "target_y", "target_z"};
  for (int k = 0; k < 3; ++k)
    add(kTarget[k], "m", "the intermediate position the approach steers the TCP to, world (nan: none yet)",
        [](const State& s, int i) { return s.phases.target[i]; }, k);
  static constexpr const char* kTcp[] = {"tcp_x", "tcp_y", "tcp_z"};
  for (int k = 0; k < 3; ++k)
    add(kTcp[k], "m", "the hand's true TCP, world", [](const State& s, int i) { return s.world.tcp.translation()[i]; }, k);
  static constexpr const char* kCam[] = {"camera_x", "camera_y", "camera_z"};
  for (int k = 0; k < 3; ++k)
    add(kCam[k], "m", "the tracker camera's true centre, world", [](const State& s, int i) { return s.world.camera[i]; }, k);
  static constexpr const char* kMotion[] = {"v_x", "v_y", "v_z", "w_x", "w_y", "w_z"};
  for (int k = 0; k < 6; ++k)
    add(kMotion[k], k < 3 ? "m/s" : "rad/s", k < 3 ? "commanded TCP velocity, world" : "commanded angular velocity, world",
        [](const State& s, int i) { return s.phases.motion[i]; }, k);
  add("excursion", "rad", "the last inverse-kinematics update's largest joint step",
      [](const State& s, int) { return s.phases.excursion; });
  add("force", "N", "the force sensor's reading: the vertical push on the hand, noise included",
      [](const State& s, int) { return s.force; });
  add("force_true", "N", "the true vertical contact force on the hand", [](const State& s, int) { return s.world.contact.force; });
  add("penetration", "m", "the deepest contact point's penetration", [](const State& s, int) { return s.world.contact.penetration; });
  add("gripper", "1", "the hand's command: 1 closed, 0 open", [](const State& s, int) { return s.phases.gripper_closed ? 1.0 : 0.0; });
  add("held", "1", "1 while the fingers hold the target", [](const State& s, int) { return s.world.held >= 0 ? 1.0 : 0.0; });
  static constexpr const char* kObj[] = {"object_x", "object_y", "object_z"};
  for (int k = 0; k < 3; ++k)
    add(kObj[k], "m", "the target object's true centre, world",
        [](const State& s, int i) { return s.world.target < 0 ? kNaN : s.world.objects[static_cast<std::size_t>(s.world.target)].translation()[i]; }, k);
}

}  // namespace

bool produces(const Model& m, Needs n) {
  const bool image_joints = m.cameras.enabled || m.joint_vision;
  switch (n) {
    case Needs::nothing: return true;
    case Needs::reference: return follows_reference(m);
    case Needs::dynamics: return !(m.arm && m.arm->kinematic());
    case Needs::image_joints: return image_joints;
    case Needs::faults: return image_joints || !m.faults.list.empty();
  }
  return true;
}

std::vector<Column> csv_columns(const Model& m) {
  const auto fits = [&](Needs n) { return produces(m, n); };
  std::vector<Column> cols;
  for (const ColumnSpec& c : kColumns) {
    if (c.thesis && !m.cameras.enabled) continue;
    if (!c.per_joint) {
      cols.push_back({c.name, c.fixed_unit, c.what, c.get, 0, c.group, {}, fits(c.need)});
      continue;
    }
    for (int i = 0; i < m.dof(); ++i)
      cols.push_back({c.name + std::to_string(i + 1),
                      c.fixed_unit ? c.fixed_unit : joint_unit(m.joint_kind(i), c.quantity),
                      c.what, c.get, i, c.group, c.name, fits(c.need)});
  }
  if (m.vision) {
    std::vector<char> desired(m.vision->cameras().size(), follows_reference(m));
    CameraImage scratch;
    for (std::size_t c = 0; c < desired.size() && !follows_reference(m); ++c)
      desired[c] = m.law->goal_image(static_cast<int>(c), scratch);
    add_image_columns(*m.vision, desired, cols);
  }
  if (const auto* law = dynamic_cast<const VisualServoLaw*>(m.law.get())) add_servo_columns(*law, cols);
  if (const auto* law = dynamic_cast<const StereoSkillLaw*>(m.law.get())) add_skill_columns(*law, cols);
  if (m.grasp.enabled && dynamic_cast<const PhasedLaw*>(m.law.get())) add_grasp_columns(cols);
  return cols;
}

const std::vector<Column>& csv_columns() {
  static const std::vector<Column> thesis = csv_columns(Model{});
  return thesis;
}

namespace {

// '*' any run of characters, '?' one.
bool glob_match(std::string_view pat, std::string_view s) {
  std::size_t p = 0, k = 0, star = std::string_view::npos, mark = 0;
  while (k < s.size()) {
    if (p < pat.size() && (pat[p] == '?' || pat[p] == s[k])) {
      ++p, ++k;
    } else if (p < pat.size() && pat[p] == '*') {
      star = p++, mark = k;
    } else if (star != std::string_view::npos) {
      p = star + 1, k = ++mark;
    } else {
      return false;
    }
  }
  while (p < pat.size() && pat[p] == '*') ++p;
  return p == pat.size();
}

}  // namespace

const std::vector<std::string>& column_groups() {
  static const std::vector<std::string> groups = {"all",    kState,   kReference, kTorques, kErrors,
                                                  kImage,   kSensors, kRobot,     kCartesian, kServo, kSkill, kGrasp};
  return groups;
}

std::vector<Column> select_columns(const std::vector<Column>& all, const std::vector<std::string>& names,
                                   std::size_t* unknown) {
  if (names.empty()) {
    std::vector<Column> out;
    for (const Column& c : all)
      if (c.fits) out.push_back(c);
    return out;
  }
  std::vector<char> taken(all.size(), 0);
  std::vector<std::size_t> order;
  const auto take = [&](std::size_t i) {
    if (!taken[i]) taken[i] = 1, order.push_back(i);
  };
  take(0);  // t: every trace keeps its time first
  for (std::size_t n = 0; n < names.size(); ++n) {
    const std::string& name = names[n];
    const bool glob = name.find_first_of("*?") != std::string::npos;
    // A group is always a valid name, even where this run has none of its columns.
    bool matched = std::find(column_groups().begin(), column_groups().end(), name) != column_groups().end();
    // A group or a pattern picks among the run's default columns; a column's own name (or
    // stem) and "all" reach any.
    for (std::size_t i = 0; i < all.size(); ++i) {
      const Column& c = all[i];
      if (name == "all" || name == c.name || name == c.stem ||
          (c.fits && (name == c.group || (glob && glob_match(name, c.name)))))
        take(i), matched = true;
    }
    if (!matched) {
      if (unknown) *unknown = n;
      return {};
    }
  }
  std::vector<Column> out;
  out.reserve(order.size());
  for (std::size_t i : order) out.push_back(all[i]);
  return out;
}

char* format_number(char* out, double v) {
  // Whole numbers (pixels, zeros) print as integers: exact, and much faster than Ryu.
  constexpr double kExactInt = 9007199254740992.0;  // 2^53
  if (v == std::trunc(v) && std::abs(v) < kExactInt && !(v == 0.0 && std::signbit(v)))
    return std::to_chars(out, out + kNumberChars, static_cast<long long>(v)).ptr;
  return std::to_chars(out, out + kNumberChars, v).ptr;
}

void append_number(std::string& out, double v) {
  char buf[kNumberChars];
  out.append(buf, format_number(buf, v));
}

std::string csv_header(const std::vector<Column>& cols) {
  std::string h;
  for (std::size_t c = 0; c < cols.size(); ++c) {
    if (c) h += ',';
    h += cols[c].name;
  }
  h += '\n';
  return h;
}

std::size_t csv_rows(const double* values, long rows, std::size_t cols, char* out) {
  // A column that repeats its last value (a constant length, a held pixel) copies its text:
  // the same bytes, without formatting again.
  struct Last {
    std::uint64_t bits;
    std::size_t len;
    char text[kNumberChars];
  };
  std::vector<Last> last(cols, Last{~std::uint64_t{0}, 0, {}});
  char* p = out;
  for (long r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < cols; ++c) {
      const double v = values[static_cast<std::size_t>(r) * cols + c];
      std::uint64_t bits;
      std::memcpy(&bits, &v, sizeof bits);
      Last& l = last[c];
      if (bits == l.bits) {
        std::memcpy(p, l.text, kNumberChars);  // whole buffer: a fixed-size copy, no call
      } else {
        l.len = static_cast<std::size_t>(format_number(p, v) - p);
        l.bits = bits;
        std::memcpy(l.text, p, kNumberChars);
      }
      p += l.len;
      *p++ = c + 1 < cols ? ',' : '\n';
    }
  }
  return static_cast<std::size_t>(p - out);
}

}  // namespace vservo
