#include "sim/grasp/objects.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace vservo::grasp {

namespace {
// A world point in the object's frame, horizontally (its frame turns about z only).
Eigen::Vector2d local_xy(const Pose& pose, double x, double y) {
  const Vec3 p = pose.inverse() * Vec3(x, y, pose.translation().z());
  return {p.x(), p.y()};
}
}  // namespace

double Object::height() const { return shape == Shape::box ? size.z() : size.x(); }

Pose Object::pose(double table) const {
  Pose p = Pose::Identity();
  p.linear() = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
  p.translation() = Vec3(position.x(), position.y(), table + 0.5 * height());
  return p;
}

double Object::extent(const Eigen::Vector2d& d) const {
  const double c = std::cos(yaw), s = std::sin(yaw);
  const Eigen::Vector2d l(c * d.x() + s * d.y(), -s * d.x() + c * d.y());  // in the object's axes
  switch (shape) {
    case Shape::box: return std::abs(size.x() * l.x()) + std::abs(size.y() * l.y());
    case Shape::sphere: return size.x();
    case Shape::cylinder: return std::abs(size.x() * l.x()) + std::abs(size.y() * l.y());
  }
  return 0.0;
}

double surface_height(const Object& o, const Pose& pose, double x, double y) {
  constexpr double kNone = -std::numeric_limits<double>::infinity();
  const Eigen::Vector2d l = local_xy(pose, x, y);
  const double zc = pose.translation().z();
  switch (o.shape) {
    case Shape::box:
      if (std::abs(l.x()) <= 0.5 * o.size.x() && std::abs(l.y()) <= 0.5 * o.size.y()) return zc + 0.5 * o.size.z();
      return kNone;
    case Shape::sphere: {
      const double r = 0.5 * o.size.x(), rho2 = l.squaredNorm();
      return rho2 <= r * r ? zc + std::sqrt(r * r - rho2) : kNone;
    }
    case Shape::cylinder: {
      const double r = 0.5 * o.size.x();
      if (std::abs(l.y()) > 0.5 * o.size.y() || std::abs(l.x()) > r) return kNone;
      return zc + std::sqrt(r * r - l.x() * l.x());
    }
  }
  return kNone;
}

std::vector<Vec3> surface_features(const Object& o, int count) {
  if (count < 2 || count % 2 != 0) throw std::invalid_argument("surface_features: an even count of at least 2");
  std::vector<Vec3> out;
  const double pi = std::numbers::pi;
  switch (o.shape) {
    case Shape::box: {
      // where rays from the top's centre at evenly spaced angles meet the inset border
      const double a = 0.4 * o.size.x(), b = 0.4 * o.size.y();
      for (int i = 0; i < count; ++i) {
        const double th = 2.0 * pi * (i + 0.5) / count, c = std::cos(th), s = std::sin(th);
        const double t = std::min(std::abs(c) > 1e-12 ? a / std::abs(c) : 1e300, std::abs(s) > 1e-12 ? b / std::abs(s) : 1e300);
        out.emplace_back(t * c, t * s, 0.5 * o.size.z());
      }
      break;
    }
    case Shape::sphere: {
      const double r = 0.5 * o.size.x(), polar = 40.0 * pi / 180.0;
      for (int i = 0; i < count; ++i) {
        const double th = 2.0 * pi * (i + 0.5) / count;
        out.emplace_back(r * std::sin(polar) * std::cos(th), r * std::sin(polar) * std::sin(th), r * std::cos(polar));
      }
      break;
    }
    case Shape::cylinder: {
      const double r = 0.5 * o.size.x(), side = 30.0 * pi / 180.0;
      const int per_row = count / 2;
      for (int row = 0; row < 2; ++row)
        for (int j = 0; j < per_row; ++j) {
          const double y = 0.8 * o.size.y() * ((j + 0.5) / per_row - 0.5);
          out.emplace_back((row == 0 ? -1.0 : 1.0) * r * std::sin(side), y, r * std::cos(side));
        }
      break;
    }
  }
  return out;
}

ContactPoints Hand::contact_points() const {
  ContactPoints p;
  std::size_t i = 0;
  for (double sx : {-1.0, 1.0})
    for (double sy : {-1.0, 1.0}) p[i++] = Vec3(sx * 0.5 * opening, sy * 0.5 * finger_width, 0.0);
  p[i++] = Vec3(0.0, 0.0, -finger_length);
  for (double sx : {-1.0, 1.0})
    for (double sy : {-1.0, 1.0}) p[i++] = Vec3(sx * 0.5 * palm_size, sy * 0.5 * palm_size, -finger_length);
  return p;
}

ContactForce contact_force(const ContactModel& c, const ContactPoints& points,
                           const ContactPoints& velocities, double table,
                           const std::vector<Object>& objects, const std::vector<Pose>& poses, int skip) {
  ContactForce out;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec3& p = points[i];
    double top = table;
    int on = -1;
    for (std::size_t k = 0; k < objects.size(); ++k) {
      if (static_cast<int>(k) == skip) continue;
      const double h = surface_height(objects[k], poses[k], p.x(), p.y());
      if (h > top) top = h, on = static_cast<int>(k);
    }
    const double delta = top - p.z();
    if (delta <= 0.0) continue;
    const double f = std::max(0.0, c.stiffness * delta - c.damping * velocities[i].z());
    out.point_forces(2, static_cast<Eigen::Index>(i)) = f;
    out.force += f;
    if (delta > out.penetration) out.penetration = delta, out.touching = on;
  }
  return out;
}

CaptureCheck check_capture(const Hand& h, const Pose& tcp, const Object& o, const Pose& pose) {
  CaptureCheck out;
  const auto horizontal = [](const Vec3& v) {
    const Eigen::Vector2d d(v.x(), v.y());
    return d.norm() > 1e-12 ? Eigen::Vector2d(d.normalized()) : Eigen::Vector2d(1.0, 0.0);
  };
  const Eigen::Vector2d cx = horizontal(tcp.linear().col(0)), cy = horizontal(tcp.linear().col(1));
  const Eigen::Vector2d d = (pose.translation() - tcp.translation()).head<2>();
  out.offset_closing = d.dot(cx);
  out.offset_across = d.dot(cy);
  out.width = o.extent(cx);
  if (out.width > h.opening) {
    out.result = Capture::too_wide;
  } else if (std::abs(out.offset_closing) + 0.5 * out.width > 0.5 * h.opening ||
             std::abs(out.offset_across) > 0.5 * (o.extent(cy) + h.finger_width)) {
    out.result = Capture::missed;
  } else if (tcp.translation().z() > pose.translation().z()) {
    out.result = Capture::too_high;
  } else {
    out.result = Capture::caught;
  }
  return out;
}

bool holds(const Hand& h, const Object& o, double gravity) {
  return 2.0 * h.friction * h.grip_force >= o.mass * gravity;
}

}  // namespace vservo::grasp
