#include "io/sweep.hpp"

#include "sim/control/law.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cctype>
#include <cstring>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <new>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "io/atomic_file.hpp"
#include "io/csv_writer.hpp"
#include "io/metric_table.hpp"
#include "io/sidecar.hpp"
#include "io/version.hpp"
#include "sim/random.hpp"
#include "sim/simulation.hpp"

namespace vservo {

namespace {

[[noreturn]] void bad(const std::string& where, const std::string& msg) {
  throw cfg::ConfigError(where + ": " + msg);
}

bool split_assignment(const std::string& text, std::string& key, std::string& rest) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) return false;
  key = text.substr(0, eq);
  rest = text.substr(eq + 1);
  return true;
}

bool to_double(const std::string& s, double& v) {
  std::istringstream is(s);
  is >> v;
  return !is.fail() && is.eof() && std::isfinite(v);
}

std::string number_text(double v) {
  std::string s;
  append_number(s, v);
  return s;
}

// Splits `text` at the commas outside [...], {...} and quotes, each piece trimmed of spaces.
std::vector<std::string> split_values(const std::string& text, const std::string& where) {
  std::vector<std::string> parts(1);
  int depth = 0;
  char quote = 0;  // the open quote, if any
  bool escaped = false;
  char last = 0;  // the last character outside spaces: a quote opens only where a value starts
  for (char c : text) {
    if (quote) {
      if (escaped) escaped = false;
      else if (quote == '"' && c == '\\') escaped = true;
      else if (c == quote) quote = 0;  // YAML's '' inside '...' closes and reopens: the same
    } else if ((c == '"' || c == '\'') && (last == 0 || std::strchr("[{,:", last))) {
      quote = c;
    } else if (c == '[' || c == '{') {
      ++depth;
    } else if (c == ']' || c == '}') {
      if (--depth < 0) bad(where, std::string("'") + c + "' without its opening bracket");
    } else if (c == ',' && depth == 0) {
      parts.emplace_back();
      last = 0;
      continue;
    }
    parts.back() += c;
    if (c != ' ') last = c;
  }
  if (quote) bad(where, std::string("unclosed ") + quote + " in the values");
  if (depth > 0) bad(where, "unclosed bracket in the values");
  for (std::string& v : parts) {
    v.erase(0, v.find_first_not_of(' '));
    v.erase(v.find_last_not_of(' ') + 1);
    if (v.empty()) bad(where, "empty value in the axis");
  }
  return parts;
}

// "key.path=..." with a key path of letters, digits, '_', '-' and dots (a zip's next key).
bool starts_with_key(const std::string& piece) {
  const auto eq = piece.find('=');
  if (eq == std::string::npos || eq == 0) return false;
  const auto c0 = static_cast<unsigned char>(piece[0]);
  if (!std::isalpha(c0) && piece[0] != '_') return false;
  return std::all_of(piece.begin(), piece.begin() + static_cast<std::ptrdiff_t>(eq), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
  });
}

// A YAML node as one flow-style text for an override: [1, 2, 3], {a: 1}, "a b".
std::string flow_text(const cfg::Node& n) {
  const auto scalar = [](const std::string& v) {
    const bool plain = !v.empty() && std::all_of(v.begin(), v.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '+' || c == '-';
    });
    if (plain) return v;
    std::string q = "\"";
    for (char c : v) {
      if (c == '"' || c == '\\') q += '\\';
      q += c;
    }
    return q + '"';
  };
  switch (n.kind) {
    case cfg::Node::Kind::null: return "~";
    case cfg::Node::Kind::scalar: return scalar(n.scalar);
    case cfg::Node::Kind::sequence: {
      std::string s = "[";
      for (std::size_t i = 0; i < n.seq.size(); ++i) s += (i ? ", " : "") + flow_text(n.seq[i]);
      return s + "]";
    }
    case cfg::Node::Kind::map: {
      std::string s = "{";
      for (std::size_t i = 0; i < n.map.size(); ++i)
        s += (i ? ", " : "") + scalar(n.map[i].first) + ": " + flow_text(n.map[i].second);
      return s + "}";
    }
  }
  return "~";
}

std::vector<std::string> range_values(double start, double stop, double step,
                                      const std::string& where) {
  if (step == 0.0 || (stop - start) * step < 0.0)
    bad(where, "the step must be non-zero and lead from start to stop");
  const double n = (stop - start) / step;
  constexpr double kLandsOnStop = 1e-9;  // relative slack for the last value
  constexpr long kMaxValues = 1000000;
  if (!(n < static_cast<double>(kMaxValues))) bad(where, "more than a million values");
  const long count = static_cast<long>(std::floor(n + kLandsOnStop)) + 1;
  std::vector<std::string> out;
  for (long i = 0; i < count; ++i) {
    // 12 significant digits: 0.1 + 2 x 0.1 is 0.3 here, not 0.30000000000000004
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.12g", start + static_cast<double>(i) * step);
    out.push_back(number_text(std::stod(buf)));
  }
  return out;
}

// RFC 4180: a field holding a comma, a quote or a line break is quoted, its quotes doubled.
std::string csv_line(const std::vector<std::string>& fields) {
  std::string s;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (i) s += ',';
    const std::string& f = fields[i];
    if (f.find_first_of(",\"\r\n") == std::string::npos) {
      s += f;
      continue;
    }
    s += '"';
    for (char c : f) s += c == '"' ? std::string("\"\"") : std::string(1, c);
    s += '"';
  }
  s += '\n';
  return s;
}

std::string summary_row(const SweepRun& run, const RunResult& r, const std::vector<char>& metrics,
                        bool servo, bool skill, bool grasp) {
  std::vector<std::string> f;
  f.push_back(std::to_string(run.index));
  for (const auto& v : run.values) f.push_back(v);
  f.push_back(std::to_string(run.seed));
  for (std::size_t k = 0; k < metric_columns().size(); ++k) {
    if (!metrics[k]) continue;
    for (double v : metric_columns()[k].get(r)) f.push_back(std::isfinite(v) ? number_text(v) : "nan");
  }
  f.push_back(std::to_string(r.metrics.false_alarms));
  f.push_back(r.diverged ? "1" : "0");
  f.push_back(r.failed ? "1" : "0");
  f.push_back(std::to_string(r.steps));
  if (servo)
    for (const ServoColumn& c : servo_columns()) {
      const double v = c.get(r.metrics.servo);
      f.push_back(std::isfinite(v) ? number_text(v) : "nan");
    }
  if (skill)
    for (const SkillColumn& c : skill_columns()) {
      const double v = c.get(r.metrics.skill);
      f.push_back(std::isfinite(v) ? number_text(v) : "nan");
    }
  if (grasp)
    for (const GraspColumn& c : grasp_columns()) {
      if (c.text) {
        f.push_back(c.text(r.metrics.grasp));
        continue;
      }
      const double v = c.number(r.metrics.grasp);
      f.push_back(std::isfinite(v) ? number_text(v) : "nan");
    }
  return csv_line(f);
}

nlohmann::json manifest_json(const Sweep& sw) {
  const SweepSpec& sp = sw.spec();
  nlohmann::json axes = nlohmann::json::array();
  for (std::size_t i = 0; i < sp.axes.size(); ++i) {
    const SweepAxis& a = sp.axes[i];
    nlohmann::json ax = {{"key", a.key}, {"values", a.values}};
    if (a.zip && i > 0) ax["zip"] = true;  // with the axis before; plain sweeps' manifests unchanged
    axes.push_back(std::move(ax));
  }
  return {{"program", "vservo-sim"},
          {"version", kVersion},
          {"commit", git_commit()},
          {"scenario", sp.scenario},
          {"set", sp.sets},
          {"axes", axes},
          {"seeds", sp.seeds},
          {"base_seed", sw.base_seed()},
          {"total_runs", sw.total_runs()},
          {"parameters", sw.base_parameters()},
          {"shard", std::to_string(sp.shard) + "/" + std::to_string(sp.shards)},
          {"columns", sw.header()}};
}

std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) bad(p.string(), "cannot open file");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A sweep folder's manifest.json, as this program wrote it.
nlohmann::json parse_manifest(const std::filesystem::path& p) {
  nlohmann::json m = nlohmann::json::parse(cfg::read_input_file(p), nullptr, false);
  if (m.is_discarded() || !m.is_object() || m.value("program", "") != "vservo-sim")
    bad(p.string(), "not a vservo-sim sweep manifest (damaged or foreign): cannot use this folder");
  return m;
}

// Complete lines of a journal or summary (a trailing line without '\n' was cut by a kill).
std::vector<std::string> complete_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (true) {
    const auto nl = text.find('\n', start);
    if (nl == std::string::npos) break;
    lines.push_back(text.substr(start, nl - start + 1));
    start = nl + 1;
  }
  return lines;
}

// The run index that starts a summary row; `where` names the file and row for the error.
long run_id_of(const std::string& line, const std::string& where) {
  long id = -1;
  const char* end = line.data() + line.find(',');
  const auto [p, ec] = std::from_chars(line.data(), end, id);
  if (line.find(',') == std::string::npos || ec != std::errc() || p != end || id < 0)
    bad(where, "not a summary row (its first field is no run index): the file is damaged");
  return id;
}

// Writes header + rows sorted by run id, atomically.
void write_sorted(const std::filesystem::path& path, const std::string& header,
                  std::map<long, std::string> rows) {
  AtomicFile f(path);
  f.write(header);
  for (const auto& [id, line] : rows) f.write(line);
  f.commit();
}

class Journal {
 public:
  explicit Journal(const std::filesystem::path& p) {
    fd_ = ::open(p.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd_ < 0) throw OutputError(p.string() + ": cannot write (" + reason(errno) + ")");
    path_ = p;
  }
  ~Journal() {
    if (fd_ >= 0) ::close(fd_);
  }
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;
  // One write per line: rows of concurrent runs never interleave, a kill cuts at most one.
  void append(const std::string& line) {
    if (const int err = write_all(fd_, line); err != 0)
      throw OutputError(path_.string() + ": cannot write (" + reason(err) + ")");
  }

 private:
  int fd_ = -1;
  std::filesystem::path path_;
};

}  // namespace

SweepAxis parse_grid(const std::string& text) {
  SweepAxis a;
  a.flag = "--grid " + text;
  std::string rest;
  if (!split_assignment(text, a.key, rest)) bad(a.flag, "expected key.path=v1,v2,...");
  a.values = split_values(rest, a.flag);
  return a;
}

std::vector<SweepAxis> parse_zip(const std::string& text) {
  const std::string flag = "--zip " + text;
  std::vector<SweepAxis> axes;
  for (const std::string& piece : split_values(text, flag)) {
    if (starts_with_key(piece)) {
      SweepAxis a;
      a.flag = flag;
      a.zip = !axes.empty();
      std::string first;
      split_assignment(piece, a.key, first);
      first.erase(0, first.find_first_not_of(' '));
      if (first.empty()) bad(flag, "empty value in the axis");
      a.values.push_back(first);
      axes.push_back(std::move(a));
    } else if (axes.empty()) {
      bad(flag, "expected key.path=v1,v2,...,key.path=w1,w2,...");
    } else {
      axes.back().values.push_back(piece);
    }
  }
  return axes;
}

SweepAxis parse_range(const std::string& text) {
  SweepAxis a;
  a.flag = "--range " + text;
  std::string rest;
  if (!split_assignment(text, a.key, rest)) bad(a.flag, "expected key.path=start:stop:step");
  double v[3];
  std::size_t start = 0;
  for (int i = 0; i < 3; ++i) {
    const auto colon = rest.find(':', start);
    if ((i < 2) == (colon == std::string::npos))
      bad(a.flag, "expected key.path=start:stop:step");
    const std::string part = rest.substr(start, i < 2 ? colon - start : std::string::npos);
    if (!to_double(part, v[i])) bad(a.flag, "'" + part + "' is not a number");
    start = colon + 1;
  }
  a.values = range_values(v[0], v[1], v[2], a.flag);
  return a;
}

void parse_shard(const std::string& text, int& shard, int& shards) {
  const std::string where = "--shard " + text;
  const auto slash = text.find('/');
  try {
    if (slash == std::string::npos) throw std::invalid_argument("");
    std::size_t n1 = 0, n2 = 0;
    shard = std::stoi(text.substr(0, slash), &n1);
    shards = std::stoi(text.substr(slash + 1), &n2);
    if (n1 != slash || n2 != text.size() - slash - 1) throw std::invalid_argument("");
  } catch (const std::logic_error&) {
    bad(where, "expected K/N, e.g. 2/3");
  }
  if (shards < 1 || shard < 1 || shard > shards)
    bad(where, "shard K of N needs 1 <= K <= N, got " + text);
}

bool is_sweep_file(const std::filesystem::path& file) {
  const cfg::Node root = cfg::parse_text(cfg::read_input_file(file), file.string());
  return root.kind == cfg::Node::Kind::map &&
         (root.find("axes") != nullptr || root.find("scenario") != nullptr);
}

SweepSpec load_sweep_file(const std::filesystem::path& file) {
  const cfg::Node root = cfg::parse_text(cfg::read_input_file(file), file.string());
  SweepSpec sp;
  const auto need = [&](const cfg::Node& n, const std::string& path, cfg::Node::Kind k,
                        const char* what) {
    if (n.kind != k) cfg::fail(n, path, std::string("expected ") + what);
  };
  for (const auto& [key, value] : root.map) {
    if (key == "scenario") {
      need(value, key, cfg::Node::Kind::scalar, "a file name");
      sp.scenario = (file.parent_path() / value.scalar).lexically_normal().string();
    } else if (key == "set") {
      need(value, key, cfg::Node::Kind::sequence, "a list of key.path=value");
      for (const auto& s : value.seq) {
        need(s, key, cfg::Node::Kind::scalar, "key.path=value");
        sp.sets.push_back(s.scalar);
      }
    } else if (key == "seeds") {
      double v = 0;
      if (value.kind != cfg::Node::Kind::scalar || !to_double(value.scalar, v) || v < 1 ||
          v != std::floor(v) || v > static_cast<double>(kMaxSeeds))
        cfg::fail(value, key, "expected a whole number in [1, " + std::to_string(kMaxSeeds) + "]");
      sp.seeds = static_cast<long>(v);
    } else if (key == "axes") {
      need(value, key, cfg::Node::Kind::sequence, "a list of axes");
      // One axis: key, and values (YAML values, lists too) or range.
      const auto read_axis = [&](const cfg::Node& ax, const std::string& path) {
        need(ax, path, cfg::Node::Kind::map, "a map with key and values (or range), or zip");
        SweepAxis a;
        a.flag = ax.where();
        for (const auto& [k, v] : ax.map) {
          if (k == "key") {
            need(v, path + ".key", cfg::Node::Kind::scalar, "a key path");
            a.key = v.scalar;
          } else if (k == "values") {
            need(v, path + ".values", cfg::Node::Kind::sequence, "a list of values");
            for (const auto& item : v.seq) {
              if (item.kind == cfg::Node::Kind::null) cfg::fail(item, path + ".values", "an empty value");
              a.values.push_back(item.kind == cfg::Node::Kind::scalar ? item.scalar : flow_text(item));
            }
          } else if (k == "range") {
            double r[3];
            if (v.kind != cfg::Node::Kind::sequence || v.seq.size() != 3 ||
                !std::all_of(v.seq.begin(), v.seq.end(), [](const cfg::Node& n) {
                  double d;
                  return n.kind == cfg::Node::Kind::scalar && to_double(n.scalar, d);
                }))
              cfg::fail(v, path + ".range", "expected [start, stop, step]");
            for (int j = 0; j < 3; ++j) to_double(v.seq[static_cast<std::size_t>(j)].scalar, r[j]);
            a.values = range_values(r[0], r[1], r[2], v.where() + ": " + path + ".range");
          } else {
            cfg::fail(v, path + "." + k, "unknown key (valid here: key, values, range, zip)");
          }
        }
        if (a.key.empty()) cfg::fail(ax, path, "missing key");
        if (a.values.empty()) cfg::fail(ax, path, "empty axis");
        return a;
      };
      for (std::size_t i = 0; i < value.seq.size(); ++i) {
        const cfg::Node& ax = value.seq[i];
        const std::string path = "axes[" + std::to_string(i) + "]";
        const cfg::Node* zip = ax.kind == cfg::Node::Kind::map ? ax.find("zip") : nullptr;
        if (!zip) {
          sp.axes.push_back(read_axis(ax, path));
          continue;
        }
        // zip: axes that vary together, run k taking the k-th value of each.
        if (ax.map.size() != 1) cfg::fail(ax, path, "a zip entry holds only zip: [axes]");
        need(*zip, path + ".zip", cfg::Node::Kind::sequence, "a list of axes (key and values or range)");
        if (zip->seq.empty()) cfg::fail(*zip, path + ".zip", "empty: list the axes that vary together");
        for (std::size_t j = 0; j < zip->seq.size(); ++j) {
          SweepAxis a = read_axis(zip->seq[j], path + ".zip[" + std::to_string(j) + "]");
          a.zip = j > 0;
          sp.axes.push_back(std::move(a));
        }
      }
    } else {
      cfg::fail(value, key, "unknown key (valid here: scenario, set, axes, seeds)");
    }
  }
  if (sp.scenario.empty()) cfg::fail(root, "scenario", "missing: the scenario file to sweep");
  return sp;
}

std::uint64_t sweep_seed(std::uint64_t base, long k) {
  // 53 bits: a seed the loader takes back (`--set seed=S`) and any float64 reader keeps exact.
  return k == 0 ? base : stream_seed(base, static_cast<std::uint64_t>(k)) >> 11;
}

Sweep::Sweep(SweepSpec spec) : spec_(std::move(spec)) {
  if (spec_.seeds < 1 || spec_.seeds > kMaxSeeds)
    bad("--seeds " + std::to_string(spec_.seeds), "expected 1 to " + std::to_string(kMaxSeeds));
  root_ = cfg::load_file(spec_.scenario);
  for (const auto& s : spec_.sets) cfg::apply_override(root_, s);
  const Scenario base = decode_scenario(root_, spec_.scenario);
  base_seed_ = base.model.seed;
  dof_ = base.model.dof();
  servo_ = base.model.servo.camera >= 0;
  for (const MetricColumn& c : metric_columns()) metrics_.push_back(metric_fits(c, base.model));
  skill_ = base.model.skill.enabled;
  grasp_ = base.model.grasp.enabled && base.model.tracker && base.model.law && base.model.law->type() == "phases";
  base_parameters_ = base.resolved;
  for (std::size_t i = 0; i < spec_.axes.size(); ++i) {
    const SweepAxis& a = spec_.axes[i];
    if (a.values.empty()) bad(a.flag, "empty axis");
    for (const auto& v : a.values)
      if (v.find_first_of("\r\n") != std::string::npos) bad(a.flag, "a value holds a line break");
    for (std::size_t j = 0; j < i; ++j)
      if (spec_.axes[j].key == a.key) bad(a.flag, "'" + a.key + "' is already an axis (" + spec_.axes[j].flag + ")");
    if (i == 0 || !a.zip) {
      groups_.push_back(i);
      continue;
    }
    const SweepAxis& lead = spec_.axes[groups_.back()];
    const auto count = [](std::size_t n) { return std::to_string(n) + (n == 1 ? " value" : " values"); };
    if (a.values.size() != lead.values.size())
      bad(a.flag, "'" + a.key + "' has " + count(a.values.size()) + " but varies together (zip) with '" +
                      lead.key + "', which has " + count(lead.values.size()) +
                      ": give each key of a zip as many");
  }

  // The product in double first: it may be past any integer. A zip group is one factor.
  double total = static_cast<double>(spec_.seeds);
  for (std::size_t g : groups_) total *= static_cast<double>(spec_.axes[g].values.size());
  constexpr double kMaxRuns = 1e15;  // all shards
  if (total > kMaxRuns) bad("sweep " + spec_.scenario, "more than 10^15 runs in all");
  if (total / spec_.shards > static_cast<double>(kMaxShardRuns))
    bad("sweep " + spec_.scenario, "more than " + std::to_string(kMaxShardRuns) +
                                       " runs in one shard: split it with --shard K/N");
  total_ = static_cast<long>(total);
  for (long i = spec_.shard - 1; i < total_; i += spec_.shards) {
    SweepRun run;
    run.index = i;
    run.seed_index = i % spec_.seeds;
    long point = i / spec_.seeds;
    run.values.resize(spec_.axes.size());
    for (std::size_t g = groups_.size(); g-- > 0;) {
      const std::size_t end = g + 1 < groups_.size() ? groups_[g + 1] : spec_.axes.size();
      const long n = static_cast<long>(spec_.axes[groups_[g]].values.size());
      for (std::size_t a = groups_[g]; a < end; ++a)
        run.values[a] = spec_.axes[a].values[static_cast<std::size_t>(point % n)];
      point /= n;
    }
    run.seed = sweep_seed(base.model.seed, run.seed_index);
    runs_.push_back(std::move(run));
    // Decoded now: a bad value stops the sweep before it starts.
    if (scenario_of(runs_.size() - 1).model.dof() != dof_)
      bad("sweep " + spec_.scenario, "run " + std::to_string(i) +
                                         " has another joint count than the scenario: one summary "
                                         "needs one robot");
  }
}

Scenario Sweep::scenario_of(std::size_t i) const {
  const SweepRun& run = runs_[i];
  cfg::Node tree = root_;
  for (std::size_t a = 0; a < spec_.axes.size(); ++a) {
    const std::string& flag = spec_.axes[a].flag;
    const std::string word = flag.substr(0, flag.find(' '));
    cfg::apply_override(tree, spec_.axes[a].key + "=" + run.values[a],
                        word.rfind("--", 0) == 0 ? word : flag + ": axis");
  }
  // The run's seed through the loader, as a --set: the model and the resolved parameters (a
  // kept trace's sidecar) both get it.
  std::string seed = "seed=";
  seed += std::to_string(run.seed);
  cfg::apply_override(tree, seed, "sweep seed");
  return decode_scenario(tree, spec_.scenario);
}

std::vector<std::string> Sweep::header() const {
  std::vector<std::string> h{"run"};
  for (const auto& a : spec_.axes) h.push_back(a.key);
  h.push_back("seed");
  for (std::size_t k = 0; k < metric_columns().size(); ++k)
    if (metrics_[k])
      for (int i = 1; i <= dof_; ++i) h.push_back(std::string(metric_columns()[k].name) + std::to_string(i));
  h.push_back("false_alarms");
  h.push_back("diverged");
  h.push_back("failed");
  h.push_back("steps");
  if (servo_)
    for (const ServoColumn& c : servo_columns()) h.push_back(c.name);
  if (skill_)
    for (const SkillColumn& c : skill_columns()) h.push_back(c.name);
  if (grasp_)
    for (const GraspColumn& c : grasp_columns()) h.push_back(c.name);
  return h;
}

namespace {
// An address-space limit can refuse memory anywhere, also where C++ cannot throw (the JSON
// library's destructors allocate): a reserve held while the sweep runs is given back at the
// first refusal, so the allocation goes through; the sweep then hands out no more runs and ends
// with its rows journalled, once the runs in flight are done.
constexpr std::size_t kMemoryReserve = std::size_t{32} << 20;  // bytes
std::atomic<char*> g_reserve{nullptr};
std::atomic<bool> g_memory_low{false};

void give_back_reserve() {
  g_memory_low = true;
  if (char* r = g_reserve.exchange(nullptr)) {
    delete[] r;
    return;
  }
  std::set_new_handler(nullptr);  // nothing left: new throws std::bad_alloc
}

struct MemoryReserve {
  std::new_handler previous;
  MemoryReserve() {
    g_memory_low = false;
    // address space, not touched: a limit on it (ulimit -v) is what refuses memory here
    char* r = new (std::nothrow) char[kMemoryReserve];
    g_reserve = r;
    previous = std::set_new_handler(r ? give_back_reserve : nullptr);
  }
  ~MemoryReserve() {
    std::set_new_handler(previous);
    delete[] g_reserve.exchange(nullptr);
  }
  MemoryReserve(const MemoryReserve&) = delete;
  MemoryReserve& operator=(const MemoryReserve&) = delete;
};
}  // namespace

SweepOutcome run_sweep(const Sweep& sweep, const std::filesystem::path& dir, int jobs,
                       bool resume, const std::atomic<bool>* stop,
                       const std::function<void(const SweepProgress&)>& progress) {
  namespace fs = std::filesystem;
  const auto t0 = std::chrono::steady_clock::now();
  fs::create_directories(dir);
  const fs::path summary = dir / "summary.csv", journal = dir / "summary.csv.partial";
  const fs::path timing = dir / "timing.csv", timing_journal = dir / "timing.csv.partial";
  const fs::path manifest = dir / "manifest.json";
  const std::string header = csv_line(sweep.header());
  const std::string timing_header = "run,wall_time_s\n";
  const nlohmann::json man = manifest_json(sweep);

  const bool existing = fs::exists(manifest) || fs::exists(journal) || fs::exists(summary);
  if (existing && !resume)
    bad(dir.string(), "already holds a sweep: add --resume to continue it, or choose another --out");
  if (existing) {
    nlohmann::json old;
    old = parse_manifest(manifest);
    // The same sweep: everything but how the scenario's path was spelled.
    nlohmann::json a = old, b = man;
    a.erase("scenario");
    b.erase("scenario");
    if (a != b) bad(dir.string(), "holds a different sweep (manifest.json differs): cannot resume");
  } else {
    AtomicFile f(manifest);
    f.write(json_text(man));
    f.commit();
  }

  // Runs already done: the complete summary, or the journal's complete, unique rows.
  std::map<long, std::string> done, done_timing;
  const auto load_rows = [&](const fs::path& p, const std::string& head, std::map<long, std::string>& into) {
    if (!fs::exists(p)) return;
    const auto lines = complete_lines(read_text(p));
    if (lines.empty()) return;
    if (lines[0] != head) bad(p.string(), "header differs from this sweep's: cannot resume");
    for (std::size_t i = 1; i < lines.size(); ++i)
      into.emplace(run_id_of(lines[i], p.string() + ":" + std::to_string(i + 1)), lines[i]);
  };
  load_rows(fs::exists(summary) ? summary : journal, header, done);
  load_rows(fs::exists(timing) ? timing : timing_journal, timing_header, done_timing);
  // Rewrite the journals clean (no cut line, no duplicate), then append to them.
  write_sorted(journal, header, done);
  write_sorted(timing_journal, timing_header, done_timing);

  std::vector<std::size_t> pending;
  for (std::size_t i = 0; i < sweep.runs().size(); ++i)
    if (!done.count(sweep.runs()[i].index)) pending.push_back(i);

  SweepOutcome out;
  out.skipped = static_cast<long>(sweep.runs().size() - pending.size());
  Journal rows(journal), times(timing_journal);
  std::mutex mu;
  std::condition_variable cv;  // a run finished: the main thread reports without polling
  std::atomic<std::size_t> next{0};
  std::atomic<long> finished{0}, diverged{0}, steps{0};
  std::exception_ptr failure;

  const auto worker = [&]() {
    while (!(stop && *stop) && !g_memory_low) {
      const std::size_t k = next.fetch_add(1);
      if (k >= pending.size()) return;
      const std::size_t i = pending[k];
      const SweepRun& run = sweep.runs()[i];
      try {
        const Scenario sc = sweep.scenario_of(i);  // may be refused memory too
        const auto r0 = std::chrono::steady_clock::now();
        RunResult r;
        if (sweep.spec().keep_traces) {
          char name[32];
          std::snprintf(name, sizeof name, "run_%06ld.csv", run.index);
          const fs::path csv = dir / "traces" / name;
          TraceWriter w(csv.string(), trace_columns(sc), 0);  // the runs already fill the cores
          r = vservo::run(sc.model, sc.output.log_every, [&](const State& s) { w.row(s); });
          publish_run(w, sidecar_json(sc, r, csv.string(), w.rows()));
        } else {
          r = vservo::run(sc.model, sc.output.log_every, nullptr);
        }
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - r0).count();
        const std::string line = summary_row(run, r, sweep.metrics(), sweep.servo(), sweep.skill(), sweep.grasp());
        std::string tline = std::to_string(run.index) + ",";
        append_number(tline, wall);
        tline += '\n';
        {
          std::lock_guard<std::mutex> lock(mu);
          rows.append(line);
          times.append(tline);
        }
        diverged += r.diverged ? 1 : 0;
        steps += r.steps;
        ++finished;
        cv.notify_one();
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu);
        if (!failure) failure = std::current_exception();
        next = pending.size();  // stop handing out runs
        cv.notify_one();
        return;
      }
    }
  };

  int n = jobs > 0 ? jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  n = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(n), std::max<std::size_t>(1, pending.size())));
  const MemoryReserve reserve;
  // Whatever leaves this function (an allocation refused here too) first stops and joins the
  // workers: a joinable thread destroyed would abort the process.
  struct Pool {
    std::vector<std::thread> threads;
    std::atomic<std::size_t>& next;
    std::size_t end;
    ~Pool() {
      next = end;
      for (auto& t : threads)
        if (t.joinable()) t.join();
    }
  } pool{{}, next, pending.size()};
  // A process limit may refuse threads (EAGAIN) or the memory for their state (an address-space
  // limit): the sweep goes on with those it got, or on this one.
  try {
    pool.threads.reserve(static_cast<std::size_t>(n));
  } catch (const std::bad_alloc&) {
    n = 0;
  }
  for (int j = 0; j < n; ++j) {
    try {
      pool.threads.emplace_back(worker);
    } catch (const std::system_error&) {
      break;
    } catch (const std::bad_alloc&) {
      break;
    }
  }
  if (pool.threads.empty()) worker();
  const auto report = [&] {
    if (progress)
      progress({finished.load(), static_cast<long>(pending.size()),
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()});
  };
  {
    std::unique_lock<std::mutex> lock(mu);
    const auto all_done = [&] {
      return finished.load() >= static_cast<long>(pending.size()) || failure || (stop && *stop) || g_memory_low;
    };
    while (!all_done()) {
      cv.wait_for(lock, std::chrono::milliseconds(200), all_done);
      lock.unlock();
      report();
      lock.lock();
    }
  }
  for (auto& t : pool.threads) t.join();
  report();
  const auto out_of_memory = [&] {
    return OutputError(dir.string() + ": out of memory after " + std::to_string(finished.load()) +
                       " runs; their rows are kept in " + journal.filename().string() +
                       ": continue with --resume");
  };
  if (failure) {
    try {
      std::rethrow_exception(failure);
    } catch (const std::bad_alloc&) {
      throw out_of_memory();
    }
  }
  if (g_memory_low && finished.load() < static_cast<long>(pending.size())) throw out_of_memory();

  out.ran = finished.load();
  out.diverged = diverged.load();
  out.steps = steps.load();
  out.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (out.ran + out.skipped == static_cast<long>(sweep.runs().size())) {
    // Complete: the sorted summary appears under its final name, the journals go.
    std::map<long, std::string> all, all_timing;
    load_rows(journal, header, all);
    load_rows(timing_journal, timing_header, all_timing);
    write_sorted(summary, header, all);
    write_sorted(timing, timing_header, all_timing);
    fs::remove(journal);
    fs::remove(timing_journal);
  }
  return out;
}

long merge_sweeps(const std::vector<std::filesystem::path>& dirs, const std::filesystem::path& out) {
  namespace fs = std::filesystem;
  if (dirs.empty()) bad("merge", "no folders given");
  nlohmann::json first;
  std::vector<bool> shard_seen;
  std::map<long, std::string> rows, timing_rows;
  std::string header;
  long total = 0;
  std::error_code ec;
  for (const auto& d : dirs)
    if (fs::weakly_canonical(d, ec) == fs::weakly_canonical(out, ec))
      bad(out.string(), "is one of the folders being merged: choose another --out");
  std::string scenario_path;
  for (const auto& d : dirs) {
    const fs::path mp = d / "manifest.json", sp = d / "summary.csv";
    if (!fs::exists(mp)) bad(mp.string(), "missing: not a sweep folder");
    if (!fs::exists(sp)) bad(sp.string(), "missing: that shard has not finished (run it with --resume)");
    nlohmann::json m = parse_manifest(mp);
    std::string shard;
    try {
      shard = m.value("shard", "1/1");
      if (first.is_null()) total = m.value("total_runs", 0L);
    } catch (const nlohmann::json::exception&) {
      bad(mp.string(), "not a vservo-sim sweep manifest (damaged): shard or total_runs unreadable");
    }
    int k = 0, n = 0;
    parse_shard(shard, k, n);
    m.erase("shard");
    if (scenario_path.empty()) scenario_path = m.value("scenario", "");
    m.erase("scenario");
    if (first.is_null()) {
      first = m;
      shard_seen.assign(static_cast<std::size_t>(n), false);
    } else if (m != first) {
      bad(mp.string(), "belongs to a different sweep than " + (dirs[0] / "manifest.json").string());
    }
    if (static_cast<std::size_t>(n) != shard_seen.size()) bad(mp.string(), "shard count differs");
    if (shard_seen[static_cast<std::size_t>(k - 1)]) bad(mp.string(), "shard " + shard + " given twice");
    shard_seen[static_cast<std::size_t>(k - 1)] = true;
    const auto lines = complete_lines(read_text(sp));
    if (lines.empty()) bad(sp.string(), "empty");
    if (header.empty()) header = lines[0];
    if (lines[0] != header) bad(sp.string(), "header differs");
    for (std::size_t i = 1; i < lines.size(); ++i) {
      const std::string where = sp.string() + ":" + std::to_string(i + 1);
      const long id = run_id_of(lines[i], where);
      if (!rows.emplace(id, lines[i]).second) bad(where, "run " + std::to_string(id) + " appears twice");
    }
    const fs::path tp = d / "timing.csv";
    if (fs::exists(tp)) {
      const auto tl = complete_lines(read_text(tp));
      for (std::size_t i = 1; i < tl.size(); ++i)
        timing_rows.emplace(run_id_of(tl[i], tp.string() + ":" + std::to_string(i + 1)), tl[i]);
    }
  }
  for (std::size_t k = 0; k < shard_seen.size(); ++k)
    if (!shard_seen[k])
      bad("merge", "shard " + std::to_string(k + 1) + "/" + std::to_string(shard_seen.size()) +
                       " is missing");
  if (static_cast<long>(rows.size()) != total)
    bad("merge", std::to_string(rows.size()) + " runs found, the sweep has " + std::to_string(total));
  fs::create_directories(out);
  nlohmann::json m = first;
  m["scenario"] = scenario_path;
  m["shard"] = "1/1";
  AtomicFile mf(out / "manifest.json");
  mf.write(json_text(m));
  mf.commit();
  write_sorted(out / "summary.csv", header, rows);
  write_sorted(out / "timing.csv", "run,wall_time_s\n", timing_rows);
  return static_cast<long>(rows.size());
}

}  // namespace vservo
