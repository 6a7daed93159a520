#include "sim/grasp/world.hpp"

namespace vservo {

void start_world(const Model& m, State& s) {
  const GraspTask& g = m.grasp;
  s.world.objects.clear();
  for (const grasp::Object& o : g.objects) s.world.objects.push_back(o.pose(g.table));
  s.world.target = g.target;
  s.world.point = s.world.objects[static_cast<std::size_t>(g.target)] * g.reference;
}

void update_world(const Model& m, State& s) {
  const GraspTask& g = m.grasp;
  GraspWorld& w = s.world;
  const RobotModel& arm = *s.arm;
  const Pose frame = arm.frame_pose(*s.arm_data, s.q, g.hand.frame);
  w.tcp = frame * g.hand.frame_T_tcp;
  const FrameJacobian J = arm.frame_jacobian(*s.arm_data, s.q, g.hand.frame);
  const Eigen::Matrix<double, 6, 1> xi = J * s.qd;  // the frame's origin velocity, angular velocity
  const grasp::ContactPoints local = g.hand.contact_points();
  grasp::ContactPoints points, velocities;
  for (std::size_t i = 0; i < local.size(); ++i) {
    points[i] = w.tcp * local[i];
    velocities[i] = xi.head<3>() + xi.tail<3>().cross(points[i] - frame.translation());
  }
  // the held object moves with the hand and touches nothing
  if (w.held >= 0) w.objects[static_cast<std::size_t>(w.held)] = w.tcp * w.tcp_T_object;
  w.point = w.objects[static_cast<std::size_t>(g.target)] * g.reference;
  w.contact = grasp::contact_force(g.contact, points, velocities, g.table, g.objects, w.objects, w.held);
  s.force = w.contact.force + (g.force_noise > 0.0 ? g.force_noise * s.rng_force.normal() : 0.0);
  if (!arm.kinematic()) {
    // each contact point's force through its point Jacobian: (J_v - [r]x J_w)^T F
    s.tau_contact.setZero(s.dof());
    for (std::size_t i = 0; i < points.size(); ++i) {
      const Vec3 f = w.contact.point_forces.col(static_cast<Eigen::Index>(i));
      if (f.isZero(0.0)) continue;
      const Vec3 r = points[i] - frame.translation();
      s.tau_contact += J.topRows<3>().transpose() * f + J.bottomRows<3>().transpose() * r.cross(f);
    }
  }
  // the fingers: closing catches the target or not, once
  const bool closing = s.phases.gripper_closed;
  if (closing && !w.closed) {
    w.closed = true;
    w.t_closed = s.t;
    const auto target = static_cast<std::size_t>(g.target);
    w.capture = grasp::check_capture(g.hand, w.tcp, g.objects[target], w.objects[target]);
    if (w.capture.result == grasp::Capture::caught) {
      if (grasp::holds(g.hand, g.objects[target], g.gravity)) {
        w.held = g.target;
        w.tcp_T_object = w.tcp.inverse() * w.objects[target];
      } else {
        w.slipped = true;
      }
    }
  } else if (!closing && w.closed) {
    // opened: what it held is put down where it is
    if (w.held >= 0) {
      const auto k = static_cast<std::size_t>(w.held);
      Pose rest = g.objects[k].pose(g.table);
      rest.translation().head<2>() = w.objects[k].translation().head<2>();
      w.objects[k] = rest;
    }
    w.held = -1;
    w.closed = false;
  }
}

}  // namespace vservo
