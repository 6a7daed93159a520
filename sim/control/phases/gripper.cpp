#include "sim/control/phases/behaviours.hpp"

namespace vservo::phases {

namespace {

class Gripper final : public Behaviour {
 public:
  explicit Gripper(const GripperParams& p) : p_(p) {}
  std::string_view type() const override { return "gripper"; }
  void enter(const Context&, PhaseMemory& m) const override { m.gripper_closed = p_.close; }
  void update(const Context&, PhaseMemory& m, Motion& out) const override {
    out = Motion{};
    m.e = 0.0;
  }
  std::vector<std::pair<std::string, double>> parameters() const override { return {{"close", p_.close ? 1.0 : 0.0}}; }

 private:
  GripperParams p_;
};

}  // namespace

std::shared_ptr<const Behaviour> make_gripper(const GripperParams& p) { return std::make_shared<Gripper>(p); }

}  // namespace vservo::phases
