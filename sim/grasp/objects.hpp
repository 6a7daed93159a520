#pragma once
// Objects on a table, a robot hand over them, and what touches what (Koch 2010, 3.2.4 and
// 4.1; docs/grasping.md). The table is the plane z = table height; each object rests on it
// with a yaw about the vertical. The hand is a parallel gripper at a tool point (TCP) on a
// robot frame: its z axis is the approach direction, its x axis the fingers' closing
// direction. Contact is a stiff spring-damper at points of the hand (fingertips, palm)
// against the table and the objects' top surfaces, along the vertical only (frictionless):
// F = k delta + c d(delta)/dt, never pulling. Side contacts are not modelled.

#include <Eigen/Core>

#include <array>
#include <string>
#include <vector>

#include "sim/robot/robot.hpp"

namespace vservo::grasp {

using Vec3 = Eigen::Vector3d;

enum class Shape {
  box,       // size = extents along its x, y, z, m
  sphere,    // size.x = diameter, m
  cylinder,  // lying on its side, axis along its y: size.x = diameter, size.y = length, m
};

struct Object {
  std::string name;   // the scenario's name
  std::string label;  // what the report calls it (box, cube, sphere, bottle, frame)
  Shape shape = Shape::box;
  Vec3 size{0.05, 0.05, 0.05};
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // its footprint's centre on the table, m, world
  double yaw = 0.0;   // rad, about world z
  double mass = 0.2;  // kg

  double height() const;  // m, its top above the table
  // The world pose of its centre (the middle of its height) resting on a table at z = table.
  Pose pose(double table) const;
  // Its extent along a horizontal world direction (unit, in the xy plane), m.
  double extent(const Eigen::Vector2d& direction) const;
};

// The top surface's height at a world point (x, y) for an object at world pose `pose` (its
// centre), m; -infinity where the object is not under (x, y).
double surface_height(const Object& o, const Pose& pose, double x, double y);

// The tracked features on an object: `count` points on its upper surface, symmetric about its
// top's centre (box: around the top face's border, inset 20 %; sphere: a ring 40 degrees from
// the top; cylinder: two rows 30 degrees either side of the top line), in the object's frame
// (origin at its centre), m.
std::vector<Vec3> surface_features(const Object& o, int count);

// The hand (a parallel gripper) in its TCP frame.
struct Hand {
  int frame = -1;                    // the robot frame it is mounted on
  Pose frame_T_tcp = Pose::Identity();
  double opening = 0.08;             // m, between the fingertips when open
  double finger_length = 0.05;       // m, from the palm to the fingertips
  double finger_width = 0.02;        // m, each finger's width across the closing direction
  double palm_size = 0.04;           // m, the palm's side (a square)
  double grip_force = 20.0;          // N, each finger's squeeze when closed
  double friction = 0.5;             // finger-object Coulomb coefficient
  // The contact points in the TCP frame (the fingertips at z = 0, the palm at z = -finger_length).
  static constexpr int kContactPoints = 9;
  std::array<Vec3, kContactPoints> contact_points() const;
};
using ContactPoints = std::array<Vec3, Hand::kContactPoints>;  // the hand's points, in that order

struct ContactModel {
  double stiffness = 5000.0;  // N/m
  double damping = 50.0;      // N s/m
};

// The vertical force of the table and the objects on the hand at its contact points.
struct ContactForce {
  double force = 0.0;        // N, upward on the hand (the force sensor's vertical reading, true)
  double penetration = 0.0;  // m, the deepest contact point's
  int touching = -1;         // the object touched (-1: the table or nothing), deepest point
  Eigen::Matrix<double, 3, Hand::kContactPoints> point_forces =  // per contact point, world, N
      Eigen::Matrix<double, 3, Hand::kContactPoints>::Zero();
};
// (the contact points in the world and their velocities, the table height, each object and its
// pose, an object to leave out: the one held, or -1) => the force
ContactForce contact_force(const ContactModel& c, const ContactPoints& points,
                           const ContactPoints& velocities, double table,
                           const std::vector<Object>& objects, const std::vector<Pose>& poses, int skip = -1);

// Whether closing the hand at the TCP pose `tcp` (world) catches the object: it fits between
// the open fingers along the closing direction, its centre is between the fingertips, the
// fingers overlap it across, and the fingertips reach below its centre's height.
enum class Capture { caught, too_wide, missed, too_high };
struct CaptureCheck {
  Capture result = Capture::missed;
  double offset_closing = 0.0, offset_across = 0.0;  // m, the object's centre in the TCP frame
  double width = 0.0;  // m, its extent along the closing direction
};
CaptureCheck check_capture(const Hand& h, const Pose& tcp, const Object& o, const Pose& pose);

// Whether the closed fingers hold the object's weight: 2 mu F >= m g.
bool holds(const Hand& h, const Object& o, double gravity);

}  // namespace vservo::grasp
