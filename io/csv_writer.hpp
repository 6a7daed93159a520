#pragma once
// The run trace's columns, and their CSV text: a header of column names, then one row per
// logged step, numbers in their shortest round-trip form. Columns, units and groups:
// docs/scenario-schema.md#csv-columns.

#include <cstddef>
#include <string>
#include <vector>

#include "sim/state.hpp"

namespace vservo {

struct Column {
  std::string name;  // per-joint columns end in the joint's number, 1 .. dof
  std::string unit;
  const char* what;
  double (*get)(const State&, int joint);
  int joint;
  const char* group;  // "state", "errors", ...: a name output.columns may give
  std::string stem;   // a per-joint column's name without its number ("q" for q2), else empty
  bool fits = true;   // produced by this run's robot, cameras, law and faults: in the default trace
};

// The unit of a joint's quantity: a revolute joint's rad-based, a prismatic joint's m-based.
enum class JointQuantity { position, velocity, acceleration, force };
const char* joint_unit(JointKind k, JointQuantity q);

// What a run's components must produce for a column or a metric to be in its default trace or
// the sweep summary: a joint reference followed (q_des, e, e_true), dynamics (torques,
// accelerations), joints measured from camera images (q_img, the source switch, the detector's
// residual), sensor faults.
enum class Needs { nothing, reference, dynamics, image_joints, faults };
bool produces(const Model& m, Needs n);

// Every column of a run of the model, in file order.
std::vector<Column> csv_columns(const Model& m);
// Those of the default model (the thesis SCARA): what `vservo-sim columns` lists.
const std::vector<Column>& csv_columns();

// The names output.columns takes besides columns: "all" and each column's group.
const std::vector<std::string>& column_groups();

// The columns `names` asks for, in the order asked (a group, a per-joint stem or a '*' / '?'
// pattern in file order), each once, `t` always first; for an empty list the run's default
// trace, the columns that fit it ("all": every column).
// A name that is no group and matches nothing gives an empty result and its index in `unknown`.
std::vector<Column> select_columns(const std::vector<Column>& all, const std::vector<std::string>& names,
                                   std::size_t* unknown = nullptr);

// Shortest decimal form of v that reads back to the same double (whole numbers as integers):
// at most kNumberChars characters written at `out`; returns their end.
constexpr std::size_t kNumberChars = 24;
char* format_number(char* out, double v);
void append_number(std::string& out, double v);

// The header line, and rows (row-major, `cols` values each) as CSV lines written at `out`,
// which must hold csv_rows_bound(rows, cols) characters (more than may be written: the copies
// are of whole number buffers); returns the characters written.
std::string csv_header(const std::vector<Column>& cols);
inline std::size_t csv_rows_bound(long rows, std::size_t cols) {
  return static_cast<std::size_t>(rows) * cols * (kNumberChars + 1) + kNumberChars;
}
std::size_t csv_rows(const double* values, long rows, std::size_t cols, char* out);

}  // namespace vservo
