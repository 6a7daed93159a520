#pragma once
// Parameter sweeps and Monte Carlo studies: the Cartesian product of axes times N seeds, run
// in parallel threads, one summary row per run. Interruptible and resumable (rows are
// journalled as runs finish), shardable (run K of N disjoint slices, then merge).

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "io/config_tree.hpp"
#include "io/scenario.hpp"

namespace vservo {

struct SweepAxis {
  std::string key;                  // scenario key path, as for --set
  std::vector<std::string> values;  // YAML texts, in order (a scalar or a flow list: "[1, 2]")
  std::string flag;                 // how the user gave it ("--grid", "--range", a file:line)
  bool zip = false;                 // varies together with the axis before it (same count)
};

inline constexpr long kMaxSeeds = 1'000'000'000;        // per grid point
inline constexpr long kMaxShardRuns = 10'000'000;       // runs one invocation lists

struct SweepSpec {
  std::string scenario;               // scenario file
  std::vector<std::string> sets;      // base overrides, applied before the axes
  std::vector<SweepAxis> axes;        // the last group of zipped axes varies fastest
  long seeds = 1;                     // seeds per grid point
  int shard = 1, shards = 1;          // run only the runs with index % shards == shard - 1
  bool keep_traces = false;           // write one CSV per run under DIR/traces/
};

// "key=v1,v2,..." => axis; a bad spec throws cfg::ConfigError naming the flag. Commas inside
// [...], {...} or quotes do not split values: "controller.kp=[1,2,3],[4,5,6]" has two.
SweepAxis parse_grid(const std::string& text);
// "key1=v1,v2,...,key2=w1,w2,..." => axes that vary together (zip: run i takes the i-th value
// of each): a value of the form key.path=... starts the next key (quote a value holding '=').
std::vector<SweepAxis> parse_zip(const std::string& text);
// "key=start:stop:step" => axis (stop included when a step lands on it)
SweepAxis parse_range(const std::string& text);
// "K/N" with 1 <= K <= N
void parse_shard(const std::string& text, int& shard, int& shards);
// A sweep file: scenario (relative to the file), set, axes (key + values or range, or zip: a
// list of those), seeds.
SweepSpec load_sweep_file(const std::filesystem::path& file);
// Whether a YAML file is a sweep file (has top-level `axes`) rather than a scenario.
bool is_sweep_file(const std::filesystem::path& file);

// One run of the sweep: its index, its grid point, its seed.
struct SweepRun {
  long index = 0;
  std::vector<std::string> values;  // one per axis
  std::uint64_t seed = 0;
  long seed_index = 0;
};

// Seed of the k-th seed of every grid point: the scenario's own seed for k = 0, then derived
// from it. Every grid point gets the same seeds (common random numbers).
std::uint64_t sweep_seed(std::uint64_t base, long k);

class Sweep {
 public:
  // Loads the scenario and decodes every run of this shard: any bad key or value is reported
  // here, before a run starts.
  explicit Sweep(SweepSpec spec);

  const SweepSpec& spec() const { return spec_; }
  long total_runs() const { return total_; }           // all shards
  const std::vector<SweepRun>& runs() const { return runs_; }  // this shard's
  // The i-th run of this shard, decoded (on demand: a sweep holds one tree, not every run).
  Scenario scenario_of(std::size_t i) const;
  std::uint64_t base_seed() const { return base_seed_; }
  const nlohmann::json& base_parameters() const { return base_parameters_; }

  // The summary header, and the row of one finished run.
  std::vector<std::string> header() const;
  bool servo() const { return servo_; }
  const std::vector<char>& metrics() const { return metrics_; }
  bool skill() const { return skill_; }
  bool grasp() const { return grasp_; }
  // The axes' groups (a plain axis alone, zipped axes together): the first axis of each.
  const std::vector<std::size_t>& groups() const { return groups_; }

 private:
  SweepSpec spec_;
  long total_ = 0;
  std::uint64_t base_seed_ = 0;
  int dof_ = 0;  // the base scenario's joints: the summary's metric columns per joint
  std::vector<char> metrics_;  // per metric_columns() entry: in the summary (metric_fits)
  bool servo_ = false;  // a visual-servo law: the summary has the servo metrics' columns too
  bool skill_ = false;  // a stereo-skill law: the summary has the skill metrics' columns too
  bool grasp_ = false;  // a phased grasp: the summary has the grasp metrics' columns too
  nlohmann::json base_parameters_;
  std::vector<SweepRun> runs_;
  std::vector<std::size_t> groups_;
  cfg::Node root_;  // the scenario with its includes and the sweep's --set
};

struct SweepProgress {
  long done = 0, total = 0;  // runs of this invocation
  double elapsed = 0;        // s
};

struct SweepOutcome {
  long ran = 0, skipped = 0, diverged = 0;
  double wall = 0;           // s
  long steps = 0;            // steps integrated by this invocation
};

// Runs the sweep into `dir` with `jobs` threads (0: all cores). With `resume`, runs already in
// the journal are skipped. `progress` is called from the main thread about every 200 ms.
// `stop`, when set (e.g. by a signal), ends the sweep after the runs in flight.
SweepOutcome run_sweep(const Sweep& sweep, const std::filesystem::path& dir, int jobs,
                       bool resume, const std::atomic<bool>* stop,
                       const std::function<void(const SweepProgress&)>& progress);

// Combines the summaries of shard folders into `out`: identical to a single-machine sweep.
// Throws cfg::ConfigError when the shards disagree or a run is missing or duplicated.
long merge_sweeps(const std::vector<std::filesystem::path>& dirs, const std::filesystem::path& out);

}  // namespace vservo
