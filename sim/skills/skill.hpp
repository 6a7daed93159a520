#pragma once
// A primitive positioning skill (Hager 1997, section IV-A; docs/stereo-skills.md): a kinematic
// constraint between features on the tool (moving with the robot) and on the target (fixed),
// enforced through an image error of both cameras and its Jacobian. Skills compose by
// stacking their errors and Jacobians (the law, sim/control/stereo_skill.*); each primitive is
// one file (point_to_point.cpp, point_to_line.cpp, line_to_point.cpp) and one line of the
// registry make_skill().
//
// Operands are scene points (indices into the scene): a point, or a line through two points
// (oriented first -> second). What a skill reads at an update is a StereoView: each scene
// point's normalised coordinates in both delivered images (nominal intrinsics) and its
// triangulation with the nominal calibration; the Jacobian is evaluated at those estimates only,
// the error is the images'. The screw u = (v, w) is about the rotation centre O (world).

#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "sim/skills/stereo.hpp"

namespace vservo::skills {

enum class SkillType { point_to_point, point_to_line, line_to_point };

// An operand: a point (b < 0) or the line through points a and b.
struct Operand {
  int a = -1, b = -1;
  bool line() const { return b >= 0; }
};

struct StereoView {
  const StereoRig2* rig = nullptr;   // the nominal calibration
  std::span<const Vec2> x[2];        // per scene point: normalised image coordinates, camera 0 and 1
  std::span<const Vec3> X;           // per scene point: its triangulation (world, m)
  std::span<const double> ray_angle; // per scene point: the triangulation's ray angle, rad
};

using Rows = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>;
using RowsJ = Eigen::Matrix<double, Eigen::Dynamic, 6, 0, 6, 6>;

class Skill {
 public:
  virtual ~Skill() = default;
  virtual SkillType type() const = 0;
  virtual std::string_view type_name() const = 0;  // the registry's name
  // Rows of the image error: point_to_point 4 (x0, y0, x1, y1 of tool minus target),
  // point_to_line and line_to_point 2 (the signed point-line distances in camera 0 and 1).
  virtual int rows() const = 0;
  // The degree of the kinematic constraint: 3, 2, 2.
  virtual int degree() const = 0;
  // The error's components' names (the trace's e_NAME_*): x0 y0 x1 y1 | d0 d1.
  virtual std::vector<std::string> components() const = 0;
  const Operand& tool() const { return tool_; }
  const Operand& target() const { return target_; }

  // (view, O) => e (rows()), J (rows() x 6): de/dt = J u for the screw u about O moving the
  // tool operand, the target fixed.
  virtual void image_error(const StereoView& view, const Vec3& O, Rows& e, RowsJ& J) const = 0;
  // The position-based (endpoint open-loop) equivalent: the tool's points as the robot's
  // kinematics place them (tool_world, per scene point; only the tool operand's are read), the
  // target's triangulated with the nominal calibration (view.X). e in m, 3 rows (point_to_point:
  // S - P; point_to_line, line_to_point: the point's offset from the line, perpendicular to
  // it), J (3 x 6) its rate for the screw about O.
  virtual void position_error(const StereoView& view, std::span<const Vec3> tool_world, const Vec3& O,
                              Rows& e, RowsJ& J) const = 0;
  // The task-space error from true world positions (per scene point), m: point_to_point
  // S - P; the others the point's perpendicular offset from the line (3-vector).
  virtual Vec3 task_error(std::span<const Vec3> world) const = 0;
  // Empty when the estimated configuration is regular; otherwise why it is singular, naming the
  // scene points (names, per scene point): a point whose rays meet at less than `min_angle`
  // (rad; on the baseline they are parallel), a line within `min_angle` of an epipolar plane.
  virtual std::string singular(const StereoView& view, double min_angle,
                               std::span<const std::string> names) const = 0;

 protected:
  Skill(Operand tool, Operand target) : tool_(tool), target_(target) {}
  Operand tool_, target_;
};

// The registry: tool and target operands of the right kinds (point_to_point: point, point;
// point_to_line: point, line; line_to_point: line, point), else std::invalid_argument.
std::unique_ptr<const Skill> make_skill(SkillType type, Operand tool, Operand target);

}  // namespace vservo::skills
