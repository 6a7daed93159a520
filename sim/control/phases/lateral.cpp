#include <cmath>
#include <cstdio>

#include "sim/camera.hpp"
#include "sim/control/phases/behaviours.hpp"

namespace vservo::phases {

namespace {

Eigen::Vector2d normalised_centre(const Context& c) {
  return normalised_from_pixel(c.k, c.o.tracked.centre);
}

class Lateral final : public Behaviour {
 public:
  explicit Lateral(const LateralParams& p) : p_(p) {}
  std::string_view type() const override { return "lateral"; }
  bool tracks(const PhaseMemory&) const override { return true; }
  bool camera_travel() const override { return true; }
  void enter(const Context& c, PhaseMemory& m) const override {
    m.enter_centre = c.o.tracked.centre;
    m.rays.assign(1, rays::viewing_ray(c.camera, normalised_centre(c)));
    const std::size_t n = c.o.tracked.tracks.size();
    m.enter_px.assign(n, Eigen::Vector2d::Constant(kNaN));
    m.feature_rays.assign(n, {});
    m.feature_points.assign(n, Eigen::Vector3d::Constant(kNaN));
    for (std::size_t i = 0; i < n; ++i) {
      const Track& tr = c.o.tracked.tracks[i];
      if (!tr.alive) continue;
      m.enter_px[i] = tr.px;
      m.feature_rays[i].push_back(rays::viewing_ray(c.camera, normalised_from_pixel(c.k, tr.px)));
    }
  }
  void update(const Context&, PhaseMemory& m, Motion& out) const override {
    out.v = p_.sign * p_.speed * m.enter_camera.linear().col(p_.axis);
    out.w.setZero();
    m.e = p_.baseline - m.travelled;
  }
  void leave(const Context& c, PhaseMemory& m) const override {
    const int a = p_.axis;
    const double d = p_.sign * (m.enter_centre[a] - c.o.tracked.centre[a]);  // px
    const double b = p_.sign * (c.camera.translation() - m.enter_camera.translation()).dot(m.enter_camera.linear().col(a));
    const double f = a == 0 ? c.k.fx : c.k.fy;
    m.disparity = d;
    m.depth = rays::depth_from_disparity(b, f, d);
    if (!(d >= p_.min_disparity) || !(m.depth > 0.0)) {
      m.failure = GraspFailure::wrong_estimate;
      char msg[160];
      std::snprintf(msg, sizeof msg, "wrong initial estimate: a disparity of %.3g px over %.3g m (at least %.3g px needed)", d, b,
                    p_.min_disparity);
      throw ModelFailure(msg);
    }
    const Eigen::Vector2d xn = normalised_centre(c);
    m.rays.push_back(rays::viewing_ray(c.camera, xn));
    if (p_.rays == RaysOf::centre) {
      m.estimate = rays::back_project(c.camera, xn, m.depth);
    } else {
      // each feature live at both ends: its own disparity and depth
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      int count = 0;
      for (std::size_t i = 0; i < c.o.tracked.tracks.size(); ++i) {
        const Track& tr = c.o.tracked.tracks[i];
        if (!tr.alive || std::isnan(m.enter_px[i].x())) continue;
        const double di = p_.sign * (m.enter_px[i][a] - tr.px[a]);
        const double zi = rays::depth_from_disparity(b, f, di);
        if (!(di >= p_.min_disparity) || !(zi > 0.0)) continue;
        const Eigen::Vector2d xi = normalised_from_pixel(c.k, tr.px);
        m.feature_points[i] = rays::back_project(c.camera, xi, zi);
        m.feature_rays[i].push_back(rays::viewing_ray(c.camera, xi));
        sum += m.feature_points[i];
        ++count;
      }
      if (count == 0) {
        m.failure = GraspFailure::wrong_estimate;
        throw ModelFailure("wrong initial estimate: no feature live at both ends of the sideways move with a disparity");
      }
      m.estimate = sum / count;
    }
    m.initial_estimate = m.estimate;
    m.has_estimate = true;
  }
  std::vector<std::pair<std::string, double>> parameters() const override {
    return {{"baseline", p_.baseline}, {"speed", p_.speed}, {"axis", p_.axis}, {"sign", p_.sign},
            {"min_disparity", p_.min_disparity}, {"rays", static_cast<double>(p_.rays)}};
  }

 private:
  LateralParams p_;
};

}  // namespace

std::shared_ptr<const Behaviour> make_lateral(const LateralParams& p) { return std::make_shared<Lateral>(p); }

}  // namespace vservo::phases
