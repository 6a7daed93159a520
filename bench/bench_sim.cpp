// vservo-bench: speed of the simulation loop (not part of the test run).
//   BM_Step: ns per full step (reference, measure, control, dynamics, integrate), no logging
//   BM_Traj3RunWithCsv: wall time of the whole traj3 scenario run with its CSV written (every
//     column; encoded beside the simulation as `vservo-sim run` does)
//   BM_Traj3RunFewColumns: the same with output.columns [t, q, e] (7 columns of 72)
//   BM_Traj3RunWithHdf5: the same written as HDF5 (every column)
//   BM_RenderOverhead: one full 2048 x 2048 overhead image (video, snapshots)
//   BM_Traj3Rendered: the whole traj3_rendered scenario (1 kHz rendered cameras: 8000 frames of
//     windowed rendering and extraction; minus BM_Traj3RunNoLog, / 8000 = cost per frame)
//   BM_StepPumaKdl: ns per step of the PUMA 560 through KDL (puma560_joints.yaml)
//   BM_StepPumaLines: ns per step of thesis 6.3 (puma_lines.yaml: KDL + the line-mark vision)
//   BM_StepPumaCartesian: ns per step of puma560_cartesian.yaml (KDL, the Cartesian law and the
//     inner loop, two listed cameras seeing five points at 30 Hz)
//   BM_StepFreeCamera: ns per step of free_camera.yaml (the kinematic free body, the Cartesian
//     law, one camera seeing four points at 30 Hz)
//   BM_IbvsIteration: ns per control iteration of the kinematic 4-point IBVS (a whole step:
//     capture, features, L, pseudo-inverse, twist, exact integration)
//   BM_StepKoch: ns per step of Koch's grasp (scenarios/koch/grasp.yaml: the velocity-resolved
//     Panda, the camera's capture, the tracker, the contact, the phased law at 30 Hz)
//   BM_KochIkUpdate: one inverse-kinematics update of the Panda's flange (KDL's LMA from the arm)
//   BM_KochBatch: Koch's 20 trials (scenarios/koch/trials.yaml) with the default error model, no
//     logging, one core: the batch's budget is a minute of CPU
//   BM_PumaKdlForwardDynamics: one KDL forward dynamics of the PUMA 560
//   BM_VispIbvs4PointsIteration: ns per control iteration of ViSP's four-point IBVS
//     (tutorial-ibvs-4pts.cpp; bench/bench_visp.cpp), where ViSP is installed
// Run from the repository root: build/vservo-bench [--benchmark_filter=...]

#include <benchmark/benchmark.h>

#include <filesystem>
#include <random>

#include "io/trace_writer.hpp"
#include "io/robot_description.hpp"
#include "io/scenario.hpp"
#include "io/sweep.hpp"
#include "sim/simulation.hpp"
#include "vision/render.hpp"
#ifdef VSERVO_WITH_VISP
#include "bench/bench_visp.hpp"
#endif

namespace {

vservo::Scenario traj3() { return vservo::load_scenario("scenarios/traj3.yaml"); }

void BM_Step(benchmark::State& st) {
  const vservo::Model m = traj3().model;
  vservo::State s = vservo::initial_state(m);
  const long n = vservo::step_count(m);
  for (auto _ : st) {
    vservo::evaluate(m, s);
    vservo::stage_integrate(m, s);
    if (s.step == n) s = vservo::initial_state(m);  // stay on the scenario's 8 s path
    benchmark::DoNotOptimize(s.q);
  }
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_Step);

void BM_Traj3RunNoLog(benchmark::State& st) {
  const vservo::Model m = traj3().model;
  for (auto _ : st) {
    const vservo::RunResult r = vservo::run(m, 1, nullptr);
    benchmark::DoNotOptimize(r.metrics.max_abs_e);
  }
}
BENCHMARK(BM_Traj3RunNoLog)->Unit(benchmark::kMillisecond);

// The whole run with its trace written as `vservo-sim run` writes it (encoding threads
// beside the simulation's): wall time, the measure a user waits for.
void run_with_trace(benchmark::State& st, const vservo::Scenario& sc, const char* name) {
  const std::string out = (std::filesystem::temp_directory_path() / name).string();
  for (auto _ : st) {
    vservo::TraceWriter w(out, vservo::trace_columns(sc));
    const vservo::RunResult r =
        vservo::run(sc.model, sc.output.log_every, [&](const vservo::State& s) { w.row(s); });
    w.commit();
    benchmark::DoNotOptimize(r.steps);
  }
  std::filesystem::remove(out);
}

void BM_Traj3RunWithCsv(benchmark::State& st) { run_with_trace(st, traj3(), "vservo-bench.csv"); }
BENCHMARK(BM_Traj3RunWithCsv)->Unit(benchmark::kMillisecond)->UseRealTime();

// output.columns: t, q1..3, e1..3 only.
void BM_Traj3RunFewColumns(benchmark::State& st) {
  run_with_trace(st, vservo::load_scenario("scenarios/traj3.yaml", {"output.columns=[t, q, e]"}),
                 "vservo-bench-few.csv");
}
BENCHMARK(BM_Traj3RunFewColumns)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Traj3RunWithHdf5(benchmark::State& st) {
  if (!vservo::hdf5_available()) return st.SkipWithError("built without HDF5");
  run_with_trace(st, traj3(), "vservo-bench.h5");
}
BENCHMARK(BM_Traj3RunWithHdf5)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_RenderOverhead(benchmark::State& st) {
  const vservo::Model m = vservo::load_scenario("scenarios/traj3_rendered.yaml").model;
  const vservo::JointOrigins o = vservo::forward_kinematics(m.robot, vservo::Vec3(0.3, 0.7, 0.1));
  const vservo::vision::RenderConfig cfg;
  for (auto _ : st) {
    cv::Mat img = vservo::vision::render_overhead(m.cameras, cfg, m.robot, o, 1);
    benchmark::DoNotOptimize(img.data);
  }
}
BENCHMARK(BM_RenderOverhead)->Unit(benchmark::kMillisecond);

void BM_Traj3Rendered(benchmark::State& st) {
  const vservo::Model m = vservo::load_scenario("scenarios/traj3_rendered.yaml").model;
  for (auto _ : st) {
    const vservo::RunResult r = vservo::run(m, 1000000, nullptr);
    benchmark::DoNotOptimize(r.steps);
  }
}
BENCHMARK(BM_Traj3Rendered)->Unit(benchmark::kMillisecond)->Iterations(2);

// A general arm's step through the engine (evaluate + integrate), as BM_Step for the SCARA:
// the PUMA 560 of puma560_joints.yaml through KDL (joint sensors, PD), and thesis 6.3's
// puma_lines.yaml (KDL dynamics, the line marks imaged and the joints recovered every step).
void step_of(benchmark::State& st, const char* scenario, long restart = 0) {
  const vservo::Model m = vservo::load_scenario(scenario).model;
  const long n = restart > 0 ? restart : vservo::step_count(m);
  vservo::State s = vservo::initial_state(m);
  for (auto _ : st) {
    vservo::evaluate(m, s);
    vservo::stage_integrate(m, s);
    if (s.step == n) s = vservo::initial_state(m);
  }
  st.SetItemsProcessed(st.iterations());
}
void BM_StepPumaKdl(benchmark::State& st) { step_of(st, "scenarios/puma560_joints.yaml"); }
BENCHMARK(BM_StepPumaKdl);
void BM_StepPumaLines(benchmark::State& st) { step_of(st, "scenarios/puma_lines.yaml"); }
BENCHMARK(BM_StepPumaLines);
void BM_StepPumaCartesian(benchmark::State& st) { step_of(st, "scenarios/puma560_cartesian.yaml"); }
BENCHMARK(BM_StepPumaCartesian);
void BM_StepFreeCamera(benchmark::State& st) { step_of(st, "scenarios/free_camera.yaml"); }
BENCHMARK(BM_StepFreeCamera);
// One control iteration of the kinematic 4-point IBVS (scenarios/vs/ibvs_4points.yaml): the
// camera's capture of the four points, the features, L, its pseudo-inverse, the twist, the
// exact integration, the metrics: a whole engine step, restarted every 100 iterations so the
// error stays far from zero.
void BM_IbvsIteration(benchmark::State& st) { step_of(st, "scenarios/vs/ibvs_4points.yaml", 100); }
BENCHMARK(BM_IbvsIteration);

void BM_StepKoch(benchmark::State& st) { step_of(st, "scenarios/koch/grasp.yaml"); }
BENCHMARK(BM_StepKoch);

void BM_KochIkUpdate(benchmark::State& st) {
  const vservo::Model m = vservo::load_scenario("scenarios/koch/grasp.yaml").model;
  auto data = m.arm->make_data();
  const int frame = m.grasp.hand.frame;
  const vservo::JointVec q0 = m.sim.q0;
  vservo::Pose target = m.arm->frame_pose(*data, q0, frame);
  target.translation() += vservo::Vec3(0.001, 0.0005, -0.001);  // one period's step of the approach
  vservo::JointVec q;
  vservo::RobotModel::IkResidual res;
  for (auto _ : st) {
    benchmark::DoNotOptimize(m.arm->inverse_kinematics(*data, frame, target, q0, q, res));
  }
}
BENCHMARK(BM_KochIkUpdate)->Unit(benchmark::kMicrosecond);

void BM_KochBatch(benchmark::State& st) {
  const vservo::Sweep sweep(vservo::load_sweep_file("scenarios/koch/trials.yaml"));
  std::vector<vservo::Model> models;
  for (std::size_t i = 0; i < sweep.runs().size(); ++i) models.push_back(sweep.scenario_of(i).model);
  for (auto _ : st) {
    long steps = 0;
    for (const vservo::Model& m : models) steps += vservo::run(m, 1 << 30, nullptr).steps;
    benchmark::DoNotOptimize(steps);
  }
}
BENCHMARK(BM_KochBatch)->Unit(benchmark::kMillisecond)->Iterations(3);

// The KDL serial-chain backend alone: one forward_dynamics of the PUMA 560 at a random state.
void BM_PumaKdlForwardDynamics(benchmark::State& st) {
  const auto robot = vservo::load_urdf_robot("configs/puma560.urdf");
  auto data = robot->make_data();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  vservo::JointVec q(6), qd(6), tau(6);
  for (int i = 0; i < 6; ++i) {
    q[i] = u(rng);
    qd[i] = u(rng);
    tau[i] = 10.0 * u(rng);
  }
  for (auto _ : st) {
    vservo::JointVec qdd = robot->forward_dynamics(*data, q, qd, tau);
    benchmark::DoNotOptimize(qdd.data());
  }
}
BENCHMARK(BM_PumaKdlForwardDynamics)->Unit(benchmark::kNanosecond);

#ifdef VSERVO_WITH_VISP
// ViSP's loop as an independent reference for the kinematic servo's cost (BM_StepFreeCamera).
void BM_VispIbvs4PointsIteration(benchmark::State& st) { vservo_visp::ibvs_4points_iteration(st); }
BENCHMARK(BM_VispIbvs4PointsIteration);
#endif

}  // namespace

BENCHMARK_MAIN();
