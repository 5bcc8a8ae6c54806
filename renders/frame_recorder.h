#pragma once
// Frames at a fixed rate in simulated time, fed snapshot by snapshot by whoever runs the scene
// (`lama run --frames --video`: the simulated robot after each physics step).
//
// Frame k shows simulated time t_k = start + k / fps. The caller offers snapshots in order of
// time; frame k is rendered from the first snapshot offered at or after t_k. When a snapshot
// jumps over several frame times at once, the skipped frames repeat the previous frame (the state
// did not visibly change as far as the recorder knows) and the last of them shows the new
// snapshot. WantsFrame tells the caller when building a snapshot is worth it.
//
//   FrameRecorder rec(renderer, CameraOptions::Closeup(), 25.0);
//   VideoWriter video("out/video.mp4", w, h, 25.0);
//   rec.AddSink(&video);
//   while (stepping) { ...; if (rec.WantsFrame(t)) rec.Offer(SnapshotNow()); }
//   rec.Finish(&final_snapshot);   // a last frame if the run ended after the last frame time

#include <vector>

#include "renders/camera.h"
#include "renders/frame_sink.h"
#include "renders/progress.h"
#include "renders/renderer.h"
#include "renders/snapshot.h"

namespace lama::render {

class FrameRecorder {
 public:
  // `fps` > 0. The renderer must outlive the recorder.
  FrameRecorder(Renderer& renderer, CameraOptions camera, double fps, double start_time_s = 0.0);

  // Sinks receive every frame, in the order added; not owned.
  void AddSink(FrameSink* sink) { sinks_.push_back(sink); }
  // Optional; not owned. Updated after every frame.
  void SetProgress(Progress* progress) { progress_ = progress; }

  double fps() const { return fps_; }
  // The simulated time of the next frame.
  double next_frame_time() const;
  // Whether a snapshot at `time_s` would produce a frame.
  bool WantsFrame(double time_s) const;
  // Renders every frame due at `snapshot.time_s`. Throws InternalError when time goes backwards.
  void Offer(const RenderSnapshot& snapshot);
  // Ends the recording: when `final_state` is later than the last frame, one more frame shows
  // it; then every sink is closed. Call once.
  void Finish(const RenderSnapshot* final_state);

  int frames() const { return next_; }
  double duration_s() const { return next_ / fps_; }  // of the video made of the frames so far

 private:
  void Emit(const Image& image, double time_s);

  Renderer& renderer_;
  CameraOptions camera_;
  double fps_;
  double start_;
  int next_ = 0;  // index of the next frame
  double last_offer_time_ = -1e300;
  Image last_;  // the last frame written
  std::vector<FrameSink*> sinks_;
  Progress* progress_ = nullptr;
  bool finished_ = false;
};

}  // namespace lama::render
