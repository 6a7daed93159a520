#include "io/config_tree.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <fstream>
#include <numeric>
#include <sstream>

namespace vservo::cfg {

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

namespace {

Node convert(const YAML::Node& y, const std::string& origin) {
  Node n;
  n.file = origin;
  n.line = y.Mark().line + 1;
  switch (y.Type()) {
    case YAML::NodeType::Scalar:
      n.kind = Node::Kind::scalar;
      n.scalar = y.Scalar();
      break;
    case YAML::NodeType::Sequence:
      n.kind = Node::Kind::sequence;
      for (const auto& item : y) n.seq.push_back(convert(item, origin));
      break;
    case YAML::NodeType::Map:
      n.kind = Node::Kind::map;
      for (const auto& kv : y) {
        Node key = convert(kv.first, origin);
        if (key.kind != Node::Kind::scalar) fail(key, "", "a key must be a plain name");
        if (n.find(key.scalar)) fail(key, key.scalar, "duplicate key");
        Node value = convert(kv.second, origin);
        value.line = key.line;  // errors about a value name the line of its key
        n.map.emplace_back(key.scalar, std::move(value));
      }
      break;
    default:
      n.kind = Node::Kind::null;
      break;
  }
  return n;
}

Node load_recursive(const std::filesystem::path& path, std::vector<std::string>& stack) {
  const std::string name = path.lexically_normal().string();
  if (std::find(stack.begin(), stack.end(), name) != stack.end())
    throw ConfigError(name + ": include cycle");
  std::ifstream in(path);
  if (!in) throw ConfigError(name + ": cannot open file");
  std::stringstream text;
  text << in.rdbuf();
  Node own = parse_text(text.str(), name);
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

  stack.push_back(name);
  Node merged;
  merged.kind = Node::Kind::map;
  merged.file = name;
  merged.line = 1;
  for (const Node& inc : includes.seq) {
    if (inc.kind != Node::Kind::scalar) fail(inc, "include", "expected a file name");
    const std::filesystem::path target = path.parent_path() / inc.scalar;
    try {
      merge(merged, load_recursive(target, stack));
    } catch (const ConfigError& e) {
      // Name the include line as well: the missing file alone does not say who asked for it.
      if (!std::filesystem::exists(target)) fail(inc, "include", "cannot open " + target.string());
      throw;
    }
  }
  stack.pop_back();
  merge(merged, own);
  return merged;
}

}  // namespace

Node parse_text(const std::string& text, const std::string& origin) {
  try {
    return convert(YAML::Load(text), origin);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(origin + ":" + std::to_string(e.mark.line + 1) + ": malformed YAML: " +
                      e.msg);
  }
}

Node load_file(const std::filesystem::path& path) {
  std::vector<std::string> stack;
  return load_recursive(path, stack);
}

void merge(Node& base, const Node& over) {
  if (base.kind != Node::Kind::map || over.kind != Node::Kind::map) {
    base = over;
    return;
  }
  for (const auto& [key, value] : over.map) {
    if (Node* existing = base.find(key))
      merge(*existing, value);
    else
      base.map.emplace_back(key, value);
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
}  // namespace

void apply_override(Node& root, const std::string& assignment, const std::string& flag) {
  const std::string origin = flag + " " + assignment;
  const auto eq = assignment.find('=');
  Node at;
  at.file = origin;
  if (eq == std::string::npos || eq == 0) fail(at, "", "expected key.path=value");
  const std::string path = assignment.substr(0, eq);
  Node value = parse_text(assignment.substr(eq + 1), origin);
  mark_origin(value, origin);
  Node* cur = &root;
  std::size_t start = 0;
  while (true) {
    const auto dot = path.find('.', start);
    const std::string part = path.substr(start, dot == std::string::npos ? dot : dot - start);
    if (part.empty()) fail(at, path, "empty key in the path");
    const bool last = dot == std::string::npos;
    const bool index = std::all_of(part.begin(), part.end(), ::isdigit);
    Node* next = nullptr;
    if (index && cur->kind == Node::Kind::sequence) {
      const std::size_t i = std::stoul(part);
      if (i >= cur->seq.size())
        fail(at, path, "index " + part + " past the end of a list of " +
                           std::to_string(cur->seq.size()));
      next = &cur->seq[i];
    } else {
      if (cur->kind != Node::Kind::map) {
        if (cur->kind != Node::Kind::null) fail(at, path, "'" + part + "' is inside a value");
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
