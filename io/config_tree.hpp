#pragma once
// A YAML document as a plain tree that remembers, for every node, the file and line it came
// from, so that any later error can name them. Includes and --set overrides merge into it.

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

struct Node {
  enum class Kind { null, scalar, sequence, map };
  Kind kind = Kind::null;
  std::string scalar;
  std::vector<Node> seq;
  std::vector<std::pair<std::string, Node>> map;  // in file order
  std::string file;  // where it was written: a path, or "--set ..." for an override
  int line = 0;      // 1-based; 0 when there is no line

  const Node* find(std::string_view key) const;
  Node* find(std::string_view key);
  std::string where() const;  // "FILE:LINE" (or "FILE")
};

// "FILE:LINE: PATH: message"
[[noreturn]] void fail(const Node& at, std::string_view path, std::string_view message);

// Parses one YAML text; `origin` names it in errors.
Node parse_text(const std::string& text, const std::string& origin);

// Reads a file and everything it includes ("include: FILE" or a list of files, relative to the
// including file): included files give defaults, the including file's own keys win.
Node load_file(const std::filesystem::path& path);

// Deep merge: maps merge key by key, anything else in `over` replaces `base`.
void merge(Node& base, const Node& over);

// Applies "key.path=value" (value parsed as YAML; numeric path parts index sequences).
// Errors about it name `flag assignment` (e.g. "--set key=value") instead of a file and line.
void apply_override(Node& root, const std::string& assignment, const std::string& flag = "--set");

// Levenshtein distance, for "did you mean" suggestions.
std::size_t edit_distance(std::string_view a, std::string_view b);

}  // namespace vservo::cfg
