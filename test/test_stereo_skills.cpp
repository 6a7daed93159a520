// Stereo positioning skills (sim/skills/, Hager 1997 III-B and IV-A) on a rig like Hager's: two
// cameras 0.3 m apart, 0.8 m from a workspace point W, each verged ~10.6 deg onto it. The
// independent computations: central finite differences of `project` and of each skill's image
// error when the tool's points move rigidly by the screw (v, w) about O (rotated about O by
// Eigen::AngleAxisd(h |w|), translated by h v, images recomputed by projection), the 2-D
// point-line distance and the point-line offset written out here, the ray angle from the two
// centres, the epipolar plane from the centres, and SVD ranks.

#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <iomanip>
#include <numbers>
#include <ostream>
#include <random>
#include <sstream>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "sim/skills/skill.hpp"

using namespace vservo::skills;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr unsigned long long kSeed = 19970601ULL;
constexpr int kDraws = 300;
// Central differences: truncation ~ h^2 e''' ~ 1e-12, round-off ~ eps |e| / h ~ 1e-10.
constexpr double kStep = 1e-6;
constexpr double kTol = 1e-6;
constexpr double kRankTol = 1e-9;  // numerical rank: singular values above kRankTol * sigma_max

using Rng = std::mt19937_64;
using MatX = Eigen::MatrixXd;

double uniform(Rng& g, double a, double b) { return std::uniform_real_distribution<double>(a, b)(g); }

Vec3 unit_vector(Rng& g) {
  std::normal_distribution<double> n;
  return Vec3(n(g), n(g), n(g)).normalized();
}

// A point uniformly in the ball of radius r about c.
Vec3 in_ball(Rng& g, const Vec3& c, double r) {
  for (;;) {
    const Vec3 d(uniform(g, -1, 1), uniform(g, -1, 1), uniform(g, -1, 1));
    if (d.norm() <= 1.0) return c + r * d;
  }
}

// The rig: W the workspace point (1.1 m from the world origin, so O = 0 is far from the tool);
// the cameras look at it from above and in front, their baseline horizontal.
struct Rig {
  Vec3 W{0.9, -0.5, 0.4};
  StereoRig2 rig;
  Vec3 baseline_dir;  // unit, c0 -> c1
  Rig() {
    const Vec3 g = Vec3(0.3, 0.6, 0.74).normalized();  // from W towards the rig
    const Vec3 M = W + 0.8 * g;                         // the midpoint of the baseline
    baseline_dir = g.cross(Vec3::UnitZ()).normalized();
    for (int i = 0; i < 2; ++i) {
      StereoCamera& cam = rig.cam[i];
      cam.c = M + (i == 0 ? -0.15 : 0.15) * baseline_dir;
      const Vec3 z = (W - cam.c).normalized();
      const Vec3 x = (baseline_dir - baseline_dir.dot(z) * z).normalized();
      const Vec3 y = z.cross(x);
      cam.R.row(0) = x.transpose(), cam.R.row(1) = y.transpose(), cam.R.row(2) = z.transpose();
    }
  }
  const Vec3& c(int i) const { return rig.cam[i].c; }
};

const Rig& rig() {
  static const Rig r;
  return r;
}

// A scene: true world points, their exact images and triangulations, as the law's view has them.
struct Scene {
  std::vector<Vec3> P;
  std::vector<Vec2> x[2];
  std::vector<Vec3> X;
  std::vector<double> angle;
  std::vector<std::string> names;

  explicit Scene(std::vector<Vec3> pts) : P(std::move(pts)) {
    for (std::size_t i = 0; i < P.size(); ++i) names.push_back(std::string(1, 'p').append(std::to_string(i)));
    update();
  }
  void update() {
    const StereoRig2& r = rig().rig;
    for (int c = 0; c < 2; ++c) x[c].resize(P.size());
    X.resize(P.size()), angle.resize(P.size());
    for (std::size_t i = 0; i < P.size(); ++i) {
      x[0][i] = project(r.cam[0], P[i]), x[1][i] = project(r.cam[1], P[i]);
      const Triangulation t = triangulate(r, x[0][i], x[1][i]);
      X[i] = t.point, angle[i] = t.ray_angle;
    }
  }
  StereoView view() const {
    StereoView v;
    v.rig = &rig().rig;
    v.x[0] = x[0], v.x[1] = x[1];
    v.X = X, v.ray_angle = angle;
    return v;
  }
};

// X moved rigidly by h times the screw u = (v, w) about O.
Vec3 moved(const Vec3& X, const Vec6& u, const Vec3& O, double h) {
  const Vec3 w = u.tail<3>();
  const double a = h * w.norm();
  const Mat3 R = a == 0.0 ? Mat3::Identity() : Eigen::AngleAxisd(a, w.normalized()).toRotationMatrix();
  return O + R * (X - O) + h * u.head<3>();
}

// The scene with the points `tool` moved by the screw.
Scene moved(const Scene& s, const std::vector<int>& tool, const Vec6& u, const Vec3& O, double h) {
  Scene m = s;
  for (int i : tool) m.P[static_cast<std::size_t>(i)] = moved(s.P[static_cast<std::size_t>(i)], u, O, h);
  m.update();
  return m;
}

// max |A - B| / max(max |A|, tiny): the relative measure of the Jacobian comparisons
double rel_error(const MatX& A, const MatX& B) {
  return (A - B).cwiseAbs().maxCoeff() / std::max(A.cwiseAbs().maxCoeff(), 1e-300);
}

// The central-difference Jacobian of e(screw) (rows x 6), column j for the unit screw j.
template <class Error>
MatX fd_jacobian(int rows, Error e) {
  MatX J(rows, 6);
  for (int j = 0; j < 6; ++j) J.col(j) = (e(Vec6::Unit(j), kStep) - e(Vec6::Unit(j), -kStep)) / (2.0 * kStep);
  return J;
}

Eigen::VectorXd singular_values(const MatX& J) { return Eigen::JacobiSVD<MatX>(J).singularValues(); }

int rank(const MatX& J) {
  const Eigen::VectorXd s = singular_values(J);
  int r = 0;
  for (int i = 0; i < s.size(); ++i) r += s[i] > kRankTol * s[0];
  return r;
}

// The signed distance of p from the 2-D line a -> b, positive to its left: (b - a) x (p - a) / |b - a|.
double signed_distance(const Vec2& a, const Vec2& b, const Vec2& p) {
  const Vec2 d = b - a, r = p - a;
  return (d.x() * r.y() - d.y() * r.x()) / d.norm();
}

// The acute angle between the lines through P and the two centres (0 on the baseline), from
// the law of cosines in the triangle c0 P c1.
double ray_angle_from_centres(const Vec3& P) {
  const double a = (P - rig().c(0)).norm(), b = (P - rig().c(1)).norm(), c = (rig().c(1) - rig().c(0)).norm();
  const double gamma = std::acos(std::clamp((a * a + b * b - c * c) / (2.0 * a * b), -1.0, 1.0));
  return std::min(gamma, kPi - gamma);
}

// The angle between the line (point, direction d) and the plane through c0, c1 and the point:
// 90 deg minus the angle between d and the plane's normal.
double epipolar_angle_independent(const Vec3& point, const Vec3& d) {
  const Vec3 n = (rig().c(1) - rig().c(0)).cross(point - rig().c(0));
  const double c = std::abs(n.normalized().dot(d.normalized()));
  return 0.5 * kPi - std::acos(std::min(1.0, c));
}

Vec3 random_screw_centre(Rng& g, int i, const Vec3& near) {
  switch (i % 3) {
    case 0: return Vec3::Zero();                                // the origin, ~1.1 m away
    case 1: return in_ball(g, near, 0.02);                      // next to the tool
    default: return in_ball(g, rig().W, 1.0);                   // anywhere
  }
}

struct Worst {
  double error = 0.0;
  int at = -1;
  void add(double e, int i) {
    if (e > error || at < 0) error = e, at = i;
  }
};
std::ostream& operator<<(std::ostream& o, const Worst& w) {
  return o << std::scientific << std::setprecision(2) << w.error << " at draw " << w.at;
}

}  // namespace

TEST_CASE("stereo: projection Jacobian, triangulation, ray angle against independent values", "[skills]") {
  Rng g(kSeed);
  const StereoRig2& r = rig().rig;
  Worst jac, tri, angle;
  for (int i = 0; i < kDraws; ++i) {
    const Vec3 P = in_ball(g, rig().W, 0.1);
    for (int c = 0; c < 2; ++c) {
      Eigen::Matrix<double, 2, 3> fd;
      for (int k = 0; k < 3; ++k)
        fd.col(k) = (project(r.cam[c], P + kStep * Vec3::Unit(k)) - project(r.cam[c], P - kStep * Vec3::Unit(k))) /
                    (2.0 * kStep);
      jac.add(rel_error(projection_jacobian(r.cam[c], P), fd), i);
    }
    // the projection itself: the camera-frame point's X/Z, Y/Z with the camera axes as rows
    const Vec3 Xc = r.cam[1].R * (P - r.cam[1].c);
    CHECK((project(r.cam[1], P) - Vec2(Xc.x() / Xc.z(), Xc.y() / Xc.z())).norm() < 1e-15);
    const Triangulation t = triangulate(r, project(r.cam[0], P), project(r.cam[1], P));
    tri.add((t.point - P).norm() / (P - r.cam[0].c).norm(), i);
    angle.add(std::abs(t.ray_angle - ray_angle_from_centres(P)), i);
  }
  INFO("projection Jacobian vs central differences: " << jac << "; triangulation relative error " << tri
                                                       << "; ray angle error (rad) " << angle);
  CHECK(jac.error <= kTol);
  CHECK(tri.error <= 1e-9);
  CHECK(angle.error <= 1e-9);
  // Hager's rig: the rays meet at 2 atan(0.15 / 0.8) at W
  CHECK(triangulate(r, project(r.cam[0], rig().W), project(r.cam[1], rig().W)).ray_angle ==
        Approx(2.0 * std::atan(0.15 / 0.8)).margin(1e-12));
}

TEST_CASE("stereo: a point moved onto the baseline, beyond or between the cameras, has ray angle near 0",
          "[skills]") {
  const StereoRig2& r = rig().rig;
  const Vec3 b = rig().baseline_dir, mid = 0.5 * (rig().c(0) + rig().c(1));
  const Vec3 off = (rig().W - mid).normalized();  // perpendicular to the baseline
  // feet on the baseline: 0.25 m beyond camera 1 (the rays parallel) and the midpoint (the
  // rays opposite: the singular set is the whole baseline line)
  for (const Vec3& foot : {Vec3(rig().c(1) + 0.25 * b), mid}) {
    double last = kPi;
    for (double s : {0.1, 1e-2, 1e-3, 1e-5, 1e-7}) {
      const Vec3 P = foot + s * off;
      const Triangulation t = triangulate(r, project(r.cam[0], P), project(r.cam[1], P));
      INFO("offset " << s << " m: ray angle " << t.ray_angle << ", from the centres " << ray_angle_from_centres(P));
      // the triangulation's round-off grows as the planes close on the baseline: 1e-6 down to
      // 1 mm off it, 1e-2 below
      CHECK(t.ray_angle == Approx(ray_angle_from_centres(P)).epsilon(s >= 1e-3 ? 1e-6 : 1e-2));
      CHECK(t.ray_angle < last);
      last = t.ray_angle;
      if (s <= 1e-3) CHECK(t.ray_angle < 0.02);
    }
    CHECK(last < 1e-5);  // 2e-7 / 0.15 rad at the midpoint
  }
}

TEST_CASE("stereo: image_line is the oriented unit-normal line, and its normalisation Jacobian", "[skills]") {
  Rng g(kSeed + 1);
  Worst through, dist, norm_jac;
  for (int i = 0; i < kDraws; ++i) {
    const Vec2 a(uniform(g, -0.3, 0.3), uniform(g, -0.3, 0.3));
    const Vec2 b = a + uniform(g, 0.01, 0.3) * Vec2(unit_vector(g).head<2>().normalized());
    const Vec3 l = image_line(a, b), l_swapped = image_line(b, a);
    CHECK(std::hypot(l.x(), l.y()) == Approx(1.0).margin(1e-15));
    through.add(std::max(std::abs(l.dot(Vec3(a.x(), a.y(), 1.0))), std::abs(l.dot(Vec3(b.x(), b.y(), 1.0)))), i);
    const Vec2 p(uniform(g, -0.5, 0.5), uniform(g, -0.5, 0.5));
    const double d = signed_distance(a, b, p);
    dist.add(std::abs(l.dot(Vec3(p.x(), p.y(), 1.0)) - d), i);
    CHECK((l + l_swapped).norm() < 1e-15);  // swapping a and b flips the orientation
    // N(m) against central differences of m / |(m0, m1)|
    const Vec3 m(uniform(g, -1, 1), uniform(g, -1, 1), uniform(g, -1, 1));
    const auto normalise = [](const Vec3& v) -> Vec3 { return v / std::hypot(v.x(), v.y()); };
    Mat3 fd;
    for (int k = 0; k < 3; ++k)
      fd.col(k) = (normalise(m + kStep * Vec3::Unit(k)) - normalise(m - kStep * Vec3::Unit(k))) / (2.0 * kStep);
    if (std::hypot(m.x(), m.y()) > 0.1) norm_jac.add(rel_error(line_normalisation_jacobian(m), fd), i);
  }
  INFO("|l . (a, 1)|, |l . (b, 1)| " << through << "; signed distance error " << dist
                                     << "; normalisation Jacobian " << norm_jac);
  CHECK(through.error <= 1e-12);
  CHECK(dist.error <= 1e-12);
  CHECK(norm_jac.error <= kTol);
  // the sign convention: positive to the left of a -> b
  CHECK(image_line(Vec2(0, 0), Vec2(1, 0)).dot(Vec3(0.5, 0.2, 1.0)) == Approx(0.2).margin(1e-15));
}

TEST_CASE("stereo: screw_to_point is the velocity v + w x (X - O)", "[skills]") {
  Rng g(kSeed + 2);
  for (int i = 0; i < kDraws; ++i) {
    const Vec3 r = in_ball(g, Vec3::Zero(), 1.0);
    Vec6 u;
    u << unit_vector(g), unit_vector(g);
    const Vec3 O = in_ball(g, Vec3::Zero(), 1.0);
    const Vec3 fd = (moved(O + r, u, O, kStep) - moved(O + r, u, O, -kStep)) / (2.0 * kStep);
    CHECK((screw_to_point(r) * u - fd).norm() < 1e-8);
    CHECK((screw_to_point(r) * u - (u.head<3>() + u.tail<3>().cross(r))).norm() < 1e-15);
  }
}

namespace {

// A random configuration of the three primitives' operands near W: scene points
// 0 S (tool point), 1 P, 2 Q (target line P-Q, or 1 the target point), 3 A, 4 B (tool line).
struct Config {
  Scene scene;
  Vec3 O;
};

Config random_config(Rng& g, int i) {
  const Vec3 S = in_ball(g, rig().W, 0.1);
  const Vec3 P = S + in_ball(g, Vec3::Zero(), 0.05);                       // tool-target offset
  const Vec3 Q = P + uniform(g, 0.05, 0.15) * unit_vector(g);
  const Vec3 A = in_ball(g, rig().W, 0.1);
  const Vec3 B = A + uniform(g, 0.05, 0.15) * unit_vector(g);
  return {Scene({S, P, Q, A, B}), random_screw_centre(g, i, S)};
}

struct Case {
  const char* name;
  SkillType type;
  Operand tool, target;
  std::vector<int> tool_points;
};

const std::array<Case, 4> kCases{{
    {"point_to_point", SkillType::point_to_point, {0, -1}, {1, -1}, {0}},
    {"point_to_line", SkillType::point_to_line, {0, -1}, {1, 2}, {0}},
    {"line_to_point", SkillType::line_to_point, {3, 4}, {1, -1}, {3, 4}},
    // the tool line passing through the target's side: the other orientation of the line
    {"line_to_point (B -> A)", SkillType::line_to_point, {4, 3}, {0, -1}, {3, 4}},
}};

}  // namespace

TEST_CASE("skills: image_error's Jacobian equals central differences of its error", "[skills]") {
  for (const Case& c : kCases) {
    Rng g(kSeed + 3);
    const auto skill = make_skill(c.type, c.tool, c.target);
    Worst worst;
    for (int i = 0; i < kDraws; ++i) {
      const Config k = random_config(g, i);
      Rows e;
      RowsJ J;
      skill->image_error(k.scene.view(), k.O, e, J);
      REQUIRE(e.size() == skill->rows());
      REQUIRE(J.rows() == skill->rows());
      const MatX fd = fd_jacobian(skill->rows(), [&](const Vec6& u, double h) -> Eigen::VectorXd {
        const Scene m = moved(k.scene, c.tool_points, u, k.O, h);
        Rows em;
        RowsJ Jm;
        skill->image_error(m.view(), k.O, em, Jm);
        return em;
      });
      worst.add(rel_error(J, fd), i);
    }
    INFO(c.name << ": max |J - J_fd| / max |J| " << worst);
    CHECK(worst.error <= kTol);
  }
}

TEST_CASE("skills: position_error's Jacobian equals central differences of its error", "[skills]") {
  for (const Case& c : kCases) {
    Rng g(kSeed + 4);
    const auto skill = make_skill(c.type, c.tool, c.target);
    Worst worst;
    for (int i = 0; i < kDraws; ++i) {
      const Config k = random_config(g, i);
      Rows e;
      RowsJ J;
      skill->position_error(k.scene.view(), k.scene.P, k.O, e, J);
      REQUIRE(e.size() == 3);
      // the target's triangulation stays; only the kinematic tool points move
      const MatX fd = fd_jacobian(3, [&](const Vec6& u, double h) -> Eigen::VectorXd {
        std::vector<Vec3> tool_world = k.scene.P;
        for (int p : c.tool_points)
          tool_world[static_cast<std::size_t>(p)] = moved(k.scene.P[static_cast<std::size_t>(p)], u, k.O, h);
        Rows em;
        RowsJ Jm;
        skill->position_error(k.scene.view(), tool_world, k.O, em, Jm);
        return em;
      });
      worst.add(rel_error(J, fd), i);
      // with exact triangulations the position error is the task error
      CHECK((e - skill->task_error(k.scene.P)).norm() < 1e-10);
    }
    INFO(c.name << ": max |J - J_fd| / max |J| " << worst);
    CHECK(worst.error <= kTol);
  }
}

TEST_CASE("skills: the image errors' values are the images' offsets and point-line distances", "[skills]") {
  Rng g(kSeed + 5);
  const auto pp = make_skill(SkillType::point_to_point, {0, -1}, {1, -1});
  const auto pl = make_skill(SkillType::point_to_line, {0, -1}, {1, 2});
  const auto lp = make_skill(SkillType::line_to_point, {3, 4}, {1, -1});
  double worst = 0.0;
  for (int i = 0; i < kDraws; ++i) {
    const Config k = random_config(g, i);
    const Scene& s = k.scene;
    Rows e;
    RowsJ J;
    pp->image_error(s.view(), k.O, e, J);
    worst = std::max(worst, (e - (Eigen::Vector4d() << s.x[0][0] - s.x[0][1], s.x[1][0] - s.x[1][1]).finished())
                                .cwiseAbs().maxCoeff());
    pl->image_error(s.view(), k.O, e, J);
    for (int c = 0; c < 2; ++c)
      worst = std::max(worst, std::abs(e[c] - signed_distance(s.x[c][1], s.x[c][2], s.x[c][0])));
    lp->image_error(s.view(), k.O, e, J);
    for (int c = 0; c < 2; ++c)
      worst = std::max(worst, std::abs(e[c] - signed_distance(s.x[c][3], s.x[c][4], s.x[c][1])));
  }
  INFO("max |e - independent| " << worst);
  CHECK(worst <= 1e-14);
}

TEST_CASE("skills: the error is zero exactly on the constraint, and only there", "[skills]") {
  Rng g(kSeed + 6);
  const auto pp = make_skill(SkillType::point_to_point, {0, -1}, {1, -1});
  const auto pl = make_skill(SkillType::point_to_line, {0, -1}, {1, 2});
  const auto lp = make_skill(SkillType::line_to_point, {3, 4}, {1, -1});
  double on_pp = 0.0, on_pl = 0.0, on_lp = 0.0;                 // max |e| on the constraint
  double off_pp = 1e300, off_pl = 1e300, off_lp = 1e300;       // min |e| / |offset| 1 mm off it
  double task = 0.0;                                            // max task-error mismatch, m
  for (int i = 0; i < kDraws; ++i) {
    Config k = random_config(g, i);
    Scene& s = k.scene;
    const double t = uniform(g, -1.0, 2.0);  // anywhere on the line, also beyond the points
    const Vec3 n1 = unit_vector(g);
    Rows e;
    RowsJ J;
    // point_to_point: S = P gives identical images; 1 mm away in any direction does not
    s.P[0] = s.P[1], s.update();
    pp->image_error(s.view(), k.O, e, J);
    on_pp = std::max(on_pp, e.cwiseAbs().maxCoeff());
    CHECK(pp->task_error(s.P).norm() == 0.0);
    s.P[0] = s.P[1] + 1e-3 * n1, s.update();
    pp->image_error(s.view(), k.O, e, J);
    off_pp = std::min(off_pp, e.norm() / 1e-3);
    task = std::max(task, (pp->task_error(s.P) - 1e-3 * n1).norm());
    // point_to_line: S on the line P-Q; then 1 mm off it, perpendicular
    const Vec3 d = (s.P[2] - s.P[1]).normalized();
    s.P[0] = s.P[1] + t * (s.P[2] - s.P[1]), s.update();
    pl->image_error(s.view(), k.O, e, J);
    on_pl = std::max(on_pl, e.cwiseAbs().maxCoeff());
    CHECK(pl->task_error(s.P).norm() < 1e-14);
    const Vec3 perp = d.cross(n1).normalized();
    s.P[0] += 1e-3 * perp, s.update();
    pl->image_error(s.view(), k.O, e, J);
    if (epipolar_angle_independent(s.P[1], d) > 0.1) off_pl = std::min(off_pl, e.norm() / 1e-3);
    // the task error: perpendicular to the line, |(S - P) x (Q - P)| / |Q - P| long (Hager eq. 37),
    // and S minus it on the line
    {
      const Vec3 E = pl->task_error(s.P);
      const Vec3 r = s.P[0] - s.P[1];
      task = std::max({task, std::abs(E.dot(d)), std::abs(E.norm() - r.cross(s.P[2] - s.P[1]).norm() / (s.P[2] - s.P[1]).norm()),
                       (s.P[0] - E - s.P[1]).cross(d).norm(), (E - 1e-3 * perp).norm()});
    }
    // line_to_point: P anywhere on the tool line A-B; then 1 mm off it
    const Vec3 a = (s.P[4] - s.P[3]).normalized();
    s.P[1] = s.P[3] + t * (s.P[4] - s.P[3]), s.update();
    lp->image_error(s.view(), k.O, e, J);
    on_lp = std::max(on_lp, e.cwiseAbs().maxCoeff());
    CHECK(lp->task_error(s.P).norm() < 1e-14);
    const Vec3 perp2 = a.cross(n1).normalized();
    s.P[1] += 1e-3 * perp2, s.update();
    lp->image_error(s.view(), k.O, e, J);
    if (epipolar_angle_independent(s.P[3], a) > 0.1) off_lp = std::min(off_lp, e.norm() / 1e-3);
    {
      const Vec3 E = lp->task_error(s.P);
      const Vec3 r = s.P[1] - s.P[3];
      task = std::max({task, std::abs(E.dot(a)), std::abs(E.norm() - r.cross(s.P[4] - s.P[3]).norm() / (s.P[4] - s.P[3]).norm()),
                       (s.P[1] - E - s.P[3]).cross(a).norm(), (E - 1e-3 * perp2).norm()});
    }
  }
  INFO("on the constraint max |e|: point_to_point " << on_pp << ", point_to_line " << on_pl << ", line_to_point "
       << on_lp << "; 1 mm off it min |e| / offset (1/m): " << off_pp << ", " << off_pl << ", " << off_lp
       << "; task error mismatch (m) " << task);
  CHECK(on_pp == 0.0);
  CHECK(on_pl <= 1e-12);
  CHECK(on_lp <= 1e-12);
  // a 1 mm offset shows in the images (normalised units, ~1/0.8 m per metre at best): well
  // above round-off, lines more than 0.1 rad from an epipolar plane
  CHECK(off_pp > 0.05);
  CHECK(off_pl > 0.01);
  CHECK(off_lp > 0.01);
  CHECK(task <= 1e-12);
}

namespace {

// The stacked image Jacobian of several skills.
MatX stacked(const std::vector<std::unique_ptr<const Skill>>& skills, const StereoView& v, const Vec3& O) {
  MatX J(0, 6);
  for (const auto& s : skills) {
    Rows e;
    RowsJ Js;
    s->image_error(v, O, e, Js);
    MatX K(J.rows() + Js.rows(), 6);
    K << J, Js;
    J = K;
  }
  return J;
}

std::vector<std::unique_ptr<const Skill>> skills_of(std::initializer_list<std::pair<SkillType, std::pair<Operand, Operand>>> l) {
  std::vector<std::unique_ptr<const Skill>> v;
  for (const auto& [t, ops] : l) v.push_back(make_skill(t, ops.first, ops.second));
  return v;
}

}  // namespace

TEST_CASE("skills: Jacobian rank 3, 2, 2, alignment 4, positioned alignment 5, rigid link 6", "[skills]") {
  Rng g(kSeed + 7);
  using T = SkillType;
  // scene points: 0..3 tool (A, B on line L; C, D on line M), 4..6 target (P, S, T)
  const auto align = skills_of({{T::line_to_point, {{0, 1}, {4, -1}}}, {T::line_to_point, {{0, 1}, {5, -1}}}});
  const auto positioned = skills_of({{T::point_to_point, {{0, -1}, {4, -1}}}, {T::point_to_line, {{1, -1}, {5, 6}}}});
  const auto rigid = skills_of({{T::line_to_point, {{0, 1}, {4, -1}}},
                                {T::line_to_point, {{0, 1}, {5, -1}}},
                                {T::line_to_point, {{2, 3}, {6, -1}}}});
  struct Expect {
    const char* name;
    const std::vector<std::unique_ptr<const Skill>>* skills;
    std::vector<std::unique_ptr<const Skill>> own;
    int rank;
    double min_kept = 1.0, max_dropped = -1.0;  // sigma_rank / sigma_1, sigma_rank+1 / sigma_1 (if rows > rank)
  };
  std::vector<Expect> ex;
  ex.push_back({"point_to_point", nullptr, skills_of({{T::point_to_point, {{0, -1}, {4, -1}}}}), 3});
  ex.push_back({"point_to_line", nullptr, skills_of({{T::point_to_line, {{0, -1}, {4, 5}}}}), 2});
  ex.push_back({"line_to_point", nullptr, skills_of({{T::line_to_point, {{0, 1}, {4, -1}}}}), 2});
  ex.push_back({"alignment", &align, {}, 4});
  ex.push_back({"positioned alignment", &positioned, {}, 5});
  ex.push_back({"rigid link", &rigid, {}, 6});
  int regular = 0;
  for (int i = 0; i < kDraws; ++i) {
    const Vec3 A = in_ball(g, rig().W, 0.1), B = A + uniform(g, 0.05, 0.15) * unit_vector(g);
    const Vec3 C = in_ball(g, rig().W, 0.1), D = C + uniform(g, 0.05, 0.15) * unit_vector(g);
    // even draws with the targets on the tool lines (P, S on L, T on M: the goal of the
    // alignment and of the rigid link), odd draws anywhere
    Vec3 P = in_ball(g, rig().W, 0.1), S = in_ball(g, rig().W, 0.1), Tt = in_ball(g, rig().W, 0.1);
    if (i % 2 == 0) P = A + uniform(g, -1, 2) * (B - A), S = A + uniform(g, -1, 2) * (B - A), Tt = C + uniform(g, -1, 2) * (D - C);
    // regular: every line used away from the epipolar planes, the targets apart
    if (epipolar_angle_independent(A, B - A) < 0.05 || epipolar_angle_independent(C, D - C) < 0.05 ||
        epipolar_angle_independent(S, Tt - S) < 0.05 || epipolar_angle_independent(P, S - P) < 0.05 ||
        (S - P).norm() < 0.03 || (Tt - S).norm() < 0.03 || (B - A).cross(D - C).norm() < 0.1 * (B - A).norm() * (D - C).norm())
      continue;
    ++regular;
    Scene s({A, B, C, D, P, S, Tt});
    const Vec3 O = random_screw_centre(g, i, A);
    for (Expect& x : ex) {
      const MatX J = stacked(x.skills ? *x.skills : x.own, s.view(), O);
      const Eigen::VectorXd sv = singular_values(J);
      INFO(x.name << " at draw " << i << ": singular values " << sv.transpose());
      CHECK(rank(J) == x.rank);
      x.min_kept = std::min(x.min_kept, sv[x.rank - 1] / sv[0]);
      if (x.rank < sv.size()) x.max_dropped = std::max(x.max_dropped, sv[x.rank] / sv[0]);
    }
  }
  CHECK(regular >= 200);
  for (const Expect& x : ex) {
    INFO(x.name << ": min sigma_" << x.rank << "/sigma_1 " << x.min_kept << ", max sigma_" << x.rank + 1
                << "/sigma_1 " << (x.max_dropped < 0.0 ? std::string("- (full row rank)") : (std::ostringstream() << x.max_dropped).str()));
    CHECK(x.min_kept > 1e-7);
    CHECK(x.max_dropped < 1e-12);
  }
}

TEST_CASE("skills: singular() names a point near the baseline and a line in an epipolar plane", "[skills]") {
  const double min_angle = 2.0 * kPi / 180.0;
  const Vec3 b = rig().baseline_dir, mid = 0.5 * (rig().c(0) + rig().c(1));
  const Vec3 fwd = (rig().W - mid).normalized();
  const auto pp = make_skill(SkillType::point_to_point, {0, -1}, {1, -1});
  const auto pl = make_skill(SkillType::point_to_line, {0, -1}, {1, 2});
  const auto lp = make_skill(SkillType::line_to_point, {3, 4}, {1, -1});

  SECTION("a point near the baseline: named, and the stereo Jacobian there drops a rank") {
    // the tool point S (p0) 1e-4 m off the baseline: 0.25 m beyond camera 1, or mid-way
    for (const Vec3& foot : {Vec3(rig().c(1) + 0.25 * b), mid}) {
      Scene s({foot + 1e-4 * fwd, rig().W, rig().W + Vec3(0.1, 0.02, 0.03), rig().W + Vec3(0, 0.05, 0), rig().W - Vec3(0.02, 0.08, 0.05)});
      s.names[0] = "S";
      INFO("ray angle from the centres " << ray_angle_from_centres(s.P[0]));
      REQUIRE(ray_angle_from_centres(s.P[0]) < min_angle);
      for (const Skill* k : {pp.get(), pl.get()}) {
        const std::string why = k->singular(s.view(), min_angle, s.names);
        INFO(k->type_name() << ": \"" << why << "\"");
        CHECK(why.find("point S ") != std::string::npos);
        CHECK(why.find("baseline") != std::string::npos);
      }
      // on the baseline itself the images do not see motion along it: rank 2 of 3
      const Vec3 on = foot;
      Eigen::Matrix<double, 4, 3> Js;
      Js << projection_jacobian(rig().rig.cam[0], on), projection_jacobian(rig().rig.cam[1], on);
      INFO("stereo Jacobian singular values on the baseline " << singular_values(Js).transpose());
      CHECK(rank(Js) == 2);
      CHECK((Js * b).norm() < 1e-12 * Js.norm());
      // and the point_to_point Jacobian with S there: rank 2 of 3
      s.P[0] = on, s.update();
      Rows e;
      RowsJ J;
      pp->image_error(s.view(), Vec3::Zero(), e, J);
      CHECK(rank(J) == 2);
      // the target point near the baseline is named too
      const auto pp_rev = make_skill(SkillType::point_to_point, {1, -1}, {0, -1});
      s.P[0] = foot + 1e-4 * fwd, s.update();
      CHECK(pp_rev->singular(s.view(), min_angle, s.names).find("point S ") != std::string::npos);
    }
  }

  SECTION("a line in an epipolar plane: named, and the Jacobian at the goal drops a rank") {
    Rng g(kSeed + 8);
    int used = 0;
    double in_plane_s2 = 0.0, tilted_s2 = 1.0;  // max, min sigma_2 / sigma_1 over both skills
    const auto s2 = [](const RowsJ& J) {
      const Eigen::VectorXd sv = singular_values(J);
      return sv[1] / sv[0];
    };
    const auto record = [&](bool epipolar, const RowsJ& J) {
      if (epipolar)
        in_plane_s2 = std::max(in_plane_s2, s2(J));
      else
        tilted_s2 = std::min(tilted_s2, s2(J));
    };
    for (int i = 0; i < kDraws; ++i) {
      // the line through A (p3) with direction in the plane through c0, c1 and A
      const Vec3 A = in_ball(g, rig().W, 0.1);
      const Vec3 in_plane = (A - rig().c(0)).normalized();
      const Vec3 normal = b.cross(in_plane).normalized();
      const double phi = uniform(g, 0.0, kPi);
      const Vec3 d = (std::cos(phi) * b + std::sin(phi) * (in_plane - in_plane.dot(b) * b).normalized()).normalized();
      // not (nearly) through a camera centre, where its image degenerates to a point
      if ((A - rig().c(0)).cross(d).norm() < 0.1 || (A - rig().c(1)).cross(d).norm() < 0.1) continue;
      ++used;
      const double len = uniform(g, 0.05, 0.15), t = uniform(g, -1, 2);
      const Vec3 O = random_screw_centre(g, i, A);
      // the line in the plane, then tilted 0.2 rad out of it about A
      for (const Vec3& dir : {d, Vec3((std::cos(0.2) * d + std::sin(0.2) * normal).normalized())}) {
        const bool epipolar = dir == d;
        const Vec3 B = A + len * dir, on_line = A + t * (B - A);
        REQUIRE(std::abs(epipolar_angle_independent(A, dir) - (epipolar ? 0.0 : 0.2)) < 1e-12);
        // point_to_line: the target line P-Q = A-B, the tool point S on it (the goal)
        Scene s({on_line, A, B, A, B});
        s.names = {"S", "P", "Q", "A", "B"};
        const std::string why_pl = pl->singular(s.view(), min_angle, s.names);
        INFO("draw " << i << (epipolar ? " in the epipolar plane" : " tilted") << ": point_to_line "" << why_pl << """);
        Rows e;
        RowsJ J;
        pl->image_error(s.view(), O, e, J);
        INFO("point_to_line singular values " << singular_values(J).transpose());
        CHECK(rank(J) == (epipolar ? 1 : 2));
        record(epipolar, J);
        // line_to_point: the target P (p1) on the tool line A-B (the goal)
        s.P[1] = on_line, s.update();
        const std::string why_lp = lp->singular(s.view(), min_angle, s.names);
        INFO("line_to_point \"" << why_lp << "\"");
        lp->image_error(s.view(), O, e, J);
        INFO("line_to_point singular values " << singular_values(J).transpose());
        CHECK(rank(J) == (epipolar ? 1 : 2));
        record(epipolar, J);
        if (!epipolar) {
          CHECK(why_pl.empty());
          CHECK(why_lp.empty());
          continue;
        }
        CHECK(why_pl.find("line P-Q ") != std::string::npos);
        CHECK(why_pl.find("epipolar") != std::string::npos);
        CHECK(why_lp.find("line A-B ") != std::string::npos);
        CHECK(why_lp.find("epipolar") != std::string::npos);
        // a point of the epipolar plane 5 cm off the line still gives e = 0: the constraint is lost
        s.P[1] = A;
        s.P[0] = A + 0.05 * (in_plane - in_plane.dot(d) * d).normalized(), s.update();
        pl->image_error(s.view(), O, e, J);
        CHECK(pl->task_error(s.P).norm() == Approx(0.05).epsilon(1e-12));
        CHECK(e.cwiseAbs().maxCoeff() < 1e-12);
        CHECK(rank(J) == 1);
      }
    }
    INFO(used << " lines; max sigma_2/sigma_1 in the epipolar plane " << in_plane_s2 << ", min tilted 0.2 rad "
              << tilted_s2);
    CHECK(used >= 200);
    CHECK(in_plane_s2 < 1e-12);
    CHECK(tilted_s2 > 1e-3);
  }

  SECTION("random configurations: \"\" exactly when every point and line is regular") {
    Rng g(kSeed + 9);
    int flagged = 0, clear = 0;
    for (int i = 0; i < kDraws; ++i) {
      const Config k = random_config(g, i);
      const Scene& s = k.scene;
      const double pl_line = epipolar_angle_independent(s.P[1], s.P[2] - s.P[1]);
      const double lp_line = epipolar_angle_independent(s.P[3], s.P[4] - s.P[3]);
      // near W the rays meet at ~21 deg: only the lines decide
      for (int p = 0; p < 5; ++p) REQUIRE(ray_angle_from_centres(s.P[static_cast<std::size_t>(p)]) > 5.0 * min_angle);
      // the lines within 1e-6 rad of the threshold are left out (round-off decides there)
      CHECK(pp->singular(s.view(), min_angle, s.names).empty());
      for (const auto& [skill, angle, name] : {std::tuple{pl.get(), pl_line, std::string("line p1-p2 ")},
                                              std::tuple{lp.get(), lp_line, std::string("line p3-p4 ")}}) {
        if (std::abs(angle - min_angle) < 1e-6) continue;
        const std::string why = skill->singular(s.view(), min_angle, s.names);
        INFO(skill->type_name() << " at draw " << i << ", line " << angle << " rad from the epipolar plane: \"" << why
                                << "\"");
        if (angle < min_angle) {
          ++flagged;
          CHECK(why.find(name) != std::string::npos);
        } else {
          ++clear;
          CHECK(why.empty());
        }
      }
    }
    INFO(flagged << " flagged, " << clear << " regular");
    CHECK(flagged >= 5);
    CHECK(clear >= 400);
  }
}
