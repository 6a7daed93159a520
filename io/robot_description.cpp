#include "io/robot_description.hpp"

#include <console_bridge/console.h>
#include <kdl/chain.hpp>
#include <urdf_parser/urdf_parser.h>

#include "io/config_tree.hpp"

#include <mutex>
#include <stdexcept>

namespace vservo {

namespace {

// urdfdom reports why a file does not parse through console_bridge: keep the first message
// for the exception instead of letting it print.
class FirstMessage final : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN && text_.empty())
      text_ = text.substr(0, text.find('\n'));
  }
  const std::string& text() const { return text_; }

 private:
  std::string text_;
};

urdf::ModelInterfaceSharedPtr parse(const std::string& xml, std::string& message) {
  static std::mutex m;  // the output handler is process-wide
  std::lock_guard<std::mutex> lock(m);
  FirstMessage capture;
  console_bridge::useOutputHandler(&capture);
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(xml);
  console_bridge::restorePreviousOutputHandler();
  message = capture.text();
  return model;
}

// URDF -> KDL, as kdl_parser's treeFromUrdfModel converts them (its Debian package pulls in
// ROS 1: roscpp, rosconsole, log4cxx, Python, 34 libraries more for every run of the
// program; docs/robots.md).
KDL::Frame frame_of(const urdf::Pose& p) {
  return KDL::Frame(KDL::Rotation::Quaternion(p.rotation.x, p.rotation.y, p.rotation.z, p.rotation.w),
                    KDL::Vector(p.position.x, p.position.y, p.position.z));
}

KDL::Joint joint_of(const urdf::Joint& j) {
  const KDL::Frame f = frame_of(j.parent_to_joint_origin_transform);
  const KDL::Vector axis = f.M * KDL::Vector(j.axis.x, j.axis.y, j.axis.z);
  switch (j.type) {
    case urdf::Joint::REVOLUTE:
    case urdf::Joint::CONTINUOUS: return KDL::Joint(j.name, f.p, axis, KDL::Joint::RotAxis);
    case urdf::Joint::PRISMATIC: return KDL::Joint(j.name, f.p, axis, KDL::Joint::TransAxis);
    default: return KDL::Joint(j.name, KDL::Joint::None);
  }
}

// The link's inertia in its own frame: the centre of mass at the inertial origin, the inertia
// tensor (given in the inertial frame, about the centre of mass) turned into link axes.
KDL::RigidBodyInertia inertia_of(const urdf::Link& l) {
  if (!l.inertial) return KDL::RigidBodyInertia();
  const urdf::Inertial& i = *l.inertial;
  const KDL::Frame o = frame_of(i.origin);
  const KDL::RotationalInertia about_com(i.ixx, i.iyy, i.izz, i.ixy, i.ixz, i.iyz);
  const KDL::RigidBodyInertia turned = o.M * KDL::RigidBodyInertia(0.0, KDL::Vector::Zero(), about_com);
  return KDL::RigidBodyInertia(i.mass, o.p, turned.getRotationalInertia());
}

JointLimits limits_of(const urdf::Joint& j) {
  JointLimits l;
  if (j.limits) {
    if (j.type != urdf::Joint::CONTINUOUS) {
      l.lower = j.limits->lower;
      l.upper = j.limits->upper;
    }
    if (j.limits->velocity > 0.0) l.velocity = j.limits->velocity;
    if (j.limits->effort > 0.0) l.effort = j.limits->effort;
  }
  return l;
}

}  // namespace

std::shared_ptr<const KdlChainRobot> load_urdf_robot(const std::filesystem::path& file,
                                                     const ChainSelection& selection,
                                                     const Eigen::Vector3d& gravity) {
  const std::string where = file.string() + ": ";
  auto fail = [&](const std::string& what) { return std::runtime_error(where + what); };

  // A regular file of bounded size, as a scenario is: /dev/zero or a FIFO must not hang the loader.
  const std::string text = cfg::read_input_file(file);
  std::string message;
  const urdf::ModelInterfaceSharedPtr model = parse(text, message);
  if (!model) throw fail("not a valid URDF" + (message.empty() ? "" : " (" + message + ")"));

  const std::string root = selection.root.empty() ? model->getRoot()->name : selection.root;
  std::string tip = selection.tip;
  if (!model->getLink(root)) throw fail("no link '" + root + "'");
  if (tip.empty()) {
    std::vector<urdf::LinkSharedPtr> links;
    model->getLinks(links);
    std::string leaves;
    for (const auto& l : links)
      if (l->child_links.empty()) leaves += (leaves.empty() ? "" : ", ") + l->name;
    if (leaves.find(',') != std::string::npos)
      throw fail("the tree branches (leaves " + leaves + "): name the tip link");
    tip = leaves;
  }
  if (!model->getLink(tip)) throw fail("no link '" + tip + "'");

  // Only revolute, continuous, prismatic and fixed joints between root and tip.
  for (urdf::LinkConstSharedPtr l = model->getLink(tip); l->name != root; l = l->getParent()) {
    const urdf::JointSharedPtr& j = l->parent_joint;
    if (!j) throw fail("link '" + tip + "' is not below link '" + root + "'");
    if (j->type == urdf::Joint::FLOATING || j->type == urdf::Joint::PLANAR ||
        j->type == urdf::Joint::UNKNOWN)
      throw fail("joint '" + j->name + "': only revolute, continuous, prismatic and fixed joints");
  }

  // One segment per link below the root: its parent joint, that joint's origin as the
  // segment's tip frame, the link's inertia (the root link never moves: its inertia is dropped).
  std::vector<urdf::LinkConstSharedPtr> path;
  for (urdf::LinkConstSharedPtr l = model->getLink(tip); l->name != root; l = l->getParent())
    path.push_back(l);
  KDL::Chain chain;
  for (auto it = path.rbegin(); it != path.rend(); ++it) {
    const urdf::Link& l = **it;
    chain.addSegment(KDL::Segment(l.name, joint_of(*l.parent_joint),
                                  frame_of(l.parent_joint->parent_to_joint_origin_transform),
                                  inertia_of(l)));
  }

  std::vector<JointLimits> limits;
  std::vector<double> friction;
  for (unsigned s = 0; s < chain.getNrOfSegments(); ++s) {
    const KDL::Joint& kj = chain.getSegment(s).getJoint();
    if (kj.getType() == KDL::Joint::Fixed) continue;
    const urdf::JointConstSharedPtr j = model->getJoint(kj.getName());
    limits.push_back(limits_of(*j));
    friction.push_back(j->dynamics ? j->dynamics->friction : 0.0);
  }
  try {
    return std::make_shared<const KdlChainRobot>(chain, limits, friction, gravity);
  } catch (const std::invalid_argument& e) {
    throw fail(e.what());
  }
}

}  // namespace vservo
