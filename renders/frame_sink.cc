#include "renders/frame_sink.h"

#include <fmt/format.h>

#include <filesystem>
#include <system_error>

#include "engine/common/error.h"
#include "renders/png_io.h"

namespace lama::render {

PngSequenceWriter::PngSequenceWriter(std::string dir) : dir_(std::move(dir)) {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec) throw InputError(SourceLocation{dir_, 0, 0}, "cannot create directory: " + ec.message());
}

std::string PngSequenceWriter::PathOf(int index) const {
  return (std::filesystem::path(dir_) / fmt::format("frame_{:05d}.png", index)).string();
}

void PngSequenceWriter::Write(const Image& frame, int index, double /*time_s*/) {
  WritePng(PathOf(index), frame);
}

}  // namespace lama::render
