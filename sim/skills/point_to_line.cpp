// Point-to-line (Hager 1997, IV-A.2): the tool point S onto the target line through P and Q.
// A point off the baseline is on a line outside the epipolar planes iff its image is on the
// line's image in both cameras: e_i = l_i . (s_i, 1), l_i the target line's image through p_i,
// q_i (unit normal: e_i is a signed distance, normalised units), degree 2.
#include "sim/skills/geometry.hpp"

namespace vservo::skills {

namespace {

using namespace detail;

class PointToLine final : public Skill {
 public:
  PointToLine(Operand tool, Operand target) : Skill(tool, target) {}
  SkillType type() const override { return SkillType::point_to_line; }
  std::string_view type_name() const override { return "point_to_line"; }
  int rows() const override { return 2; }
  int degree() const override { return 2; }
  std::vector<std::string> components() const override { return {"d0", "d1"}; }

  // e_i = l_i . (s_i, 1); row i of J = (l_i0, l_i1) J_i(S^) D(S^ - O): the line is fixed
  void image_error(const StereoView& v, const Vec3& O, Rows& e, RowsJ& J) const override {
    const auto S = static_cast<std::size_t>(tool_.a), P = static_cast<std::size_t>(target_.a),
               Q = static_cast<std::size_t>(target_.b);
    e.resize(2);
    J.resize(2, 6);
    const Mat36 D = screw_to_point(v.X[S] - O);
    for (int i = 0; i < 2; ++i) {
      const Vec3 l = image_line(v.x[i][P], v.x[i][Q]);
      e[i] = l.dot(homogeneous(v.x[i][S]));
      J.row(i) = l.head<2>().transpose() * projection_jacobian(v.rig->cam[i], v.X[S]) * D;
    }
  }

  // e = (I - d d^T)(S - P^), d the unit direction of Q^ - P^; J = (I - d d^T) D(S - O)
  void position_error(const StereoView& v, std::span<const Vec3> tool_world, const Vec3& O, Rows& e,
                      RowsJ& J) const override {
    const Vec3& S = tool_world[static_cast<std::size_t>(tool_.a)];
    const Vec3& P = v.X[static_cast<std::size_t>(target_.a)];
    const Mat3 Pp = perpendicular((v.X[static_cast<std::size_t>(target_.b)] - P).normalized());
    e = Pp * (S - P);
    J = Pp * screw_to_point(S - O);
  }

  Vec3 task_error(std::span<const Vec3> w) const override {
    const Vec3& P = w[static_cast<std::size_t>(target_.a)];
    return perpendicular((w[static_cast<std::size_t>(target_.b)] - P).normalized()) *
           (w[static_cast<std::size_t>(tool_.a)] - P);
  }

  std::string singular(const StereoView& v, double min_angle, std::span<const std::string> names) const override {
    return first_of({baseline_check(v, tool_.a, min_angle, names), epipolar_check(v, target_, min_angle, names)});
  }
};

}  // namespace

std::unique_ptr<const Skill> make_point_to_line(Operand tool, Operand target) {
  return std::make_unique<PointToLine>(tool, target);
}

}  // namespace vservo::skills
