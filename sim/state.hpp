#pragma once
// The mutable state of a run. Each field names the stage that writes it.

#include "sim/camera.hpp"
#include "sim/trajectory.hpp"

namespace vservo {

struct State {
  long step = 0;     // step index k
  double t = 0.0;    // s, = k dt
  Vec3 q;            // joints, rad, rad, m                      (integrate)
  Vec3 qd;           // joint velocities, rad/s, rad/s, m/s      (integrate)

  Reference ref;            // desired q, qd                      (reference)
  JointOrigins origins;     // true O1, O2, O3, m                 (measure)
  JointOrigins origins_des; // desired O1, O2, O3, m              (measure)
  ImagePoints img;          // digital coordinates of the robot, px        (measure)
  ImagePoints img_des;      // digital coordinates of the desired pose, px (measure)
  Vec3 q_img;               // joints seen by the cameras (unwrapped)       (measure)
  Vec3 q_des_img;           // desired joints seen through the cameras      (measure)

  Vec3 e;            // image-space error q_des_img - q_img, rad, rad, m    (control)
  Vec3 edot;         // its rate as used by the PD law, rad/s, rad/s, m/s  (control)
  Vec3 e_prev;       // e of the previous step                             (control)
  Vec3 tau;          // applied joint torques/forces over the next step, N m, N m, N (control)
  Vec3 qdd;          // joint accelerations produced by tau at (q, qd)      (dynamics)
};

}  // namespace vservo
