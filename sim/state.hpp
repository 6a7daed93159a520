#pragma once
// The mutable state of a run. Each field names the stage that writes it.

#include "sim/camera.hpp"
#include "sim/random.hpp"
#include "sim/trajectory.hpp"

namespace vservo {

struct State {
  long step = 0;     // step index k
  double t = 0.0;    // s, = k dt
  Vec3 q = Vec3::Zero();            // joints, rad, rad, m                      (integrate)
  Vec3 qd = Vec3::Zero();           // joint velocities, rad/s, rad/s, m/s      (integrate)

  Robot robot;              // the true robot (link-length error)  (robot)
  double next_link_draw = 0.0;  // s, when the link lengths are drawn again (robot)
  Rng rng_image;            // image-noise stream                   (measure)
  Rng rng_link;             // link-length stream                   (robot)

  Reference ref;            // desired q, qd                      (reference)
  JointOrigins origins;     // true O1, O2, O3, m                 (measure)
  JointOrigins origins_des; // desired O1, O2, O3, m              (measure)
  ImagePoints img;          // digital coordinates of the robot, px        (measure)
  ImagePoints img_des;      // digital coordinates of the desired pose, px (measure)
  Vec3 q_img = Vec3::Zero();               // joints seen by the cameras (unwrapped)       (measure)
  Vec3 q_des_img = Vec3::Zero();           // desired joints seen through the cameras      (measure)

  Vec3 e = Vec3::Zero();            // image-space error q_des_img - q_img, rad, rad, m    (control)
  Vec3 edot = Vec3::Zero();         // its rate as used by the PD law, rad/s, rad/s, m/s  (control)
  Vec3 e_prev = Vec3::Zero();       // e of the previous step                             (control)
  Vec3 tau_cmd = Vec3::Zero();      // PD output before saturation, N m, N m, N              (control)
  Vec3 tau = Vec3::Zero();          // applied (saturated) torques/forces over the next step (control)
  Vec3 tau_dist = Vec3::Zero();     // disturbance added to tau over the next step          (dynamics)
  Vec3 qdd = Vec3::Zero();          // joint accelerations produced by tau + tau_dist at (q, qd) (dynamics)
};

}  // namespace vservo
