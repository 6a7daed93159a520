#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include "sim/control/phases/behaviours.hpp"

namespace vservo::phases {

namespace {

class Approach final : public Behaviour {
 public:
  explicit Approach(const ApproachParams& p) : p_(p) {}
  std::string_view type() const override { return "approach"; }
  bool tracks(const PhaseMemory& m) const override { return !m.frozen; }
  void enter(const Context&, PhaseMemory& m) const override {
    m.frozen = false;
    m.excitation = 0.0;
    if (m.has_estimate) m.target = m.estimate + p_.offset;
  }
  void update(const Context& c, PhaseMemory& m, Motion& out) const override {
    if (!m.frozen && c.o.tracked.frame != m.frame && c.o.tracked.alive > 0) {
      m.frame = c.o.tracked.frame;
      refine(c, m);
    }
    if (!m.has_estimate) return;  // nothing to approach: the guards and limits decide
    m.target = m.estimate + p_.offset;
    const Vec3 p = c.tcp.translation();
    const double d = (m.target - p).norm();
    m.e = d;
    if (d < p_.freeze_within) m.frozen = true;
    Vec3 step = p_.gain * (m.target - p);
    const double cap = p_.max_speed * c.period;
    if (step.norm() > cap) step *= cap / step.norm();
    // the excitation: its offset along the camera's horizontal x axis, changed since the last update
    Vec3 axis = c.camera.linear().col(0);
    axis.z() = 0.0;
    const double amplitude = m.frozen ? 0.0 : std::min(p_.excitation_max, p_.excitation_gain * d);
    const double offset = amplitude * std::sin(2.0 * std::numbers::pi * p_.excitation_frequency * (c.t - m.t_enter));
    if (axis.norm() > 1e-9) step += (offset - m.excitation) * axis.normalized();
    m.excitation = offset;
    double e_px = 0.0;
    out.w = m.frozen ? Vec3::Zero() : centering_rate(c, p_.rotation_gain, e_px);
    out.v = step / c.period + out.w.cross(p - c.camera.translation());  // the turn about the camera's centre
  }
  std::vector<std::pair<std::string, double>> parameters() const override {
    return {{"gain", p_.gain}, {"offset_x", p_.offset.x()}, {"offset_y", p_.offset.y()}, {"offset_z", p_.offset.z()},
            {"max_speed", p_.max_speed}, {"rotation_gain", p_.rotation_gain}, {"excitation_gain", p_.excitation_gain},
            {"excitation_max", p_.excitation_max}, {"excitation_frequency", p_.excitation_frequency},
            {"method", static_cast<double>(p_.method)}, {"window", p_.window}, {"min_angle", p_.min_angle},
            {"freeze_within", p_.freeze_within}, {"rays", static_cast<double>(p_.rays)}};
  }

 private:
  // the new ray through the selection's centre, and the estimate from the rays kept
  void refine(const Context& c, PhaseMemory& m) const {
    if (p_.rays == RaysOf::centre) {
      const rays::Ray r = rays::viewing_ray(c.camera, normalised_from_pixel(c.k, c.o.tracked.centre));
      if (const auto e = triangulate(m.rays, r)) m.estimate = *e;
      return;
    }
    const std::size_t n = c.o.tracked.tracks.size();
    if (m.feature_rays.size() != n) m.feature_rays.assign(n, {}), m.feature_points.assign(n, Eigen::Vector3d::Constant(kNaN));
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int count = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const Track& tr = c.o.tracked.tracks[i];
      if (tr.alive) {
        const rays::Ray r = rays::viewing_ray(c.camera, normalised_from_pixel(c.k, tr.px));
        if (const auto e = triangulate(m.feature_rays[i], r)) m.feature_points[i] = *e;
      }
      if (!std::isnan(m.feature_points[i].x())) sum += m.feature_points[i], ++count;
    }
    if (count > 0) m.estimate = sum / count;
  }

  // (the rays kept, a new one) => the rays kept with it, and their point if it is determined
  std::optional<Eigen::Vector3d> triangulate(std::vector<rays::Ray>& kept, const rays::Ray& r) const {
    kept.push_back(r);
    if (p_.window > 0 && static_cast<int>(kept.size()) > p_.window) kept.erase(kept.begin(), kept.end() - p_.window);
    if (p_.method == Triangulation::least_squares) {
      const rays::LeastSquares ls = rays::least_squares_point(kept);
      if (ls.ok) return ls.point;
      return std::nullopt;
    }
    const rays::Ray* partner = nullptr;
    double best = 0.0;
    for (std::size_t i = 0; i + 1 < kept.size(); ++i) {
      const double a = rays::ray_angle(kept[i], r);
      if (a > best) best = a, partner = &kept[i];
    }
    if (partner && best >= p_.min_angle) return rays::closest_point(*partner, r).midpoint;
    return std::nullopt;
  }

  ApproachParams p_;
};

}  // namespace

std::shared_ptr<const Behaviour> make_approach(const ApproachParams& p) { return std::make_shared<Approach>(p); }

}  // namespace vservo::phases
