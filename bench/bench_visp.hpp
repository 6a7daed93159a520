#pragma once
// ViSP's four-point IBVS loop in the benchmark (bench/bench_visp.cpp, built where ViSP is
// installed: VSERVO_WITH_VISP). Its own translation unit: ViSP 3.5's headers are C++17 only.

#include <benchmark/benchmark.h>

namespace vservo_visp {

// One control iteration of tutorial-ibvs-4pts.cpp's loop per benchmark iteration.
void ibvs_4points_iteration(benchmark::State& st);

}  // namespace vservo_visp
