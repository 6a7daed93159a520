#include "vision/render.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace vservo::vision {
namespace {

// Drawing coordinates are fixed point with kShift fractional bits (1/4096 px). A coordinate is
// converted with floor(x * 2^kShift + 1/2), which commutes with integer translations, so a
// window drawn at an integer offset gets exactly the pixels of the whole image.
constexpr int kShift = 12;
constexpr double kOne = static_cast<double>(1 << kShift);
constexpr double kMaxCoord = static_cast<double>(1 << 18);  // px: beyond, int overflow: not drawn

constexpr double kThreshold = 177.0;  // g > 177: midway (177.5) between grey 100 and white 255
constexpr int kNoiseTile = 64;        // px: noise is drawn per 64 x 64 tile of the full image
constexpr int kSearchSlack = 16;      // px: first window reaches this far around the prediction
constexpr double kMinAreaFraction = 0.25;  // a blob under 1/4 of a mark's area is not a mark
constexpr double kMaxBlur = 10.0;          // px
constexpr double kMaxNoise = 40.0;         // grey levels: a quarter of the grey-white contrast
constexpr int kOverhead = 0, kSide = 1;    // camera ids (noise streams)

// Radial distortion about the image centre, r normalised by the focal length f in px.
struct Lens {
  cv::Point2d centre;
  double f, k1, k2;
  cv::Point2d apply(const cv::Point2d& u) const {
    const cv::Point2d d = u - centre;
    const double r2 = (d.x * d.x + d.y * d.y) / (f * f);
    return centre + d * (1.0 + k1 * r2 + k2 * r2 * r2);
  }
};

Lens overhead_lens(const Cameras& cams, const RenderConfig& cfg) {
  return {{0.5 * (cfg.overhead_width - 1), 0.5 * (cfg.overhead_height - 1)},
          kOverheadDistance / cams.overhead.pixel_size,
          cfg.k1,
          cfg.k2};
}

Lens side_lens(const Cameras& cams, const RenderConfig& cfg) {
  return {{0.5 * (cfg.side_width - 1), 0.5 * (cfg.side_height - 1)},
          kSideDistance / cams.side.pixel_size,
          cfg.k1,
          cfg.k2};
}

// One drawing primitive, in px of the full image.
struct Prim {
  enum Kind { disc, quad } kind;
  std::array<cv::Point2d, 4> p;  // disc: p[0] is the centre
  double radius;                 // disc, px
  double level;                  // grey level
  bool fine = false;             // drawn supersampled (the marks)
};

struct Scene {
  cv::Size size;
  int camera;
  std::vector<Prim> prims;  // in drawing order
  cv::Point2d base;         // overhead: the base axis (distorted)
};

Prim disc(const cv::Point2d& c, double r, double level, bool fine = false) {
  return {Prim::disc, {c, c, c, c}, r, level, fine};
}

Prim quad(const cv::Point2d& a, const cv::Point2d& b, const cv::Point2d& c, const cv::Point2d& d,
          double level, bool fine = false) {
  return {Prim::quad, {a, b, c, d}, 0.0, level, fine};
}

// a bar of half-width h from a to b (nothing if a and b coincide)
void add_bar(std::vector<Prim>& prims, const cv::Point2d& a, const cv::Point2d& b, double h,
             double level) {
  const cv::Point2d d = b - a;
  const double len = std::hypot(d.x, d.y);
  if (!(len > 1e-9) || !(h > 0.0)) return;
  const cv::Point2d n(-d.y / len * h, d.x / len * h);
  prims.push_back(quad(a + n, b + n, b - n, a - n, level));
}

// Overhead view: base cap, links, joint caps, marks. Distortion moves the drawn points (link
// ends, cap and mark centres); a disc is drawn at its distorted centre, undistorted in shape:
// for a mark of radius rho the centroid of the truly distorted disc differs from the distorted
// centre by O(rho^2 k r / f^2) (~0.01 px for rho = 15 px, k1 = 0.05, r = f = 1000 px).
Scene overhead_scene(const Cameras& cams, const RenderConfig& cfg, const JointOrigins& o) {
  const OverheadCamera& c = cams.overhead;
  const double p = c.pixel_size;
  const Lens lens = overhead_lens(cams, cfg);
  const auto px = [&](const Vec3& x) { return lens.apply({c.I0 + x.x() / p, c.J0 + x.y() / p}); };
  Scene s{{cfg.overhead_width, cfg.overhead_height}, kOverhead, {}, lens.apply({c.I0, c.J0})};
  const cv::Point2d o1 = px(o.O1), o2 = px(o.O2);
  const double rho = cfg.marker_radius / p, half = 0.5 * cfg.link_width / p, cap = rho + half;
  s.prims.push_back(disc(s.base, cap, kGreyLevel));
  add_bar(s.prims, s.base, o1, half, kGreyLevel);
  add_bar(s.prims, o1, o2, half, kGreyLevel);
  s.prims.push_back(disc(o1, cap, kGreyLevel));
  s.prims.push_back(disc(o2, cap, kGreyLevel));
  s.prims.push_back(disc(o1, rho, kWhiteLevel, true));
  s.prims.push_back(disc(o2, rho, kWhiteLevel, true));
  return s;
}

// Side view: the prismatic cylinder, vertical on the middle column, from one diameter below
// O3 to one diameter above the top plane (d1), and the white ring centred at z(O3). Rows are
// distorted (the middle column is the distortion centre's, so columns do not move); the
// ring's width is not.
double side_column(const RenderConfig& cfg) { return 0.5 * (cfg.side_width - 1); }

Scene side_scene(const Cameras& cams, const RenderConfig& cfg, const Robot& robot,
                 const JointOrigins& o) {
  const SideCamera& c = cams.side;
  const double p2 = c.pixel_size;
  const Lens lens = side_lens(cams, cfg);
  const double cx = side_column(cfg);
  const auto row = [&](double z) { return lens.apply({cx, c.K0 + z / p2}).y; };
  Scene s{{cfg.side_width, cfg.side_height}, kSide, {}, {cx, 0.0}};
  const double z3 = o.O3.z(), d = cfg.cylinder_diameter, hc = 0.5 * d / p2;
  const double lo = row(z3 - d), hi = row(std::max(z3, robot.d1) + d);
  s.prims.push_back(quad({cx - hc, lo}, {cx + hc, lo}, {cx + hc, hi}, {cx - hc, hi}, kGreyLevel));
  const double k = row(z3), hr = 0.5 * cfg.ring_width / p2;
  s.prims.push_back(quad({cx - hc, k - hr}, {cx + hc, k - hr}, {cx + hc, k + hr}, {cx - hc, k + hr},
                         kWhiteLevel, true));
  return s;
}

bool fixed_point(const cv::Point2d& x, const cv::Point& offset, cv::Point& out) {
  const double u = x.x - offset.x, v = x.y - offset.y;  // exact: integer offsets
  if (!(std::abs(u) < kMaxCoord && std::abs(v) < kMaxCoord)) return false;
  out = cv::Point(static_cast<int>(std::floor(u * kOne + 0.5)),
                  static_cast<int>(std::floor(v * kOne + 0.5)));
  return true;
}

void draw_at(cv::Mat& img, const Prim& q, const std::array<cv::Point2d, 4>& p, double radius,
             const cv::Point& offset) {
  const cv::Scalar colour(q.level);
  if (q.kind == Prim::disc) {
    cv::Point c;
    if (!fixed_point(p[0], offset, c) || !(radius < kMaxCoord)) return;
    const int r = static_cast<int>(std::floor(radius * kOne + 0.5));
    cv::circle(img, c, r, colour, cv::FILLED, cv::LINE_AA, kShift);
  } else {
    std::array<cv::Point, 4> pts;
    for (std::size_t i = 0; i < 4; ++i)
      if (!fixed_point(p[i], offset, pts[i])) return;
    cv::fillConvexPoly(img, pts.data(), 4, colour, cv::LINE_AA, kShift);
  }
}

// A mark, supersampled: OpenCV's anti-aliased polygon fill (which cv::circle uses too) fills
// its first and last scanlines by rounding and steps its edges from rounded rows, a centroid
// bias of up to 0.16 px along y at 1x (measured on the ring). So a mark is drawn with
// cv::LINE_AA and sub-pixel shift at kFine times the resolution into its own patch (anchored
// to the full image, never to a window), area-averaged to a coverage a per pixel and blended,
// g <- g + (level - g) a: the bias shrinks by kFine.
constexpr int kFine = 8;
constexpr double kMaxFinePixels = 4.0e6;  // high-resolution patch size cap (huge marks)

void draw_fine(cv::Mat& img, const Prim& q, const cv::Point& offset) {
  double x0 = q.p[0].x, x1 = x0, y0 = q.p[0].y, y1 = y0;
  if (q.kind == Prim::disc) {
    x0 -= q.radius, x1 += q.radius, y0 -= q.radius, y1 += q.radius;
  } else {
    for (const cv::Point2d& c : q.p) {
      x0 = std::min(x0, c.x), x1 = std::max(x1, c.x), y0 = std::min(y0, c.y),
      y1 = std::max(y1, c.y);
    }
  }
  if (!(std::abs(x0) < kMaxCoord && std::abs(x1) < kMaxCoord && std::abs(y0) < kMaxCoord &&
        std::abs(y1) < kMaxCoord))
    return;
  const int px0 = static_cast<int>(std::floor(x0)) - 1, py0 = static_cast<int>(std::floor(y0)) - 1;
  const cv::Rect patch(px0, py0, static_cast<int>(std::ceil(x1)) + 2 - px0,
                       static_cast<int>(std::ceil(y1)) + 2 - py0);
  const cv::Rect visible = patch & cv::Rect(offset, img.size());
  if (visible.empty()) return;
  int f = kFine;
  while (f > 1 && static_cast<double>(patch.area()) * f * f > kMaxFinePixels) f /= 2;
  if (static_cast<double>(patch.area()) > kMaxFinePixels) {  // a mark larger than ~2000 px
    draw_at(img, q, q.p, q.radius, offset);
    return;
  }
  // Full-image px -> patch px at f times (pixel centres stay pixel centres). A quad (the
  // ring, measured along y) is drawn with x and y swapped: the fill's spans are exact in x
  // (ceil/floor) where its rows are rounded, which leaves the ring's centre row a bias of
  // ~0.004 px instead of ~0.02 px at f = 8.
  const bool swap = q.kind == Prim::quad;
  std::array<cv::Point2d, 4> p;
  for (std::size_t i = 0; i < 4; ++i) {
    const cv::Point2d h((q.p[i].x - patch.x + 0.5) * f - 0.5, (q.p[i].y - patch.y + 0.5) * f - 0.5);
    p[i] = swap ? cv::Point2d(h.y, h.x) : h;
  }
  const cv::Size hs(patch.width * f, patch.height * f);
  cv::Mat hi(swap ? hs.width : hs.height, swap ? hs.height : hs.width, CV_8UC1, cv::Scalar(0));
  Prim white = q;
  white.level = 255.0;
  draw_at(hi, white, p, q.radius * f, cv::Point(0, 0));
  if (swap) hi = hi.t();
  const double norm = 1.0 / (255.0 * f * f);
  for (int y = visible.y; y < visible.y + visible.height; ++y) {
    std::uint8_t* row = img.ptr<std::uint8_t>(y - offset.y);
    for (int x = visible.x; x < visible.x + visible.width; ++x) {
      int sum = 0;
      for (int dy = 0; dy < f; ++dy) {
        const std::uint8_t* h = hi.ptr<std::uint8_t>((y - patch.y) * f + dy) + (x - patch.x) * f;
        for (int dx = 0; dx < f; ++dx) sum += h[dx];
      }
      if (sum == 0) continue;
      const double a = sum * norm, g = row[x - offset.x];
      row[x - offset.x] = cv::saturate_cast<std::uint8_t>(g + (q.level - g) * a);
    }
  }
}

// Draws the scene into img, whose pixel (0, 0) is the full image's pixel `offset`.
void draw(cv::Mat& img, const Scene& s, const cv::Point& offset) {
  for (const Prim& q : s.prims) {
    if (q.fine)
      draw_fine(img, q, offset);
    else
      draw_at(img, q, q.p, q.radius, offset);
  }
}

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// Additive Gaussian grey-level noise. Each 64 x 64 tile of the full image has its own cv::RNG,
// seeded from (noise_seed, camera, tile), so a window gets the same noise as the whole image.
void add_noise(cv::Mat& img, const cv::Point& origin, int camera, double sigma,
               std::uint64_t seed) {
  const int x0 = origin.x, y0 = origin.y, x1 = x0 + img.cols, y1 = y0 + img.rows;
  cv::Mat tile(kNoiseTile, kNoiseTile, CV_32F);
  const std::uint64_t base = splitmix64(seed);
  for (int ty = y0 / kNoiseTile; ty <= (y1 - 1) / kNoiseTile; ++ty) {
    for (int tx = x0 / kNoiseTile; tx <= (x1 - 1) / kNoiseTile; ++tx) {
      const std::uint64_t key = (static_cast<std::uint64_t>(camera) << 40) |
                                (static_cast<std::uint64_t>(ty) << 20) |
                                static_cast<std::uint64_t>(tx);
      cv::RNG rng(splitmix64(base ^ key));
      rng.fill(tile, cv::RNG::NORMAL, 0.0, sigma);
      const int ya = std::max(y0, ty * kNoiseTile), yb = std::min(y1, (ty + 1) * kNoiseTile);
      const int xa = std::max(x0, tx * kNoiseTile), xb = std::min(x1, (tx + 1) * kNoiseTile);
      for (int y = ya; y < yb; ++y) {
        std::uint8_t* row = img.ptr<std::uint8_t>(y - y0);
        const float* n = tile.ptr<float>(y - ty * kNoiseTile);
        for (int x = xa; x < xb; ++x) {
          row[x - x0] = cv::saturate_cast<std::uint8_t>(static_cast<float>(row[x - x0]) +
                                                        n[x - tx * kNoiseTile]);
        }
      }
    }
  }
}

int blur_radius(const RenderConfig& cfg) {
  return cfg.blur_sigma > 0.0 ? static_cast<int>(std::ceil(3.0 * cfg.blur_sigma)) : 0;
}

// The pixels of `region` (inside the full image) as the full image would have them: drawn
// with a border wide enough for the blur kernel, blurred (the full image's border rule where
// the region meets the image edge), cropped, noise added.
cv::Mat render_region(const Scene& s, const RenderConfig& cfg, const cv::Rect& region,
                      std::uint64_t seed) {
  const int pad = blur_radius(cfg);
  const cv::Rect image(cv::Point(0, 0), s.size);
  const cv::Rect padded =
      cv::Rect(region.x - pad, region.y - pad, region.width + 2 * pad, region.height + 2 * pad) &
      image;
  cv::Mat canvas(padded.size(), CV_8UC1, cv::Scalar(kBackgroundLevel));
  draw(canvas, s, padded.tl());
  if (pad > 0) {
    cv::Mat blurred;
    cv::GaussianBlur(canvas, blurred, cv::Size(2 * pad + 1, 2 * pad + 1), cfg.blur_sigma,
                     cfg.blur_sigma, cv::BORDER_REFLECT_101);
    canvas = blurred;
  }
  cv::Mat out = padded == region
                    ? canvas
                    : canvas(cv::Rect(region.tl() - padded.tl(), region.size())).clone();
  if (cfg.pixel_noise > 0.0) add_noise(out, region.tl(), s.camera, cfg.pixel_noise, seed);
  return out;
}

// ---- extraction ----

struct Blob {
  int label;
  int area;
  cv::Rect box;      // full-image px
  cv::Point2d mean;  // centroid of the thresholded pixels, full-image px
};

std::vector<Blob> find_blobs(const cv::Mat& img, const cv::Point& origin, int min_area,
                             cv::Mat& labels) {
  cv::Mat bin, stats, centroids;
  cv::threshold(img, bin, kThreshold, 255.0, cv::THRESH_BINARY);
  const int n = cv::connectedComponentsWithStats(bin, labels, stats, centroids, 8, CV_32S);
  std::vector<Blob> blobs;
  for (int l = 1; l < n; ++l) {
    const int area = stats.at<int>(l, cv::CC_STAT_AREA);
    if (area < min_area) continue;
    const cv::Rect box(stats.at<int>(l, cv::CC_STAT_LEFT) + origin.x,
                       stats.at<int>(l, cv::CC_STAT_TOP) + origin.y,
                       stats.at<int>(l, cv::CC_STAT_WIDTH), stats.at<int>(l, cv::CC_STAT_HEIGHT));
    const cv::Point2d mean(centroids.at<double>(l, 0) + origin.x,
                           centroids.at<double>(l, 1) + origin.y);
    blobs.push_back({l, area, box, mean});
  }
  return blobs;
}

cv::Rect grow(const cv::Rect& r, int m) {
  return {r.x - m, r.y - m, r.width + 2 * m, r.height + 2 * m};
}

bool touches_border(const cv::Rect& box, const cv::Size& size) {
  return box.x <= 0 || box.y <= 0 || box.x + box.width >= size.width ||
         box.y + box.height >= size.height;
}

// Centroid of the weights clamp((g - grey) / (white - grey), 0, 1) over the blob grown by
// `margin` px (a disc-shaped dilation), clipped to the image. Everything here depends on the
// full-image pixels only (never on the window), and the sums run in full-image row order, so
// any window containing the grown blob gives the same bits.
cv::Point2d weighted_centroid(const cv::Mat& img, const cv::Point& origin, const cv::Mat& labels,
                              const Blob& b, int margin, const cv::Size& image_size) {
  const cv::Rect region = grow(b.box, margin) & cv::Rect(cv::Point(0, 0), image_size);
  cv::Mat mask(region.size(), CV_8UC1, cv::Scalar(0));
  for (int y = b.box.y; y < b.box.y + b.box.height; ++y) {
    const int* l = labels.ptr<int>(y - origin.y);
    std::uint8_t* m = mask.ptr<std::uint8_t>(y - region.y);
    for (int x = b.box.x; x < b.box.x + b.box.width; ++x) {
      if (l[x - origin.x] == b.label) m[x - region.x] = 255;
    }
  }
  if (margin > 0) {
    const cv::Mat kernel =
        cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * margin + 1, 2 * margin + 1));
    cv::dilate(mask, mask, kernel, cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  }
  constexpr double inv = 1.0 / (kWhiteLevel - kGreyLevel);
  double sw = 0.0, sx = 0.0, sy = 0.0;
  for (int y = region.y; y < region.y + region.height; ++y) {
    const std::uint8_t* g = img.ptr<std::uint8_t>(y - origin.y);
    const std::uint8_t* m = mask.ptr<std::uint8_t>(y - region.y);
    for (int x = region.x; x < region.x + region.width; ++x) {
      if (!m[x - region.x]) continue;
      const double w = std::clamp((g[x - origin.x] - kGreyLevel) * inv, 0.0, 1.0);
      sw += w;
      sx += w * x;
      sy += w * y;
    }
  }
  return {sx / sw, sy / sw};
}

struct MarkSpec {
  const char* name;    // "O1", "O2", "ring"
  const char* camera;  // "overhead", "side"
  const char* coords;  // "(I1, J1)", ...
  cv::Size half0;      // px: first window's half-size
  int margin;          // px: weights taken this far around the thresholded blob
  int min_area;        // px^2
};

std::string describe(const cv::Point2d& p) {
  std::ostringstream s;
  s << "(" << p.x << ", " << p.y << ")";
  return s.str();
}

[[noreturn]] void outside(const MarkSpec& m, const Blob& b, const cv::Size& size) {
  std::ostringstream s;
  s << "measure_rendered: mark " << m.name << " touches the border of the " << m.camera
    << " image (" << size.width << " x " << size.height << " px) at " << describe(b.mean)
    << " px: it is partly outside the image";
  throw ModelFailure(s.str());
}

// Tracker search: windows centred on the prediction, doubled while the mark is missing or
// its grown blob crosses a window edge, up to the whole image.
cv::Point2d track(const Scene& s, const RenderConfig& cfg, const MarkSpec& m,
                  const cv::Point2d& predicted, std::uint64_t seed) {
  const cv::Rect image(cv::Point(0, 0), s.size);
  // a centre far off the image only needs to be off it
  const double cx = std::clamp(predicted.x, -2.0 * s.size.width, 3.0 * s.size.width);
  const double cy = std::clamp(predicted.y, -2.0 * s.size.height, 3.0 * s.size.height);
  const int ix = static_cast<int>(std::floor(cx + 0.5)),
            iy = static_cast<int>(std::floor(cy + 0.5));
  // With the centre clamped, a half-size of 3 image sides always covers the whole image.
  const cv::Size cap(3 * s.size.width, 3 * s.size.height);
  cv::Size half(std::min(m.half0.width, cap.width), std::min(m.half0.height, cap.height));
  for (;;) {
    const cv::Rect win =
        cv::Rect(ix - half.width, iy - half.height, 2 * half.width + 1, 2 * half.height + 1) &
        image;
    const bool whole = win == image;
    if (!win.empty()) {
      const cv::Mat img = render_region(s, cfg, win, seed);
      cv::Mat labels;
      const std::vector<Blob> blobs = find_blobs(img, win.tl(), m.min_area, labels);
      const Blob* best = nullptr;
      double best_d2 = 0.0;
      for (const Blob& b : blobs) {
        const cv::Point2d d = b.mean - predicted;
        const double d2 = d.dot(d);
        if (!best || d2 < best_d2) best = &b, best_d2 = d2;
      }
      if (best) {
        if (touches_border(best->box, s.size)) outside(m, *best, s.size);
        const cv::Rect region = grow(best->box, m.margin) & image;
        if ((region & win) == region)
          return weighted_centroid(img, win.tl(), labels, *best, m.margin, s.size);
      }
    }
    if (whole || half == cap) break;
    half = cv::Size(std::min(2 * half.width, cap.width), std::min(2 * half.height, cap.height));
  }
  std::ostringstream e;
  e << "measure_rendered: mark " << m.name << " not found in the " << m.camera << " image ("
    << s.size.width << " x " << s.size.height << " px): searched windows around the predicted "
    << m.coords << " = " << describe(predicted) << " px up to the whole image";
  throw ModelFailure(e.str());
}

// mean grey level of the 3 x 3 pixels around p (0 off the image)
double grey_at(const cv::Mat& img, const cv::Point2d& p) {
  const int x = static_cast<int>(std::floor(p.x + 0.5)),
            y = static_cast<int>(std::floor(p.y + 0.5));
  double s = 0.0;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const int u = x + dx, v = y + dy;
      if (u >= 0 && v >= 0 && u < img.cols && v < img.rows) s += img.at<std::uint8_t>(v, u);
    }
  return s / 9.0;
}

// whether the straight segment from the base axis to p lies on a grey link (sampled inside,
// away from the caps at its ends)
bool on_link_from_base(const cv::Mat& img, const cv::Point2d& base, const cv::Point2d& p) {
  for (const double t : {0.3, 0.5, 0.7}) {
    if (grey_at(img, base + (p - base) * t) < 0.5 * kGreyLevel) return false;
  }
  return true;
}

MarkSpec overhead_spec(const char* name, const char* coords, const Cameras& cams,
                       const RenderConfig& cfg) {
  const double rho = cfg.marker_radius / cams.overhead.pixel_size;
  const int margin = 2 + blur_radius(cfg);
  const int h = static_cast<int>(std::ceil(rho)) + margin + kSearchSlack;
  const int area = std::max(1, static_cast<int>(kMinAreaFraction * std::numbers::pi * rho * rho));
  return {name, "overhead", coords, cv::Size(h, h), margin, area};
}

MarkSpec side_spec(const Cameras& cams, const RenderConfig& cfg) {
  const double p2 = cams.side.pixel_size;
  const double hc = 0.5 * cfg.cylinder_diameter / p2, hr = 0.5 * cfg.ring_width / p2;
  const int margin = 2 + blur_radius(cfg);
  const cv::Size half(static_cast<int>(std::ceil(hc)) + margin + 2,
                      static_cast<int>(std::ceil(hr)) + margin + kSearchSlack);
  const int area = std::max(1, static_cast<int>(kMinAreaFraction * 4.0 * hc * hr));
  return {"ring", "side", "K", half, margin, area};
}

void require_valid(const Cameras& cams, const RenderConfig& cfg) {
  if (const std::string e = check(cfg); !e.empty()) throw std::invalid_argument("render: " + e);
  if (!(cams.overhead.pixel_size > 0.0) || !std::isfinite(cams.overhead.pixel_size) ||
      !(cams.side.pixel_size > 0.0) || !std::isfinite(cams.side.pixel_size))
    throw std::invalid_argument("render: camera pixel_size must be > 0");
}

std::string range_message(const char* name, double lo, double hi) {
  std::ostringstream s;
  s << name << " must be within [" << lo << ", " << hi << "]";
  return s.str();
}

}  // namespace

cv::Mat render_overhead(const Cameras& cams, const RenderConfig& cfg, const Robot& /*robot*/,
                        const JointOrigins& o, std::uint64_t noise_seed) {
  require_valid(cams, cfg);
  const Scene s = overhead_scene(cams, cfg, o);
  return render_region(s, cfg, cv::Rect(cv::Point(0, 0), s.size), noise_seed);
}

cv::Mat render_side(const Cameras& cams, const RenderConfig& cfg, const Robot& robot,
                    const JointOrigins& o, std::uint64_t noise_seed) {
  require_valid(cams, cfg);
  const Scene s = side_scene(cams, cfg, robot, o);
  return render_region(s, cfg, cv::Rect(cv::Point(0, 0), s.size), noise_seed);
}

ImagePoints measure_rendered(const Cameras& cams, const RenderConfig& cfg, const Robot& robot,
                             const JointOrigins& o, const ImagePoints* predicted,
                             std::uint64_t noise_seed) {
  require_valid(cams, cfg);
  if (predicted && !(std::isfinite(predicted->I1) && std::isfinite(predicted->J1) &&
                     std::isfinite(predicted->I2) && std::isfinite(predicted->J2) &&
                     std::isfinite(predicted->K)))
    throw std::invalid_argument("measure_rendered: the predicted image points must be finite");
  const Scene top = overhead_scene(cams, cfg, o);
  const Scene side = side_scene(cams, cfg, robot, o);
  const MarkSpec m1 = overhead_spec("O1", "(I1, J1)", cams, cfg);
  const MarkSpec m2 = overhead_spec("O2", "(I2, J2)", cams, cfg);
  const MarkSpec mr = side_spec(cams, cfg);
  ImagePoints ip;
  if (predicted) {
    const cv::Point2d p1(predicted->I1, predicted->J1), p2(predicted->I2, predicted->J2);
    const cv::Point2d c1 = track(top, cfg, m1, p1, noise_seed);
    const cv::Point2d c2 = track(top, cfg, m2, p2, noise_seed);
    if (c1 == c2) {
      // A window grown far enough to hold both marks found the same one for both: the mark
      // predicted farther from it was not found (e.g. off the image).
      const bool lost2 = cv::norm(c2 - p2) >= cv::norm(c1 - p1);
      const MarkSpec& m = lost2 ? m2 : m1;
      std::ostringstream e;
      e << "measure_rendered: mark " << m.name << " not found in the overhead image ("
        << top.size.width << " x " << top.size.height << " px): searched windows around the "
        << "predicted " << m.coords << " = " << describe(lost2 ? p2 : p1)
        << " px up to the whole image, and the nearest mark there is " << (lost2 ? m1 : m2).name
        << ", at " << describe(c1) << " px";
      throw ModelFailure(e.str());
    }
    const cv::Point2d k = track(side, cfg, mr, {side_column(cfg), predicted->K}, noise_seed);
    ip.I1 = c1.x, ip.J1 = c1.y, ip.I2 = c2.x, ip.J2 = c2.y, ip.K = k.y;
    return ip;
  }

  // Whole images: the two largest mark-like blobs overhead, the largest one on the side.
  {
    const cv::Rect image(cv::Point(0, 0), top.size);
    const cv::Mat img = render_region(top, cfg, image, noise_seed);
    cv::Mat labels;
    std::vector<Blob> blobs = find_blobs(img, image.tl(), m1.min_area, labels);
    std::sort(blobs.begin(), blobs.end(),
              [](const Blob& a, const Blob& b) { return a.area > b.area; });
    if (blobs.size() < 2) {
      std::ostringstream e;
      e << "measure_rendered: mark " << (blobs.empty() ? "O1" : "O2")
        << " not found in the overhead image (" << top.size.width << " x " << top.size.height
        << " px): searched the whole image (no prediction), found " << blobs.size()
        << " mark-like blob" << (blobs.size() == 1 ? "" : "s");
      throw ModelFailure(e.str());
    }
    // O1 is the mark joined to the base axis by link 1. Both or neither can pass that test
    // only when link 2 lies along link 1 (q2 near 0 or pi), where O1's distance from the base,
    // a1 / p, tells it apart (O2 is then at (a1 +- a2) / p).
    const Blob* a = &blobs[0];
    const Blob* b = &blobs[1];
    const bool la = on_link_from_base(img, top.base, a->mean);
    const bool lb = on_link_from_base(img, top.base, b->mean);
    bool a_is_o1 = la;
    if (la == lb) {
      const double r1 = robot.a1 / cams.overhead.pixel_size;
      const double ea = std::abs(cv::norm(a->mean - top.base) - r1);
      const double eb = std::abs(cv::norm(b->mean - top.base) - r1);
      a_is_o1 = ea <= eb;
    }
    if (!a_is_o1) std::swap(a, b);
    if (touches_border(a->box, top.size)) outside(m1, *a, top.size);
    if (touches_border(b->box, top.size)) outside(m2, *b, top.size);
    const cv::Point2d c1 = weighted_centroid(img, image.tl(), labels, *a, m1.margin, top.size);
    const cv::Point2d c2 = weighted_centroid(img, image.tl(), labels, *b, m2.margin, top.size);
    ip.I1 = c1.x, ip.J1 = c1.y, ip.I2 = c2.x, ip.J2 = c2.y;
  }
  {
    const cv::Rect image(cv::Point(0, 0), side.size);
    const cv::Mat img = render_region(side, cfg, image, noise_seed);
    cv::Mat labels;
    const std::vector<Blob> blobs = find_blobs(img, image.tl(), mr.min_area, labels);
    const auto best = std::max_element(
        blobs.begin(), blobs.end(), [](const Blob& x, const Blob& y) { return x.area < y.area; });
    if (best == blobs.end()) {
      std::ostringstream e;
      e << "measure_rendered: mark ring not found in the side image (" << side.size.width << " x "
        << side.size.height << " px): searched the whole image (no prediction)";
      throw ModelFailure(e.str());
    }
    if (touches_border(best->box, side.size)) outside(mr, *best, side.size);
    ip.K = weighted_centroid(img, image.tl(), labels, *best, mr.margin, side.size).y;
  }
  return ip;
}

std::string check(const RenderConfig& c) {
  const auto size = [](const char* name, int v) -> std::string {
    if (v <= 0) return std::string(name) + " must be > 0";
    if (v > kMaxImageSide)
      return std::string(name) + " must be <= " + std::to_string(kMaxImageSide);
    return "";
  };
  const auto positive = [](const char* name, double v, bool zero_ok) -> std::string {
    if (zero_ok ? !(v >= 0.0) : !(v > 0.0))
      return std::string(name) + (zero_ok ? " must be >= 0" : " must be > 0");
    if (!std::isfinite(v)) return std::string(name) + " must be finite";
    return "";
  };
  const auto within = [](const char* name, double v, double lo, double hi) -> std::string {
    if (!(v >= lo && v <= hi)) return range_message(name, lo, hi);
    return "";
  };
  for (const std::string& e :
       {size("overhead_width", c.overhead_width), size("overhead_height", c.overhead_height),
        size("side_width", c.side_width), size("side_height", c.side_height),
        positive("marker_radius", c.marker_radius, false),
        positive("link_width", c.link_width, true),
        positive("cylinder_diameter", c.cylinder_diameter, false),
        positive("ring_width", c.ring_width, false),
        within("blur_sigma", c.blur_sigma, 0.0, kMaxBlur),
        within("pixel_noise", c.pixel_noise, 0.0, kMaxNoise), within("k1", c.k1, -1.0, 1.0),
        within("k2", c.k2, -1.0, 1.0)}) {
    if (!e.empty()) return e;
  }
  return "";
}

std::string check(const RenderConfig& cfg, const Cameras& cams, const Robot& robot) {
  if (std::string e = check(cfg); !e.empty()) return e;
  const double p = cams.overhead.pixel_size, p2 = cams.side.pixel_size;
  if (!(p > 0.0) || !std::isfinite(p)) return "cameras.overhead.pixel_size must be > 0";
  if (!(p2 > 0.0) || !std::isfinite(p2)) return "cameras.side.pixel_size must be > 0";
  const int margin = 2 + blur_radius(cfg);
  std::ostringstream s;
  const double rho = cfg.marker_radius / p;
  if (rho < 2.0) {
    s << "marker_radius is " << rho << " px in the overhead image (pixel_size " << p
      << " m/px): must be at least 2 px";
    return s.str();
  }
  if (2.0 * (rho + margin) >= robot.a2 / p) {
    s << "marker_radius is too large: the marks O1 and O2, " << robot.a2 / p
      << " px apart, would touch";
    return s.str();
  }
  const double ring = cfg.ring_width / p2;
  if (ring < 2.0) {
    s << "ring_width is " << ring << " px in the side image (pixel_size " << p2
      << " m/px): must be at least 2 px";
    return s.str();
  }
  const double cyl = cfg.cylinder_diameter / p2;
  if (cyl + 2.0 * margin + 2.0 > cfg.side_width) {
    s << "cylinder_diameter is " << cyl << " px in the side image: does not fit its side_width of "
      << cfg.side_width << " px";
    return s.str();
  }
  // The marks' reach: a circle of radius (a1 + a2) / p + rho + margin about the base axis.
  const Lens top = overhead_lens(cams, cfg);
  const double reach = (robot.a1 + robot.a2) / p + rho + margin;
  for (int i = 0; i < 720; ++i) {
    const double t = 2.0 * std::numbers::pi * i / 720.0;
    const cv::Point2d u(cams.overhead.I0 + reach * std::cos(t),
                        cams.overhead.J0 + reach * std::sin(t));
    const cv::Point2d d = top.apply(u);
    if (!(d.x >= 0.0 && d.y >= 0.0 && d.x <= cfg.overhead_width - 1.0 &&
          d.y <= cfg.overhead_height - 1.0)) {
      s << "the overhead image (" << cfg.overhead_width << " x " << cfg.overhead_height
        << " px) does not contain the arm's reach: a mark can be at " << describe(d)
        << " px (I0 = " << cams.overhead.I0 << ", J0 = " << cams.overhead.J0
        << ", reach (a1 + a2) / p = " << (robot.a1 + robot.a2) / p << " px)";
      return s.str();
    }
  }
  // The ring over the prismatic stroke.
  const Lens sl = side_lens(cams, cfg);
  for (const double q3 : {robot.q3_min, robot.q3_max}) {
    for (const double e : {-1.0, 1.0}) {
      const double k = cams.side.K0 + (robot.d1 - q3) / p2 + e * (0.5 * ring + margin);
      const double kd = sl.apply({side_column(cfg), k}).y;
      if (!(kd >= 0.0 && kd <= cfg.side_height - 1.0)) {
        s << "the side image (" << cfg.side_width << " x " << cfg.side_height
          << " px) does not contain the prismatic stroke: the ring can be at row " << kd
          << " (K0 = " << cams.side.K0 << ", z = d1 - q3 over q3 in [" << robot.q3_min << ", "
          << robot.q3_max << "] m)";
        return s.str();
      }
    }
  }
  return "";
}

namespace {

class RenderedMeasurement final : public PixelMeasurement {
 public:
  RenderedMeasurement(const Cameras& cams, const RenderConfig& cfg, const Robot& robot)
      : cams_(cams), cfg_(cfg), robot_(robot) {}
  ImagePoints measure(const JointOrigins& o, const ImagePoints* last,
                      std::uint64_t seed) const override {
    return measure_rendered(cams_, cfg_, robot_, o, last, seed);
  }

 private:
  Cameras cams_;
  RenderConfig cfg_;
  Robot robot_;
};

}  // namespace

std::shared_ptr<const PixelMeasurement> make_pixel_measurement(const Cameras& cams,
                                                               const RenderConfig& cfg,
                                                               const Robot& robot) {
  return std::make_shared<RenderedMeasurement>(cams, cfg, robot);
}

}  // namespace vservo::vision
