#pragma once
// A phase's behaviour: what the robot does while the phase runs (docs/phases.md). Each
// behaviour is a file in sim/control/phases/ plus a line in the loader's registry
// (io/decode/phases.cpp). At each control update it reads the observation through the
// context (the tracker's selection, the force reading, the measured camera and TCP poses) and
// the law's memory, and commands the TCP's velocity and the hand's angular velocity (world
// axes) until the next update.

#include <Eigen/Core>

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "sim/camera/pinhole.hpp"
#include "sim/state.hpp"

namespace vservo::phases {

using Vec3 = Eigen::Vector3d;

struct Context {
  const Observation& o;
  double t = 0.0;       // s
  double period = 0.0;  // s, between control updates
  Pose camera;          // the camera's pose from the nominal kinematics of the measured joints
  Pose tcp;             // the TCP's, likewise
  PinholeIntrinsics k;  // the nominal camera's
};

struct Motion {
  Vec3 v = Vec3::Zero();  // m/s, the TCP's velocity, world
  Vec3 w = Vec3::Zero();  // rad/s, the hand's angular velocity, world
};

class Behaviour {
 public:
  virtual ~Behaviour() = default;
  virtual std::string_view type() const = 0;  // the registry's name
  // Whether it needs the tracker's selection now: a lost selection then fails the run.
  virtual bool tracks(const PhaseMemory&) const { return false; }
  // The point whose travel the phase's `travelled` guard measures: the camera or the TCP.
  virtual bool camera_travel() const { return false; }
  virtual void enter(const Context&, PhaseMemory&) const {}
  // (context, memory) => memory (the phase's error e, the estimate, ...), the motion
  virtual void update(const Context& c, PhaseMemory& m, Motion& out) const = 0;
  // At the guard that ends the phase; may fail the run (throws ModelFailure, memory's failure set).
  virtual void leave(const Context&, PhaseMemory&) const {}
  // Its parameters by name (SI units, choices as their index): for the sidecar and the tests.
  virtual std::vector<std::pair<std::string, double>> parameters() const = 0;
};

// The centering P law of Koch's eq. (3.1): turn the camera about its x (pitch) and y (yaw)
// axes so the selection's centre (u_c, v_c) moves to the principal point (c_u, c_v), no roll:
// w_camera = k (-(v_c - c_v) / f_y, (u_c - c_u) / f_x, 0), 1/s times normalised units.
// Returns the world angular velocity; e = |(u_c, v_c) - (c_u, c_v)|, px.
Vec3 centering_rate(const Context& c, double gain, double& e);

}  // namespace vservo::phases
