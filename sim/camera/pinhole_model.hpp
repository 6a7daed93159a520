#pragma once
// The pinhole camera (sim/camera/pinhole.hpp, with lens distortion) behind CameraModel: the
// intrinsics and the near plane, without a pose (the mount places it) and without
// digitisation (FeatureVision digitises). docs/cameras.md.

#include "sim/camera/camera_model.hpp"

namespace vservo {

class PinholeModel final : public CameraModel {
 public:
  explicit PinholeModel(const PinholeIntrinsics& k, double near = 1e-3) : k_(k), near_(near) {}
  const PinholeIntrinsics& intrinsics() const { return k_; }
  double near() const { return near_; }

  std::string_view type() const override { return "pinhole"; }
  int width() const override { return k_.width; }
  int height() const override { return k_.height; }
  // behind when Z <= near, outside when the analog pixel leaves [0, width) x [0, height)
  ImagePoint project(const Eigen::Vector3d& p_camera) const override;
  Matrix23d jacobian(const Eigen::Vector3d& p_camera) const override;
  // fx, fy, cx, cy, skew (px), k1, k2, k3, p1, p2; an offset adds to the nominal value
  std::vector<std::string> parameter_names() const override;
  std::shared_ptr<const CameraModel> with_offsets(
      const std::vector<ParameterOffset>& offsets) const override;

 private:
  PinholeIntrinsics k_;
  double near_;  // m
};

}  // namespace vservo
