#include "sim/vision/tracker.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace vservo {

const char* loss_text(TrackLoss l) {
  switch (l) {
    case TrackLoss::none: return "tracked";
    case TrackLoss::outside: return "left the image";
    case TrackLoss::border: return "reached the image border";
    case TrackLoss::behind: return "behind the camera";
    case TrackLoss::occluded: return "hidden by the hand";
    case TrackLoss::random: return "lost by the tracker";
  }
  return "lost";
}

Tracker::Tracker(TrackerParams p, int width, int height) : p_(std::move(p)), width_(width), height_(height) {
  if (p_.features.empty()) throw std::invalid_argument("tracker: no features selected");
  if (p_.min_features < 1 || p_.min_features > static_cast<int>(p_.features.size()))
    throw std::invalid_argument("tracker: min_features must be between 1 and the selection's size");
  for (std::size_t i = 1; i < p_.jumps.size(); ++i)
    if (p_.jumps[i].time < p_.jumps[i - 1].time) throw std::invalid_argument("tracker: jumps must be in time order");
}

void Tracker::update(const CameraImage& image, long frame, double t, Rng& rng, TrackedSelection& sel) const {
  const std::size_t n = p_.features.size();
  const bool first = sel.tracks.size() != n;
  if (first) sel.tracks.assign(n, Track{});
  const double dt = first ? 0.0 : t - sel.t_frame;
  const double step = p_.drift * std::sqrt(std::max(0.0, dt));
  const double p_loss = p_.loss_rate > 0.0 ? 1.0 - std::exp(-p_.loss_rate * std::max(0.0, dt)) : 0.0;
  Eigen::Vector2d jump = Eigen::Vector2d::Zero();
  while (sel.jumps < static_cast<int>(p_.jumps.size()) && p_.jumps[static_cast<std::size_t>(sel.jumps)].time <= t)
    jump += p_.jumps[static_cast<std::size_t>(sel.jumps++)].shift;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  int alive = 0;
  for (std::size_t i = 0; i < n; ++i) {
    Track& tr = sel.tracks[i];
    if (p_.drift > 0.0) {
      const double du = rng.normal(), dv = rng.normal();
      tr.drift += step * Eigen::Vector2d(du, dv);
    }
    tr.drift += jump;
    const bool drop = p_.loss_rate > 0.0 && rng.uniform() <= p_loss && !first;
    if (!tr.alive) continue;
    const FeatureImage& f = image[static_cast<std::size_t>(p_.features[i])];
    const Eigen::Vector2d px = Eigen::Vector2d(f.value[0], f.value[1]) + tr.drift;
    TrackLoss why = TrackLoss::none;
    if (!f.visible) {
      why = f.why == Visibility::behind ? TrackLoss::behind : TrackLoss::outside;
    } else if (px.x() < p_.border || px.y() < p_.border || px.x() > width_ - p_.border ||
               px.y() > height_ - p_.border) {
      why = p_.border > 0.0 ? TrackLoss::border : TrackLoss::outside;
    } else {
      for (const Eigen::Vector4d& r : p_.occluded)
        if (px.x() >= r[0] && px.x() <= r[2] && px.y() >= r[1] && px.y() <= r[3]) why = TrackLoss::occluded;
      if (why == TrackLoss::none && drop) why = TrackLoss::random;
    }
    if (why != TrackLoss::none) {
      tr.alive = false, tr.lost = why, tr.t_lost = t;
      continue;
    }
    tr.px = px;
    sum += px;
    ++alive;
  }
  sel.alive = alive;
  sel.centre = alive > 0 ? Eigen::Vector2d(sum / alive)
                         : Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  sel.lost = alive < p_.min_features;
  sel.needed = p_.min_features;
  sel.frame = frame;
  sel.t_frame = t;
}

}  // namespace vservo
