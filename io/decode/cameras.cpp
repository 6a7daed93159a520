// cameras (a list) and scene: the registry of camera models and scene features
// (docs/scenario-schema.md#cameras-list-and-scene).
//   camera type  pinhole | scaled_orthographic
//   feature type point | segment | line
#include "io/decode/components.hpp"

#include <Eigen/Geometry>

#include "sim/camera/orthographic.hpp"
#include "sim/camera/pinhole.hpp"
#include "sim/camera/pinhole_model.hpp"
#include "sim/random.hpp"
#include "sim/vision/feature_vision.hpp"

namespace vservo::decode {

namespace {

// A name that makes CSV column names: letters, digits and '_', unique in its list.
std::string read_name(Reader& r, std::set<std::string>& taken) {
  const std::string name = r.text("name", "");
  const Node* n = r.node("name");
  const bool plain = plain_name(name);
  if (!plain)
    cfg::fail(n ? *n : r.anchor(), r.sub("name"),
              n ? "expected a name of letters, digits and '_', up to 64, got " + cfg::quote(name)
                : "missing: a name (letters, digits and '_')");
  if (!taken.insert(name).second) cfg::fail(*n, r.sub("name"), "the name " + cfg::quote(name) + " is taken");
  return name;
}

// `frame`: world (-1) or a robot frame's index.
int read_frame(Reader& r, const Model& m) {
  const std::string f = r.text("frame", "world");
  if (f == "world") return -1;
  const int i = m.arm ? m.arm->frame_index(f) : -1;
  if (i < 0) {
    std::string valid = "world";
    if (m.arm)
      for (const std::string& name : m.arm->frame_names()) valid += ", " + name;
    cfg::fail(*r.node("frame"), r.sub("frame"), "no frame " + cfg::quote(f) + " (frames: " + valid + ")");
  }
  return i;
}

// timing, digitisation and image noise: the keys every camera of the list and the rig share
void read_camera_common(Reader& c, CameraSpec& cam) {
  cam.timing = read_timing(c, cam.timing);
  cam.digitise = c.boolean("digitise", cam.digitise);
  cam.rounding = c.choice("rounding", cam.rounding, kRounding);
  Reader nz = c.section("noise");
  cam.noise_sigma = nz.number("sigma", 0.0, kNonNegative);
  cam.noise_max = nz.number("max", 3.0 * cam.noise_sigma, kNonNegative);
  nz.finish();
}

CameraSpec read_camera(Reader& c, const Model& m, std::set<std::string>& names) {
  CameraSpec cam;
  cam.name = read_name(c, names);
  enum class Type { pinhole, scaled_orthographic };
  const Type type = c.choice("type", Type::pinhole,
                             {{"pinhole", Type::pinhole}, {"scaled_orthographic", Type::scaled_orthographic}});
  constexpr long kMaxSide = 1 << 16;  // px
  if (type == Type::pinhole) {
    PinholeIntrinsics k;
    const auto size = c.integers<2>("size", {long{k.width}, long{k.height}}, 1, kMaxSide);
    k.width = static_cast<int>(size[0]);
    k.height = static_cast<int>(size[1]);
    const Vec2 f = c.vector<2>("focal_length", Vec2(k.fx, k.fy), kPositive);
    k.fx = f[0], k.fy = f[1];
    const Vec2 ctr = c.vector<2>("center", Vec2(0.5 * k.width, 0.5 * k.height), kImageCentre);
    k.cx = ctr[0], k.cy = ctr[1];
    k.skew = c.number("skew", k.skew);
    // OpenCV's order: k1, k2, p1, p2, k3
    const Eigen::Matrix<double, 5, 1> d =
        c.vector<5>("distortion", Eigen::Matrix<double, 5, 1>::Zero(), Range{-10.0, 10.0});
    k.k1 = d[0], k.k2 = d[1], k.p1 = d[2], k.p2 = d[3], k.k3 = d[4];
    const double near = c.number("near", 1e-3, kPositive);
    cam.nominal = std::make_shared<PinholeModel>(k, near);
  } else {
    OrthographicIntrinsics k;
    const auto size = c.integers<2>("size", {long{k.width}, long{k.height}}, 1, kMaxSide);
    k.width = static_cast<int>(size[0]);
    k.height = static_cast<int>(size[1]);
    k.pixel_size = c.number("pixel_size", k.pixel_size, kPixelSize);
    const Vec2 ctr = c.vector<2>("center", Vec2(0.5 * k.width, 0.5 * k.height), kImageCentre);
    k.u0 = ctr[0], k.v0 = ctr[1];
    cam.nominal = std::make_shared<ScaledOrthographicModel>(k);
  }
  {
    Reader mt = c.section("mount");
    cam.mount_nominal.frame = read_frame(mt, m);
    cam.mount_nominal.frame_T_camera = read_pose(mt.section("pose"));
    mt.finish();
  }
  read_camera_common(c, cam);
  // The true camera: the model's parameters and the mount offset (calibration error).
  cam.actual = cam.nominal;
  cam.mount_actual = cam.mount_nominal;
  if (c.has("error")) {
    Reader e = c.section("error");
    std::vector<ParameterOffset> off;
    for (const std::string& p : cam.nominal->parameter_names())
      if (e.has(p)) off.push_back({p, e.number(p.c_str(), 0.0)});
    Pose d = read_pose(e.section("mount"));
    // a hand-eye calibration's error at random: per-axis normal turn (rad) and shift (m) of the
    // mount, drawn from the seed (the mount stream, cameras in list order)
    if (e.has("random")) {
      Reader rnd = e.section("random");
      const double sr = rnd.number("rotation", 0.0, kNonNegative), st = rnd.number("translation", 0.0, kNonNegative);
      rnd.finish();
      static_assert(static_cast<int>(Stream::mount) > 0);
      Rng rng(m.seed + static_cast<std::uint64_t>(names.size()), Stream::mount);  // this camera: the count so far
      Vec3 w, t;
      for (int i = 0; i < 3; ++i) w[i] = sr * rng.normal();
      for (int i = 0; i < 3; ++i) t[i] = st * rng.normal();
      Pose r = Pose::Identity();
      r.translation() = t;
      if (w.norm() > 0.0) r.linear() = Eigen::AngleAxisd(w.norm(), w / w.norm()).toRotationMatrix();
      d = d * r;
    }
    e.finish();
    cam.actual = cam.nominal->with_offsets(off);
    cam.mount_actual.frame_T_camera = cam.mount_nominal.frame_T_camera * d;
  }
  c.finish();
  return cam;
}

SceneFeature read_feature(Reader& r, const Model& m, std::set<std::string>& names, Rng& jitter_rng) {
  SceneFeature f;
  f.name = read_name(r, names);
  enum class Type { point, segment, line };
  const Type type = r.choice("type", Type::point,
                             {{"point", Type::point}, {"segment", Type::segment}, {"line", Type::line}});
  switch (type) {
    case Type::point: f.shape = ScenePoint{r.vector<3>("point", Vec3::Zero())}; break;
    case Type::segment:
      f.shape = SceneSegment{r.vector<3>("a", Vec3::Zero()), r.vector<3>("b", Vec3::UnitX())};
      break;
    case Type::line: {
      const Vec3 dir = r.vector<3>("direction", Vec3::UnitX());
      if (dir.norm() == 0.0) cfg::fail(*r.node("direction"), r.sub("direction"), "expected a non-zero direction");
      f.shape = SceneLine{r.vector<3>("point", Vec3::Zero()), dir};
      break;
    }
  }
  f.frame = read_frame(r, m);
  // a world point placed at random about where it is written: uniform in +-jitter per axis
  const double jitter = r.number("jitter", 0.0, kNonNegative);
  if (jitter > 0.0) {
    auto* p = std::get_if<ScenePoint>(&f.shape);
    if (!p || f.frame >= 0)
      cfg::fail(*r.node("jitter"), r.sub("jitter"), "jitter places a point of the world target at random: this feature is not one");
    for (int a = 0; a < 3; ++a) p->p[a] += jitter * (2.0 * jitter_rng.uniform() - 1.0);
  }
  if (f.frame < 0) {
    f.target.pose0 = read_pose(r.section("pose"));
    f.target.velocity = r.vector<3>("velocity", Vec3::Zero());
    f.target.angular_velocity = r.vector<3>("angular_velocity", Vec3::Zero());
  }
  r.finish();
  return f;
}

// A rotation about the camera's y axis: + turns its optical axis toward its +x (the left
// camera's inward turn).
Pose turn_y(double a) {
  Pose p = Pose::Identity();
  p.linear() = Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix();
  return p;
}

// stereo_rig: two pinhole cameras built from the rig's geometry (Hager 1997's by default),
// with the true rig's calibration errors by parameter (docs/cameras.md#the-stereo-rig-section).
std::vector<CameraSpec> read_stereo_rig(Reader r, const Model& m, std::set<std::string>& names) {
  std::array<std::string, 2> name{"left", "right"};
  if (const Node* n = r.node("names")) {
    if (n->kind != Kind::sequence || n->seq.size() != 2 || n->seq[0].kind != Kind::scalar || n->seq[1].kind != Kind::scalar)
      cfg::fail(*n, r.sub("names"), "expected the two cameras' names [left, right], got " + show(*n));
    for (int i = 0; i < 2; ++i) {
      name[static_cast<std::size_t>(i)] = n->seq[static_cast<std::size_t>(i)].scalar;
      if (!plain_name(name[static_cast<std::size_t>(i)]))
        cfg::fail(n->seq[static_cast<std::size_t>(i)], r.sub("names"), "expected a name of letters, digits and '_', up to 64");
      if (!names.insert(name[static_cast<std::size_t>(i)]).second)
        cfg::fail(n->seq[static_cast<std::size_t>(i)], r.sub("names"), "the name " + cfg::quote(name[static_cast<std::size_t>(i)]) + " is taken");
    }
    r.record("names", nlohmann::json::array({name[0], name[1]}));
  } else {
    for (const std::string& s : name)
      if (!names.insert(s).second) cfg::fail(r.anchor(), r.sub("names"), "the name " + cfg::quote(s) + " is taken");
    r.record("names", nlohmann::json::array({name[0], name[1]}));
  }
  PinholeIntrinsics k;
  const auto size = r.integers<2>("size", {long{k.width}, long{k.height}}, 1, 1 << 16);
  k.width = static_cast<int>(size[0]), k.height = static_cast<int>(size[1]);
  const Vec2 f = r.vector<2>("focal_length", Vec2(1250.0, 1250.0), kPositive);
  k.fx = f[0], k.fy = f[1];
  const Vec2 ctr = r.vector<2>("center", Vec2(0.5 * k.width, 0.5 * k.height), kImageCentre);
  k.cx = ctr[0], k.cy = ctr[1];
  const double near = r.number("near", 1e-3, kPositive);
  const double baseline = r.number("baseline", 0.30, kPositive);
  const double distance = r.number("distance", 0.80, kPositive);
  const double vergence = r.number("vergence", fixation_vergence(baseline, distance), Range{-1.5, 1.5});
  const Vec3 fixation = r.vector<3>("fixation", Vec3::Zero());
  const Vec3 dir = r.vector<3>("direction", Vec3::UnitX());
  const Vec3 up = r.vector<3>("up", Vec3::UnitZ());
  const Vec3 z = -dir.normalized();
  const Vec3 y_raw = -(up - up.dot(z) * z);
  if (!(dir.norm() > 0.0) || !(y_raw.norm() > 1e-9 * up.norm()))
    cfg::fail(r.node("up") ? *r.node("up") : r.anchor(), r.sub("up"), "expected `up` and `direction` non-zero and not parallel");
  const Vec3 y = y_raw.normalized();
  Pose world_T_target = Pose::Identity();
  world_T_target.linear() << y.cross(z), y, z;
  world_T_target.translation() = fixation;
  const StereoRig rig = stereo_rig(baseline, vergence, distance, k, world_T_target);

  CameraSpec base;
  base.nominal = std::make_shared<PinholeModel>(k, near);
  read_camera_common(r, base);
  std::array<CameraSpec, 2> cam{base, base};
  cam[0].name = name[0], cam[1].name = name[1];
  cam[0].mount_nominal.frame_T_camera = rig.left.world_T_camera;
  cam[1].mount_nominal.frame_T_camera = rig.right.world_T_camera;
  // The true rig: the nominal one with the errors below, each in the nominal camera's frame.
  std::array<Pose, 2> off{Pose::Identity(), Pose::Identity()};
  std::vector<ParameterOffset> intr;
  {
    Reader e = r.section("error");
    const double left = e.number("left_rotation", 0.0, Range{-1.5, 1.5});
    const double right = e.number("right_rotation", 0.0, Range{-1.5, 1.5});
    const double verg = e.number("vergence", 0.0, Range{-1.5, 1.5});
    const double db = e.number("baseline", 0.0, Range{-baseline, 10.0});
    const double dd = e.number("distance", 0.0, Range{-distance, 10.0});
    off[0] = turn_y(left + verg), off[1] = turn_y(-(right + verg));
    const double df = e.number("focal_length", 0.0, kAny);
    const Vec2 dc = e.vector<2>("center", Vec2::Zero());
    if (df != 0.0) intr.push_back({"fx", df}), intr.push_back({"fy", df});
    if (dc[0] != 0.0) intr.push_back({"cx", dc[0]});
    if (dc[1] != 0.0) intr.push_back({"cy", dc[1]});
    // the right camera moved along the nominal baseline, away from the left (db < 0: toward)
    const Vec3 b = (rig.right.world_T_camera.translation() - rig.left.world_T_camera.translation()).normalized();
    Pose shift = Pose::Identity();
    shift.translation() = rig.right.world_T_camera.linear().transpose() * (db * b);
    off[1] = shift * off[1];
    // both cameras moved along the rig's axis, away from the fixation point (dd < 0: toward)
    for (int i = 0; i < 2; ++i) {
      const Pose& T = i == 0 ? rig.left.world_T_camera : rig.right.world_T_camera;
      Pose back = Pose::Identity();
      back.translation() = T.linear().transpose() * (-dd * z);
      off[static_cast<std::size_t>(i)] = back * off[static_cast<std::size_t>(i)];
    }
    for (int i = 0; i < 2; ++i) off[static_cast<std::size_t>(i)] = off[static_cast<std::size_t>(i)] *
                                                                    read_pose(e.section(i == 0 ? "left" : "right"));
    Reader rnd = e.section("random");
    const double sr = rnd.number("rotation", 0.0, kNonNegative), st = rnd.number("translation", 0.0, kNonNegative);
    rnd.finish();
    e.finish();
    // per camera, left then right: a rotation vector and a translation, each axis normal,
    // clipped at 3 sigma, from the scenario's seed (its calibration stream)
    Rng rng(m.seed, Stream::calibration);
    if (sr > 0.0 || st > 0.0)
      for (int i = 0; i < 2; ++i) {
        Vec3 w, t;
        for (int a = 0; a < 3; ++a) w[a] = rng.clipped_normal(sr, 3.0 * sr);
        for (int a = 0; a < 3; ++a) t[a] = rng.clipped_normal(st, 3.0 * st);
        Pose d = Pose::Identity();
        d.translation() = t;
        if (w.norm() > 0.0) d.linear() = Eigen::AngleAxisd(w.norm(), w / w.norm()).toRotationMatrix();
        off[static_cast<std::size_t>(i)] = off[static_cast<std::size_t>(i)] * d;
      }
  }
  for (int i = 0; i < 2; ++i) {
    CameraSpec& c = cam[static_cast<std::size_t>(i)];
    c.actual = intr.empty() ? c.nominal : c.nominal->with_offsets(intr);
    c.mount_actual = c.mount_nominal;
    c.mount_actual.frame_T_camera = c.mount_nominal.frame_T_camera * off[static_cast<std::size_t>(i)];
  }
  r.finish();
  (void)m;
  return {cam[0], cam[1]};
}

}  // namespace

Pose read_pose(Reader r) {
  const Vec3 t = r.vector<3>("translation", Vec3::Zero());
  const Vec3 w = r.vector<3>("rotation", Vec3::Zero());
  r.finish();
  Pose p = Pose::Identity();
  p.translation() = t;
  if (w.norm() > 0.0) p.linear() = Eigen::AngleAxisd(w.norm(), w / w.norm()).toRotationMatrix();
  return p;
}

void read_camera_list(Reader& top, Model& m, std::vector<SceneFeature> extra) {
  const Node* cams = top.node("cameras");
  const Node* scene = top.node("scene");
  const Node& cams_at = cams ? *cams : *top.node("stereo_rig");
  if (!m.arm) cfg::fail(cams_at, "cameras", "a list of cameras needs a general robot (robot.type urdf, dh or free_body)");
  std::vector<CameraSpec> cameras;
  std::set<std::string> names;
  if (top.has("stereo_rig")) cameras = read_stereo_rig(top.section("stereo_rig"), m, names);
  for (Reader& c : top.items("cameras")) cameras.push_back(read_camera(c, m, names));
  std::vector<SceneFeature> features;
  std::set<std::string> feature_names;
  Rng jitter_rng(m.seed, Stream::scene);  // the scene's jittered points, in scene order
  for (Reader& f : top.items("scene")) features.push_back(read_feature(f, m, feature_names, jitter_rng));
  const std::size_t listed = features.size();
  for (SceneFeature& f : extra) {
    if (!feature_names.insert(f.name).second)
      cfg::fail(*scene, "scene", "a feature named " + cfg::quote(f.name) + " clashes with an object's tracked feature");
    features.push_back(std::move(f));
  }
  if (cameras.empty()) cfg::fail(cams_at, "cameras", "expected at least one camera");
  if (features.empty())
    cfg::fail(scene ? *scene : cams_at, "scene", "missing: the features the cameras see (a list)");
  // The CSV packs camera and feature indices into a column's key (io/csv_writer.cpp).
  constexpr std::size_t kMaxCameras = 64, kMaxFeatures = 4096;
  if (cameras.size() > kMaxCameras) cfg::fail(cams_at, "cameras", "more than 64 cameras");
  if (features.size() > kMaxFeatures) cfg::fail(scene ? *scene : cams_at, "scene", "more than 4096 features");
  // Column names CAMERA_FEATURE_*: two pairs must not spell the same one (a_b + c, a + b_c).
  std::set<std::string> stems;
  for (std::size_t c = 0; c < cameras.size(); ++c)
    for (std::size_t f = 0; f < features.size(); ++f)
      if (!stems.insert(cameras[c].name + "_" + features[f].name).second)
        cfg::fail(f < listed ? scene->seq[f] : *top.node("objects"), f < listed ? "scene[" + std::to_string(f) + "].name" : "objects",
                  "camera " + cfg::quote(cameras[c].name) + " and feature " +
                      cfg::quote(features[f].name) + " make the same CSV column names as another pair");
  try {
    m.vision = std::make_shared<FeatureVision>(std::move(cameras), std::move(features));
  } catch (const std::exception& e) {
    cfg::fail(cams_at, "cameras", e.what());
  }
}

}  // namespace vservo::decode
