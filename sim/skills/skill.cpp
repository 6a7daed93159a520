// The registry of primitive skills: one line per primitive (each in its own file).
#include "sim/skills/skill.hpp"

#include <stdexcept>

namespace vservo::skills {

std::unique_ptr<const Skill> make_point_to_point(Operand tool, Operand target);
std::unique_ptr<const Skill> make_point_to_line(Operand tool, Operand target);
std::unique_ptr<const Skill> make_line_to_point(Operand tool, Operand target);

std::unique_ptr<const Skill> make_skill(SkillType type, Operand tool, Operand target) {
  const auto need = [](const Operand& o, bool line, const char* what) {
    if (o.a < 0 || o.line() != line) throw std::invalid_argument(what);
  };
  switch (type) {
    case SkillType::point_to_point:
      need(tool, false, "point_to_point: the tool operand is a point"), need(target, false, "point_to_point: the target operand is a point");
      return make_point_to_point(tool, target);
    case SkillType::point_to_line:
      need(tool, false, "point_to_line: the tool operand is a point"), need(target, true, "point_to_line: the target operand is a line");
      return make_point_to_line(tool, target);
    case SkillType::line_to_point:
      need(tool, true, "line_to_point: the tool operand is a line"), need(target, false, "line_to_point: the target operand is a point");
      return make_line_to_point(tool, target);
  }
  throw std::invalid_argument("unknown skill");
}

}  // namespace vservo::skills
