#include "renders/frame_recorder.h"

#include <fmt/format.h>

#include <cmath>

#include "engine/common/error.h"

namespace lama::render {

namespace {
// Simulated times within this of a frame time count as reaching it (accumulated step round-off).
constexpr double kTimeEps = 1e-9;
}  // namespace

FrameRecorder::FrameRecorder(Renderer& renderer, CameraOptions camera, double fps,
                             double start_time_s)
    : renderer_(renderer), camera_(std::move(camera)), fps_(fps), start_(start_time_s) {
  LAMA_CHECK_MSG(fps > 0 && std::isfinite(fps), "frame rate must be positive");
}

double FrameRecorder::next_frame_time() const { return start_ + next_ / fps_; }

bool FrameRecorder::WantsFrame(double time_s) const {
  return time_s >= next_frame_time() - kTimeEps;
}

void FrameRecorder::Emit(const Image& image, double time_s) {
  for (FrameSink* sink : sinks_) sink->Write(image, next_, time_s);
  ++next_;
  if (progress_ != nullptr) progress_->Update(next_, fmt::format("t = {:.3f} s", time_s));
}

void FrameRecorder::Offer(const RenderSnapshot& s) {
  LAMA_CHECK_MSG(!finished_, "FrameRecorder::Offer after Finish");
  LAMA_CHECK_MSG(s.time_s >= last_offer_time_, "snapshots must be offered in order of time");
  last_offer_time_ = s.time_s;
  if (!WantsFrame(s.time_s)) return;
  // Frames whose time is passed before this snapshot's frame repeat the previous picture.
  const int due_last = static_cast<int>(std::floor((s.time_s - start_) * fps_ + kTimeEps * fps_));
  while (next_ < due_last && !last_.empty()) Emit(last_, next_frame_time());
  Image image = renderer_.Render(s, camera_);
  while (next_ <= due_last) Emit(image, next_frame_time());
  last_ = std::move(image);
}

void FrameRecorder::Finish(const RenderSnapshot* final_state) {
  LAMA_CHECK_MSG(!finished_, "FrameRecorder::Finish called twice");
  if (final_state != nullptr && final_state->time_s > start_ + (next_ - 1) / fps_ + kTimeEps) {
    LAMA_CHECK_MSG(final_state->time_s >= last_offer_time_,
                   "the final snapshot is earlier than one already offered");
    // Skipped frame times first, then the final state at the next frame time.
    const double t = final_state->time_s;
    const int due_last = static_cast<int>(std::floor((t - start_) * fps_ + kTimeEps * fps_));
    while (next_ < due_last && !last_.empty()) Emit(last_, next_frame_time());
    last_ = renderer_.Render(*final_state, camera_);
    Emit(last_, next_frame_time());
  }
  finished_ = true;
  for (FrameSink* sink : sinks_) sink->Close();
}

}  // namespace lama::render
