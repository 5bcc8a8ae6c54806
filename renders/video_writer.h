#pragma once
// An H.264 MP4 video made by ffmpeg (Debian's `ffmpeg`, installed by scripts/setup.sh) from raw
// RGBA frames written to its standard input through a pipe: no files in between.
//
// The video is written whole or not at all: ffmpeg writes a temporary file beside the target,
// which Close renames over it once ffmpeg has succeeded. ffmpeg's messages go to a log file beside
// it (kept, and quoted in the error, when ffmpeg fails).

#include <string>

#include "renders/frame_sink.h"

namespace lama::render {

class VideoWriter : public FrameSink {
 public:
  // Starts ffmpeg. Width and height must be even (H.264 in yuv420p), `fps` > 0. Throws InputError
  // for odd sizes and std::runtime_error when ffmpeg cannot be started.
  VideoWriter(std::string path, int width, int height, double fps);
  // Without Close, stops ffmpeg and removes the partial video.
  ~VideoWriter() override;
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  // Throws std::runtime_error when ffmpeg has stopped reading (it failed).
  void Write(const Image& frame, int index, double time_s) override;
  // Waits for ffmpeg and moves the video into place; throws std::runtime_error with ffmpeg's
  // messages when it failed.
  void Close() override;

  int frames() const { return frames_; }
  const std::string& path() const { return path_; }

 private:
  void Abort();

  std::string path_, tmp_path_, log_path_;
  int width_, height_;
  int pipe_fd_ = -1;
  int pid_ = -1;
  int frames_ = 0;
};

}  // namespace lama::render
