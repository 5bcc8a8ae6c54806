#pragma once
// Where rendered frames go: numbered PNG files, an MP4 video (renders/video_writer.h), or both.

#include <string>

#include "renders/image.h"

namespace lama::render {

class FrameSink {
 public:
  virtual ~FrameSink() = default;
  // Frames arrive in order, index 0, 1, 2, ...; `time_s` is the simulated time the frame shows.
  virtual void Write(const Image& frame, int index, double time_s) = 0;
  // After the last frame; throws when the output could not be completed.
  virtual void Close() {}
};

// Writes DIR/frame_00000.png, DIR/frame_00001.png, ... (the directory is created if needed).
class PngSequenceWriter : public FrameSink {
 public:
  explicit PngSequenceWriter(std::string dir);
  void Write(const Image& frame, int index, double time_s) override;
  // The file frame `index` is written to.
  std::string PathOf(int index) const;

 private:
  std::string dir_;
};

}  // namespace lama::render
