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

 private:
  MoveParams p_;
};

}  // namespace

std::shared_ptr<const Behaviour> make_move(const MoveParams& p) { return std::make_shared<Move>(p); }

}  // namespace vservo::phases
