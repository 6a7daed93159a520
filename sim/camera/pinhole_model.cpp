#include "sim/camera/pinhole_model.hpp"

#include <stdexcept>

namespace vservo {

namespace {
double* parameter(PinholeIntrinsics& k, const std::string& name) {
  if (name == "fx") return &k.fx;
  if (name == "fy") return &k.fy;
  if (name == "cx") return &k.cx;
  if (name == "cy") return &k.cy;
  if (name == "skew") return &k.skew;
  if (name == "k1") return &k.k1;
  if (name == "k2") return &k.k2;
  if (name == "k3") return &k.k3;
  if (name == "p1") return &k.p1;
  if (name == "p2") return &k.p2;
  throw std::invalid_argument("pinhole camera: no parameter '" + name + "'");
}
}  // namespace

ImagePoint PinholeModel::project(const Eigen::Vector3d& p_camera) const {
  return project_analog(k_, near_, p_camera);
}

Matrix23d PinholeModel::jacobian(const Eigen::Vector3d& p_camera) const {
  return pixel_jacobian(k_, p_camera);
}

std::vector<std::string> PinholeModel::parameter_names() const {
  return {"fx", "fy", "cx", "cy", "skew", "k1", "k2", "k3", "p1", "p2"};
}

std::shared_ptr<const CameraModel> PinholeModel::with_offsets(
    const std::vector<ParameterOffset>& offsets) const {
  PinholeIntrinsics k = k_;
  for (const ParameterOffset& o : offsets) *parameter(k, o.name) += o.delta;
  return std::make_shared<PinholeModel>(k, near_);
}

}  // namespace vservo
