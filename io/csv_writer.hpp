#pragma once
// The run trace as CSV: a header of column names, then one row per logged step; numbers in
// their shortest round-trip form. Columns and units: docs/scenario-schema.md#csv-columns.

#include <string>
#include <vector>

#include "io/atomic_file.hpp"
#include "sim/state.hpp"

namespace vservo {

struct Column {
  const char* name;
  const char* unit;
  const char* what;
  double (*get)(const State&);
};

// Every column, in file order.
const std::vector<Column>& csv_columns();

class CsvWriter {
 public:
  explicit CsvWriter(const std::string& path);  // header written at once, file still temporary
  void row(const State& s);
  void finish();  // flush to disk; still under the temporary name
  void commit();  // finish and rename to the final name
  long rows() const { return rows_; }
  AtomicFile& file() { return file_; }

 private:
  void flush();
  AtomicFile file_;
  std::string buf_;
  long rows_ = 0;
};

// Shortest decimal form of v that reads back to the same double.
void append_number(std::string& out, double v);

}  // namespace vservo
