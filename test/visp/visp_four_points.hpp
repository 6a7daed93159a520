#pragma once
// ViSP's canonical four-point servo, as an independent implementation of the classical laws:
// tutorial-ibvs-4pts.cpp for IBVS, servoSimu3D_cdMc_CamVelocity.cpp for PBVS. Shared by
// vservo-visp-reference (test/visp/visp_reference.cpp) and the benchmark (bench/bench_visp.cpp).
// ViSP 3.5's headers need C++17: they are not valid C++20.

#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpMath.h>
#include <visp3/core/vpPoint.h>
#include <visp3/robot/vpSimulatorCamera.h>
#include <visp3/visual_features/vpFeatureBuilder.h>
#include <visp3/visual_features/vpFeaturePoint.h>
#include <visp3/visual_features/vpFeatureThetaU.h>
#include <visp3/visual_features/vpFeatureTranslation.h>
#include <visp3/vs/vpAdaptiveGain.h>
#include <visp3/vs/vpServo.h>

namespace vservo_visp {

enum class Scheme { ibvs, pbvs };

constexpr double sampling_time = 0.040;  // s, vpSimulatorCamera's step in the tutorials

inline vpHomogeneousMatrix desired_cMo() { return vpHomogeneousMatrix(0, 0, 0.75, 0, 0, 0); }
// Translation, then theta u.
inline vpHomogeneousMatrix initial_cMo() {
  return vpHomogeneousMatrix(0.15, -0.1, 1, vpMath::rad(10), vpMath::rad(-10), vpMath::rad(50));
}

// The scene (four points (+-0.1, +-0.1, 0) in the object frame), the task and the simulated
// free camera. The camera starts at vpSimulatorCamera's initial pose (identity) with the object
// at wMo = wMc * initial_cMo(). vpServo keeps pointers to the features: neither copied nor moved.
class FourPointServo {
 public:
  FourPointServo(Scheme scheme, vpServo::vpServoIteractionMatrixType interaction,
                 const vpAdaptiveGain& gain)
      : scheme_(scheme), cdMo_(desired_cMo()) {
    robot.setSamplingTime(sampling_time);
    wMc0_ = robot.getPosition();
    wMo_ = wMc0_ * initial_cMo();
    task.setServo(vpServo::EYEINHAND_CAMERA);
    task.setInteractionMatrixType(interaction);
    task.setLambda(gain);
    const double xy[4][2] = {{-0.1, -0.1}, {0.1, -0.1}, {0.1, 0.1}, {-0.1, 0.1}};
    if (scheme_ == Scheme::ibvs) {
      for (int i = 0; i < 4; ++i) {
        point_[i].setWorldCoordinates(xy[i][0], xy[i][1], 0);
        point_[i].track(cdMo_);
        vpFeatureBuilder::create(pd_[i], point_[i]);  // desired x, y and depth
        task.addFeature(p_[i], pd_[i]);
      }
    } else {
      task.addFeature(t_, td_);  // s* = 0: c*_t_c and theta u of c*_R_c vanish at the goal
      task.addFeature(tu_, tud_);
    }
  }
  FourPointServo(const FourPointServo&) = delete;
  FourPointServo& operator=(const FourPointServo&) = delete;

  // One control iteration at the current pose; the velocity is not applied (apply()).
  // t < 0: the plain law computeControlLaw(); else the smooth start computeControlLaw(t).
  vpColVector control(double t) {
    observe();
    return t < 0 ? task.computeControlLaw() : task.computeControlLaw(t);
  }
  void apply(const vpColVector& v) { robot.setVelocity(vpRobot::CAMERA_FRAME, v); }
  // Back to the initial pose.
  void reset() { robot.setPosition(wMc0_); }

  vpServo task;
  vpSimulatorCamera robot;
  vpHomogeneousMatrix cMo;  // at the last control()

 private:
  // cMo from the camera's current pose; the features there (IBVS: x, y and the current depth Z).
  void observe() {
    cMo = robot.getPosition().inverse() * wMo_;
    if (scheme_ == Scheme::ibvs) {
      for (int i = 0; i < 4; ++i) {
        point_[i].track(cMo);
        vpFeatureBuilder::create(p_[i], point_[i]);
      }
    } else {
      const vpHomogeneousMatrix cdMc = cdMo_ * cMo.inverse();
      t_.buildFrom(cdMc);
      tu_.buildFrom(cdMc);
    }
  }

  Scheme scheme_;
  vpHomogeneousMatrix cdMo_, wMc0_, wMo_;
  vpPoint point_[4];
  vpFeaturePoint p_[4], pd_[4];
  vpFeatureTranslation t_{vpFeatureTranslation::cdMc}, td_{vpFeatureTranslation::cdMc};
  vpFeatureThetaU tu_{vpFeatureThetaU::cdRc}, tud_{vpFeatureThetaU::cdRc};
};

}  // namespace vservo_visp
