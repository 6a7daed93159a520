#pragma once
// The component decoders outside io/scenario.cpp, each next to the components it builds
// (docs/scenario-schema.md lists every key).

#include <algorithm>
#include <cctype>
#include <string>

#include "io/reader.hpp"
#include "sim/vision/feature_vision.hpp"

namespace vservo::decode {

// controller: the law by `type` (pd, joint_velocity, cartesian_velocity) and the inner loop
// => m.controller, m.law, m.inner. Needs m's robot.
void read_controller(Reader r, Model& m, const Pose* camera_to_target = nullptr);

// A name that makes CSV column names: 1 to 64 letters, digits and '_'.
inline bool plain_name(const std::string& n) {
  return !n.empty() && n.size() <= 64 &&
         std::all_of(n.begin(), n.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
}

// A pose as the scenarios write it: {translation: [m], rotation: [theta-u, rad]}.
Pose read_pose(Reader r);

// A servo law's `stop` section: |e| threshold (0: never), update count (0: the duration),
// whether convergence ends the run.
struct StopRule {
  double e_norm = 0.0;
  long iterations = 0;
  bool at_convergence = true;
};
StopRule read_stop(Reader r);

// controller.type visual_servo => m.law (a VisualServoLaw), m.servo.
// Needs m's robot, listed cameras and initial joints. camera_to_target (initial.camera_to_target,
// or null): the world targets are placed so that the servo camera sees them at this pose at
// t = 0, the target's features given relative to it => m.vision.
void read_visual_servo(Reader& r, Model& m, const Pose* camera_to_target);

// controller.type stereo_skill => m.law (a StereoSkillLaw), m.skill. Needs m's robot and
// listed cameras.
void read_stereo_skill(Reader& r, Model& m);

// cameras (a list) and scene => m.vision, the scene followed by `extra` (the objects'
// features). Needs m's robot (mounts and marks on its frames).
void read_camera_list(Reader& top, Model& m, std::vector<SceneFeature> extra = {});

// table and objects => m.grasp's objects; returns their tracked features (scene points named
// OBJECT_f1 .. OBJECT_fN in each object's frame) for the camera list's scene.
std::vector<SceneFeature> read_grasp_objects(Reader& top, Model& m);
// hand, contact, force_sensor, tracker => m.grasp, m.tracker. Needs m's robot and cameras.
void read_grasp_rest(Reader& top, Model& m);
// controller.type phases => m.law (a PhasedLaw), m.grasp's phase bookkeeping. Needs the tracker.
void read_phased_law(Reader& r, Model& m);

}  // namespace vservo::decode
