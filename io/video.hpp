#pragma once
// Watching a run: the overhead view as a video and as PNG stills. The arm is drawn from the
// true state (vision/render.hpp), the desired configuration as a ghost over it, the
// image-space errors as text. An observer of the logged rows: it changes no result.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "sim/state.hpp"

namespace vservo {

struct Scenario;

// Whether the video format is one the viewer writes (.mp4, .avi, .mkv).
bool video_extension_ok(const std::filesystem::path& video);

class RunViewer {
 public:
  // video: "" or FILE.mp4 / FILE.avi; snapshots: times (s) of PNG stills named
  // STEM_tT.png beside `still_stem`. Throws OutputError if the video cannot be started (ffmpeg missing).
  RunViewer(const Scenario& sc, const std::string& video, double video_fps,
            std::vector<double> snapshots, const std::string& still_stem);
  ~RunViewer();
  RunViewer(const RunViewer&) = delete;
  RunViewer& operator=(const RunViewer&) = delete;

  void observe(const State& s);  // call for every evaluated step (or logged row)
  void finish();                 // close the video and move it into place
  long frames() const { return frames_; }
  std::vector<double> missed_snapshots() const;  // times past the run's last row
  const std::vector<std::string>& stills() const { return stills_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  long frames_ = 0;
  std::vector<std::string> stills_;
};

}  // namespace vservo
