#pragma once
// The behaviours the phase sequencer ships (docs/phases.md#behaviours), each in its own file.

#include <memory>

#include "sim/control/phases/behaviour.hpp"

namespace vservo::phases {

// center: the camera turned about its centre by the centering law (Koch eq. 3.1); e in px.
struct CenterParams {
  double gain = 1.0;  // 1/s
};
std::shared_ptr<const Behaviour> make_center(const CenterParams& p);

// What the estimate is made of: the ray through the selection's centre (Koch's; the centre of
// several features' images is the image of no one point, so its rays need not meet), or each
// tracked feature's own rays, the estimate the mean of the features' triangulated points.
enum class RaysOf { features, centre };

// lateral: the camera translated along its own x (or y) axis as it was at the phase's start,
// no rotation; at the end the depth Z = b f / d from the measured baseline b along that axis
// and the disparity d, and the pixel back-projected to Z: the initial estimate (Koch eq. 3.2),
// of the selection's centre, or of each feature live at both ends (their mean). e = the
// baseline left, m.
struct LateralParams {
  double baseline = 0.05;      // m
  double speed = 0.02;         // m/s
  int axis = 0;                // 0: the camera's x, 1: its y
  double sign = 1.0;           // +1 or -1 along it
  double min_disparity = 2.0;  // px: less is no estimate (fails as wrong_estimate)
  RaysOf rays = RaysOf::features;
};
std::shared_ptr<const Behaviour> make_lateral(const LateralParams& p);

// approach: Koch's hybrid law. The TCP steps toward the intermediate position t = estimate +
// offset, p(i+1) = p(i) + k (t - p(i)) (at most max_speed), plus a sinusoidal excitation along
// the camera's horizontal x axis of amplitude min(max, gain |t - p|); the camera turns by the
// centering law. Every new frame's ray through the selection's centre refines the estimate
// (least squares over the rays kept, or the midpoint with the ray most apart). Within
// freeze_within of t the tracking ends: the estimate, the rotation and the excitation stop.
// e = |t - p|, m.
enum class Triangulation { least_squares, midpoint };
struct ApproachParams {
  double gain = 0.1;                       // k per update, (0, 1]
  Vec3 offset = Vec3(0.0, 0.0, 0.1);       // m, world: the intermediate position above the estimate
  double max_speed = 0.05;                 // m/s, the TCP's
  double rotation_gain = 1.0;              // 1/s, the centering law's
  double excitation_gain = 0.1;            // m of amplitude per m of distance
  double excitation_max = 0.02;            // m
  double excitation_frequency = 0.5;       // Hz
  Triangulation method = Triangulation::least_squares;
  int window = 0;                          // rays kept (the newest); 0: all
  double min_angle = 0.005;                // rad: a midpoint needs two rays this far apart
  double freeze_within = 0.03;             // m
  RaysOf rays = RaysOf::features;
};
std::shared_ptr<const Behaviour> make_approach(const ApproachParams& p);

// move: the TCP at constant speed along a world direction, the orientation held (the guarded
// descent, the lift). e = travelled, m.
struct MoveParams {
  Vec3 direction = -Vec3::UnitZ();  // unit, world
  double speed = 0.01;              // m/s
};
std::shared_ptr<const Behaviour> make_move(const MoveParams& p);

// gripper: close (or open) the hand and hold still. e = 0.
struct GripperParams {
  bool close = true;
};
std::shared_ptr<const Behaviour> make_gripper(const GripperParams& p);

}  // namespace vservo::phases
