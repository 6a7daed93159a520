#include "io/video.hpp"

#include <algorithm>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "io/atomic_file.hpp"
#include "io/process.hpp"
#include "io/scenario.hpp"
#include "vision/render.hpp"

namespace vservo {

namespace {

constexpr int kViewSize = 800;  // px, the side of the video frame

// ffmpeg encodes what we pipe to it: raw 8-bit BGR frames of kViewSize x kViewSize, into a
// temporary file with the final name's extension (ffmpeg picks the format by it).
// (OpenCV's own writers would link some 240 libraries into every run of the program.)
struct Encoder {
  AtomicFile file;
  Subprocess ffmpeg;

  Encoder(const std::filesystem::path& out, double fps, bool single)
      : file(out, out.extension().string()), ffmpeg(command(file.temp_path(), fps, single)) {}

  static std::vector<std::string> command(const std::filesystem::path& temp, double fps, bool single) {
    char size[32], rate[32];
    std::snprintf(size, sizeof size, "%dx%d", kViewSize, kViewSize);
    std::snprintf(rate, sizeof rate, "%.17g", fps);
    std::vector<std::string> argv{"ffmpeg", "-nostdin", "-loglevel", "error", "-y", "-f", "rawvideo",
                                  "-pix_fmt", "bgr24", "-s", size, "-r", rate, "-i", "pipe:0"};
    if (single) {
      argv.insert(argv.end(), {"-frames:v", "1"});
    } else {
      argv.insert(argv.end(), {"-c:v", "mpeg4", "-q:v", "3", "-pix_fmt", "yuv420p"});
    }
    argv.push_back("file:" + temp.string());  // "file:": a name is never taken for a protocol
    return argv;
  }

  void frame(const cv::Mat& bgr) {
    const std::size_t n = bgr.total() * bgr.elemSize();
    if (!ffmpeg.write(std::string_view(reinterpret_cast<const char*>(bgr.data), n)))
      throw OutputError(file.path().string() + ": ffmpeg stopped reading frames");
  }

  void publish() {
    const int status = ffmpeg.finish();
    if (status != 0)
      throw OutputError(file.path().string() + ": ffmpeg failed (exit status " +
                        std::to_string(status) + ")");
    file.publish();
  }
};

}  // namespace

struct RunViewer::Impl {
  const Scenario& sc;
  vision::RenderConfig cfg;
  std::unique_ptr<Encoder> encoder;
  double period = 0, next = 0;
  std::vector<double> snaps;
  std::size_t next_snap = 0;
  std::string stem;

  explicit Impl(const Scenario& s) : sc(s) {}

  // The overhead view of a state: the arm, the desired arm as a ghost, the errors.
  cv::Mat view(const State& s) const {
    const Cameras& cams = sc.model.cameras;
    const cv::Mat grey = vision::render_overhead(cams, cfg, s.robot, s.origins, 0);
    cv::Mat big, out;
    cv::cvtColor(grey, big, cv::COLOR_GRAY2BGR);
    const double scale = static_cast<double>(kViewSize) / std::max(big.cols, big.rows);
    cv::resize(big, out, cv::Size(), scale, scale, cv::INTER_AREA);
    const OverheadCamera& c = cams.overhead;
    const auto px = [&](const Vec3& p) {
      return cv::Point2d((c.I0 + p.x() / c.pixel_size) * scale, (c.J0 + p.y() / c.pixel_size) * scale);
    };
    const cv::Scalar ghost(255, 200, 0);  // BGR: light blue
    cv::line(out, px(Vec3(0, 0, 0)), px(s.origins_des.O1), ghost, 1, cv::LINE_AA);
    cv::line(out, px(s.origins_des.O1), px(s.origins_des.O2), ghost, 1, cv::LINE_AA);
    cv::circle(out, px(s.origins_des.O1), 4, ghost, 1, cv::LINE_AA);
    cv::circle(out, px(s.origins_des.O2), 4, ghost, 1, cv::LINE_AA);
    char text[160];
    std::snprintf(text, sizeof text, "%s  t = %.3f s", sc.model.name.c_str(), s.t);
    cv::putText(out, text, {10, 24}, cv::FONT_HERSHEY_SIMPLEX, 0.6, {255, 255, 255}, 1, cv::LINE_AA);
    std::snprintf(text, sizeof text, "e = %+.4f rad  %+.4f rad  %+.2f mm", s.e[0], s.e[1],
                  s.e[2] * 1000.0);
    cv::putText(out, text, {10, 48}, cv::FONT_HERSHEY_SIMPLEX, 0.55, {0, 255, 255}, 1, cv::LINE_AA);
    cv::putText(out, "ghost: desired", {10, kViewSize - 12}, cv::FONT_HERSHEY_SIMPLEX, 0.5, ghost,
                1, cv::LINE_AA);
    return out;
  }
};

RunViewer::RunViewer(const Scenario& sc, const std::string& video, double video_fps,
                     std::vector<double> snapshots, const std::string& still_stem)
    : impl_(std::make_unique<Impl>(sc)) {
  impl_->snaps = std::move(snapshots);
  std::sort(impl_->snaps.begin(), impl_->snaps.end());
  impl_->stem = still_stem;
  if (video.empty()) return;
  if (video_fps <= 0) throw std::runtime_error("--video-fps must be > 0");
  if (!video_extension_ok(video))
    throw std::invalid_argument(video + ": use a .mp4, .avi or .mkv file name");
  impl_->encoder = std::make_unique<Encoder>(video, video_fps, false);
  impl_->period = 1.0 / video_fps;
}

RunViewer::~RunViewer() = default;

bool video_extension_ok(const std::filesystem::path& video) {
  const std::string ext = video.extension().string();
  return ext == ".mp4" || ext == ".avi" || ext == ".mkv";
}

void RunViewer::observe(const State& s) {
  Impl& im = *impl_;
  const double slack = 1e-9;
  if (im.encoder && s.t + slack >= im.next) {
    im.encoder->frame(im.view(s));
    ++frames_;
    im.next += im.period;
  }
  while (im.next_snap < im.snaps.size() && s.t + slack >= im.snaps[im.next_snap]) {
    char name[64];
    std::snprintf(name, sizeof name, "_t%g.png", im.snaps[im.next_snap]);
    const std::filesystem::path out = im.stem + name;
    Encoder still(out, 1.0, true);
    still.frame(im.view(s));
    still.publish();
    stills_.push_back(out.string());
    ++im.next_snap;
  }
}

void RunViewer::finish() {
  if (!impl_->encoder) return;
  impl_->encoder->publish();
  impl_->encoder.reset();
}

std::vector<double> RunViewer::missed_snapshots() const {
  return {impl_->snaps.begin() + static_cast<long>(impl_->next_snap), impl_->snaps.end()};
}

}  // namespace vservo
