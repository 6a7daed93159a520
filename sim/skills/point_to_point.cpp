// Point-to-point (Hager 1997, IV-A.1): the tool point S onto the target point P. Two points off
// the baseline coincide iff their stereo images do, so e = s - p (x0, y0, x1, y1: the
// homogeneous rows of Hager's 6-vector are identically zero and dropped), degree 3.
#include "sim/skills/geometry.hpp"

namespace vservo::skills {

namespace {

using namespace detail;

class PointToPoint final : public Skill {
 public:
  PointToPoint(Operand tool, Operand target) : Skill(tool, target) {}
  SkillType type() const override { return SkillType::point_to_point; }
  std::string_view type_name() const override { return "point_to_point"; }
  int rows() const override { return 4; }
  int degree() const override { return 3; }
  std::vector<std::string> components() const override { return {"x0", "y0", "x1", "y1"}; }

  // e = s - p; J = [J0(S^); J1(S^)] D(S^ - O), S^ the tool point's triangulation
  void image_error(const StereoView& v, const Vec3& O, Rows& e, RowsJ& J) const override {
    const auto S = static_cast<std::size_t>(tool_.a), P = static_cast<std::size_t>(target_.a);
    e.resize(4);
    e << v.x[0][S] - v.x[0][P], v.x[1][S] - v.x[1][P];
    J = stereo_jacobian(*v.rig, v.X[S]) * screw_to_point(v.X[S] - O);
  }

  // e = S (kinematics) - P^ (triangulated); J = D(S - O)
  void position_error(const StereoView& v, std::span<const Vec3> tool_world, const Vec3& O, Rows& e,
                      RowsJ& J) const override {
    const Vec3& S = tool_world[static_cast<std::size_t>(tool_.a)];
    e = S - v.X[static_cast<std::size_t>(target_.a)];
    J = screw_to_point(S - O);
  }

  Vec3 task_error(std::span<const Vec3> w) const override {
    return w[static_cast<std::size_t>(tool_.a)] - w[static_cast<std::size_t>(target_.a)];
  }

  std::string singular(const StereoView& v, double min_angle, std::span<const std::string> names) const override {
    return first_of({baseline_check(v, tool_.a, min_angle, names), baseline_check(v, target_.a, min_angle, names)});
  }
};

}  // namespace

std::unique_ptr<const Skill> make_point_to_point(Operand tool, Operand target) {
  return std::make_unique<PointToPoint>(tool, target);
}

}  // namespace vservo::skills
