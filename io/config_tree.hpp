#pragma once
// A YAML document as a plain tree that remembers, for every node, the file and line it came
// from, so that any later error can name them. Includes and --set overrides merge into it.
// Safe on any input: files, nesting, alias expansion and includes are bounded (kLimits), and
// every failure is a ConfigError with one line.

#include <cstddef>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace vservo::cfg {

// Bad input: the message is one line, "FILE:LINE: KEY.PATH: what is wrong".
struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// What the loader accepts at most (docs/scenario-schema.md, "Limits").
struct Limits {
  std::size_t file_bytes = 1 << 20;  // a scenario, include or sweep file
  int depth = 32;                    // nesting of maps and lists
  std::size_t values = 100000;       // nodes of one document once its aliases are expanded
  int include_depth = 16;            // files including files
  int include_files = 64;            // files read for one scenario
};
inline constexpr Limits kLimits{};

struct Node {
  enum class Kind { null, scalar, sequence, map };
  Kind kind = Kind::null;
  std::string scalar;
  std::vector<Node> seq;
  std::vector<std::pair<std::string, Node>> map;  // in file order
  std::string file;  // where it was written: a path, or "--set ..." for an override
  int line = 0;      // 1-based; 0 when there is no line

  // Declared here, defaulted in the .cpp: Clang needs Node complete before pair<string, Node>
  // is instantiated.
  Node();
  Node(const Node&);
  Node(Node&&) noexcept;
  Node& operator=(const Node&);
  Node& operator=(Node&&) noexcept;
  ~Node();

  const Node* find(std::string_view key) const;
  Node* find(std::string_view key);
  std::string where() const;  // "FILE:LINE" (or "FILE")
};

// "FILE:LINE: PATH: message"
[[noreturn]] void fail(const Node& at, std::string_view path, std::string_view message);

// A user's text as errors show it: control characters escaped, cut at 60 bytes; quote() adds
// quotes around it.
std::string printable(std::string_view text, std::size_t max = 60);
std::string quote(std::string_view text);

// The bytes of a regular file of at most kLimits.file_bytes; anything else (a directory, a
// FIFO, a device, a missing or larger file) throws ConfigError naming `path`.
std::string read_input_file(const std::filesystem::path& path);

// Parses one YAML text holding a single document; `origin` names it in errors.
Node parse_text(const std::string& text, const std::string& origin);

// Reads a file and everything it includes ("include: FILE" or a list of files, relative to the
// including file, .yaml or .yml only): included files give defaults, the including file's own
// keys win.
Node load_file(const std::filesystem::path& path);

// Deep merge: maps merge key by key, anything else in `over` replaces `base`.
void merge(Node& base, const Node& over);

// Applies "key.path=value" (value parsed as YAML; numeric path parts index sequences).
// Errors about it name `flag assignment` (e.g. "--set key=value") instead of a file and line.
void apply_override(Node& root, const std::string& assignment, const std::string& flag = "--set");

// Levenshtein distance, for "did you mean" suggestions.
std::size_t edit_distance(std::string_view a, std::string_view b);

}  // namespace vservo::cfg
