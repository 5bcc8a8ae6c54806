// Frames at a fixed simulated-time rate, PNG sequences and MP4 videos checked with ffprobe.

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "renders/frame_recorder.h"
#include "renders/png_io.h"
#include "renders/video_writer.h"
#include "tests/render/golden_util.h"
#include "tests/render/insertion_fixture.h"

namespace lama::render {
namespace {

namespace fs = std::filesystem;
using testing::InsertionFixture;

// Records every frame's index, time and a digest of its pixels.
struct FakeSink : FrameSink {
  std::vector<int> indices;
  std::vector<double> times;
  std::vector<std::size_t> digests;
  bool closed = false;
  void Write(const Image& frame, int index, double time_s) override {
    indices.push_back(index);
    times.push_back(time_s);
    digests.push_back(std::hash<std::string>{}(std::string(frame.rgba.begin(), frame.rgba.end())));
  }
  void Close() override { closed = true; }
};

RenderOptions Small() {
  RenderOptions o;
  o.width = 160;
  o.height = 120;
  o.samples = 0;
  return o;
}

std::string Run(const std::string& command) {
  std::string out;
  FILE* p = popen(command.c_str(), "r");
  if (p == nullptr) return out;
  char buf[4096];
  for (std::size_t n; (n = fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  pclose(p);
  return out;
}

// ffprobe's view of the first video stream.
nlohmann::json Probe(const std::string& path) {
  const std::string out = Run(
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=codec_name,pix_fmt,width,height,nb_read_frames,duration,avg_frame_rate -of json '" +
      path + "'");
  const nlohmann::json j = nlohmann::json::parse(out, nullptr, false);
  if (j.is_discarded() || !j.contains("streams") || j["streams"].empty()) return {};
  return j["streams"][0];
}

std::string FreshDir(const std::string& name) {
  const std::string dir = testing::TestOutputDir() + "/" + name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// A close-up recording at 10 frames per second into a FakeSink.
struct Recording {
  InsertionFixture fx;
  Renderer renderer{fx.scenario.scene, &fx.scenario.robot, Small()};
  FrameRecorder rec{renderer, CameraOptions::Closeup(), 10.0};
  FakeSink sink;
  Recording() { rec.AddSink(&sink); }
};

TEST(FrameRecorderTest, FramesAtAFixedRateInSimulatedTime) {
  Recording r;
  const InsertionFixture& fx = r.fx;
  FrameRecorder& rec = r.rec;
  const FakeSink& sink = r.sink;
  int offered = 0;
  // A physics step of 0.5 ms for 1 s: frames at 0, 0.1, ..., 1.0.
  for (int i = 0; i <= 2000; ++i) {
    const double t = i * 0.0005;
    if (!rec.WantsFrame(t)) continue;
    ++offered;
    rec.Offer(fx.At(t));
  }
  rec.Finish(nullptr);
  EXPECT_EQ(offered, 11);
  ASSERT_EQ(rec.frames(), 11);
  EXPECT_DOUBLE_EQ(rec.duration_s(), 1.1);
  for (int k = 0; k < 11; ++k) {
    EXPECT_EQ(sink.indices[static_cast<std::size_t>(k)], k);
    EXPECT_NEAR(sink.times[static_cast<std::size_t>(k)], k * 0.1, 1e-12);
  }
  EXPECT_TRUE(sink.closed);
  // The rod moves, so consecutive frames differ.
  EXPECT_NE(sink.digests[0], sink.digests[5]);
}

TEST(FrameRecorderTest, SkippedFrameTimesRepeatThePreviousFrame) {
  Recording r;
  const InsertionFixture& fx = r.fx;
  FrameRecorder& rec = r.rec;
  const FakeSink& sink = r.sink;
  rec.Offer(fx.At(0.0));
  rec.Offer(fx.At(0.35));  // frames 1, 2 repeat frame 0; frame 3 shows t = 0.35
  const RenderSnapshot last = fx.At(0.42);
  rec.Finish(&last);  // after frame 3's time: one more frame shows the final state
  ASSERT_EQ(rec.frames(), 5);
  EXPECT_EQ(sink.digests[1], sink.digests[0]);
  EXPECT_EQ(sink.digests[2], sink.digests[0]);
  EXPECT_NE(sink.digests[3], sink.digests[0]);
  EXPECT_NE(sink.digests[4], sink.digests[3]);
  EXPECT_NEAR(sink.times[4], 0.4, 1e-12);
}

TEST(FrameRecorderTest, TimeMustNotGoBackwards) {
  const InsertionFixture fx;
  Renderer r(fx.scenario.scene, &fx.scenario.robot, Small());
  FrameRecorder rec(r, CameraOptions::Overview(), 25.0);
  rec.Offer(fx.At(0.5));
  EXPECT_THROW(rec.Offer(fx.At(0.2)), InternalError);
}

TEST(VideoTest, FramesAndMp4OfTheInsertion) {
  const InsertionFixture fx;
  const std::string dir = FreshDir("insertion_video");
  RenderOptions o;
  o.width = 320;
  o.height = 240;
  Renderer r(fx.scenario.scene, &fx.scenario.robot, o);
  const double fps = 20.0;
  FrameRecorder rec(r, CameraOptions::Closeup(), fps);
  PngSequenceWriter pngs(dir + "/frames");
  VideoWriter video(dir + "/video.mp4", o.width, o.height, fps);
  rec.AddSink(&pngs);
  rec.AddSink(&video);
  std::ostringstream log;
  Progress progress(log, false, "frames", 21);
  rec.SetProgress(&progress);
  for (int i = 0; i <= 1000; ++i) {
    const double t = i * 0.001;
    if (rec.WantsFrame(t)) rec.Offer(fx.At(t));
  }
  rec.Finish(nullptr);
  progress.Finish("done");

  EXPECT_EQ(rec.frames(), 21);
  int png_count = 0;
  for (const auto& e : fs::directory_iterator(dir + "/frames")) {
    png_count += e.path().extension() == ".png";
  }
  EXPECT_EQ(png_count, 21);
  EXPECT_EQ(ReadPng(pngs.PathOf(20)).width, 320);

  const nlohmann::json s = Probe(dir + "/video.mp4");
  ASSERT_FALSE(s.is_null()) << "ffprobe could not read " << dir << "/video.mp4";
  EXPECT_EQ(s.value("codec_name", ""), "h264");
  EXPECT_EQ(s.value("pix_fmt", ""), "yuv420p");
  EXPECT_EQ(s.value("width", 0), 320);
  EXPECT_EQ(s.value("height", 0), 240);
  EXPECT_EQ(std::stoi(s.value("nb_read_frames", "0")), 21);
  EXPECT_NEAR(std::stod(s.value("duration", "0")), 21 / fps, 1e-3);
  EXPECT_FALSE(fs::exists(dir + "/video.mp4.ffmpeg.log"));
  // Plain progress lines (not a terminal), ending with the summary.
  EXPECT_NE(log.str().find("frames 21/21 (100%)"), std::string::npos) << log.str();
  EXPECT_NE(log.str().find("frames: done"), std::string::npos);
}

TEST(VideoTest, OddSizesAreRejected) {
  const std::string dir = FreshDir("odd_video");
  EXPECT_THROW(VideoWriter(dir + "/v.mp4", 321, 240, 25), InputError);
  EXPECT_THROW(VideoWriter(dir + "/v.mp4", 320, 241, 25), InputError);
}

TEST(VideoTest, AnUnfinishedVideoLeavesNoFile) {
  const std::string dir = FreshDir("unfinished_video");
  {
    VideoWriter video(dir + "/v.mp4", 64, 48, 25);
    video.Write(Image(64, 48), 0, 0.0);
  }  // destroyed without Close
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST(VideoTest, MissingFfmpegIsReported) {
  const char* old = std::getenv("PATH");
  const std::string saved = old != nullptr ? old : "";
  setenv("PATH", "/nonexistent", 1);
  const std::string dir = FreshDir("no_ffmpeg");
  try {
    VideoWriter video(dir + "/v.mp4", 64, 48, 25);
    ADD_FAILURE() << "ffmpeg started without a PATH";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot start ffmpeg"), std::string::npos) << e.what();
  }
  setenv("PATH", saved.c_str(), 1);
}

TEST(ProgressTest, TerminalRewritesOneLine) {
  std::ostringstream out;
  Progress p(out, true, "frames", 10);
  p.Update(1, "t = 0.1 s");
  p.Finish("10 frames");
  EXPECT_EQ(out.str().rfind("\rframes 1/10 ( 10%)  t = 0.1 s", 0), 0u) << out.str();
  EXPECT_NE(out.str().find("\rframes: 10 frames"), std::string::npos);
  EXPECT_EQ(out.str().back(), '\n');
}

TEST(ProgressTest, PlainLinesEveryTenth) {
  std::ostringstream out;
  Progress p(out, false, "frames", 100);
  for (int i = 1; i <= 100; ++i) p.Update(i);
  int lines = 0;
  for (char c : out.str()) lines += c == '\n';
  EXPECT_EQ(lines, 11);  // the first update, then every 10
}

}  // namespace
}  // namespace lama::render
