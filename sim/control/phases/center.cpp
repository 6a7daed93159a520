#include <cmath>

#include "sim/control/phases/behaviours.hpp"

namespace vservo::phases {

Vec3 centering_rate(const Context& c, double gain, double& e) {
  const Eigen::Vector2d& px = c.o.tracked.centre;
  const double du = px.x() - c.k.cx, dv = px.y() - c.k.cy;
  e = std::hypot(du, dv);
  const Vec3 w_camera(-gain * dv / c.k.fy, gain * du / c.k.fx, 0.0);
  return c.camera.linear() * w_camera;
}

namespace {

class Center final : public Behaviour {
 public:
  explicit Center(const CenterParams& p) : p_(p) {}
  std::string_view type() const override { return "center"; }
  bool tracks(const PhaseMemory&) const override { return true; }
  void update(const Context& c, PhaseMemory& m, Motion& out) const override {
    out.w = centering_rate(c, p_.gain, m.e);
    out.v = out.w.cross(c.tcp.translation() - c.camera.translation());  // about the camera's centre
  }
  std::vector<std::pair<std::string, double>> parameters() const override { return {{"gain", p_.gain}}; }

 private:
  CenterParams p_;
};

}  // namespace

std::shared_ptr<const Behaviour> make_center(const CenterParams& p) { return std::make_shared<Center>(p); }

}  // namespace vservo::phases
