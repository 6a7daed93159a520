#include "sim/control/phases/behaviours.hpp"

namespace vservo::phases {

namespace {

class Move final : public Behaviour {
 public:
  explicit Move(const MoveParams& p) : p_(p) {}
  std::string_view type() const override { return "move"; }
  void update(const Context&, PhaseMemory& m, Motion& out) const override {
    out.v = p_.speed * p_.direction;
    out.w.setZero();
    m.e = m.travelled;
  }
  std::vector<std::pair<std::string, double>> parameters() const override {
    return {{"direction_x", p_.direction.x()}, {"direction_y", p_.direction.y()}, {"direction_z", p_.direction.z()},
            {"speed", p_.speed}};
  }

 private:
  MoveParams p_;
};

}  // namespace

std::shared_ptr<const Behaviour> make_move(const MoveParams& p) { return std::make_shared<Move>(p); }

}  // namespace vservo::phases
