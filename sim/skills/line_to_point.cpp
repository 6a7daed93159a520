// Line-to-point (Hager 1997, IV-A.3): the tool line through A and B onto the target point P.
// The error is point-to-line's with the roles swapped, e_i = l_i . (p_i, 1), l_i the TOOL
// line's image through a_i, b_i; its rate comes from the line's motion: l_i is the normalised
// m_i = R_i ((A - c_i) x (B - A)) (the plane through the centre and the line), so
// de_i/dt = (p_i, 1)^T N(m_i) dm_i/dt, with dA/dt, dB/dt the points' velocities under the screw.
#include "sim/skills/geometry.hpp"

namespace vservo::skills {

namespace {

using namespace detail;

class LineToPoint final : public Skill {
 public:
  LineToPoint(Operand tool, Operand target) : Skill(tool, target) {}
  SkillType type() const override { return SkillType::line_to_point; }
  std::string_view type_name() const override { return "line_to_point"; }
  int rows() const override { return 2; }
  int degree() const override { return 2; }
  std::vector<std::string> components() const override { return {"d0", "d1"}; }

  void image_error(const StereoView& v, const Vec3& O, Rows& e, RowsJ& J) const override {
    const auto A = static_cast<std::size_t>(tool_.a), B = static_cast<std::size_t>(tool_.b),
               P = static_cast<std::size_t>(target_.a);
    e.resize(2);
    J.resize(2, 6);
    const Vec3& Xa = v.X[A];
    const Vec3& Xb = v.X[B];
    const Mat36 Da = screw_to_point(Xa - O), Db = screw_to_point(Xb - O);
    for (int i = 0; i < 2; ++i) {
      const StereoCamera& cam = v.rig->cam[i];
      const Vec3 p = homogeneous(v.x[i][P]);
      e[i] = image_line(v.x[i][A], v.x[i][B]).dot(p);
      // m = R ((A - c) x (B - A)): dm = R (-[B - A]x dA + [A - c]x (dB - dA))
      const Vec3 m = cam.R * (Xa - cam.c).cross(Xb - Xa);
      const Eigen::Matrix<double, 3, 6> dm = cam.R * (-skew(Xb - Xa) * Da + skew(Xa - cam.c) * (Db - Da));
      J.row(i) = p.transpose() * line_normalisation_jacobian(m) * dm;
    }
  }

  // e = (I - d d^T)(P^ - A), d = (B - A)/|B - A| with A, B from the kinematics; its rate with
  // P fixed: -(I - d d^T) dA - (d.r) dd - d (r . dd), dd = (I - d d^T)(dB - dA)/|B - A|, r = P - A
  void position_error(const StereoView& v, std::span<const Vec3> tool_world, const Vec3& O, Rows& e,
                      RowsJ& J) const override {
    const Vec3& A = tool_world[static_cast<std::size_t>(tool_.a)];
    const Vec3& B = tool_world[static_cast<std::size_t>(tool_.b)];
    const Vec3 r = v.X[static_cast<std::size_t>(target_.a)] - A;
    const double len = (B - A).norm();
    const Vec3 d = (B - A) / len;
    const Mat3 Pp = perpendicular(d);
    e = Pp * r;
    const Mat36 Da = screw_to_point(A - O);
    const Mat36 dd = Pp * (screw_to_point(B - O) - Da) / len;
    J = -Pp * Da - d.dot(r) * dd - d * (r.transpose() * dd);
  }

  Vec3 task_error(std::span<const Vec3> w) const override {
    const Vec3& A = w[static_cast<std::size_t>(tool_.a)];
    return perpendicular((w[static_cast<std::size_t>(tool_.b)] - A).normalized()) *
           (w[static_cast<std::size_t>(target_.a)] - A);
  }

  std::string singular(const StereoView& v, double min_angle, std::span<const std::string> names) const override {
    return first_of({baseline_check(v, tool_.a, min_angle, names), baseline_check(v, tool_.b, min_angle, names),
                     baseline_check(v, target_.a, min_angle, names), epipolar_check(v, tool_, min_angle, names)});
  }
};

}  // namespace

std::unique_ptr<const Skill> make_line_to_point(Operand tool, Operand target) {
  return std::make_unique<LineToPoint>(tool, target);
}

}  // namespace vservo::skills
