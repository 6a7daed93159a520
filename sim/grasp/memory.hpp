#pragma once
// What a phased law keeps between control updates (PhaseMemory, the controller's side) and
// what the grasping world holds (GraspWorld, the true side the controller never sees).

#include <Eigen/Core>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "sim/estimators/rays.hpp"
#include "sim/grasp/objects.hpp"

namespace vservo {

// Why a phased run failed (Koch 2010's failure reasons, and the simulator's own).
enum class GraspFailure {
  none,
  features_lost,   // fewer tracks than the selection needs during a tracking phase
  wrong_estimate,  // no depth from the sideways move, or the hand closed beside the object
  ik_excursion,    // the inverse kinematics found no pose, or drove a joint out of its range
  orientation,     // the object does not fit between the fingers the way it lies
  no_contact,      // the guarded move travelled its limit without feeling the force
  slipped,         // the fingers could not hold the object's weight
  timeout,         // a phase ran out of time
};
const char* failure_name(GraspFailure f);  // "features_lost", ...: the metrics' and summaries' word

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct PhaseMemory {
  int phase = -1;              // the running phase; -1: not started; = count: all done
  double t_enter = 0.0;        // s, when it began
  long updates = 0;            // control updates so far
  double t_next = 0.0;         // s, the next update's time
  long frame = -1;             // the tracker frame last used
  int good = 0;                // consecutive updates meeting the phase's e_below
  double e = kNaN;             // the phase's error at the last update (its unit: px or m)
  double travelled = 0.0;      // m, the phase's moving point since it began (measured)
  double force = 0.0;          // N, the force reading at the last update
  Eigen::Vector3d enter_point = Eigen::Vector3d::Zero();  // m, the phase's moving point at its start
  Pose enter_camera = Pose::Identity();                     // the camera's (measured) pose at the start
  Eigen::Vector2d enter_centre = Eigen::Vector2d::Zero();   // px, the selection's centre at the start
  // the object's position estimate (world, m): from the rays through the selection's centre, or
  // the mean of each tracked feature's own triangulation
  std::vector<rays::Ray> rays;
  std::vector<std::vector<rays::Ray>> feature_rays;   // per track
  std::vector<Eigen::Vector3d> feature_points;        // per track, m (NaN: not triangulated)
  std::vector<Eigen::Vector2d> enter_px;              // per track, px, at the phase's start (NaN: not live)
  bool has_estimate = false;
  Eigen::Vector3d estimate = Eigen::Vector3d::Zero(), initial_estimate = Eigen::Vector3d::Zero();
  Eigen::Vector3d target = Eigen::Vector3d::Constant(kNaN);  // the intermediate position, m
  double depth = kNaN;         // m, Z from the sideways move
  double disparity = kNaN;     // px
  bool frozen = false;         // approach: tracking over, estimate and rotation held
  double excitation = 0.0;     // m, the lateral excitation's offset at the last update
  Eigen::Matrix<double, 6, 1> motion = Eigen::Matrix<double, 6, 1>::Zero();  // TCP velocity, angular velocity, world
  double excursion = 0.0;      // rad, |q_ik - q|_inf at the last inverse-kinematics update
  double max_excursion = 0.0;  // rad, over the run
  bool gripper_closed = false; // the hand's command
  bool done = false;           // every phase ended
  GraspFailure failure = GraspFailure::none;
};

// The grasping world, true: where the objects are, what the hand touches and holds.
struct GraspWorld {
  std::vector<Pose> objects;   // each object's centre (world)
  int target = -1;             // the object the law is after
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // m: its tracked features' centroid (what the estimate estimates)
  grasp::ContactForce contact; // the table's and objects' push on the hand
  Pose tcp = Pose::Identity(); // the hand's true TCP
  Eigen::Vector3d camera = Eigen::Vector3d::Zero();  // the tracker camera's true position, m
  Eigen::Vector2d true_centre = Eigen::Vector2d::Constant(kNaN);  // px: the selection's features
  //   projected without noise or drift (those in the image)
  bool closed = false;         // the hand closed (it closed at t_closed)
  double t_closed = -1.0;      // s
  grasp::CaptureCheck capture; // what closing found
  int held = -1;               // the object the fingers hold; -1: none
  Pose tcp_T_object = Pose::Identity();
  bool slipped = false;        // caught but too heavy for the grip
};

}  // namespace vservo
