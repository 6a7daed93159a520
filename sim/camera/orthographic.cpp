#include "sim/camera/orthographic.hpp"

#include <stdexcept>

namespace vservo {

ImagePoint ScaledOrthographicModel::project(const Eigen::Vector3d& p) const {
  ImagePoint ip;
  // divided, not multiplied by 1 / pixel_size: the side camera's K = K0 + z / p2 to the bit
  ip.px = {k_.u0 + p.x() / k_.pixel_size, k_.v0 + p.y() / k_.pixel_size};
  ip.depth = p.z();
  const bool inside =
      ip.px.x() >= 0.0 && ip.px.x() < k_.width && ip.px.y() >= 0.0 && ip.px.y() < k_.height;
  ip.visible = inside;
  ip.why = inside ? Visibility::seen : Visibility::outside;
  return ip;
}

Matrix23d ScaledOrthographicModel::jacobian(const Eigen::Vector3d&) const {
  const double s = 1.0 / k_.pixel_size;
  Matrix23d j;
  j << s, 0.0, 0.0, 0.0, s, 0.0;
  return j;
}

std::vector<std::string> ScaledOrthographicModel::parameter_names() const {
  return {"pixel_size", "u0", "v0"};
}

std::shared_ptr<const CameraModel> ScaledOrthographicModel::with_offsets(
    const std::vector<ParameterOffset>& offsets) const {
  OrthographicIntrinsics k = k_;
  for (const ParameterOffset& o : offsets) {
    double* v = o.name == "pixel_size" ? &k.pixel_size
                : o.name == "u0"       ? &k.u0
                : o.name == "v0"       ? &k.v0
                                       : nullptr;
    if (!v) throw std::invalid_argument("scaled_orthographic camera: no parameter '" + o.name + "'");
    *v += o.delta;
  }
  return std::make_shared<ScaledOrthographicModel>(k);
}

}  // namespace vservo
