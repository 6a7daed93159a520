#pragma once
// The immutable model of one run: robot, cameras, controller, trajectory, integrator.
// Plain structs with in-class defaults (the thesis' values, model-notes.md); the scenario
// loader fills them, nothing in the engine changes them during a run.

#include <string>
#include <variant>

#include "sim/types.hpp"

namespace vservo {

// 3-DOF SCARA: shoulder q1, elbow q2 (link 2 at absolute angle q1 - q2), prismatic q3
// (q3 > 0 moves the tool down). Thin-rod links, m3 a point mass at O2.
struct Robot {
  double a1 = 0.425;               // link 1 length, m
  double a2 = 0.375;               // link 2 length, m
  double d1 = 0.877;               // base height (top planes of joints 1, 2), m
  double q3_min = 0.0;             // prismatic stroke, lower end, m
  double q3_max = 0.2;             // prismatic stroke, upper end, m
  Vec3 mass{10.0, 5.0, 2.5};       // link masses, kg
  Vec3 friction{0.15, 0.15, 2.5};  // Coulomb coefficients b_i, N m, N m, N
  bool friction_enabled = true;
  double gravity = 9.81;           // m/s^2, acts along +q3
};

enum class Rounding { nearest, floor };

// Scaled orthographic camera: only the object-space pixel size matters (m/px).
// Overhead camera: image axes aligned with base x, y; base axis at (I0, J0).
struct OverheadCamera {
  double pixel_size = 0.001;  // m/px
  double I0 = 512.0;          // px
  double J0 = 512.0;          // px
  Rounding rounding = Rounding::nearest;
};

// Side camera: sees the height z of the ring mark on the prismatic cylinder (O3).
struct SideCamera {
  double pixel_size = 0.0005;  // m/px
  double K0 = 0.0;             // px
  Rounding rounding = Rounding::nearest;
};

struct Cameras {
  OverheadCamera overhead;
  SideCamera side;
};

// How the controller gets edot.
enum class EdotSource {
  reference,   // qd_des - qd: planner velocity minus joint velocity (thesis Fig 4.6)
  difference,  // backward difference of the image-space error
  filtered,    // backward difference, first-order low-pass with time constant filter_tau
};

struct Controller {
  Vec3 kp{4000.0, 3000.0, 20000.0};  // N m/rad, N m/rad, N/m
  Vec3 kd{100.0, 100.0, 200.0};      // N m s/rad, N m s/rad, N s/m
  EdotSource edot = EdotSource::reference;
  double filter_tau = 0.001;  // s, for EdotSource::filtered
};

// TRAJ1: constant joint velocities; q3 a triangle wave over the stroke.
struct Traj1 {
  Vec3 velocity{1.0, 1.0, 0.1};  // w1, w2 (rad/s), v3 (m/s)
};

// TRAJ2: q_i = A_i (1 - cos n_i t) (i = 1, 2), q3 = d3 - A3 cos(n3 t - pi/2), A_i = w_i / n_i.
struct Traj2 {
  Vec3 peak_velocity{1.0, 1.0, 0.1};  // w1, w2 (rad/s), v3 (m/s)
  Vec3 frequency{1.0, 1.0, 1.0};      // n1, n2, n3, rad/s
  double d3 = 0.1;                    // centre of the prismatic motion, m
};

// TRAJ3: spiral of the end point, x = a1 + a2/2 (1 + cos wt), y = a2/2 sin wt,
// z = d1 - q3 with q3 a triangle wave over the stroke; joints by inverse kinematics.
struct Traj3 {
  double angular_velocity = 1.5707963267948966;  // w, rad/s
  double z_velocity = 0.1;                      // m/s
};

using Trajectory = std::variant<Traj1, Traj2, Traj3>;

enum class Integrator { semi_implicit_euler, explicit_euler, rk4 };

struct Simulation {
  double dt = 1.0e-4;        // s
  double duration = 8.0;     // s
  Integrator integrator = Integrator::semi_implicit_euler;
  double max_velocity = 1.0e4;  // |qd_i| above this (rad/s, m/s) counts as divergence
  bool has_initial = false;     // false: start at rest at the desired q of t = 0
  Vec3 q0 = Vec3::Zero();       // rad, rad, m
  Vec3 qd0 = Vec3::Zero();      // rad/s, rad/s, m/s
};

struct Model {
  std::string name;
  Robot robot;
  Cameras cameras;
  Controller controller;
  Trajectory trajectory = Traj1{};
  Simulation sim;
  double metrics_transient = 0.5;  // s, start-up excluded from the "after transient" maxima
};

}  // namespace vservo
