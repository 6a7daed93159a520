#pragma once
// Cartesian (resolved-rate) velocity law (docs/control-laws.md): a frame of the NOMINAL robot
// driven to the pose the reference joints give it,
//   v_ref = J(q_des) qd_des + lambda err,   qd_ref = J(q)^+ v_ref,
// err = (p_des - p, theta u of R_des R^T), world axes; the task's rows of J and v only.

#include <memory>

#include "sim/control/law.hpp"
#include "sim/robot/robot.hpp"

namespace vservo {

enum class CartesianTask {
  position,  // 3 rows: the frame's origin
  pose,      // 6 rows: origin, then orientation
};

struct CartesianVelocityParams {
  int frame = -1;  // index into the nominal robot's frame_names()
  CartesianTask task = CartesianTask::pose;
  double lambda = 1.0;   // 1/s
  // Damped least squares J^T (J J^T + damping^2 I)^-1, damping in J's units (m/rad for a
  // revolute joint's position row, 1 for its orientation row); 0: the minimum-norm
  // pseudo-inverse (complete orthogonal decomposition).
  double damping = 0.0;
  bool feed_forward = true;  // add the desired frame's twist J(q_des) qd_des
};

class CartesianVelocityLaw final : public ControlLaw {
 public:
  // Throws std::invalid_argument for a null robot, a frame out of range, lambda or damping < 0.
  CartesianVelocityLaw(std::shared_ptr<const RobotModel> nominal, CartesianVelocityParams p);
  const CartesianVelocityParams& params() const { return p_; }
  const RobotModel& nominal() const { return *nominal_; }
  int rows() const { return p_.task == CartesianTask::pose ? 6 : 3; }

  std::string_view type() const override { return "cartesian_velocity"; }
  Command command() const override { return Command::joint_velocity; }
  std::shared_ptr<RobotData> make_data() const override;  // the nominal robot's
  // (observation: ref, measured joints (measured_joints); memory: law_data, made here if
  //  null) => memory: qd_ref, e = q_des - q (joint error, for logging: the task error is not
  //  kept), edot = qd_des - qd
  void control(const Observation& o, double dt, ControlMemory& mem) const override;

 private:
  std::shared_ptr<const RobotModel> nominal_;
  CartesianVelocityParams p_;
};

}  // namespace vservo
