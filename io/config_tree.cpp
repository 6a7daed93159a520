#include "io/config_tree.hpp"

#include "io/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <numeric>
#include <sstream>
#include <unordered_map>
#include <unordered_set>

namespace vservo::cfg {

Node::Node() = default;
Node::Node(const Node&) = default;
Node::Node(Node&&) noexcept = default;
Node& Node::operator=(const Node&) = default;
Node& Node::operator=(Node&&) noexcept = default;
Node::~Node() = default;

const Node* Node::find(std::string_view key) const {
  for (const auto& [k, v] : map)
    if (k == key) return &v;
  return nullptr;
}

Node* Node::find(std::string_view key) {
  return const_cast<Node*>(static_cast<const Node*>(this)->find(key));
}

std::string Node::where() const { return line > 0 ? file + ":" + std::to_string(line) : file; }

void fail(const Node& at, std::string_view path, std::string_view message) {
  std::string msg = at.where() + ": ";
  if (!path.empty()) msg.append(path).append(": ");
  msg.append(message);
  throw ConfigError(msg);
}

std::string printable(std::string_view text, std::size_t max) {
  const std::size_t kShown = max;
  std::string out;
  std::size_t i = 0;
  for (; i < text.size() && i < kShown; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c < 0x20 || c == 0x7f) {
      char esc[8];
      std::snprintf(esc, sizeof esc, "\\x%02x", c);
      out += esc;
    } else {
      out += static_cast<char>(c);
    }
  }
  if (i < text.size()) {
    while (!out.empty() && (static_cast<unsigned char>(out.back()) & 0xC0) == 0x80) out.pop_back();
    if (!out.empty() && static_cast<unsigned char>(out.back()) >= 0xC0) out.pop_back();
    out += "...";
  }
  return out;
}

std::string quote(std::string_view text) {
  std::string out(1, '\'');
  out += printable(text);
  out += '\'';
  return out;
}

namespace {

[[noreturn]] void fail_at(const std::string& origin, int line, std::string_view message) {
  Node at;
  at.file = origin;
  at.line = line;
  fail(at, "", message);
}

// YAML is UTF-8 text: the line of the first byte that is not (JSON output needs it too).
void check_utf8(std::string_view s, const std::string& origin) {
  int line = 1;
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c == '\n') ++line;
    std::size_t len = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
    bool ok = len > 0 && c != 0 && i + len <= s.size() && !(len == 2 && c < 0xC2);
    for (std::size_t k = 1; ok && k < len; ++k)
      ok = (static_cast<unsigned char>(s[i + k]) & 0xC0) == 0x80;
    if (!ok) {
      char what[64];
      std::snprintf(what, sizeof what, "not UTF-8 text (byte 0x%02x)", c);
      fail_at(origin, line, what);
    }
    i += len;
  }
}

// Where each document of a YAML stream starts; nothing else is kept.
struct DocumentStarts : YAML::EventHandler {
  std::vector<YAML::Mark> marks;
  void OnDocumentStart(const YAML::Mark& m) override { marks.push_back(m); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

class Converter {
 public:
  explicit Converter(const std::string& origin) : origin_(origin) {}

  Node operator()(const YAML::Node& y, int depth) {
    const int line = y.Mark().line + 1;
    if (depth > kLimits.depth)
      fail_at(origin_, line, "nested deeper than " + std::to_string(kLimits.depth) +
                                 " levels (the limit; a self-referencing alias?)");
    if (++values_ > kLimits.values)
      fail_at(origin_, line, "more than " + std::to_string(kLimits.values) +
                                 " values (the limit; aliases expanding?)");
    Node n;
    n.file = origin_;
    n.line = line;
    switch (y.Type()) {
      case YAML::NodeType::Scalar:
        n.kind = Node::Kind::scalar;
        n.scalar = y.Scalar();
        break;
      case YAML::NodeType::Sequence:
        n.kind = Node::Kind::sequence;
        for (const auto& item : y) n.seq.push_back((*this)(item, depth + 1));
        break;
      case YAML::NodeType::Map: {
        n.kind = Node::Kind::map;
        std::unordered_set<std::string> keys;
        for (const auto& kv : y) {
          Node key = (*this)(kv.first, depth + 1);
          if (key.kind != Node::Kind::scalar) fail(key, "", "a key must be a plain name");
          if (!keys.insert(key.scalar).second) fail(key, printable(key.scalar), "duplicate key");
          Node value = (*this)(kv.second, depth + 1);
          value.line = key.line;  // errors about a value name the line of its key
          n.map.emplace_back(std::move(key.scalar), std::move(value));
        }
        break;
      }
      default:
        n.kind = Node::Kind::null;
        break;
    }
    return n;
  }

 private:
  const std::string& origin_;
  std::size_t values_ = 0;
};

// Why a file cannot be read as input, or "" when it can; fills `text`.
std::string try_read(const std::filesystem::path& path, std::string& text) {
  // O_NONBLOCK: opening a FIFO must not wait for a writer.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) return "cannot open file (" + reason(errno) + ")";
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) return "cannot open file (" + reason(errno) + ")";
  if (S_ISDIR(st.st_mode)) return "is a directory, not a file";
  if (!S_ISREG(st.st_mode)) return "is not a regular file (a device, FIFO or socket)";
  const std::size_t limit = kLimits.file_bytes;
  const std::string too_big = "larger than " + std::to_string(limit >> 20) + " MiB (the limit)";
  if (static_cast<std::size_t>(st.st_size) > limit) return too_big;
  text.resize(limit + 1);
  std::size_t got = 0;
  while (got < text.size()) {
    const ssize_t n = ::read(fd, text.data() + got, text.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return "cannot read (" + reason(errno) + ")";
    if (n == 0) break;
    got += static_cast<std::size_t>(n);
  }
  if (got > limit) return too_big;
  text.resize(got);
  return "";
}

struct LoadContext {
  std::vector<std::string> stack;  // the files being included, outermost first
  int files = 0;
};

Node load_recursive(const std::filesystem::path& path, LoadContext& ctx, const Node* asked_by) {
  const std::string name = path.lexically_normal().string();
  // An include's failure to open names the include line too: the file alone does not say
  // who asked for it.
  const auto refuse = [&](const std::string& why) {
    if (asked_by) fail(*asked_by, "include", printable(name, 4096) + ": " + why);
    throw ConfigError(printable(name, 4096) + ": " + why);
  };
  if (std::find(ctx.stack.begin(), ctx.stack.end(), name) != ctx.stack.end())
    refuse("include cycle");
  if (++ctx.files > kLimits.include_files)
    refuse("more than " + std::to_string(kLimits.include_files) + " files included in all (the limit)");
  std::string text;
  if (const std::string why = try_read(path, text); !why.empty()) refuse(why);
  Node own = parse_text(text, name);
  if (own.kind == Node::Kind::null) own.kind = Node::Kind::map;
  if (own.kind != Node::Kind::map) fail(own, "", "a scenario file must be a map of keys");

  const auto it = std::find_if(own.map.begin(), own.map.end(),
                               [](const auto& kv) { return kv.first == "include"; });
  if (it == own.map.end()) return own;
  Node includes = std::move(it->second);
  own.map.erase(it);
  if (includes.kind == Node::Kind::scalar) {
    Node one = includes;
    includes.kind = Node::Kind::sequence;
    includes.seq = {one};
  }
  if (includes.kind != Node::Kind::sequence)
    fail(includes, "include", "expected a file name or a list of file names");

  ctx.stack.push_back(name);
  Node merged;
  merged.kind = Node::Kind::map;
  merged.file = name;
  merged.line = 1;
  for (const Node& inc : includes.seq) {
    if (inc.kind != Node::Kind::scalar) fail(inc, "include", "expected a file name");
    const std::filesystem::path target = path.parent_path() / inc.scalar;
    const std::string ext = target.extension().string();
    if (ext != ".yaml" && ext != ".yml")
      fail(inc, "include", quote(inc.scalar) + ": only .yaml or .yml scenario files can be included");
    if (static_cast<int>(ctx.stack.size()) >= kLimits.include_depth)
      fail(inc, "include", "files include each other deeper than " +
                               std::to_string(kLimits.include_depth) + " levels (the limit)");
    merge(merged, load_recursive(target, ctx, &inc));
  }
  ctx.stack.pop_back();
  merge(merged, own);
  return merged;
}

}  // namespace

std::string read_input_file(const std::filesystem::path& path) {
  std::string text;
  if (const std::string why = try_read(path, text); !why.empty())
    throw ConfigError(printable(path.string(), 4096) + ": " + why);
  return text;
}

Node parse_text(const std::string& text, const std::string& name) {
  const std::string origin = printable(name, 4096);  // a file name may hold a line break
  if (text.size() > kLimits.file_bytes)
    fail_at(origin, 0, "larger than " + std::to_string(kLimits.file_bytes >> 20) + " MiB (the limit)");
  check_utf8(text, origin);
  YAML::Node doc;
  try {
    // yaml-cpp 0.7's LoadAll never ends on some inputs ("!,": the parser makes no progress
    // after the first document); the events of at most two documents are asked for instead.
    std::istringstream in(text);
    YAML::Parser parser(in);
    DocumentStarts starts;
    for (int k = 0; k < 2 && parser.HandleNextDocument(starts); ++k) {
    }
    if (starts.marks.size() > 1) {
      const YAML::Mark& second = starts.marks[1];
      if (second.pos <= starts.marks[0].pos) fail_at(origin, second.line + 1, "malformed YAML");
      fail_at(origin, second.line + 1, "a second YAML document ('---'): a scenario is one document");
    }
    doc = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    fail_at(origin, e.mark.line + 1, "malformed YAML: " + printable(e.msg, 200));
  }
  try {
    return Converter(origin)(doc, 0);
  } catch (const YAML::Exception& e) {
    fail_at(origin, e.mark.line + 1, "malformed YAML: " + printable(e.msg, 200));
  }
}

Node load_file(const std::filesystem::path& path) {
  LoadContext ctx;
  return load_recursive(path, ctx, nullptr);
}

void merge(Node& base, const Node& over) {
  if (base.kind != Node::Kind::map || over.kind != Node::Kind::map) {
    base = over;
    return;
  }
  // Keys index into base.map: linear in the two maps' sizes.
  std::unordered_map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < base.map.size(); ++i) index.emplace(base.map[i].first, i);
  for (const auto& [key, value] : over.map) {
    if (const auto it = index.find(key); it != index.end()) {
      merge(base.map[it->second].second, value);
    } else {
      index.emplace(key, base.map.size());
      base.map.emplace_back(key, value);
    }
  }
}

namespace {
// A command-line value has no file line: it is named by its flag and text.
void mark_origin(Node& n, const std::string& origin) {
  n.file = origin;
  n.line = 0;
  for (auto& item : n.seq) mark_origin(item, origin);
  for (auto& [k, v] : n.map) mark_origin(v, origin);
}

bool all_digits(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}
}  // namespace

void apply_override(Node& root, const std::string& assignment, const std::string& flag) {
  Node at;
  at.file = flag + " " + printable(assignment);
  check_utf8(assignment, at.file);
  const std::string& origin = at.file;
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) fail(at, "", "expected key.path=value");
  const std::string path = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  if (text.find_first_not_of(" \t") == std::string::npos)
    fail(at, printable(path), "empty value (leave the --set out to keep the scenario's value)");
  Node value = parse_text(text, origin);
  mark_origin(value, origin);
  Node* cur = &root;
  std::size_t start = 0;
  for (int depth = 0;; ++depth) {
    if (depth >= kLimits.depth)
      fail(at, "", "a key path deeper than " + std::to_string(kLimits.depth) + " levels (the limit)");
    const auto dot = path.find('.', start);
    const std::string part = path.substr(start, dot == std::string::npos ? dot : dot - start);
    if (part.empty()) fail(at, printable(path), "empty key in the path");
    const bool last = dot == std::string::npos;
    Node* next = nullptr;
    if (all_digits(part) && cur->kind == Node::Kind::sequence) {
      std::size_t i = 0;
      const auto [p, ec] = std::from_chars(part.data(), part.data() + part.size(), i);
      if (ec != std::errc() || i >= cur->seq.size())
        fail(at, printable(path), "index " + printable(part) + " past the end of a list of " +
                                  std::to_string(cur->seq.size()));
      next = &cur->seq[i];
    } else {
      if (cur->kind != Node::Kind::map) {
        if (cur->kind != Node::Kind::null) fail(at, printable(path), quote(part) + " is inside a value");
        cur->kind = Node::Kind::map;
        cur->file = origin;
      }
      next = cur->find(part);
      if (!next) {
        Node fresh;
        fresh.file = origin;
        cur->map.emplace_back(part, std::move(fresh));
        next = &cur->map.back().second;
      }
    }
    if (last) {
      *next = value;
      return;
    }
    cur = next;
    start = dot + 1;
  }
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  std::iota(row.begin(), row.end(), std::size_t{0});
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] != b[j - 1] ? 1u : 0u)});
      diag = up;
    }
  }
  return row[b.size()];
}

}  // namespace vservo::cfg
