#pragma once
// The grasping world's stage (docs/grasping.md): the hand's contact with the table and the
// objects, the force sensor, the fingers closing on an object and carrying it.

#include "sim/model.hpp"
#include "sim/state.hpp"

namespace vservo {

// At t = 0: every object at rest on the table.
void start_world(const Model& m, State& s);

// (q, qd, the true arm, the hand's command phases.gripper_closed, the objects) => world (TCP,
// contact, held object, object poses), force (the sensor's reading: the true vertical force
// plus noise from rng_force), tau_contact (an arm with dynamics: J^T F at each contact point)
void update_world(const Model& m, State& s);

}  // namespace vservo
