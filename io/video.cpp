#include "io/video.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "io/scenario.hpp"
#include "vision/render.hpp"

namespace vservo {

namespace {

constexpr int kViewSize = 800;  // px, the side of the video frame

// A temporary name beside `p` with the same extension (the writers pick the format by it).
std::filesystem::path temp_beside(const std::filesystem::path& p) {
  std::string name = ".";
  name += p.stem().string();
  name += ".tmp";
  name += std::to_string(::getpid());
  name += p.extension().string();
  std::filesystem::path t = p;
  t.replace_filename(name);
  return t;
}

// ffmpeg encodes what we pipe to it: raw 8-bit BGR frames of kViewSize x kViewSize.
// (OpenCV's own writers would link some 240 libraries into every run of the program.)
std::FILE* open_encoder(const std::filesystem::path& out, double fps, bool single) {
  char head[160];
  std::snprintf(head, sizeof head,
                "ffmpeg -loglevel error -y -f rawvideo -pix_fmt bgr24 -s %dx%d -r %g -i - %s '",
                kViewSize, kViewSize, fps,
                single ? "-frames:v 1" : "-c:v mpeg4 -q:v 3 -pix_fmt yuv420p");
  std::string cmd = head;
  cmd += out.string();
  cmd += '\'';
  std::FILE* f = ::popen(cmd.c_str(), "w");
  if (!f) throw std::runtime_error(out.string() + ": cannot start ffmpeg");
  return f;
}

void write_frame(std::FILE* f, const cv::Mat& bgr, const std::filesystem::path& out) {
  const std::size_t n = bgr.total() * bgr.elemSize();
  if (std::fwrite(bgr.data, 1, n, f) != n) throw std::runtime_error(out.string() + ": ffmpeg stopped");
}

void close_encoder(std::FILE* f, const std::filesystem::path& out) {
  if (::pclose(f) != 0)
    throw std::runtime_error(out.string() + ": ffmpeg failed (is it installed? scripts/setup.sh installs it)");
}

}  // namespace

struct RunViewer::Impl {
  const Scenario& sc;
  vision::RenderConfig cfg;
  std::filesystem::path video, video_tmp;
  std::FILE* encoder = nullptr;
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
  impl_->video = video;
  impl_->video_tmp = temp_beside(impl_->video);
  if (impl_->video.has_parent_path()) std::filesystem::create_directories(impl_->video.parent_path());
  const std::string ext = impl_->video.extension().string();
  if (ext != ".mp4" && ext != ".avi" && ext != ".mkv")
    throw std::runtime_error(video + ": use a .mp4, .avi or .mkv file name");
  impl_->encoder = open_encoder(impl_->video_tmp, video_fps, false);
  impl_->period = 1.0 / video_fps;
}

RunViewer::~RunViewer() {
  if (impl_ && impl_->encoder) {
    ::pclose(impl_->encoder);
    std::error_code ec;
    std::filesystem::remove(impl_->video_tmp, ec);
  }
}

void RunViewer::observe(const State& s) {
  Impl& im = *impl_;
  const double slack = 1e-9;
  if (im.encoder && s.t + slack >= im.next) {
    write_frame(im.encoder, im.view(s), im.video);
    ++frames_;
    im.next += im.period;
  }
  while (im.next_snap < im.snaps.size() && s.t + slack >= im.snaps[im.next_snap]) {
    char name[64];
    std::snprintf(name, sizeof name, "_t%g.png", im.snaps[im.next_snap]);
    const std::filesystem::path out = im.stem + name;
    const std::filesystem::path tmp = temp_beside(out);
    std::FILE* f = open_encoder(tmp, 1.0, true);
    write_frame(f, im.view(s), out);
    close_encoder(f, out);
    std::filesystem::rename(tmp, out);
    stills_.push_back(out.string());
    ++im.next_snap;
  }
}

void RunViewer::finish() {
  if (!impl_->encoder) return;
  std::FILE* f = impl_->encoder;
  impl_->encoder = nullptr;
  close_encoder(f, impl_->video);
  std::filesystem::rename(impl_->video_tmp, impl_->video);
}

}  // namespace vservo
