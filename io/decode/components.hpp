#pragma once
// The component decoders outside io/scenario.cpp, each next to the components it builds
// (docs/scenario-schema.md lists every key).

#include "io/reader.hpp"

namespace vservo::decode {

// controller: the law by `type` (pd, joint_velocity, cartesian_velocity) and the inner loop
// => m.controller, m.law, m.inner. Needs m's robot.
void read_controller(Reader r, Model& m);

// cameras (a list) and scene => m.vision. Needs m's robot (mounts and marks on its frames).
void read_camera_list(Reader& top, Model& m);

}  // namespace vservo::decode
