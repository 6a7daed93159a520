#include "io/csv_writer.hpp"

#include <charconv>
#include <cmath>

namespace vservo {

namespace {

// One column per joint i = 0, 1, 2 from a member expression of the state.
// Joints 1, 2 are revolute (unit `rev`), joint 3 prismatic (unit `lin`).
#define VS_JOINT_COLUMNS(prefix, rev, lin, what, expr)                                    \
  Column{prefix "1", rev, what, [](const State& s) { constexpr int i = 0; return expr; }}, \
  Column{prefix "2", rev, what, [](const State& s) { constexpr int i = 1; return expr; }}, \
  Column{prefix "3", lin, what, [](const State& s) { constexpr int i = 2; return expr; }}

#define VS_COLUMN(name, unit, what, expr) \
  Column { name, unit, what, [](const State& s) { return expr; } }

const std::vector<Column> kColumns = {
    VS_COLUMN("t", "s", "time", s.t),
    VS_JOINT_COLUMNS("q_des", "rad", "m", "desired joint value", s.ref.q[i]),
    VS_JOINT_COLUMNS("qd_des", "rad/s", "m/s", "desired joint velocity", s.ref.qd[i]),
    VS_JOINT_COLUMNS("q", "rad", "m", "joint value", s.q[i]),
    VS_JOINT_COLUMNS("qd", "rad/s", "m/s", "joint velocity", s.qd[i]),
    VS_JOINT_COLUMNS("qdd", "rad/s^2", "m/s^2",
                     "joint acceleration produced by tau at (q, qd)", s.qdd[i]),
    VS_JOINT_COLUMNS("tau", "N m", "N", "torque/force applied over the next step (saturated)",
                     s.tau[i]),
    VS_JOINT_COLUMNS("tau_dist", "N m", "N", "disturbance added to tau over the next step",
                     s.tau_dist[i]),
    VS_JOINT_COLUMNS("sat", "1", "1", "1 if the PD output was above the torque limit, else 0",
                     s.tau_cmd[i] != s.tau[i] ? 1.0 : 0.0),
    VS_JOINT_COLUMNS("e", "rad", "m", "image-space error q_des_img - q_img", s.e[i]),
    VS_JOINT_COLUMNS("edot", "rad/s", "m/s", "error rate used by the PD law", s.edot[i]),
    VS_JOINT_COLUMNS("e_true", "rad", "m", "true joint error q_des - q", s.ref.q[i] - s.q[i]),
    VS_JOINT_COLUMNS("q_img", "rad", "m", "joint value recovered from the image", s.q_img[i]),
    VS_JOINT_COLUMNS("q_des_img", "rad", "m", "desired joint value through the cameras",
                     s.q_des_img[i]),
    VS_JOINT_COLUMNS("q_sens", "rad", "m", "joint sensor reading", s.q_sens[i]),
    VS_JOINT_COLUMNS("src", "1", "1", "source of the joint's error: 0 camera, 1 joint sensor",
                     s.source[i] == Source::sensor ? 1.0 : 0.0),
    VS_JOINT_COLUMNS("fault", "1", "1", "1 while a sensor fault is active on the joint",
                     s.faulty[i] ? 1.0 : 0.0),
    VS_JOINT_COLUMNS("residual", "rad", "m", "|q_sens - q_img|, the fault detector's input",
                     std::abs(s.q_sens[i] - s.q_img[i])),
    VS_COLUMN("frame_overhead", "1", "index of the overhead frame the measurement came from",
              static_cast<double>(s.frame_overhead)),
    VS_COLUMN("frame_side", "1", "index of the side frame the measurement came from",
              static_cast<double>(s.frame_side)),
    VS_COLUMN("I1", "px", "O1 column, overhead camera", s.img.I1),
    VS_COLUMN("J1", "px", "O1 row, overhead camera", s.img.J1),
    VS_COLUMN("I2", "px", "O2 column, overhead camera", s.img.I2),
    VS_COLUMN("J2", "px", "O2 row, overhead camera", s.img.J2),
    VS_COLUMN("K", "px", "ring mark, side camera", s.img.K),
    VS_COLUMN("I1_des", "px", "desired O1 column", s.img_des.I1),
    VS_COLUMN("J1_des", "px", "desired O1 row", s.img_des.J1),
    VS_COLUMN("I2_des", "px", "desired O2 column", s.img_des.I2),
    VS_COLUMN("J2_des", "px", "desired O2 row", s.img_des.J2),
    VS_COLUMN("K_des", "px", "desired ring mark", s.img_des.K),
    VS_COLUMN("a1_true", "m", "true link 1 length (link-length error)", s.robot.a1),
    VS_COLUMN("a2_true", "m", "true link 2 length (link-length error)", s.robot.a2),
    VS_COLUMN("x", "m", "end point O3, base frame", s.origins.O3.x()),
    VS_COLUMN("y", "m", "end point O3, base frame", s.origins.O3.y()),
    VS_COLUMN("z", "m", "end point O3, base frame", s.origins.O3.z()),
    VS_COLUMN("x_des", "m", "desired end point", s.origins_des.O3.x()),
    VS_COLUMN("y_des", "m", "desired end point", s.origins_des.O3.y()),
    VS_COLUMN("z_des", "m", "desired end point", s.origins_des.O3.z()),
};

#undef VS_JOINT_COLUMNS
#undef VS_COLUMN

constexpr std::size_t kFlushBytes = 1 << 20;

}  // namespace

const std::vector<Column>& csv_columns() { return kColumns; }

void append_number(std::string& out, double v) {
  char buf[32];
  // Whole numbers (pixels, zeros) print as integers: exact, and much faster than Ryu.
  constexpr double kExactInt = 9007199254740992.0;  // 2^53
  if (v == std::trunc(v) && std::abs(v) < kExactInt && !(v == 0.0 && std::signbit(v))) {
    const auto res = std::to_chars(buf, buf + sizeof buf, static_cast<long long>(v));
    out.append(buf, res.ptr);
    return;
  }
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, res.ptr);
}

CsvWriter::CsvWriter(const std::string& path) : file_(path) {
  for (std::size_t c = 0; c < kColumns.size(); ++c) {
    if (c) buf_ += ',';
    buf_ += kColumns[c].name;
  }
  buf_ += '\n';
}

void CsvWriter::row(const State& s) {
  for (std::size_t c = 0; c < kColumns.size(); ++c) {
    if (c) buf_ += ',';
    append_number(buf_, kColumns[c].get(s));
  }
  buf_ += '\n';
  ++rows_;
  if (buf_.size() >= kFlushBytes) flush();
}

void CsvWriter::flush() {
  file_.write(buf_);
  buf_.clear();
}

void CsvWriter::finish() {
  flush();
  file_.prepare();
}

void CsvWriter::commit() {
  finish();
  file_.publish();
}

}  // namespace vservo
