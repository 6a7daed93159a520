#include "io/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include "io/decode/components.hpp"
#include "io/reader.hpp"
#include "io/robot_description.hpp"
#include "sim/control/law.hpp"
#include "sim/estimators/puma_lines_vision.hpp"
#include "sim/robot/free_body.hpp"
#include "sim/robot/kinematic_arm.hpp"
#include "sim/robot/kdl_chain.hpp"
#include "sim/simulation.hpp"
#include "vision/render.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>

namespace vservo {

namespace {

using namespace decode;

// The thesis SCARA's keys (docs/model.md).
Robot read_scara(Reader& r) {
  Robot robot;
  const Vec2 links = r.vector<2>("link_lengths", Vec2(robot.a1, robot.a2), kPositive);
  robot.a1 = links[0];
  robot.a2 = links[1];
  robot.d1 = r.number("base_height", robot.d1, kPositive);
  const Vec2 stroke = r.vector<2>("stroke", Vec2(robot.q3_min, robot.q3_max));
  if (stroke[1] <= stroke[0])
    cfg::fail(*r.node("stroke"), r.sub("stroke"), "expected [min, max] with min < max");
  robot.q3_min = stroke[0];
  robot.q3_max = stroke[1];
  robot.mass = r.vector<3>("masses", robot.mass, kPositive);
  robot.friction = r.vector<3>("friction", robot.friction, kNonNegative);
  robot.friction_enabled = r.boolean("friction_enabled", robot.friction_enabled);
  robot.gravity = r.number("gravity", robot.gravity, kNonNegative);
  return robot;
}

// A file named in a scenario: relative to the file that names it (a --set: to the working
// directory).
std::filesystem::path file_key(Reader& r, const char* key) {
  const std::string name = r.text(key, "");
  const Node* n = r.node(key);
  if (!n || name.empty()) cfg::fail(n ? *n : r.anchor(), r.sub(key), "missing: a file name");
  std::filesystem::path p(name);
  if (p.is_relative() && n->file.rfind("--", 0) != 0)
    p = std::filesystem::path(n->file).parent_path() / p;
  // recorded absolute: the resolved scenario (sidecar, `config`) runs from any folder
  std::error_code ec;
  const std::filesystem::path abs = std::filesystem::absolute(p, ec);
  r.record(key, (ec ? p : abs).lexically_normal().string());
  return p;
}

std::shared_ptr<const KdlChainRobot> read_urdf(Reader& r, const char* key, const Vec3& gravity) {
  const std::filesystem::path file = file_key(r, key);
  ChainSelection sel;
  sel.root = r.text("root", "");
  sel.tip = r.text("tip", "");
  try {
    return load_urdf_robot(file, sel, gravity);
  } catch (const std::exception& e) {
    cfg::fail(*r.node(key), r.sub(key), e.what());
  }
}

std::vector<DhJoint> read_dh_joints(Reader& r) {
  std::vector<DhJoint> joints;
  for (Reader& j : r.items("joints")) {
    DhJoint d;
    d.kind = j.choice("kind", d.kind, {{"revolute", JointKind::revolute}, {"prismatic", JointKind::prismatic}});
    d.a = j.number("a", d.a);
    d.alpha = j.number("alpha", d.alpha);
    d.d = j.number("d", d.d);
    d.theta = j.number("theta", d.theta);
    d.mass = j.number("mass", d.mass, kNonNegative);
    d.com = j.vector<3>("com", d.com);
    // Ixx, Iyy, Izz, Ixy, Ixz, Iyz about the centre of mass, link axes
    const Eigen::Matrix<double, 6, 1> in =
        j.vector<6>("inertia", Eigen::Matrix<double, 6, 1>::Zero());
    d.inertia << in[0], in[3], in[4], in[3], in[1], in[5], in[4], in[5], in[2];
    d.limits.lower = j.optional_number("lower", d.limits.lower, kAny);  // absent: none
    d.limits.upper = j.optional_number("upper", d.limits.upper, kAny);
    d.limits.velocity = j.optional_number("max_velocity", d.limits.velocity, kPositive);
    d.limits.effort = j.optional_number("max_effort", d.limits.effort, kPositive);
    d.friction = j.number("friction", d.friction, kNonNegative);
    d.name = j.text("name", "");
    j.finish();
    joints.push_back(d);
  }
  if (joints.empty()) cfg::fail(r.anchor(), r.sub("joints"), "missing: one entry per joint");
  return joints;
}

// The robot by `type` (the registry of robot backends; docs/scenario-schema.md#robot):
//   scara  the thesis SCARA, analytic (the fast path) or its dynamics from a URDF through KDL
//   urdf   a serial chain of a URDF file, through KDL
//   dh     a serial chain from a Denavit-Hartenberg table, through KDL
//   free_body  a kinematic (velocity-controlled) free-flying body: a camera alone, ...
bool read_robot(Reader r, Model& m) {
  enum class Type { scara, urdf, dh, free_body };
  const Type type = r.choice("type", Type::scara,
                             {{"scara", Type::scara}, {"urdf", Type::urdf}, {"dh", Type::dh},
                              {"free_body", Type::free_body}});
  if (type == Type::free_body) {
    m.arm = std::make_shared<FreeBody>();
    r.finish();
    return false;
  }
  std::shared_ptr<const KdlChainRobot> arm;
  if (type == Type::scara) {
    m.robot = read_scara(r);
    const bool kdl = r.choice("dynamics", false, {{"analytic", false}, {"urdf", true}});
    if (kdl) {
      arm = read_urdf(r, "urdf", Vec3(0.0, 0.0, -m.robot.gravity));
      const bool scara_like = arm->dof() == kScaraJoints &&
                              arm->joint_kind(0) == JointKind::revolute &&
                              arm->joint_kind(1) == JointKind::revolute &&
                              arm->joint_kind(2) == JointKind::prismatic;
      if (!scara_like)
        cfg::fail(*r.node("urdf"), r.sub("urdf"),
                  "expected the SCARA's joints (revolute, revolute, prismatic)");
    }
  } else {
    const Vec3 gravity = r.vector<3>("gravity", Vec3(0.0, 0.0, -9.81));
    if (type == Type::urdf) {
      arm = read_urdf(r, "file", gravity);
    } else {
      const DhConvention conv = r.choice(
          "convention", DhConvention::standard,
          {{"standard", DhConvention::standard}, {"modified", DhConvention::modified}});
      try {
        arm = make_dh_robot(read_dh_joints(r), conv, gravity);
      } catch (const std::exception& e) {
        cfg::fail(r.anchor(), r.sub("joints"), e.what());
      }
    }
  }
  // Joints held at fixed values, by name (a locked wrist): the robot keeps the others.
  if (arm && r.has("lock")) {
    Reader lk = r.section("lock");
    std::vector<std::pair<int, double>> held;
    for (int i = 0; i < arm->dof(); ++i) {
      const std::string name = arm->joint_name(i);
      if (lk.has(name)) held.emplace_back(i, lk.number(name.c_str(), 0.0));
    }
    lk.finish();
    try {
      arm = arm->locked(held);
    } catch (const std::exception& e) {
      cfg::fail(*r.node("lock"), r.sub("lock"), e.what());
    }
  }
  // The true robot: parameters offset by name, SEGMENT.PARAMETER as nested keys (the
  // link-length error of Chapter 5, generalised).
  if (arm && r.has("offsets")) {
    Reader off = r.section("offsets");
    std::map<std::string, std::vector<std::string>> by_segment;
    for (const std::string& name : arm->parameter_names()) {
      const auto dot = name.rfind('.');
      by_segment[name.substr(0, dot)].push_back(name.substr(dot + 1));
    }
    for (const auto& [segment, params] : by_segment) {
      if (!off.has(segment)) continue;
      Reader seg = off.section(segment.c_str());
      for (const std::string& p : params)
        if (seg.has(p)) m.arm_offsets.push_back({segment + "." + p, seg.number(p.c_str(), 0.0)});
      seg.finish();
    }
    off.finish();
  }
  m.arm = arm;
  // Velocity-resolved: the joints follow the commanded velocities exactly (a stiff
  // position-controlled arm), its dynamics unused.
  if (r.boolean("kinematic", false)) {
    if (type == Type::scara) cfg::fail(*r.node("kinematic"), r.sub("kinematic"), "the thesis SCARA runs through its dynamics");
    m.arm = std::make_shared<KinematicArm>(arm);
  }
  r.finish();
  return type == Type::scara;
}


// The pixel pipeline of `cameras.measurement: rendered` (vision/render.hpp).
struct RenderChoice {
  bool rendered = false;
  vision::RenderConfig cfg;
  const Node* node = nullptr;  // where to point errors that concern the whole rendering
};

vision::RenderConfig read_render(Reader r) {
  vision::RenderConfig c;
  const auto ov = r.integers<2>("overhead_size", {c.overhead_width, c.overhead_height}, 1,
                                 vision::kMaxImageSide);
  const auto sd = r.integers<2>("side_size", {c.side_width, c.side_height}, 1, vision::kMaxImageSide);
  c.overhead_width = static_cast<int>(ov[0]);
  c.overhead_height = static_cast<int>(ov[1]);
  c.side_width = static_cast<int>(sd[0]);
  c.side_height = static_cast<int>(sd[1]);
  c.marker_radius = r.number("marker_radius", c.marker_radius, kPositive);
  c.link_width = r.number("link_width", c.link_width, kNonNegative);
  c.cylinder_diameter = r.number("cylinder_diameter", c.cylinder_diameter, kPositive);
  c.ring_width = r.number("ring_width", c.ring_width, kPositive);
  c.blur_sigma = r.number("blur", c.blur_sigma, kNonNegative);
  c.pixel_noise = r.number("pixel_noise", c.pixel_noise, kNonNegative);
  const Vec2 k = r.vector<2>("distortion", Vec2(c.k1, c.k2), Range{-1.0, 1.0});
  c.k1 = k[0];
  c.k2 = k[1];
  if (const std::string bad = vision::check(c); !bad.empty()) cfg::fail(r.anchor(), r.path(), bad);
  r.finish();
  return c;
}

Cameras read_cameras(Reader r, RenderChoice& render) {
  Cameras cams;
  {
    Reader c = r.section("overhead");
    OverheadCamera& o = cams.overhead;
    o.pixel_size = c.number("pixel_size", o.pixel_size, kPixelSize);
    const Vec2 centre = c.vector<2>("center", Vec2(o.I0, o.J0), kImageCentre);
    o.I0 = centre[0];
    o.J0 = centre[1];
    o.rounding = c.choice("rounding", o.rounding, kRounding);
    o.timing = read_timing(c, o.timing);
    c.finish();
  }
  {
    Reader c = r.section("side");
    SideCamera& s = cams.side;
    s.pixel_size = c.number("pixel_size", s.pixel_size, kPixelSize);
    s.K0 = c.number("center", s.K0, kImageCentre);
    s.rounding = c.choice("rounding", s.rounding, kRounding);
    s.timing = read_timing(c, s.timing);
    c.finish();
  }
  cams.joint2 = r.choice("joint2", cams.joint2,
                         {{"directions", Joint2From::directions},
                          {"inverse_kinematics", Joint2From::inverse_kinematics}});
  render.rendered = r.choice("measurement", false, {{"analytic", false}, {"rendered", true}});
  render.node = r.node("render") ? r.node("render") : (r.node("measurement") ? r.node("measurement") : &r.anchor());
  render.cfg = read_render(r.section("render"));
  r.finish();
  return cams;
}

Errors read_errors(Reader r, int dof) {
  Errors e;
  {
    Reader c = r.section("image_noise");
    ImageNoise& n = e.image_noise;
    n.enabled = c.boolean("enabled", n.enabled);
    n.in_pixels = c.choice("unit", true, {{"px", true}, {"m", false}});
    constexpr double kDefaultMaxPx = 0.5;     // thesis: "maximum 0.5 mm/pixel", read as px
    constexpr double kDefaultMaxM = 0.0005;   // the same read as object-space metres
    n.max = c.number("max", n.in_pixels ? kDefaultMaxPx : kDefaultMaxM, kPositive);
    n.sigma = c.number("sigma", n.max / 3.0, kPositive);
    c.finish();
  }
  {
    Reader c = r.section("link_length");
    LinkLengthError& l = e.link_length;
    l.enabled = c.boolean("enabled", l.enabled);
    l.max = c.number("max", l.max, kPositive);
    l.sigma = c.number("sigma", l.max / 3.0, kPositive);
    l.redraw_period = c.number("redraw_period", l.redraw_period, kNonNegative);
    c.finish();
  }
  {
    Reader c = r.section("disturbance");
    Disturbance& d = e.disturbance;
    d.amplitude = c.joint_vector("amplitude", zeros(d.amplitude, dof), dof);
    d.frequency = c.joint_vector("frequency", d.frequency, dof, kNonNegative);
    d.phase = c.joint_vector("phase", zeros(d.phase, dof), dof);
    c.finish();
  }
  r.finish();
  return e;
}

// A limit's bounds; a robot whose description gives none needs them only when it is on.
JointVec limit_values(Reader& c, const JointVec& def, bool enabled, int n) {
  if (def.size() != n && !enabled && !c.has("max"))
    return JointVec::Constant(n, std::numeric_limits<double>::infinity());
  return c.joint_vector("max", def, n, kPositive);
}

// The limits' defaults of a general arm are its description's, where it has them.
Limits read_limits(Reader r, int n, const RobotModel* arm) {
  Limits lim;
  if (arm) {
    JointVec v(n), e(n);
    for (int i = 0; i < n; ++i) {
      v[i] = arm->joint_limits(i).velocity;
      e[i] = arm->joint_limits(i).effort;
    }
    if (v.allFinite()) lim.velocity = v;
    if (e.allFinite()) lim.torque = e;
  }
  {
    Reader c = r.section("velocity");
    lim.velocity_enabled = c.boolean("enabled", lim.velocity_enabled);
    lim.velocity = limit_values(c, lim.velocity, lim.velocity_enabled, n);
    c.finish();
  }
  {
    Reader c = r.section("torque");
    lim.torque_enabled = c.boolean("enabled", lim.torque_enabled);
    lim.torque = limit_values(c, lim.torque, lim.torque_enabled, n);
    c.finish();
  }
  r.finish();
  return lim;
}


Trajectory read_trajectory(Reader r, int n, bool scara) {
  enum class Type { traj1, traj2, traj3, joints };
  const Type type = r.choice("type", scara ? Type::traj1 : Type::joints,
                             {{"traj1", Type::traj1}, {"traj2", Type::traj2}, {"traj3", Type::traj3},
                              {"joints", Type::joints}});
  if (!scara && type != Type::joints)
    cfg::fail(*r.node("type"), r.sub("type"), "TRAJ1-3 are the SCARA's: use joints for this robot");
  Trajectory traj;
  switch (type) {
    case Type::joints: {
      JointCosine p;
      p.start = r.joint_vector("start", JointVec::Zero(n), n);
      p.amplitude = r.joint_vector("amplitude", JointVec::Zero(n), n);
      p.frequency = r.joint_vector("frequency", JointVec::Constant(n, 1.0), n, kPositive);
      traj = p;
      break;
    }
    case Type::traj1: {
      Traj1 p;
      p.velocity = r.vector<3>("joint_velocity", p.velocity);
      traj = p;
      break;
    }
    case Type::traj2: {
      Traj2 p;
      p.peak_velocity = r.vector<3>("peak_velocity", p.peak_velocity);
      p.frequency = r.vector<3>("frequency", p.frequency, kPositive);
      p.d3 = r.number("center3", p.d3);
      traj = p;
      break;
    }
    case Type::traj3: {
      Traj3 p;
      p.angular_velocity = r.number("angular_velocity", p.angular_velocity);
      p.z_velocity = r.number("z_velocity", p.z_velocity);
      traj = p;
      break;
    }
  }
  r.finish();
  return traj;
}

// A general arm's joint vision by `type` (the registry of JointVision components):
//   puma_lines  thesis 6.3: line-segment marks on a PUMA seen by one overhead pinhole camera
void read_vision(Reader r, Model& m) {
  enum class Type { puma_lines };
  r.choice("type", Type::puma_lines, {{"puma_lines", Type::puma_lines}});
  if (m.arm->dof() != 3)
    cfg::fail(r.node("type") ? *r.node("type") : r.anchor(), r.sub("type"),
              "puma_lines measures joints 1-3: the robot has " + std::to_string(m.arm->dof()) +
                  " (hold the wrist with robot.lock)");
  PumaLinesConfig c;
  PinholeCamera& cam = c.setup.camera;
  {
    Reader k = r.section("camera");
    cam.world_T_camera.translation().z() = k.number("height", cam.world_T_camera.translation().z(), kPositive);
    cam.k.fx = cam.k.fy = k.number("focal_length", cam.k.fx, kPositive);
    const auto size = k.integers<2>("size", {long{cam.k.width}, long{cam.k.height}}, 16, 1 << 16);
    cam.k.width = static_cast<int>(size[0]);
    cam.k.height = static_cast<int>(size[1]);
    cam.k.cx = 0.5 * cam.k.width;
    cam.k.cy = 0.5 * cam.k.height;
    cam.digitise = k.boolean("digitise", cam.digitise);
    cam.rounding = k.choice("rounding", cam.rounding, kRounding);
    k.finish();
  }
  const double length = r.number("mark_length", c.setup.marks.front().length, kPositive);
  for (LineMark& mk : c.setup.marks) mk.length = length;
  c.setup.wrist = JointVec::Zero(0);  // the loader's PUMA has its wrist locked in the robot
  c.true_camera = cam;
  {
    Reader e = r.section("camera_error");  // the true camera = nominal + these (calibration error)
    CameraOffsets d;
    d.translation = e.vector<3>("translation", d.translation);
    d.rotation = e.vector<3>("rotation", d.rotation);
    e.finish();
    c.true_camera = with_offsets(cam, d);
  }
  {
    Reader nz = r.section("noise");
    c.noise_sigma = nz.number("sigma", 0.0, kNonNegative);
    c.noise_max = nz.number("max", 3.0 * c.noise_sigma, kNonNegative);
    nz.finish();
  }
  try {
    m.joint_vision = std::make_shared<PumaLinesVision>(c, m.arm);
  } catch (const std::exception& e) {
    cfg::fail(r.anchor(), r.sub("type"), e.what());
  }
  r.finish();
}

void read_fault_tolerance(Reader& top, Model& m) {
  const int n = m.dof();
  {
    Reader r = top.section("sensors");
    JointSensors& js = m.sensors;
    // Without cameras every joint is measured by its sensor.
    const bool cameras = m.cameras.enabled || m.joint_vision;
    js.source.assign(static_cast<std::size_t>(n), cameras ? Source::camera : Source::sensor);
    r.joint_choices("source", js.source, n, {{"camera", Source::camera}, {"sensor", Source::sensor}});
    for (int i = 0; i < n && !cameras; ++i)
      if (js.source[static_cast<std::size_t>(i)] == Source::camera)
        cfg::fail(*r.node("source"), r.sub("source") + "[" + std::to_string(i) + "]",
                  "camera: this robot has no camera measurement (the thesis cameras need robot.type: scara)");
    js.resolution = r.joint_vector("resolution", zeros(js.resolution, n), n, kNonNegative);
    js.noise = r.joint_vector("noise", zeros(js.noise, n), n, kNonNegative);
    js.velocity = r.choice("velocity", js.velocity,
                           {{"ideal", VelocitySensor::ideal}, {"difference", VelocitySensor::difference}});
    r.finish();
  }
  for (Reader& r : top.items("faults")) {
    Fault f;
    const long joint = r.integer("joint", std::min(2, n), 1, n);
    f.joint = static_cast<int>(joint - 1);
    f.time = r.number("time", f.time, kNonNegative);
    f.mode = r.choice("mode", f.mode,
                      {{"freeze", FaultMode::freeze}, {"zero", FaultMode::zero},
                       {"silent", FaultMode::silent}, {"bias", FaultMode::bias},
                       {"drift", FaultMode::drift}, {"dropout", FaultMode::dropout}});
    f.value = r.number("value", f.value);
    f.probability = r.number("probability", f.probability, Range{0.0, 1.0, true});
    r.finish();
    m.faults.list.push_back(f);
  }
  {
    Reader r = top.section("recovery");
    Recovery& rc = m.faults.recovery;
    rc.policy = r.choice("policy", rc.policy,
                         {{"none", RecoveryPolicy::none}, {"stop", RecoveryPolicy::stop},
                          {"full", RecoveryPolicy::full}, {"partial", RecoveryPolicy::partial}});
    rc.on_detection = r.choice("trigger", false, {{"time", false}, {"detection", true}});
    rc.time = r.number("time", rc.time, kNonNegative);
    rc.decel_time = r.number("decel_time", rc.decel_time, kPositive);
    rc.stop_speed = r.joint_vector("stop_speed", rc.stop_speed, n, kPositive);
    rc.stop_uses_camera = r.boolean("stop_uses_camera", rc.stop_uses_camera);
    r.finish();
  }
  {
    Reader r = top.section("detection");
    Detection& d = m.faults.detection;
    d.enabled = r.boolean("enabled", d.enabled);
    d.threshold = r.joint_vector("threshold", zeros(d.threshold, n), n, kNonNegative);
    constexpr long kMaxSamples = 1000000;
    d.samples = static_cast<int>(r.integer("samples", d.samples, 1, kMaxSamples));
    r.finish();
    if (d.enabled && !m.cameras.enabled)
      cfg::fail(*r.node("enabled"), "detection.enabled", "the detector compares the sensors with the cameras: this robot has none");
    if (m.faults.recovery.on_detection && !d.enabled)
      cfg::fail(*top.node("recovery"), "recovery.trigger",
                "'detection' needs detection.enabled: true");
  }
}

Simulation read_simulation(Reader r) {
  Simulation s;
  s.dt = r.number("step", s.dt, kPositive);
  s.duration = r.number("duration", s.duration, kPositive);
  if (s.dt > s.duration) cfg::fail(*r.node("step"), r.sub("step"), "longer than simulation.duration");
  // In double first: duration / step may be past any integer.
  const double steps = std::round(s.duration / s.dt);
  if (!(steps <= static_cast<double>(kMaxSteps))) {
    std::ostringstream os;
    os << "duration / step is " << steps << " steps, more than the " << static_cast<double>(kMaxSteps)
       << " a run may take";
    const char* key = r.has("step") ? "step" : "duration";
    cfg::fail(r.node(key) ? *r.node(key) : r.anchor(), r.sub(key), os.str());
  }
  s.integrator = r.choice("integrator", s.integrator,
                          {{"semi_implicit_euler", Integrator::semi_implicit_euler},
                           {"explicit_euler", Integrator::explicit_euler},
                           {"rk4", Integrator::rk4}});
  s.max_velocity = r.number("max_velocity", s.max_velocity, kPositive);
  r.finish();
  return s;
}

}  // namespace

namespace {

// output.columns: a list (or one comma-separated text) of column names, groups, per-joint
// stems and '*' patterns, each checked against the columns this model's run has.
void read_output_columns(Reader& out, Scenario& sc) {
  const Node* n = out.node("columns");
  std::vector<std::string> names;
  std::vector<const Node*> at;
  if (n && n->kind == Kind::scalar) {
    std::string_view rest = n->scalar;
    while (!rest.empty()) {
      const std::size_t comma = rest.find(',');
      std::string item(rest.substr(0, comma));
      item.erase(0, item.find_first_not_of(' '));
      item.erase(item.find_last_not_of(' ') + 1);
      names.push_back(item);
      at.push_back(n);
      rest = comma == std::string_view::npos ? std::string_view() : rest.substr(comma + 1);
    }
  } else if (n && n->kind == Kind::sequence) {
    for (const Node& item : n->seq) {
      if (item.kind != Kind::scalar) cfg::fail(item, out.sub("columns"), "expected a column name, got " + show(item));
      names.push_back(item.scalar);
      at.push_back(&item);
    }
  } else if (n && n->kind != Kind::null) {
    cfg::fail(*n, out.sub("columns"), "expected a list of column names, got " + show(*n));
  }
  constexpr std::size_t kMaxNames = 4096;
  if (names.size() > kMaxNames)
    cfg::fail(*n, out.sub("columns"), "at most " + std::to_string(kMaxNames) + " names");
  const std::vector<Column> all = csv_columns(sc.model);
  for (std::size_t i = 0; i < names.size(); ++i) {
    std::size_t bad = 0;
    if (select_columns(all, {names[i]}, &bad).empty()) {
      std::string groups;
      for (const std::string& g : column_groups()) groups += (groups.empty() ? "" : ", ") + g;
      cfg::fail(*at[i], out.sub("columns") + "[" + std::to_string(i) + "]",
                "'" + cfg::printable(names[i]) + "' is no column, joint stem or group of this run (groups: " +
                    groups + "; `vservo-sim columns SCENARIO` lists the columns)");
    }
  }
  out.record("columns", names);
  sc.output.columns = std::move(names);
}

}  // namespace

// initial.camera_pose: the joints that put the first camera on the robot at `position`,
// looking at `look_at` with its x axis horizontal (no roll), by the robot's inverse kinematics
// from `seed`.
JointVec initial_from_camera_pose(Reader r, const Model& m) {
  const Node& at = r.anchor();
  if (!m.vision || !m.arm) cfg::fail(at, r.path(), "needs a robot and a camera list");
  const int n = m.dof();
  const Vec3 position = r.vector<3>("position", Vec3::Zero());
  const Vec3 look_at = r.vector<3>("look_at", Vec3::UnitX());
  const JointVec seed = r.joint_vector("seed", JointVec::Zero(n), n);
  std::string name = r.text("camera", "");
  r.finish();
  const CameraSpec* cam = nullptr;
  for (const CameraSpec& c : m.vision->cameras())
    if (c.mount_nominal.frame >= 0 && (name.empty() || c.name == name)) {
      cam = &c;
      break;
    }
  if (!cam) cfg::fail(at, r.sub("camera"), name.empty() ? "no camera on the robot" : "no camera " + cfg::quote(name) + " on the robot");
  const Vec3 z = look_at - position;
  Vec3 x = z.cross(Vec3::UnitZ());  // horizontal, the image's u to the right of a downward look
  if (!(z.norm() > 1e-9) || !(x.norm() > 1e-9 * z.norm()))
    cfg::fail(at, r.sub("look_at"), "expected a point away from the camera and not straight above or below it");
  Pose world_T_camera = Pose::Identity();
  world_T_camera.linear().col(2) = z.normalized();
  world_T_camera.linear().col(0) = x.normalized();
  world_T_camera.linear().col(1) = z.normalized().cross(x.normalized());
  world_T_camera.translation() = position;
  const Pose target = world_T_camera * cam->mount_nominal.frame_T_camera.inverse();
  auto data = m.arm->make_data();
  JointVec q;
  RobotModel::IkResidual res;
  bool ok = false;
  try {
    ok = m.arm->inverse_kinematics(*data, cam->mount_nominal.frame, target, seed, q, res);
  } catch (const std::exception& e) {
    cfg::fail(at, r.path(), e.what());
  }
  if (!ok) {
    std::ostringstream os;
    os << "unreachable: the inverse kinematics from the seed ends " << res.position << " m and " << res.rotation
       << " rad from the camera's pose";
    cfg::fail(at, r.path(), os.str());
  }
  for (int i = 0; i < n; ++i) {
    const JointLimits l = m.arm->joint_limits(i);
    if (q[i] < l.lower || q[i] > l.upper) {
      std::ostringstream os;
      os << "unreachable within the joint ranges: " << m.arm->joint_name(i) << " = " << q[i] << " outside ["
         << l.lower << ", " << l.upper << "]";
      cfg::fail(at, r.path(), os.str());
    }
  }
  return q;
}

// The resolved scenario keeps only the sections the run's robot and law use: each section
// dropped here is one the loader refuses unless it is left at its defaults, so the scenario
// resolved without it decodes to the same model.
void prune_unused(Scenario& sc, bool scara) {
  nlohmann::json& r = sc.resolved;
  const Model& m = sc.model;
  if (!follows_reference(m)) r.erase("trajectory");  // a goal of its own
  if (r.contains("errors")) {
    nlohmann::json& e = r["errors"];
    if (!scara) e.erase("image_noise"), e.erase("link_length");  // the thesis cameras', the SCARA's
    if (m.arm && m.arm->kinematic()) e.erase("disturbance");      // a torque
    if (e.empty()) r.erase("errors");
  }
  if (!m.cameras.enabled) r.erase("detection");  // compares the sensors with the thesis cameras
  if (!m.cameras.enabled && !m.joint_vision && m.faults.list.empty() &&
      m.faults.recovery.policy == RecoveryPolicy::none)
    r.erase("recovery");
}

Scenario decode_scenario(const cfg::Node& root, const std::string& source) {
  Scenario sc;
  sc.source = source;
  Reader top(&root, root, "", sc.resolved);
  const std::string stem = std::filesystem::path(source).stem().string();
  sc.model.name = top.text("name", stem.empty() ? "scenario" : stem);
  // The name makes file names (runs/NAME.csv, stills): one plain file name, nothing that
  // leaves the folder or that a shell or a CSV reader would take apart.
  const bool plain = !sc.model.name.empty() && sc.model.name.size() <= 128 && sc.model.name[0] != '.' &&
                     std::all_of(sc.model.name.begin(), sc.model.name.end(), [](char c) {
                       return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
                     });
  if (!plain)
    cfg::fail(top.node("name") ? *top.node("name") : root, "name",
              "expected a file name of letters, digits, '_', '-' and '.' (not first), up to 128, got " +
                  cfg::quote(sc.model.name));
  top.text("description", "");
  sc.model.seed = static_cast<std::uint64_t>(top.integer("seed", 1, 0));
  const bool scara = read_robot(top.section("robot"), sc.model);
  RenderChoice render;
  // `cameras` as a map: the thesis' two cameras of the SCARA; as a list: cameras with mounts
  // looking at the `scene`.
  const Node* cams = top.node("cameras");
  const bool listed = (cams && cams->kind == Kind::sequence) || top.has("stereo_rig");
  if (scara && !listed) {
    sc.model.cameras = read_cameras(top.section("cameras"), render);
  } else {
    if (cams && !listed)
      cfg::fail(*cams, "cameras", "the thesis cameras measure the SCARA's marks: they need robot.type: scara (or give a list of cameras)");
    sc.model.cameras.enabled = false;
  }
  std::vector<SceneFeature> object_features = scara ? std::vector<SceneFeature>{} : decode::read_grasp_objects(top, sc.model);
  if (listed) read_camera_list(top, sc.model, std::move(object_features));
  else if (top.has("objects"))
    cfg::fail(*top.node("objects"), "objects", "no camera sees them: give cameras as a list");
  else if (top.has("scene"))
    cfg::fail(*top.node("scene"), "scene", "no camera sees it: give cameras as a list");
  if (render.rendered) {
    if (const std::string bad = vision::check(render.cfg, sc.model.cameras, sc.model.robot);
        !bad.empty())
      cfg::fail(*render.node, "cameras.render", bad);
    sc.model.pixels = vision::make_pixel_measurement(sc.model.cameras, render.cfg, sc.model.robot);
  }
  if (!scara && listed) decode::read_grasp_rest(top, sc.model);
  else if (scara && top.has("objects"))
    cfg::fail(*top.node("objects"), "objects", "a grasping scene needs a general robot (robot.type urdf or dh)");
  if (!scara && top.has("vision")) read_vision(top.section("vision"), sc.model);
  else if (top.has("vision"))
    cfg::fail(*top.node("vision"), "vision", "the SCARA is measured by its thesis cameras (cameras)");
  const int n = sc.model.dof();
  sc.model.limits = read_limits(top.section("limits"), n, scara ? nullptr : sc.model.arm.get());
  // The initial joints before the controller: a visual-servo target is placed from them.
  Simulation initial;
  initial.q0 = initial.qd0 = JointVec::Zero(n);
  std::optional<Pose> camera_to_target;
  if (top.has("initial")) {
    Reader ini = top.section("initial");
    initial.has_initial = true;
    initial.q0 = ini.joint_vector("q", JointVec::Zero(n), n);
    initial.qd0 = ini.joint_vector("qd", JointVec::Zero(n), n);
    if (ini.has("camera_to_target")) camera_to_target = decode::read_pose(ini.section("camera_to_target"));
    if (ini.has("camera_pose")) {
      if (ini.has("q")) cfg::fail(*ini.node("camera_pose"), "initial.camera_pose", "give initial.q or initial.camera_pose, not both");
      initial.q0 = initial_from_camera_pose(ini.section("camera_pose"), sc.model);
      ini.out().erase("q");  // the pose decides: the resolved scenario names it alone
    }
    ini.finish();
  }
  sc.model.sim.q0 = initial.q0;
  read_controller(top.section("controller"), sc.model, camera_to_target ? &*camera_to_target : nullptr);
  if (sc.model.skill.enabled && top.has("trajectory"))
    cfg::fail(*top.node("trajectory"), "trajectory",
              "a stereo_skill law's goal is its skills' constraints, not a trajectory");
  if (sc.model.tracker && top.has("trajectory"))
    cfg::fail(*top.node("trajectory"), "trajectory", "a phases law's goal is its phases, not a trajectory");
  if (sc.model.servo.camera >= 0 && top.has("trajectory"))
    cfg::fail(*top.node("trajectory"), "trajectory",
              "a visual_servo law's goal is controller.goal (the desired camera-to-target pose), not a trajectory");
  sc.model.trajectory = read_trajectory(top.section("trajectory"), n, scara);
  sc.model.errors = read_errors(top.section("errors"), n);
  const auto needs_scara = [&](const char* section, const char* key, bool on, const char* what) {
    if (!on) return;
    const Node* e = top.node(section);
    const Node* at = e ? e->find(key) : nullptr;
    cfg::fail(at ? *at : root, std::string(section) + "." + key, what);
  };
  needs_scara("errors", "link_length", sc.model.errors.link_length.enabled && sc.model.arm,
              "the link-length error is the analytic SCARA's: offset a general robot's parameters with robot.offsets");
  needs_scara("errors", "disturbance",
              sc.model.arm && sc.model.arm->kinematic() && !sc.model.errors.disturbance.amplitude.isZero(0.0),
              "a disturbance is a torque: this robot is velocity-controlled");
  needs_scara("errors", "image_noise", sc.model.errors.image_noise.enabled && !scara,
              "image noise is the thesis cameras': this robot has none");
  read_fault_tolerance(top, sc.model);
  sc.model.sim = read_simulation(top.section("simulation"));
  sc.model.sim.has_initial = initial.has_initial;
  sc.model.sim.q0 = initial.q0;
  sc.model.sim.qd0 = initial.qd0;
  {
    Reader out = top.section("output");
    sc.output.file = out.text("file", "");
    sc.output.log_every = out.integer("log_every", sc.output.log_every, 1, kMaxSteps);
    read_output_columns(out, sc);
    out.finish();
  }
  {
    Reader met = top.section("metrics");
    MetricsConfig& mc = sc.model.metrics;
    mc.transient = met.number("transient", mc.transient, kNonNegative);
    mc.settling_band = met.joint_vector("settling_band", mc.settling_band, n, kPositive);
    met.finish();
  }
  top.finish();
  prune_unused(sc, scara);
  return sc;
}

std::vector<Column> trace_columns(const Scenario& sc) {
  return select_columns(csv_columns(sc.model), sc.output.columns);
}

Scenario load_scenario(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  cfg::Node root = cfg::load_file(file);
  // A run's sidecar runs again: its `parameters` block is the resolved scenario.
  const Node* program = root.find("program");
  if (program && program->kind == Kind::scalar && program->scalar == "vservo-sim") {
    const Node* params = root.find("parameters");
    if (!params || params->kind != Kind::map)
      cfg::fail(root, "parameters", "a vservo-sim sidecar without its parameters block");
    root = cfg::Node(*params);
  }
  for (const auto& o : overrides) cfg::apply_override(root, o);
  return decode_scenario(root, file.string());
}

Scenario scenario_from_text(const std::string& yaml, const std::string& origin,
                            const std::vector<std::string>& overrides) {
  cfg::Node root = cfg::parse_text(yaml, origin);
  if (root.kind == Kind::null) root.kind = Kind::map;
  if (root.kind != Kind::map) cfg::fail(root, "", "a scenario must be a map of keys");
  for (const auto& o : overrides) cfg::apply_override(root, o);
  return decode_scenario(root, origin);
}

namespace {
// JSON values as YAML nodes; numbers keep their shortest round-trip text.
YAML::Node to_yaml(const nlohmann::json& j) {
  YAML::Node n;
  if (j.is_object()) {
    n = YAML::Node(YAML::NodeType::Map);
    for (const auto& [k, v] : j.items()) n[k] = to_yaml(v);
  } else if (j.is_array()) {
    n = YAML::Node(YAML::NodeType::Sequence);
    for (const auto& v : j) n.push_back(to_yaml(v));
    if (std::none_of(j.begin(), j.end(), [](const nlohmann::json& v) { return v.is_structured(); }))
      n.SetStyle(YAML::EmitterStyle::Flow);  // [1, 2, 3], as the scenarios write vectors
  } else if (j.is_string()) {
    n = j.get<std::string>();
  } else if (!j.is_null()) {
    n = j.dump();
  }
  return n;
}
}  // namespace

std::string resolved_yaml(const Scenario& sc) {
  YAML::Emitter out;
  out << YAML::BeginDoc << to_yaml(sc.resolved);
  return std::string("# ") + sc.source +
         ", every key this run uses, resolved (vservo-sim config); file names absolute\n" + out.c_str() + "\n";
}

}  // namespace vservo
