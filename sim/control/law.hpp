#pragma once
// A control law: the component that turns an observation into a command (docs/architecture.md).
// The thesis' independent-joint PD on image-space errors stays the engine's fast path
// (sim/controller.hpp, Model::law null); every other law implements this interface and is
// registered by `controller.type` in the loader (io/scenario.cpp, read_controller).
//
// A law commands either joint torques (ControlMemory::tau_cmd) or a joint-velocity reference
// (ControlMemory::qd_ref) that the inner joint loop (sim/control/inner_loop.hpp) turns into
// torques for an arm with dynamics, and that a kinematic robot takes as its velocity.

#include <memory>
#include <string_view>
#include <vector>

#include "sim/state.hpp"

namespace vservo {

enum class Command { torque, joint_velocity };

class ControlLaw {
 public:
  virtual ~ControlLaw() = default;
  virtual std::string_view type() const = 0;  // the registry's name
  virtual Command command() const = 0;
  // Scratch space the law needs (a nominal robot's RobotData, ...), one per run; may be null.
  virtual std::shared_ptr<RobotData> make_data() const { return nullptr; }
  // (observation, the law's memory) => memory: tau_cmd (torque laws) or qd_ref (velocity
  // laws), and whatever the law keeps between steps (e, edot, e_prev, integral)
  virtual void control(const Observation& o, double dt, ControlMemory& mem) const = 0;

  // Whether the law follows the joint reference (the trajectory): its runs have q_des, the
  // joint errors e and e_true, and each listed camera's desired image of the nominal robot at
  // q_des. A law with a goal of its own (a pose, constraints, phases) does not.
  virtual bool follows_reference() const { return true; }
  // The image the law steers listed camera c toward, fixed for the run (a visual servo's goal
  // features seen from the goal pose): one entry per scene feature, visible false where the
  // goal has none. false: no such image for camera c.
  virtual bool goal_image(int c, CameraImage& out) const {
    (void)c, (void)out;
    return false;
  }
  // Scene features the law brings the tool or the camera to (a skill's targets), for the
  // viewer to draw as goals where they are seen; empty: none.
  virtual std::vector<int> goal_features() const { return {}; }
};

// The run follows the joint reference: the thesis PD (no law) or a law that says so.
inline bool follows_reference(const Model& m) { return !m.law || m.law->follows_reference(); }

// Each joint as the controller measures it: the camera's value (q_img; velocity qd_vel) for a
// camera-measured joint, the joint sensor's (q_sens; qd_sens) otherwise.
inline void measured_joints(const Observation& o, JointVec& q, JointVec& qd) {
  const int n = o.dof();
  q.resize(n), qd.resize(n);
  for (int i = 0; i < n; ++i) {
    const bool camera = o.source[i] == Source::camera;
    q[i] = camera ? o.q_img[i] : o.q_sens[i];
    qd[i] = camera ? o.qd_vel[i] : o.qd_sens[i];
  }
}

}  // namespace vservo
