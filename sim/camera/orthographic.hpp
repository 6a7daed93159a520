#pragma once
// Scaled orthographic projection behind CameraModel: the thesis' cameras (sim/camera.hpp)
// placed by a mount. docs/cameras.md.
//   u = u0 + X / pixel_size,  v = v0 + Y / pixel_size,  depth = Z
// pixel_size is the object-space pixel size (m/px). Parallel rays have no centre to be behind:
// every depth is seen, negative too; a point is only `outside` when its pixel leaves
// [0, width) x [0, height).

#include "sim/camera/camera_model.hpp"

namespace vservo {

struct OrthographicIntrinsics {
  double pixel_size = 0.001;        // m/px
  double u0 = 1024.0, v0 = 1024.0;  // px: the pixel of the camera frame's z axis
  int width = 2048, height = 2048;  // px
};

class ScaledOrthographicModel final : public CameraModel {
 public:
  explicit ScaledOrthographicModel(const OrthographicIntrinsics& k) : k_(k) {}
  const OrthographicIntrinsics& intrinsics() const { return k_; }

  std::string_view type() const override { return "scaled_orthographic"; }
  int width() const override { return k_.width; }
  int height() const override { return k_.height; }
  ImagePoint project(const Eigen::Vector3d& p_camera) const override;
  Matrix23d jacobian(const Eigen::Vector3d& p_camera) const override;
  // pixel_size (m/px), u0, v0 (px); an offset adds to the nominal value
  std::vector<std::string> parameter_names() const override;
  std::shared_ptr<const CameraModel> with_offsets(
      const std::vector<ParameterOffset>& offsets) const override;

 private:
  OrthographicIntrinsics k_;
};

}  // namespace vservo
