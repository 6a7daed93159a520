// controller: the registry of control laws (docs/scenario-schema.md#controller).
//   pd                  the thesis' independent-joint PD on image-space errors (the fast path)
//   joint_velocity      qd_ref = qd_des + gain (q_des - q), tracked by the inner loop
//   cartesian_velocity  a frame's pose or position error through the nominal Jacobian
//   visual_servo        IBVS, PBVS, 2.5D on a listed camera's images (io/decode/servo.cpp)
//   stereo_skill        Hager's positioning skills on two fixed cameras (io/decode/skills.cpp)
//   phases              a phase sequencer (Koch 2010's grasp) on a tracker (io/decode/grasp.cpp)
#include "io/decode/components.hpp"

#include "sim/control/cartesian_velocity.hpp"
#include "sim/control/inner_loop.hpp"
#include "sim/control/joint_velocity.hpp"

namespace vservo::decode {

namespace {

Controller read_pd(Reader& r, int n) {
  Controller c;
  c.kp = r.joint_vector("kp", c.kp, n, kNonNegative);
  c.kd = r.joint_vector("kd", c.kd, n, kNonNegative);
  c.edot = r.choice("edot", c.edot,
                    {{"reference", EdotSource::reference},
                     {"difference", EdotSource::difference},
                     {"filtered", EdotSource::filtered}});
  c.filter_tau = r.number("filter_time_constant", c.filter_tau, kPositive);
  return c;
}

std::shared_ptr<const InnerLoop> read_inner(Reader r, int n) {
  auto in = std::make_shared<InnerLoop>();
  in->type = r.choice("type", in->type,
                      {{"pi", InnerLoopType::pi}, {"computed_torque", InnerLoopType::computed_torque}});
  in->kv = r.joint_vector("kv", JointVec(), n, kNonNegative);
  in->ki = r.joint_vector("ki", JointVec::Zero(n), n, kNonNegative);
  in->gravity = r.boolean("gravity", in->gravity);
  r.finish();
  return in;
}

}  // namespace

void read_controller(Reader r, Model& m, const Pose* camera_to_target) {
  enum class Type { pd, joint_velocity, cartesian_velocity, visual_servo, stereo_skill, phases };
  const Node* type_node = r.node("type");
  const Type type = r.choice("type", Type::pd,
                             {{"pd", Type::pd},
                              {"joint_velocity", Type::joint_velocity},
                              {"cartesian_velocity", Type::cartesian_velocity},
                              {"visual_servo", Type::visual_servo},
                              {"stereo_skill", Type::stereo_skill},
                              {"phases", Type::phases}});
  const int n = m.dof();
  const bool kinematic = m.arm && m.arm->kinematic();
  const Node& at = type_node ? *type_node : r.anchor();
  if (type == Type::pd) {
    if (kinematic)
      cfg::fail(at, r.sub("type"),
                "pd commands torques: " + std::string(m.arm->type()) +
                    " is velocity-controlled, use joint_velocity or cartesian_velocity");
    m.controller = read_pd(r, n);
    r.finish();
    return;
  }
  if (!m.arm)
    cfg::fail(at, r.sub("type"),
              "velocity laws need a general robot (robot.type urdf, dh or free_body, or the "
              "SCARA with dynamics: urdf)");
  const JointVec bound = m.limits.velocity_enabled
                             ? m.limits.velocity
                             : JointVec::Constant(n, std::numeric_limits<double>::infinity());
  if (camera_to_target && type != Type::visual_servo)
    cfg::fail(at, r.sub("type"), "initial.camera_to_target places a visual_servo law's target: this law has none");
  if (type == Type::visual_servo) {
    read_visual_servo(r, m, camera_to_target);
  } else if (type == Type::stereo_skill) {
    read_stereo_skill(r, m);
  } else if (type == Type::phases) {
    read_phased_law(r, m);
  } else if (type == Type::joint_velocity) {
    const bool feedforward = r.boolean("feedforward", true);
    JointVelocityParams p;
    p.lambda = r.joint_vector("gain", JointVec(), n, kNonNegative);
    p.max_velocity = bound;
    p.feed_forward = feedforward;
    m.law = std::make_shared<JointVelocityLaw>(p);
  } else {
    const bool feedforward = r.boolean("feedforward", true);
    CartesianVelocityParams c;
    const std::string last = m.arm->frame_names().back();
    const std::string frame = r.text("frame", last);
    c.frame = m.arm->frame_index(frame);
    if (c.frame < 0) {
      std::string valid;
      for (const std::string& f : m.arm->frame_names()) valid += (valid.empty() ? "" : ", ") + f;
      cfg::fail(*r.node("frame"), r.sub("frame"),
                "no frame " + cfg::quote(frame) + " in the robot (frames: " + valid + ")");
    }
    c.task = r.choice("task", CartesianTask::pose,
                      {{"pose", CartesianTask::pose}, {"position", CartesianTask::position}});
    c.lambda = r.number("gain", c.lambda, kNonNegative);
    c.damping = r.number("damping", c.damping, kNonNegative);
    c.feed_forward = feedforward;
    m.law = std::make_shared<CartesianVelocityLaw>(m.arm, c);
  }
  if (kinematic) {
    if (r.has("inner"))
      cfg::fail(*r.node("inner"), r.sub("inner"),
                std::string(m.arm->type()) + " is velocity-controlled: it has no inner loop");
  } else {
    if (!r.has("inner"))
      cfg::fail(at, r.sub("inner"),
                "missing: a velocity law on an arm with dynamics needs the inner joint loop's gains");
    m.inner = read_inner(r.section("inner"), n);
  }
  r.finish();
}

}  // namespace vservo::decode
