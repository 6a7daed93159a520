#pragma once
// A feature tracker on one listed camera (Koch 2010, 3.2.1; docs/grasping.md#tracker): the
// object's selection is a set of scene points; each camera frame gives their pixels (the
// camera's own noise and digitisation included), to which each track adds its slow drift (a
// random walk). A track is lost for good when its point leaves the image or comes within
// `border` of its edge, falls behind the camera, lies in a region the hand hides, or at random
// (`loss_rate`); Koch's selection cannot be made again once lost. The selection's centre
// (u_c, v_c) is the mean of the live tracks.

#include <Eigen/Core>

#include <vector>

#include "sim/random.hpp"
#include "sim/vision/feature_vision.hpp"

namespace vservo {

struct TrackerParams {
  int camera = 0;              // the listed camera
  std::vector<int> features;   // the selection: scene points, in order
  double drift = 0.0;          // px / sqrt(s): each track's random walk per axis
  double loss_rate = 0.0;      // 1/s: each live track's chance of being lost, per unit time
  double border = 0.0;         // px: a point this close to the image's edge is lost
  std::vector<Eigen::Vector4d> occluded;  // image rectangles (u0, v0, u1, v1), px, the hand hides
  int min_features = 3;        // fewer live tracks: the selection is lost
  // Sudden shifts of every track (a selection re-made on other features, Koch 3.2.1): from
  // `time` on each track is off by `shift` more.
  struct Jump {
    double time = 0.0;                                 // s
    Eigen::Vector2d shift = Eigen::Vector2d::Zero();   // px
  };
  std::vector<Jump> jumps;
};

enum class TrackLoss { none, outside, border, behind, occluded, random };
const char* loss_text(TrackLoss l);

struct Track {
  Eigen::Vector2d px = Eigen::Vector2d::Zero();      // px, as tracked (drift included)
  Eigen::Vector2d drift = Eigen::Vector2d::Zero();   // px, the drift so far (jumps included)
  bool alive = true;
  TrackLoss lost = TrackLoss::none;
  double t_lost = -1.0;  // s
};

// What the tracker delivers to the controller.
struct TrackedSelection {
  std::vector<Track> tracks;   // one per selected feature
  int alive = 0;               // live tracks
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  // px, mean of the live tracks (NaN: none)
  bool lost = false;           // alive < needed
  int needed = 0;              // the tracker's min_features
  long frame = -1;             // the camera frame it is from
  double t_frame = 0.0;        // s, when that frame was delivered
  int jumps = 0;               // the jumps applied so far
};

class Tracker {
 public:
  Tracker(TrackerParams p, int width, int height);
  const TrackerParams& params() const { return p_; }
  // (the camera's delivered image, its frame index, t, rng) => sel: live tracks updated,
  // newly lost ones marked, the centre. The first call starts every track. Draws two normals
  // per track per frame for the drift (live or not, so the stream never shifts) and one
  // uniform per track per frame for the random loss, only when drift or loss_rate is on.
  void update(const CameraImage& image, long frame, double t, Rng& rng, TrackedSelection& sel) const;

 private:
  TrackerParams p_;
  int width_, height_;
};

}  // namespace vservo
