// vservo-sim: the command line. Parses arguments, calls the library, prints.

#include <CLI/CLI.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <optional>
#include <thread>
#include <unistd.h>
#include <string>
#include <vector>

#include "io/atomic_file.hpp"
#include "io/trace_writer.hpp"
#include "io/metric_table.hpp"
#include "io/scenario.hpp"
#include "io/sidecar.hpp"
#include "io/sweep.hpp"
#include "io/video.hpp"
#include "io/version.hpp"
#include "sim/simulation.hpp"

namespace {

// The exit codes (README, --help).
constexpr int kExitCannotWrite = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitDiverged = 3;
constexpr int kExitModelFailure = 4;
constexpr int kExitInterrupted = 130;
constexpr const char* kExitCodes =
    "Exit codes: 0 done; 1 cannot write an output (or another failure of the machine); "
    "2 bad input (a scenario, a sweep file or the command line); 3 the simulation diverged "
    "(the rows before are kept); 4 the modelled system failed at run time, e.g. a mark lost "
    "from the image (the rows before are kept); 130 interrupted (nothing left behind).";

// Errors are one line: a user's text never breaks it.
std::string one_line(std::string_view s) {
  std::string out;
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\n') {
      out += "; ";
    } else if (u < 0x20 || u == 0x7f) {
      char esc[8];
      std::snprintf(esc, sizeof esc, "\\x%02x", u);
      out += esc;
    } else {
      out += c;
    }
  }
  while (!out.empty() && (out.back() == ' ' || out.back() == ';')) out.pop_back();
  return out;
}

int error(int code, std::string_view what) {
  std::fprintf(stderr, "vservo-sim: error: %s\n", one_line(what).c_str());
  return code;
}

// Ctrl-C / kill: stop at the next logged row; the temporary output files are removed.
std::atomic<bool> g_interrupted{false};
extern "C" void on_signal(int) { g_interrupted = true; }
struct Interrupted {};

const char* integrator_name(vservo::Integrator i) {
  switch (i) {
    case vservo::Integrator::semi_implicit_euler: return "semi-implicit Euler";
    case vservo::Integrator::explicit_euler: return "explicit Euler";
    case vservo::Integrator::rk4: return "RK4";
  }
  return "?";
}

// `none` stands for a NaN entry ("n/a" where the run never reached what the row measures).
void print_row(const char* label, const std::string& unit, const vservo::JointVec& v,
               const char* none = nullptr) {
  std::printf("  %-26s", label);
  for (double x : v) {
    if (none && std::isnan(x))
      std::printf(" %12s", none);
    else
      std::printf(" %12.6g", x);
  }
  std::printf("   %s\n", unit.c_str());
}

void print_summary(const vservo::Scenario& sc, const vservo::RunResult& r, double wall,
                   const std::string& csv, long rows) {
  const vservo::Model& m = sc.model;
  std::printf("%s (%s, seed %llu)\n", m.name.c_str(), sc.source.c_str(),
              static_cast<unsigned long long>(sc.model.seed));
  std::printf("  %ld steps of %g s (%s), %g s simulated; wall %.3f s, %.3g steps/s\n", r.steps,
              m.sim.dt, integrator_name(m.sim.integrator),
              static_cast<double>(r.steps) * m.sim.dt, wall,
              wall > 0 ? static_cast<double>(r.steps) / wall : 0.0);
  const bool servo = m.servo.camera >= 0;
  if (servo) {
    const vservo::ServoMetrics& sm = r.metrics.servo;
    std::printf("  visual servo: %s\n", vservo::servo_outcome(r).c_str());
    std::printf("  %-26s %12.6g  (initial %.6g)\n", "|e| final", sm.e_norm_final, sm.e_norm_initial);
    std::printf("  %-26s %12.6g px (all points)\n", "image path", sm.image_path);
    std::printf("  %-26s %12.6g m (relative to the target)\n", "camera path", sm.camera_path);
    std::printf("  %-26s %12.6g px%s\n", "least margin to border", sm.min_margin,
                sm.min_margin < 0 ? " (a point left the image)" : "");
    std::printf("  %-26s %12.6g m, %.6g rad (true camera against the goal)\n", "final pose error",
                sm.position_error(), sm.rotation_error());
  }
  const bool skill = m.skill.enabled;
  if (skill) {
    const vservo::SkillMetrics& k = r.metrics.skill;
    std::printf("  stereo skills: %s\n", vservo::skill_outcome(r).c_str());
    std::printf("  %-26s %12.6g  (initial %.6g)\n", "|e| final", k.e_norm_final, k.e_norm_initial);
    std::printf("  %-26s %12.6g m (largest primitive, true scene)\n", "task error", k.task_error());
    if (k.point_to_point >= 0)
      std::printf("  %-26s %12.6g m lateral, %.6g m in depth\n", "point-to-point error", k.lateral_error(),
                  k.depth_error());
    std::printf("  %-26s %12.6g (fraction of the initial task error)\n", "overshoot", k.overshoot);
    std::printf("  %-26s %12.6g m\n", "tool path", k.tool_path);
  }
  const bool grasp = m.grasp.enabled && r.metrics.grasp.enabled;
  if (grasp) {
    const vservo::GraspMetrics& g = r.metrics.grasp;
    std::printf("  grasp: %s\n", vservo::grasp_outcome(r).c_str());
    std::printf("  %-26s %12.6g px (tracked against true centre, when the tracking ended)\n", "2-D error", g.error_2d);
    std::printf("  %-26s %12.6g cm (TCP at the approach's end against the target)\n", "3-D error", 100.0 * g.error_3d);
    std::printf("  %-26s %12.6g cm (initial %.6g cm; change of the estimate %.6g cm)\n", "estimate error",
                100.0 * g.est_error_final, 100.0 * g.est_error_initial, 100.0 * g.delta_est);
    std::printf("  %-26s %12.6g cm (start to where the hand closed)\n", "distance", 100.0 * g.distance);
    std::printf("  %-26s %12.6g N, penetration %.6g mm\n", "contact force, peak", g.force_max, 1000.0 * g.penetration_max);
  }
  if ((servo || skill || grasp) && m.arm->kinematic()) {  // no actuators: no joint table
    if (!csv.empty()) std::printf("  wrote %s (%ld rows) and its .json sidecar\n", csv.c_str(), rows);
    return;
  }
  std::printf("  %-26s", "");
  for (int i = 1; i <= m.dof(); ++i) std::printf("      joint %d", i);
  std::printf("\n");
  using Shown = vservo::MetricColumn::Shown;
  for (const vservo::MetricColumn& c : vservo::metric_columns()) {
    if (c.shown == Shown::never || (c.shown == Shown::torque_limited && !m.limits.torque_enabled))
      continue;
    // a visual-servo run has no joint reference: only the actuators' rows mean something
    if ((servo || skill) && c.quantity != vservo::MetricColumn::Quantity::torque && std::string_view(c.name) != "saturated_time")
      continue;
    char label[64];
    std::snprintf(label, sizeof label, c.label, m.metrics.transient);
    const vservo::JointVec v = c.get(r);
    std::string unit = vservo::metric_unit(c, m);
    const bool none = c.after_transient && v.hasNaN();
    if (none) {
      char note[64];
      std::snprintf(note, sizeof note, " (n/a: the run ended before t = %g s)", m.metrics.transient);
      unit += note;
    }
    print_row(label, unit, v, none ? "n/a" : nullptr);
  }
  if (!csv.empty()) std::printf("  wrote %s (%ld rows) and its .json sidecar\n", csv.c_str(), rows);
}

struct ViewArgs {
  vservo::VideoOptions video;
  std::string views, size, trail;  // as given; "": the default
  bool fps_given = false;
  std::vector<std::string> snapshots;  // "t=1.5" or "1.5"
};

nlohmann::json video_json(const vservo::RunViewer& v, const std::string& file) {
  const vservo::VideoLayout& L = v.layout();
  nlohmann::json panels = nlohmann::json::array();
  for (const vservo::VideoPanel& p : L.panels)
    panels.push_back({{"view", p.name}, {"x0", p.x0}, {"y0", p.y0}, {"width", p.width}, {"height", p.height},
                      {"sx", p.sx}, {"sy", p.sy}, {"image_width", p.image_width}, {"image_height", p.image_height}});
  return {{"file", file.empty() ? nlohmann::json(nullptr) : nlohmann::json(file)},
          {"frames", v.frames()}, {"fps", v.fps()}, {"stills", v.stills()},
          {"width", L.width}, {"height", L.height}, {"marker_radius", L.marker_radius}, {"panels", panels}};
}

int cmd_run(const std::string& file, const std::vector<std::string>& sets,
            std::optional<std::string> out, bool quiet, const ViewArgs& view) {
  using vservo::cfg::ConfigError;
  const vservo::Scenario sc = vservo::load_scenario(file, sets);
  std::string csv = out ? *out : sc.output.file;
  if (csv.empty()) csv = "runs/" + sc.model.name + ".csv";
  // "-": CSV on standard output, no sidecar; what would go there goes to standard error.
  const bool to_stdout = csv == "-";
  const std::string side = to_stdout ? std::string() : vservo::sidecar_path(csv);
  if (vservo::trace_format(csv) == vservo::TraceFormat::hdf5 && !vservo::hdf5_available())
    throw ConfigError((out ? "--out " : "output.file ") + csv +
                      ": this build has no HDF5 output (install libhdf5-dev: scripts/setup.sh --all)");
  const auto same = [](const std::string& a, const std::string& b) {
    return std::filesystem::path(a).lexically_normal() == std::filesystem::path(b).lexically_normal();
  };
  if (!to_stdout && same(csv, side))
    throw ConfigError((out ? "--out " : "output.file ") + csv +
                      ": the trace would overwrite its own .json sidecar: give the trace another extension (.csv)");
  const std::vector<double> snaps = vservo::parse_snapshot_times(view.snapshots);
  vservo::VideoOptions video = view.video;
  if (!view.views.empty()) video.views = vservo::parse_video_views(view.views);
  if (!view.size.empty()) vservo::parse_video_size(view.size, video);
  if (!view.trail.empty()) video.trail = vservo::parse_video_trail(view.trail);
  const std::string& vfile = video.file;
  if (view.fps_given && !(video.fps > 0 && video.fps <= 1e6))
    throw ConfigError("--video-fps: expected a number in (0, 1e6] (frames per simulated second)");
  if (vfile.empty() && snaps.empty()) {
    const char* lone = view.fps_given ? "--video-fps" : !view.views.empty() ? "--video-views" : !view.size.empty() ? "--video-size"
                     : !view.trail.empty() ? "--video-trail" : video.curves ? "--video-curves" : nullptr;
    if (lone) throw ConfigError(std::string(lone) + ": needs --video FILE or --snapshot t=TIME");
  }
  if (!vfile.empty() || !snaps.empty()) vservo::check_video(sc, video);
  if (!vfile.empty() && (same(vfile, csv) || same(vfile, side)))
    throw ConfigError("--video " + vfile + ": the same file as the trace or its sidecar");
  if (to_stdout && !snaps.empty()) throw ConfigError("--snapshot: needs a trace file to name the stills after, not --out -");
  if (!to_stdout) {
    vservo::check_replaceable(csv);
    vservo::check_replaceable(side);
  }

  std::unique_ptr<vservo::RunViewer> viewer;
  if (!vfile.empty() || !snaps.empty()) {
    std::filesystem::path stem(csv);
    stem.replace_extension("");
    viewer = std::make_unique<vservo::RunViewer>(sc, video, snaps, stem.string());
  }
  // Before the trace's temporary file exists: once it does, an interrupt is one (a shell starts
  // background jobs with SIGINT ignored until the program sets its own handler).
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::signal(SIGPIPE, SIG_IGN);  // a dead ffmpeg is a write error, not a kill
  int trace_fd = -1;
  if (to_stdout) {
    std::fflush(stdout);
    trace_fd = dup(STDOUT_FILENO);
    if (trace_fd < 0 || dup2(STDERR_FILENO, STDOUT_FILENO) < 0)
      throw vservo::OutputError("standard output: " + vservo::reason(errno));
  }
  vservo::TraceWriter writer = to_stdout ? vservo::TraceWriter(trace_fd, vservo::trace_columns(sc))
                                         : vservo::TraceWriter(csv, vservo::trace_columns(sc));
  const auto t0 = std::chrono::steady_clock::now();
  double last_row = 0;  // s
  const vservo::RunResult r =
      vservo::run(sc.model, sc.output.log_every, [&](const vservo::State& s) {
        if (g_interrupted) throw Interrupted{};
        last_row = s.t;
        writer.row(s);
        if (viewer) viewer->observe(s);
      });
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (viewer) viewer->finish();
  if (to_stdout) {
    writer.finish();
  } else {
    nlohmann::json side_json = vservo::sidecar_json(sc, r, csv, writer.rows());
    // Where the views are in the frames: to find a camera pixel in the video or a still.
    if (viewer) side_json["video"] = video_json(*viewer, vfile);
    vservo::publish_run(writer, side_json);
  }
  if (viewer)
    for (double t : viewer->missed_snapshots())
      std::fprintf(stderr, "vservo-sim: warning: --snapshot t=%g: after the run's last row (t = %g s): no still written\n",
                   t, last_row);
  if (!quiet) {
    print_summary(sc, r, wall, to_stdout ? std::string() : csv, writer.rows());
    if (viewer && !vfile.empty())
      std::printf("  wrote %s (%ld frames at %g fps, %dx%d px)\n", vfile.c_str(), viewer->frames(),
                  viewer->fps(), viewer->layout().width, viewer->layout().height);
    if (viewer)
      for (const auto& s : viewer->stills()) std::printf("  wrote %s\n", s.c_str());
  }
  if (r.diverged || r.failed) {
    std::fprintf(stderr, "vservo-sim: %s: %s; %s keeps the %ld rows before it\n", file.c_str(),
                 one_line(r.message).c_str(), to_stdout ? "standard output" : csv.c_str(), writer.rows());
    return r.diverged ? kExitDiverged : kExitModelFailure;
  }
  return 0;
}

struct SweepArgs {
  std::string file;
  std::vector<std::string> grids, ranges, zips, sets;
  long seeds = 0;  // 0: from the sweep file, else 1
  long jobs = 0;
  std::string out, shard;
  bool keep_traces = false, resume = false, quiet = false, dry_run = false;
};

int cmd_sweep(const SweepArgs& a, bool seeds_given) {
  using vservo::cfg::ConfigError;
  if (seeds_given && (a.seeds < 1 || a.seeds > vservo::kMaxSeeds))
    throw ConfigError("--seeds " + std::to_string(a.seeds) + ": expected a whole number in [1, " +
                      std::to_string(vservo::kMaxSeeds) + "]");
  constexpr long kMaxJobs = 4096;
  if (a.jobs < 0 || a.jobs > kMaxJobs)
    throw ConfigError("--jobs " + std::to_string(a.jobs) + ": expected 0 (all cores) to " +
                      std::to_string(kMaxJobs));
  vservo::SweepSpec spec;
  if (vservo::is_sweep_file(a.file)) {
    spec = vservo::load_sweep_file(a.file);
  } else {
    spec.scenario = a.file;
  }
  for (const auto& s : a.sets) spec.sets.push_back(s);
  for (const auto& g : a.grids) spec.axes.push_back(vservo::parse_grid(g));
  for (const auto& r : a.ranges) spec.axes.push_back(vservo::parse_range(r));
  for (const auto& z : a.zips)
    for (auto& ax : vservo::parse_zip(z)) spec.axes.push_back(std::move(ax));
  if (a.seeds > 0) spec.seeds = a.seeds;
  if (!a.shard.empty()) vservo::parse_shard(a.shard, spec.shard, spec.shards);
  spec.keep_traces = a.keep_traces;
  const vservo::Sweep sweep(spec);  // every run decoded: bad input stops here
  const std::string dir =
      a.out.empty() ? "runs/sweep_" + (sweep.runs().empty() ? std::string("empty")
                                                             : sweep.scenario_of(0).model.name)
                    : a.out;
  if (a.dry_run) {
    std::printf("sweep %s: %ld runs in all, %zu in shard %d/%d, into %s\n", spec.scenario.c_str(),
                sweep.total_runs(), sweep.runs().size(), spec.shard, spec.shards, dir.c_str());
    for (std::size_t i = 0; i < spec.axes.size(); ++i) {
      const vservo::SweepAxis& ax = spec.axes[i];
      std::printf("  axis %s: %zu values (%s ... %s)%s\n", ax.key.c_str(), ax.values.size(),
                  ax.values.front().c_str(), ax.values.back().c_str(),
                  ax.zip && i > 0 ? ", together with the axis above (zip)" : "");
    }
    std::printf("  seeds per grid point: %ld; every run decoded: ok\n", spec.seeds);
    return 0;
  }

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const bool tty = ::isatty(STDERR_FILENO);
  double last_plain = 0;
  // The terminal's progress line is rewritten in place; whatever ends the sweep (done,
  // interrupted, an error) ends that line before the summary or the error is printed.
  struct ProgressLine {
    bool open = false;
    void end() {
      if (open) std::fputc('\n', stderr);
      open = false;
    }
    ~ProgressLine() { end(); }
  } line;
  bool final_shown = false;  // run_sweep reports the last count twice (before and after the join)
  const auto progress = [&](const vservo::SweepProgress& p) {
    if (a.quiet || p.total == 0 || final_shown) return;
    final_shown = p.done == p.total;
    const double rate = p.elapsed > 0 ? static_cast<double>(p.done) / p.elapsed : 0;
    const double eta = rate > 0 ? static_cast<double>(p.total - p.done) / rate : 0;
    if (tty) {
      std::fprintf(stderr, "\r  %ld/%ld runs, %.1f runs/s, ETA %.0f s   ", p.done, p.total, rate, eta);
      line.open = true;
      if (p.done == p.total) line.end();
    } else if (p.elapsed - last_plain >= 5.0 || p.done == p.total) {
      last_plain = p.elapsed;
      std::fprintf(stderr, "sweep: %ld/%ld runs, %.1f runs/s, ETA %.0f s\n", p.done, p.total, rate, eta);
    }
  };
  const vservo::SweepOutcome o =
      vservo::run_sweep(sweep, dir, static_cast<int>(a.jobs), a.resume, &g_interrupted, progress);
  line.end();
  const long shard_runs = static_cast<long>(sweep.runs().size());
  if (!a.quiet) {
    const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
    std::printf("sweep %s: %ld runs (%ld of %ld in this shard %d/%d), %ld skipped as done, %ld diverged\n",
                spec.scenario.c_str(), o.ran, shard_runs, sweep.total_runs(), spec.shard, spec.shards,
                o.skipped, o.diverged);
    std::printf("  wall %.2f s, %.1f runs/s, %.3g steps/s (%d jobs on %u cores)\n", o.wall,
                o.wall > 0 ? static_cast<double>(o.ran) / o.wall : 0.0,
                o.wall > 0 ? static_cast<double>(o.steps) / o.wall : 0.0,
                a.jobs > 0 ? static_cast<int>(a.jobs) : static_cast<int>(cores), cores);
    if (o.ran + o.skipped == shard_runs)
      std::printf("  wrote %s/summary.csv, manifest.json, timing.csv\n", dir.c_str());
  }
  if (g_interrupted) {
    std::fprintf(stderr, "vservo-sim: sweep interrupted after %ld runs; continue with --resume\n", o.ran);
    return kExitInterrupted;
  }
  return 0;
}

int cmd_merge(const std::vector<std::string>& dirs, const std::string& out) {
  std::vector<std::filesystem::path> ps(dirs.begin(), dirs.end());
  const long n = vservo::merge_sweeps(ps, out);
  std::printf("merged %zu shards: %ld runs into %s/summary.csv\n", dirs.size(), n, out.c_str());
  return 0;
}

// The thesis SCARA's columns, or with a scenario a run's own (its joints, its cameras).
// --csv: name,unit,group,description as CSV (descriptions quoted), for programs.
int cmd_columns(const std::string& file, const std::vector<std::string>& sets, bool csv) {
  const std::vector<vservo::Column> cols =
      file.empty() ? vservo::csv_columns() : vservo::trace_columns(vservo::load_scenario(file, sets));
  if (csv) {
    std::printf("name,unit,group,description\n");
    for (const vservo::Column& c : cols) {
      std::string what = c.what;
      for (std::size_t i = 0; (i = what.find('"', i)) != std::string::npos; i += 2) what.insert(i, 1, '"');
      std::printf("%s,%s,%s,\"%s\"\n", c.name.c_str(), c.unit.c_str(), c.group, what.c_str());
    }
    return 0;
  }
  int width = 0;
  for (const vservo::Column& c : cols) width = std::max(width, static_cast<int>(c.name.size()));
  for (const vservo::Column& c : cols)
    std::printf("%-*s %-24s %-10s %s\n", width, c.name.c_str(), c.unit.c_str(), c.group, c.what);
  return 0;
}

int cmd_config(const std::string& file, const std::vector<std::string>& sets) {
  std::fputs(vservo::resolved_yaml(vservo::load_scenario(file, sets)).c_str(), stdout);
  return 0;
}

int cmd_validate(const std::string& file, const std::vector<std::string>& sets) {
  const vservo::Scenario sc = vservo::load_scenario(file, sets);
  std::printf("%s: ok (%s, %ld steps)\n", file.c_str(), sc.model.name.c_str(),
              vservo::step_count(sc.model));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"vservo-sim: simulator for vision-based robot control"};
  app.footer(kExitCodes);
  // The version, then the build's git commit (io/version.hpp) on its own line.
  app.set_version_flag("--version", std::string("vservo-sim ") + vservo::kVersion + "\ncommit " +
                                        vservo::git_commit());
  app.require_subcommand(1);

  std::string file;
  std::vector<std::string> sets;
  std::string out;
  bool quiet = false;

  CLI::App* run = app.add_subcommand("run", "Run a scenario, write its CSV trace and JSON sidecar");
  run->add_option("scenario", file, "Scenario YAML file")->required();
  run->add_option("-o,--out", out, "Trace file: CSV, or HDF5 for .h5 / .hdf5; - writes the CSV to standard output (no sidecar; the summary goes to standard error) (default: output.file, else runs/NAME.csv)");
  run->add_option("--set", sets, "Override a scenario key: key.path=value (repeatable)")
      ->allow_extra_args(false);
  run->add_flag("-q,--quiet", quiet, "Print nothing but errors");
  ViewArgs view;
  run->add_option("--video", view.video.file,
                  "Also write the cameras' views as a video: .mp4 / .mkv (H.264), .avi (MPEG-4), .gif");
  CLI::Option* fps_opt = run->add_option("--video-fps", view.video.fps,
                  "Video frames per simulated second (default 25; GIF 10, at most 25)");
  run->add_option("--video-views", view.views,
                  "Views side by side, comma-separated: overhead,side or listed camera names (default: all)");
  run->add_option("--video-size", view.size,
                  "Frame size WxH, or W (height fitted), even px (default: views 540 px tall)");
  run->add_option("--video-trail", view.trail,
                  "Tool path drawn over the last SECONDS (s; 0: none) or all (default all)");
  run->add_flag("--video-curves", view.video.curves,
                "Add a strip of the errors against time (log scale) under the views");
  run->add_option("--snapshot", view.snapshots, "Also write a PNG of the view at t=TIME (repeatable)")
      ->allow_extra_args(false);

  CLI::App* validate = app.add_subcommand("validate", "Check a scenario without running it");
  validate->add_option("scenario", file, "Scenario YAML file")->required();
  validate->add_option("--set", sets, "Override a scenario key: key.path=value (repeatable)")
      ->allow_extra_args(false);

  CLI::App* columns = app.add_subcommand(
      "columns", "List the trace's columns (output.columns applied) with their units and groups");
  columns->add_option("scenario", file, "Scenario YAML file (default: the thesis SCARA's columns)");
  bool columns_csv = false;
  columns->add_flag("--csv", columns_csv, "As CSV: name,unit,group,description");
  columns->add_option("--set", sets, "Override a scenario key: key.path=value (repeatable)")
      ->allow_extra_args(false);

  CLI::App* config = app.add_subcommand(
      "config", "Print the scenario as run: every key resolved (YAML; runs to the same bytes)");
  config->add_option("scenario", file, "Scenario YAML file")->required();
  config->add_option("--set", sets, "Override a scenario key: key.path=value (repeatable)")
      ->allow_extra_args(false);

  SweepArgs sw;
  CLI::App* sweep = app.add_subcommand(
      "sweep", "Run a scenario over a grid of parameters and seeds, in parallel");
  sweep->add_option("scenario", sw.file, "Scenario YAML, or a sweep file (with `axes`)")->required();
  sweep->add_option("--grid", sw.grids, "Axis key.path=v1,v2,... (a list value: [1,2,3]; repeatable)")
      ->allow_extra_args(false);
  sweep->add_option("--range", sw.ranges, "Axis key.path=start:stop:step (repeatable)")
      ->allow_extra_args(false);
  sweep->add_option("--zip", sw.zips,
                    "Axes varying together: key1=v1,v2,...,key2=w1,w2,... (repeatable: one group each)")
      ->allow_extra_args(false);
  CLI::Option* seeds_opt = sweep->add_option(
      "--seeds", sw.seeds, "Seeds per grid point (default: the sweep file's `seeds`, else 1)");
  sweep->add_option("-j,--jobs", sw.jobs, "Parallel runs (default: all cores)");
  sweep->add_option("-o,--out", sw.out, "Output folder (default runs/sweep_NAME)");
  sweep->add_option("--set", sw.sets, "Override a scenario key for every run (repeatable)")
      ->allow_extra_args(false);
  sweep->add_option("--shard", sw.shard, "Run only the K-th of N disjoint slices: K/N");
  sweep->add_flag("--keep-traces", sw.keep_traces, "Write each run's CSV under DIR/traces/");
  sweep->add_flag("--resume", sw.resume, "Skip runs already in DIR's summary");
  sweep->add_flag("-q,--quiet", sw.quiet, "No progress, no summary");
  sweep->add_flag("--dry-run", sw.dry_run, "Check every run and print the plan; run nothing");

  std::vector<std::string> merge_dirs;
  std::string merge_out;
  CLI::App* merge = app.add_subcommand("merge", "Combine shard folders into one sweep summary");
  merge->add_option("dirs", merge_dirs, "Shard output folders")->required();
  merge->add_option("-o,--out", merge_out, "Merged output folder")->required();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    return error(kExitBadInput, std::string(e.what()) + " (see vservo-sim --help)");
  }

  // Every failure ends here as one line and its exit code.
  try {
    view.fps_given = fps_opt->count() > 0;
    if (*run)
      return cmd_run(file, sets, out.empty() ? std::nullopt : std::optional(out), quiet, view);
    if (*columns) return cmd_columns(file, sets, columns_csv);
    if (*config) return cmd_config(file, sets);
    if (*sweep) return cmd_sweep(sw, seeds_opt->count() > 0);
    if (*merge) return cmd_merge(merge_dirs, merge_out);
    return cmd_validate(file, sets);
  } catch (const Interrupted&) {
    std::fprintf(stderr, "vservo-sim: interrupted; nothing written\n");
    return kExitInterrupted;
  } catch (const vservo::cfg::ConfigError& e) {
    return error(kExitBadInput, e.what());
  } catch (const vservo::OutputError& e) {
    return error(kExitCannotWrite, e.what());
  } catch (const std::filesystem::filesystem_error& e) {
    return error(kExitCannotWrite, e.path1().string() + ": cannot write (" + e.code().message() + ")");
  } catch (const std::bad_alloc&) {
    return error(kExitCannotWrite, "out of memory");
  } catch (const std::exception& e) {
    return error(kExitCannotWrite, std::string("internal error: ") + e.what());
  }
}
