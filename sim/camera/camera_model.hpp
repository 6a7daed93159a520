#pragma once
// A camera's projection model behind one interface: camera-frame point => pixel. Each model is
// a file plus a registry line in the loader (io/scenario.cpp, read_camera). Shipped:
// pinhole (sim/camera/pinhole.hpp, with lens distortion) and scaled orthographic (the thesis'
// cameras, sim/camera/orthographic.hpp). docs/cameras.md.
//
// Camera frame: z forward along the optical axis, x right, y down; pixels (u, v) = (column,
// row), origin at the top-left corner of the image, the image [0, width) x [0, height).

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "sim/camera/pinhole.hpp"

namespace vservo {

class CameraModel {
 public:
  virtual ~CameraModel() = default;
  virtual std::string_view type() const = 0;  // the registry's name
  virtual int width() const = 0;              // px
  virtual int height() const = 0;             // px
  // camera-frame point (m) => analog pixel, depth Z and whether it is seen (behind the
  // camera, outside the image)
  virtual ImagePoint project(const Eigen::Vector3d& p_camera) const = 0;
  // d (u, v) / d p_camera of the analog pixel, px/m (2 x 3)
  virtual Matrix23d jacobian(const Eigen::Vector3d& p_camera) const = 0;
  // Calibration error: the model's parameters (fx, cx, pixel_size, ...) that a scenario may
  // offset for the true camera, and the camera with them offset; throws
  // std::invalid_argument naming an unknown parameter.
  virtual std::vector<std::string> parameter_names() const = 0;
  virtual std::shared_ptr<const CameraModel> with_offsets(
      const std::vector<ParameterOffset>& offsets) const = 0;
};

}  // namespace vservo
