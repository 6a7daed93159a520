#include "io/video.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "io/atomic_file.hpp"
#include "io/config_tree.hpp"
#include "io/process.hpp"
#include "io/scenario.hpp"
#include "sim/control/law.hpp"
#include "sim/vision/tracker.hpp"
#include "sim/vision/feature_vision.hpp"
#include "vision/render.hpp"

namespace vservo {

namespace {

using cfg::ConfigError;

constexpr double kDefaultFps = 25, kDefaultGifFps = 10;
constexpr int kDefaultViewHeight = 540;  // px: the views' height when no size is given
constexpr int kMinDefaultWidth = 640;    // px: room for the legend
constexpr double kStripShare = 0.25;     // of the views and strip's height, with --video-curves
constexpr double kTrailStep = 0.5;       // px of frame: a trail point closer to the last is skipped

// BGR
const cv::Scalar kBackground(28, 28, 28), kPlane(12, 12, 12), kBorder(90, 90, 90);
const cv::Scalar kCurrent(60, 220, 60);      // green: the measured / delivered features
const cv::Scalar kDesired(255, 200, 0);      // light blue: the desired features, the ghost arm
const cv::Scalar kTrail(0, 215, 255);        // yellow: the tool path
const cv::Scalar kDesiredTrail(150, 110, 0);  // dim blue: the desired path
const cv::Scalar kText(235, 235, 235), kDim(120, 120, 120);
const cv::Scalar kCurveColour[] = {{80, 80, 255}, {255, 255, 80}, {255, 80, 255},
                                   {80, 180, 255}, {180, 255, 180}, {255, 160, 160}};

enum class Format { png, h264, mpeg4, gif };

Format format_of(const std::filesystem::path& p) {
  const std::string ext = p.extension().string();
  if (ext == ".png") return Format::png;
  if (ext == ".gif") return Format::gif;
  if (ext == ".avi") return Format::mpeg4;
  return Format::h264;
}

// ffmpeg encodes what we pipe to it: raw 8-bit BGR frames of w x h, into a temporary file with
// the final name's extension (ffmpeg picks the container by it). (OpenCV's own writers would
// link some 240 libraries into every run of the program.)
struct Encoder {
  AtomicFile file;
  Subprocess ffmpeg;

  Encoder(const std::filesystem::path& out, double fps, int w, int h)
      : file(out, out.extension().string()),
        ffmpeg(command(file.temp_path(), format_of(out), fps, w, h)) {}

  static std::vector<std::string> command(const std::filesystem::path& temp, Format f,
                                          double fps, int w, int h) {
    char size[32], rate[32];
    std::snprintf(size, sizeof size, "%dx%d", w, h);
    std::snprintf(rate, sizeof rate, "%.17g", fps);
    std::vector<std::string> argv{"ffmpeg", "-nostdin", "-loglevel", "error", "-y", "-f", "rawvideo",
                                  "-pix_fmt", "bgr24", "-s", size, "-r", rate, "-i", "pipe:0"};
    switch (f) {
      case Format::png: argv.insert(argv.end(), {"-frames:v", "1"}); break;
      case Format::h264:
        argv.insert(argv.end(), {"-c:v", "libx264", "-preset", "fast", "-crf", "20", "-pix_fmt", "yuv420p"});
        if (temp.extension() == ".mp4") argv.insert(argv.end(), {"-movflags", "+faststart"});
        break;
      case Format::mpeg4: argv.insert(argv.end(), {"-c:v", "mpeg4", "-q:v", "3", "-pix_fmt", "yuv420p"}); break;
      case Format::gif:
        // A palette per frame (stats_mode=single, new=1): ffmpeg holds no frame back for a
        // palette of the whole video, so its memory does not grow with the run.
        argv.insert(argv.end(), {"-vf", "split[a][b];[a]palettegen=stats_mode=single[p];[b][p]paletteuse=new=1",
                                 "-loop", "0"});
        break;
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

int even_up(double x) { return 2 * static_cast<int>(std::ceil(x / 2 - 1e-9)); }

// Font scale and band heights follow the frame's width.
double font_scale(int width) { return std::clamp(width / 960.0, 0.4, 1.0); }
int band_height(int width) { return static_cast<int>(std::lround(24 * font_scale(width))) + 8; }

struct ViewSize {
  std::string name;
  int camera;
  int w, h;
};

std::vector<ViewSize> view_sizes(const Scenario& sc, const std::vector<std::string>& names) {
  const vision::RenderConfig cfg;
  std::vector<ViewSize> out;
  for (const auto& n : names) {
    if (n == "overhead") out.push_back({n, -1, cfg.overhead_width, cfg.overhead_height});
    else if (n == "side") out.push_back({n, -1, cfg.side_width, cfg.side_height});
    else if (sc.model.vision) {
      const auto& cams = sc.model.vision->cameras();
      for (std::size_t c = 0; c < cams.size(); ++c)
        if (cams[c].name == n)
          out.push_back({n, static_cast<int>(c), cams[c].actual->width(), cams[c].actual->height()});
    }
  }
  return out;
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

bool parse_int(const std::string& s, int& out) {
  if (s.empty() || s.size() > 6 || s.find_first_not_of("0123456789") != std::string::npos) return false;
  out = std::stoi(s);
  return true;
}

}  // namespace

bool video_extension_ok(const std::filesystem::path& video) {
  const std::string ext = video.extension().string();
  return ext == ".mp4" || ext == ".mkv" || ext == ".avi" || ext == ".gif";
}

std::vector<std::string> available_views(const Scenario& sc) {
  if (sc.model.cameras.enabled) return {"overhead", "side"};
  std::vector<std::string> v;
  if (sc.model.vision)
    for (const auto& c : sc.model.vision->cameras()) v.push_back(c.name);
  return v;
}

void parse_video_size(const std::string& text, VideoOptions& o) {
  const std::size_t x = text.find('x');
  int w = 0, h = 0;
  const bool ok = x == std::string::npos ? parse_int(text, w)
                                         : parse_int(text.substr(0, x), w) && parse_int(text.substr(x + 1), h);
  const auto fits = [](int v) { return v >= kVideoMinSide && v <= kVideoMaxSide && v % 2 == 0; };
  if (!ok || !fits(w) || (x != std::string::npos && !fits(h)))
    throw ConfigError("--video-size " + text + ": expected WxH or W with even numbers of pixels from " +
                      std::to_string(kVideoMinSide) + " to " + std::to_string(kVideoMaxSide) +
                      " (e.g. 1280x720; W alone: the height fitted to the views)");
  o.width = w;
  o.height = h;
}

std::vector<std::string> parse_video_views(const std::string& text) {
  std::vector<std::string> v;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string name = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (name.empty())
      throw ConfigError("--video-views " + text + ": expected view names separated by commas (e.g. overhead,side)");
    if (std::find(v.begin(), v.end(), name) != v.end())
      throw ConfigError("--video-views " + text + ": " + name + " given twice");
    v.push_back(name);
    if (comma == std::string::npos) return v;
    start = comma + 1;
  }
}

namespace {
// A number of seconds >= 0, the whole text.
bool seconds(const std::string& text, double& t) {
  std::size_t used = 0;
  try {
    t = std::stod(text, &used);
  } catch (const std::exception&) {
    return false;
  }
  return used == text.size() && t >= 0 && std::isfinite(t);
}
}  // namespace

double parse_video_trail(const std::string& text) {
  double t = 0;
  if (text == "all") return -1;
  if (!seconds(text, t))
    throw ConfigError("--video-trail " + text + ": expected all or a duration >= 0 (s; 0: no trail)");
  return t;
}

std::vector<double> parse_snapshot_times(const std::vector<std::string>& specs) {
  std::vector<double> ts;
  for (const auto& s : specs) {
    double t = 0;
    if (!seconds(s.rfind("t=", 0) == 0 ? s.substr(2) : s, t))
      throw ConfigError("--snapshot " + s + ": expected t=TIME with TIME >= 0 (s)");
    ts.push_back(t);
  }
  return ts;
}

double video_fps(const VideoOptions& o) {
  const bool gif = format_of(o.file) == Format::gif;
  const double fps = o.fps > 0 ? o.fps : (gif ? kDefaultGifFps : kDefaultFps);
  return gif ? std::min(fps, kGifMaxFps) : fps;
}

void check_video(const Scenario& sc, const VideoOptions& o) {
  if (!o.file.empty() && !video_extension_ok(o.file))
    throw ConfigError("--video " + o.file + ": use a .mp4, .mkv, .avi or .gif file name");
  if (!(o.fps == 0 || (o.fps > 0 && o.fps <= 1e6)))
    throw ConfigError("--video-fps: expected a number in (0, 1e6]");
  const std::vector<std::string> have = available_views(sc);
  if (have.empty())
    throw ConfigError(std::string(o.file.empty() ? "--snapshot" : "--video " + o.file) + ": " +
                      sc.model.name + " has no camera image to draw (no thesis cameras, no cameras: list)");
  for (const auto& v : o.views)
    if (std::find(have.begin(), have.end(), v) == have.end())
      throw ConfigError("--video-views " + v + ": no such view in " + sc.model.name + " (it has " +
                        joined(have) + ")");
}

VideoLayout video_layout(const Scenario& sc, const VideoOptions& o) {
  const std::vector<ViewSize> views = view_sizes(sc, o.views.empty() ? available_views(sc) : o.views);
  double aspect = 0;  // the views' widths at unit height
  for (const auto& v : views) aspect += static_cast<double>(v.w) / v.h;
  const int n = static_cast<int>(views.size());
  const auto gaps = [&](int width) { return (n - 1) * std::max(2, even_up(6 * font_scale(width))); };
  const double share = o.curves ? 1.0 - kStripShare : 1.0;
  VideoLayout L;
  L.width = o.width;
  L.height = o.height;
  if (L.width == 0) {
    // Views kDefaultViewHeight tall; the width their natural aspect gives (the bands' font
    // depends on the width: one fixed-point pass settles it).
    L.width = std::max(kMinDefaultWidth, even_up(kDefaultViewHeight * aspect));
    L.width = std::clamp(std::max(kMinDefaultWidth, even_up(kDefaultViewHeight * aspect + gaps(L.width))),
                         kVideoMinSide, kVideoMaxSide);
  }
  const int band = band_height(L.width);
  if (L.height == 0) {
    const double views_h = o.width == 0 ? kDefaultViewHeight : (L.width - gaps(L.width)) / aspect;
    L.height = std::clamp(even_up(2 * band + views_h / share), kVideoMinSide, kVideoMaxSide);
  }
  L.header = band;
  L.legend = band;
  L.legend_y = L.height - band;
  const int area = std::max(2, L.height - 2 * band);
  const int strip = o.curves ? static_cast<int>(std::lround(kStripShare * area)) : 0;
  const int views_area = area - strip;
  const double ph = std::max(1.0, std::floor(std::min<double>(views_area, (L.width - gaps(L.width)) / aspect)));
  int total = gaps(L.width);
  for (const auto& v : views) total += static_cast<int>(std::lround(v.w * ph / v.h));
  int x = (L.width - total) / 2;
  const int gap = n > 1 ? gaps(L.width) / (n - 1) : 0;
  for (const auto& v : views) {
    VideoPanel p;
    p.name = v.name;
    p.camera = v.camera;
    p.width = std::max(1, static_cast<int>(std::lround(v.w * ph / v.h)));
    p.height = static_cast<int>(ph);
    p.x0 = x;
    p.y0 = band + (views_area - p.height) / 2;
    p.image_width = v.w;
    p.image_height = v.h;
    p.sx = static_cast<double>(p.width) / v.w;
    p.sy = static_cast<double>(p.height) / v.h;
    L.panels.push_back(p);
    x += p.width + gap;
  }
  if (strip > 0) {
    const int m = std::max(2, even_up(6 * font_scale(L.width)));
    L.strip_x = m;
    L.strip_y = band + views_area + m;
    L.strip_width = L.width - 2 * m;
    L.strip_height = std::max(2, strip - 2 * m);
  }
  L.marker_radius = std::max(2, static_cast<int>(std::lround(5 * font_scale(L.width))));
  return L;
}

// A point of a trail in frame px, or a break (NaN) where the feature was not seen.
struct TrailPoint {
  double t, x, y;
};

struct Trail {
  std::deque<TrailPoint> points;
  void add(double t, double x, double y, double window) {
    if (!std::isfinite(x)) {
      if (!points.empty() && std::isfinite(points.back().x)) points.push_back({t, x, y});
    } else if (points.empty() || !std::isfinite(points.back().x) ||
               std::hypot(x - points.back().x, y - points.back().y) >= kTrailStep) {
      points.push_back({t, x, y});
    }
    if (window >= 0)
      while (!points.empty() && points.front().t < t - window) points.pop_front();
  }
  void draw(cv::Mat& img, const cv::Scalar& colour, int thickness) const {
    std::vector<cv::Point> run;
    const auto flush = [&] {
      if (run.size() >= 2) cv::polylines(img, run, false, colour, thickness, cv::LINE_AA, 4);
      run.clear();
    };
    for (const auto& p : points) {
      if (!std::isfinite(p.x)) {
        flush();
        continue;
      }
      run.emplace_back(static_cast<int>(std::lround(p.x * 16)), static_cast<int>(std::lround(p.y * 16)));
    }
    flush();
  }
};

struct RunViewer::Impl {
  const Scenario& sc;
  VideoOptions opt;
  VideoLayout L;
  vision::RenderConfig cfg;
  std::unique_ptr<Encoder> encoder;
  double fps = 0, next = 0;
  std::vector<double> snaps;
  std::size_t next_snap = 0;
  std::string stem;
  double font = 1;
  // Per panel: the tool path (thesis) or one path per feature (listed), true and desired.
  std::vector<std::vector<Trail>> trails, desired_trails;
  // The error strip: per curve its points (t, value); the last point of a column replaced.
  std::vector<std::string> curve_names;
  std::vector<std::vector<std::pair<double, double>>> curves;
  double curve_max = 0;

  std::vector<int> goals;  // the law's goal features (ControlLaw::goal_features)
  mutable std::shared_ptr<RobotData> tracker_data;  // the true arm's scratch: the estimate's camera pose

  Impl(const Scenario& s, const VideoOptions& o) : sc(s), opt(o), L(video_layout(s, o)) {
    font = font_scale(L.width);
    if (sc.model.law) goals = sc.model.law->goal_features();
    for (const auto& p : L.panels) {
      const std::size_t n = p.camera < 0 ? 1 : sc.model.vision->scene().size();
      trails.emplace_back(n);
      desired_trails.emplace_back(n);
    }
    if (!opt.curves) return;
    if (sc.model.cameras.enabled) {
      for (int i = 0; i < sc.model.dof(); ++i)
        curve_names.push_back("|e" + std::to_string(i + 1) + "| " +
                              (sc.model.joint_kind(i) == JointKind::revolute ? "rad" : "m"));
    } else {
      for (const auto& p : L.panels) curve_names.push_back("|s - s*| " + p.name + " px");
    }
    curves.resize(curve_names.size());
  }

  cv::Point2d to_frame(const VideoPanel& p, double u, double v) const {
    return {p.x0 + p.sx * (u + 0.5) - 0.5, p.y0 + p.sy * (v + 0.5) - 0.5};
  }
  static cv::Point fixed(const cv::Point2d& q) {
    return {static_cast<int>(std::lround(q.x * 16)), static_cast<int>(std::lround(q.y * 16))};
  }
  void current_marker(cv::Mat& img, const cv::Point2d& q) const {
    cv::circle(img, fixed(q), L.marker_radius * 16, kCurrent, cv::FILLED, cv::LINE_AA, 4);
  }
  void desired_marker(cv::Mat& img, const cv::Point2d& q) const {
    cv::circle(img, fixed(q), (L.marker_radius + 3) * 16, kDesired, 2, cv::LINE_AA, 4);
  }
  void text(cv::Mat& img, const std::string& s, cv::Point at, const cv::Scalar& c, double size = 0.55) const {
    cv::putText(img, s, at, cv::FONT_HERSHEY_SIMPLEX, size * font, c, 1, cv::LINE_AA);
  }

  // The side view's column for a path beside the cylinder (frame px), true or desired.
  double side_path_x(const VideoPanel& p, bool desired) const {
    const double c = p.x0 + p.sx * (0.5 * p.image_width) - 0.5;
    const double r = 0.5 * cfg.cylinder_diameter / sc.model.cameras.side.pixel_size * p.sx;
    return desired ? c - r - 4 : c + r + 4;
  }

  // The per-row bookkeeping: paths and curves, before a frame is drawn.
  void record(const State& s) {
    const double w = opt.trail;
    for (std::size_t i = 0; i < L.panels.size(); ++i) {
      const VideoPanel& p = L.panels[i];
      if (w == 0) break;
      if (p.camera < 0) {
        const Cameras& c = sc.model.cameras;
        if (p.name == "overhead") {
          const auto at = [&](const Vec3& o) {
            return to_frame(p, c.overhead.I0 + o.x() / c.overhead.pixel_size,
                            c.overhead.J0 + o.y() / c.overhead.pixel_size);
          };
          const cv::Point2d a = at(s.origins.O3), d = at(s.origins_des.O3);
          trails[i][0].add(s.t, a.x, a.y, w);
          desired_trails[i][0].add(s.t, d.x, d.y, w);
        } else {
          const auto row = [&](const Vec3& o) {
            return to_frame(p, 0, c.side.K0 + o.z() / c.side.pixel_size).y;
          };
          trails[i][0].add(s.t, side_path_x(p, false), row(s.origins.O3), w);
          desired_trails[i][0].add(s.t, side_path_x(p, true), row(s.origins_des.O3), w);
        }
        continue;
      }
      const auto& cur = s.images[static_cast<std::size_t>(p.camera)];
      const auto& des = s.images_des[static_cast<std::size_t>(p.camera)];
      const double nan = std::numeric_limits<double>::quiet_NaN();
      for (std::size_t f = 0; f < cur.size() && f < trails[i].size(); ++f) {
        if (cur[f].size != 2 && cur[f].size != 4) continue;  // 2 or 4 for points and segments
        const bool line = std::holds_alternative<SceneLine>(sc.model.vision->scene()[f].shape);
        if (line) continue;
        const cv::Point2d a = to_frame(p, cur[f].value[0], cur[f].value[1]);
        trails[i][f].add(s.t, cur[f].visible ? a.x : nan, a.y, w);
        if (f >= des.size()) continue;  // a law with no desired image (a skill, phases)
        const cv::Point2d d = to_frame(p, des[f].value[0], des[f].value[1]);
        desired_trails[i][f].add(s.t, des[f].visible ? d.x : nan, d.y, w);
      }
    }
    if (curves.empty()) return;
    std::vector<double> v;
    if (sc.model.cameras.enabled) {
      for (int i = 0; i < sc.model.dof(); ++i) v.push_back(std::abs(s.e[i]));
    } else {
      for (const auto& p : L.panels) v.push_back(feature_error(s, p.camera));
    }
    const double duration = std::max(sc.model.sim.duration, 1e-12);
    for (std::size_t k = 0; k < v.size(); ++k) {
      auto& c = curves[k];
      const auto col = [&](double t) { return std::lround((L.strip_width - 1) * t / duration); };
      if (!c.empty() && col(c.back().first) == col(s.t)) c.back() = {s.t, v[k]};
      else c.emplace_back(s.t, v[k]);
      if (std::isfinite(v[k])) curve_max = std::max(curve_max, v[k]);
    }
  }

  // The image error of a listed camera, px: over the features seen in both images, the
  // pixel-valued entries (a point's u, v; a segment's centre and length; a line's rho).
  double feature_error(const State& s, int camera) const {
    const auto& cur = s.images[static_cast<std::size_t>(camera)];
    const auto& des = s.images_des[static_cast<std::size_t>(camera)];
    double sum = 0;
    for (std::size_t f = 0; f < cur.size() && f < des.size(); ++f) {
      if (!cur[f].visible || !des[f].visible) continue;
      const auto& shape = sc.model.vision->scene()[f].shape;
      const int n = std::holds_alternative<SceneLine>(shape) ? 1 : std::holds_alternative<SceneSegment>(shape) ? 3 : 2;
      for (int j = 0; j < n; ++j) sum += (cur[f].value[j] - des[f].value[j]) * (cur[f].value[j] - des[f].value[j]);
    }
    return std::sqrt(sum);
  }

  void draw_thesis(cv::Mat& out, std::size_t i, const State& s) const {
    const VideoPanel& p = L.panels[i];
    const Cameras& cams = sc.model.cameras;
    const bool overhead = p.name == "overhead";
    // Drawn at the panel's size by the same cameras with larger pixels (centres kept where
    // the panel's mapping puts them): a tenth of the pixels of the full image, no scaling.
    Cameras small = cams;
    vision::RenderConfig rc = cfg;
    small.overhead.pixel_size /= p.sx;
    small.overhead.I0 = (cams.overhead.I0 + 0.5) * p.sx - 0.5;
    small.overhead.J0 = (cams.overhead.J0 + 0.5) * p.sy - 0.5;
    small.side.pixel_size /= p.sy;
    small.side.K0 = (cams.side.K0 + 0.5) * p.sy - 0.5;
    (overhead ? rc.overhead_width : rc.side_width) = p.width;
    (overhead ? rc.overhead_height : rc.side_height) = p.height;
    const cv::Mat grey = overhead ? vision::render_overhead(small, rc, s.robot, s.origins, 0)
                                  : vision::render_side(small, rc, s.robot, s.origins, 0);
    cv::Mat bgr;
    cv::cvtColor(grey, bgr, cv::COLOR_GRAY2BGR);
    bgr.copyTo(out(cv::Rect(p.x0, p.y0, p.width, p.height)));
    desired_trails[i][0].draw(out, kDesiredTrail, 1);
    trails[i][0].draw(out, kTrail, 2);
    if (overhead) {
      const OverheadCamera& c = cams.overhead;
      const auto px = [&](const Vec3& o) {
        return fixed(to_frame(p, c.I0 + o.x() / c.pixel_size, c.J0 + o.y() / c.pixel_size));
      };
      cv::line(out, px(Vec3(0, 0, 0)), px(s.origins_des.O1), kDesired, 1, cv::LINE_AA, 4);
      cv::line(out, px(s.origins_des.O1), px(s.origins_des.O2), kDesired, 1, cv::LINE_AA, 4);
      desired_marker(out, to_frame(p, s.img_des.I1, s.img_des.J1));
      desired_marker(out, to_frame(p, s.img_des.I2, s.img_des.J2));
      current_marker(out, to_frame(p, s.img.I1, s.img.J1));
      current_marker(out, to_frame(p, s.img.I2, s.img.J2));
    } else {
      const double u = 0.5 * (p.image_width - 1);  // the cylinder's column
      desired_marker(out, to_frame(p, u, s.img_des.K));
      current_marker(out, to_frame(p, u, s.img.K));
    }
    text(out, p.name, {p.x0 + 4, p.y0 + static_cast<int>(18 * font)}, kText, 0.5);
  }

  void draw_listed(cv::Mat& out, std::size_t i, const State& s) const {
    const VideoPanel& p = L.panels[i];
    const cv::Rect r(p.x0, p.y0, p.width, p.height);
    cv::rectangle(out, r, kPlane, cv::FILLED);
    cv::rectangle(out, r, kBorder, 1);
    for (const auto& t : desired_trails[i]) t.draw(out, kDesiredTrail, 1);
    for (const auto& t : trails[i]) t.draw(out, kTrail, 2);
    const auto& scene = sc.model.vision->scene();
    const auto& cur = s.images[static_cast<std::size_t>(p.camera)];
    const auto& des = s.images_des[static_cast<std::size_t>(p.camera)];
    cv::Mat roi = out(r);
    const auto feature = [&](const FeatureImage& f, const SceneFeature& sf, bool desired) {
      if (!f.visible) return;
      const cv::Scalar colour = desired ? kDesired : kCurrent;
      if (std::holds_alternative<SceneLine>(sf.shape)) {
        // u cos(theta) + v sin(theta) = rho, drawn across the image plane
        const double rho = f.value[0], th = f.value[1], c = std::cos(th), sn = std::sin(th);
        const double big = 4.0 * (p.image_width + p.image_height);
        const cv::Point2d a(rho * c - big * sn, rho * sn + big * c), b(rho * c + big * sn, rho * sn - big * c);
        cv::Point2d fa = to_frame(p, a.x, a.y) - cv::Point2d(p.x0, p.y0), fb = to_frame(p, b.x, b.y) - cv::Point2d(p.x0, p.y0);
        cv::Point ia(fa), ib(fb);
        if (cv::clipLine(roi.size(), ia, ib)) cv::line(roi, ia, ib, colour, desired ? 1 : 2, cv::LINE_AA);
        return;
      }
      const cv::Point2d centre = to_frame(p, f.value[0], f.value[1]);
      if (std::holds_alternative<SceneSegment>(sf.shape)) {
        const double h = 0.5 * f.value[2], c = std::cos(f.value[3]), sn = std::sin(f.value[3]);
        cv::line(out, fixed(to_frame(p, f.value[0] - h * c, f.value[1] - h * sn)),
                 fixed(to_frame(p, f.value[0] + h * c, f.value[1] + h * sn)), colour,
                 desired ? 1 : 2, cv::LINE_AA, 4);
      }
      if (desired) desired_marker(out, centre);
      else current_marker(out, centre);
    };
    for (std::size_t f = 0; f < des.size() && f < scene.size(); ++f) feature(des[f], scene[f], true);
    // the law's targets (a skill's) where the camera sees them: the goal of the tool's features
    for (int g : goals)
      if (static_cast<std::size_t>(g) < cur.size()) feature(cur[static_cast<std::size_t>(g)], scene[static_cast<std::size_t>(g)], true);
    for (std::size_t f = 0; f < cur.size() && f < scene.size(); ++f) feature(cur[f], scene[f], false);
    if (sc.model.tracker && p.camera == sc.model.tracker->params().camera) draw_tracker(out, p, s);
    text(out, p.name, {p.x0 + 4, p.y0 + static_cast<int>(18 * font)}, kText, 0.5);
  }

  // The tracker's selection centre (a green cross) and the law's estimate of the tracked
  // point where the true camera sees it (a light blue ring).
  void draw_tracker(cv::Mat& out, const VideoPanel& p, const State& s) const {
    const Eigen::Vector2d& c = s.tracked.centre;
    if (std::isfinite(c.x()) && std::isfinite(c.y())) {
      const cv::Point2d q = to_frame(p, c.x(), c.y());
      const double h = L.marker_radius + 4;
      cv::line(out, fixed(q - cv::Point2d(h, 0)), fixed(q + cv::Point2d(h, 0)), kCurrent, 2, cv::LINE_AA, 4);
      cv::line(out, fixed(q - cv::Point2d(0, h)), fixed(q + cv::Point2d(0, h)), kCurrent, 2, cv::LINE_AA, 4);
    }
    if (!s.phases.has_estimate || !s.arm) return;
    if (!tracker_data) tracker_data = s.arm->make_data();
    const CameraSpec& cam = sc.model.vision->cameras()[static_cast<std::size_t>(p.camera)];
    const Pose world_T_c = sc.model.vision->camera_pose(p.camera, s.arm.get(), tracker_data.get(), s.q, true);
    const ImagePoint ip = cam.actual->project(world_T_c.inverse(Eigen::Isometry) * s.phases.estimate);
    if (ip.why != Visibility::behind) desired_marker(out, to_frame(p, ip.px.x(), ip.px.y()));
  }

  // log10 scale over kCurveDecades decades, the top the power of ten at or above the largest
  // value so far; x: t from 0 (left edge) to the run's duration (right edge).
  void draw_strip(cv::Mat& out, double now) const {
    const cv::Rect r(L.strip_x, L.strip_y, L.strip_width, L.strip_height);
    cv::rectangle(out, r, kPlane, cv::FILLED);
    const double top = curve_max > 0 ? std::ceil(std::log10(curve_max)) : 0.0;
    const double duration = std::max(sc.model.sim.duration, 1e-12);
    const auto y = [&](double v) {
      const double d = v > 0 && std::isfinite(v) ? top - std::log10(v) : kCurveDecades;
      return L.strip_y + (L.strip_height - 1) * std::clamp(d / kCurveDecades, 0.0, 1.0);
    };
    const auto x = [&](double t) { return L.strip_x + (L.strip_width - 1) * t / duration; };
    for (int k = 1; k < kCurveDecades; ++k) {
      const int yy = static_cast<int>(std::lround(L.strip_y + (L.strip_height - 1) * k / double(kCurveDecades)));
      cv::line(out, {L.strip_x, yy}, {L.strip_x + L.strip_width - 1, yy}, {45, 45, 45}, 1);
    }
    const int xn = static_cast<int>(std::lround(x(now)));
    cv::line(out, {xn, L.strip_y}, {xn, L.strip_y + L.strip_height - 1}, kDim, 1);
    for (std::size_t k = 0; k < curves.size(); ++k) {
      std::vector<cv::Point> pts;
      for (const auto& [t, v] : curves[k]) pts.push_back(fixed({x(t), y(v)}));
      const cv::Scalar& c = kCurveColour[k % std::size(kCurveColour)];
      if (pts.size() >= 2) cv::polylines(out, pts, false, c, 1, cv::LINE_AA, 4);
      text(out, curve_names[k], {L.strip_x + L.strip_width - static_cast<int>(150 * font),
                                 L.strip_y + static_cast<int>((16.0 + 16.0 * static_cast<double>(k)) * font)}, c, 0.45);
    }
    char s[32];
    std::snprintf(s, sizeof s, "1e%+d", static_cast<int>(top));
    text(out, s, {L.strip_x + 3, L.strip_y + static_cast<int>(14 * font)}, kDim, 0.4);
    std::snprintf(s, sizeof s, "1e%+d", static_cast<int>(top) - kCurveDecades);
    text(out, s, {L.strip_x + 3, L.strip_y + L.strip_height - 4}, kDim, 0.4);
  }

  void draw_bands(cv::Mat& out, const State& s) const {
    char head[256];
    const int base = static_cast<int>(L.header * 0.7);
    if (sc.model.cameras.enabled && s.e.size() >= 3) {
      std::snprintf(head, sizeof head, "%s  t = %.3f s   e = %+.4f rad  %+.4f rad  %+.2f mm",
                    sc.model.name.c_str(), s.t, s.e[0], s.e[1], s.e[2] * 1000.0);
    } else {
      std::snprintf(head, sizeof head, "%s  t = %.3f s", sc.model.name.c_str(), s.t);
    }
    text(out, head, {8, base}, kText);
    // Legend: a swatch and its meaning per item.
    const int y = L.legend_y + L.legend / 2;
    int x = 10;
    const auto item = [&](int kind, const cv::Scalar& c, const std::string& what) {
      if (kind == 0) cv::circle(out, {x + 6, y}, L.marker_radius, c, cv::FILLED, cv::LINE_AA);
      else if (kind == 1) cv::circle(out, {x + 6, y}, L.marker_radius + 2, c, 2, cv::LINE_AA);
      else cv::line(out, {x, y}, {x + 14, y}, c, kind == 2 ? 2 : 1, cv::LINE_AA);
      x += 20;
      text(out, what, {x, y + static_cast<int>(5 * font)}, kText, 0.45);
      int baseline = 0;
      x += cv::getTextSize(what, cv::FONT_HERSHEY_SIMPLEX, 0.45 * font, 1, &baseline).width + 16;
    };
    char trail[48];
    if (opt.trail < 0) std::snprintf(trail, sizeof trail, "(whole run)");
    else std::snprintf(trail, sizeof trail, "(last %g s)", opt.trail);
    const bool thesis = sc.model.cameras.enabled;
    item(0, kCurrent, thesis ? "measured marks" : "features seen");
    item(1, kDesired, thesis ? "desired marks, arm" : "desired");
    if (opt.trail != 0) {
      item(2, kTrail, std::string(thesis ? "tool path " : "feature paths ") + trail);
      item(3, kDesiredTrail, "desired path");
    }
  }

  cv::Mat frame(const State& s) const {
    cv::Mat out(L.height, L.width, CV_8UC3, kBackground);
    for (std::size_t i = 0; i < L.panels.size(); ++i) {
      if (L.panels[i].camera < 0) draw_thesis(out, i, s);
      else draw_listed(out, i, s);
    }
    if (!curves.empty()) draw_strip(out, s.t);
    draw_bands(out, s);
    return out;
  }
};

RunViewer::RunViewer(const Scenario& sc, const VideoOptions& o, std::vector<double> snapshots,
                     const std::string& still_stem) {
  check_video(sc, o);
  impl_ = std::make_unique<Impl>(sc, o);
  impl_->snaps = std::move(snapshots);
  std::sort(impl_->snaps.begin(), impl_->snaps.end());
  impl_->stem = still_stem;
  impl_->fps = video_fps(o);
  if (o.file.empty()) return;
  impl_->encoder = std::make_unique<Encoder>(o.file, impl_->fps, impl_->L.width, impl_->L.height);
}

RunViewer::~RunViewer() = default;

double RunViewer::fps() const { return impl_->fps; }
const VideoLayout& RunViewer::layout() const { return impl_->L; }

void RunViewer::observe(const State& s) {
  Impl& im = *impl_;
  const double slack = 1e-9;
  im.record(s);
  if (im.encoder && s.t + slack >= im.next) {
    im.encoder->frame(im.frame(s));
    ++frames_;
    im.next = static_cast<double>(frames_) / im.fps;  // frame k at k / fps: no drift
  }
  while (im.next_snap < im.snaps.size() && s.t + slack >= im.snaps[im.next_snap]) {
    char name[64];
    std::snprintf(name, sizeof name, "_t%g.png", im.snaps[im.next_snap]);
    const std::filesystem::path out = im.stem + name;
    Encoder still(out, 1.0, im.L.width, im.L.height);
    still.frame(im.frame(s));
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
