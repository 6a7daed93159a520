// Watching a run, and runs measured from rendered images.

#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <vector>

#include "io/scenario.hpp"
#include "io/video.hpp"
#include "sim/simulation.hpp"

#include "support.hpp"

namespace {

using vservo::test::error_of;
using vservo::test::model_of;
using vservo::test::shipped;


// The frames of a video, decoded by ffmpeg into 8-bit grey images of w x h.
std::vector<std::vector<unsigned char>> decode(const std::string& file, int w, int h) {
  const std::string cmd = "ffmpeg -loglevel error -i '" + file + "' -f rawvideo -pix_fmt gray -";
  std::FILE* p = ::popen(cmd.c_str(), "r");
  std::vector<std::vector<unsigned char>> frames;
  if (!p) return frames;
  std::vector<unsigned char> f(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  while (std::fread(f.data(), 1, f.size(), p) == f.size()) frames.push_back(f);
  ::pclose(p);
  return frames;
}

}  // namespace

TEST_CASE("the video of a run reads back frame by frame and shows the arm moving", "[video]") {
  const auto dir = std::filesystem::temp_directory_path() / ("vservo-video-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string file = (dir / "traj3.mp4").string();
  const vservo::Scenario sc = shipped("traj3.yaml", {"simulation.duration=1"});
  long frames = 0;
  {
    vservo::RunViewer viewer(sc, file, 25.0, {0.5}, (dir / "traj3").string());
    vservo::run(sc.model, sc.output.log_every, [&](const vservo::State& s) { viewer.observe(s); });
    viewer.finish();
    frames = viewer.frames();
    REQUIRE(viewer.stills().size() == 1);
    CHECK(std::filesystem::exists(viewer.stills()[0]));
  }
  CHECK(frames == 25);  // 1 s at 25 frames per simulated second
  const auto read = decode(file, 800, 800);  // the view is 800 x 800 px
  REQUIRE(static_cast<long>(read.size()) == frames);
  // By the last frame (t = 0.96 s) link 1 has turned 0.87 rad and O1, O2 have moved 0.36 m,
  // 0.26 m: the grey bars (166 and 146 px long, 7.8 px wide at 2.56 mm/px) are nowhere near
  // their first places, so both frames' bars differ from the dark background: ~2 x 312 x 7 px
  // = 4400 px, less where bars cross (measured 6137 px, with marks, ghost and text).
  long changed = 0;
  for (std::size_t i = 0; i < read.front().size(); ++i)
    changed += std::abs(int(read.front()[i]) - int(read.back()[i])) > 40;
  CHECK(changed > 3500);
  std::filesystem::remove_all(dir);
}

TEST_CASE("TRAJ3 measured from rendered 1 kHz images tracks as the analytic run",
          "[video][rendered]") {
  // The peak errors after the start-up are dynamic transients, both measurements see them
  // alike: at t = 4 s for joints 1-2 (the desired elbow velocity flips at full extension), at
  // t = 2 s for joint 3 (the stroke reverses). The measurements' difference, the analytic
  // run's 0.5 px digitisation against the rendered marks' 0.006 px, moves the peaks by < 1 %
  // (measured ratios 0.997, 1.008, 1.006).
  const vservo::Model rendered = shipped("traj3_rendered.yaml").model;
  REQUIRE(rendered.pixels != nullptr);
  const vservo::Model analytic =
      shipped("traj3_rendered.yaml", {"cameras.measurement=analytic"}).model;
  const vservo::RunResult r = vservo::run(rendered, 1000000, nullptr);
  const vservo::RunResult a = vservo::run(analytic, 1000000, nullptr);
  REQUIRE_FALSE(r.diverged);
  for (int i = 0; i < 3; ++i) {
    INFO("joint " << i + 1);
    CHECK(r.metrics.max_abs_e_true_after[i] ==
          Approx(a.metrics.max_abs_e_true_after[i]).epsilon(0.05));
  }
}

TEST_CASE("30 Hz cameras one frame late are held by the reduced gains", "[video]") {
  const vservo::Model m = shipped("traj3_camera30hz.yaml").model;
  const vservo::RunResult r = vservo::run(m, 1000000, nullptr);
  CHECK_FALSE(r.diverged);
  // and not by the thesis' gains
  const vservo::Model thesis =
      shipped("traj3_camera30hz.yaml", {"controller.kp=[4000, 3000, 20000]",
                                        "controller.kd=[100, 100, 200]"}).model;
  CHECK(vservo::run(thesis, 1000000, nullptr).diverged);
}
