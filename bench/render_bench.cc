// Rendering speed: frames per second of the offscreen renderer (OSMesa llvmpipe) at 640x480 on
// the scripted rod-on-pin insertion (tests/render/insertion_fixture.h), for both cameras, with
// and without anti-aliasing; and the cost of the outputs (a PNG file, a frame through ffmpeg).
// Goal (issue #9): at least 30 frames per second at 640x480.
//
//   build/release/bench/render_bench                     # every case
//   build/release/bench/render_bench --benchmark_filter=Render/
//
// Each case prints `fps` (frames per wall-clock second: llvmpipe draws on worker threads, so the
// calling thread's CPU time would overstate the rate).

#include <benchmark/benchmark.h>

#include <filesystem>

#include "renders/png_io.h"
#include "renders/renderer.h"
#include "renders/video_writer.h"
#include "tests/render/insertion_fixture.h"

namespace lama::render {
namespace {

const testing::InsertionFixture& Fixture() {
  static const testing::InsertionFixture fx;
  return fx;
}

void SetFps(benchmark::State& state) {
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

// Args: camera (0 overview, 1 close-up), samples.
void BM_Render(benchmark::State& state) {
  const auto& fx = Fixture();
  RenderOptions o;
  o.width = 640;
  o.height = 480;
  o.samples = static_cast<int>(state.range(1));
  Renderer r(fx.scenario.scene, &fx.scenario.robot, o);
  const CameraOptions cam =
      state.range(0) == 0 ? CameraOptions::Overview() : CameraOptions::Closeup();
  // Warm up: llvmpipe compiles shader variants on first use (tens of milliseconds each); a run
  // pays that once, not per frame.
  for (int i = 0; i < 3; ++i) r.Render(fx.At(0.01 * i), cam);
  int frame = 0;
  for (auto _ : state) {
    // A new snapshot each frame, as a run gives: the rod moves, the overlays change.
    const Image image = r.Render(fx.At((frame++ % 100) * 0.01), cam);
    benchmark::DoNotOptimize(image.rgba.data());
  }
  SetFps(state);
  state.SetLabel(std::string(state.range(0) == 0 ? "overview" : "closeup") + ", " +
                 std::to_string(o.samples) + " samples, 640x480");
}
BENCHMARK(BM_Render)
    ->ArgNames({"camera", "samples"})
    ->Args({0, 4})
    ->Args({1, 4})
    ->Args({0, 0})
    ->Args({1, 0})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0)
    ->UseRealTime();

// One 640x480 close-up frame of the insertion.
Image SampleFrame() {
  const auto& fx = Fixture();
  Renderer r(fx.scenario.scene, &fx.scenario.robot, RenderOptions{});
  return r.Render(fx.At(0.5), CameraOptions::Closeup());
}

void BM_WritePng(benchmark::State& state) {
  const Image image = SampleFrame();
  const std::string path =
      (std::filesystem::temp_directory_path() / "lama_render_bench.png").string();
  for (auto _ : state) WritePng(path, image);
  std::filesystem::remove(path);
  SetFps(state);
}
BENCHMARK(BM_WritePng)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_VideoFrame(benchmark::State& state) {
  const Image image = SampleFrame();
  const std::string path =
      (std::filesystem::temp_directory_path() / "lama_render_bench.mp4").string();
  {
    VideoWriter video(path, image.width, image.height, 25);
    int i = 0;
    for (auto _ : state) {
      video.Write(image, i, i / 25.0);
      ++i;
    }
    video.Close();  // inside the measurement's scope: encoding the tail is part of the cost
  }
  std::filesystem::remove(path);
  SetFps(state);
}
BENCHMARK(BM_VideoFrame)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(100);

}  // namespace
}  // namespace lama::render

BENCHMARK_MAIN();
