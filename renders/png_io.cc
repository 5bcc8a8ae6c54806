#include "renders/png_io.h"

#include <png.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "engine/common/error.h"

namespace lama::render {
namespace {

[[noreturn]] void Fail(const std::string& path, const std::string& what) {
  throw InputError(SourceLocation{path, 0, 0}, what);
}

}  // namespace

void WritePng(const std::string& path, const Image& image) {
  LAMA_CHECK(!image.empty());
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(image.width) * image.height * 3);
  for (std::size_t i = 0, j = 0; i < image.rgba.size(); i += 4, j += 3) {
    rgb[j] = image.rgba[i];
    rgb[j + 1] = image.rgba[i + 1];
    rgb[j + 2] = image.rgba[i + 2];
  }
  png_image png;
  std::memset(&png, 0, sizeof(png));
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_RGB;

  // The temporary name is unique per process so that concurrent writers never share it.
  const std::filesystem::path target(path);
  const std::string tmp = (target.parent_path() / ("." + target.filename().string() + "." +
                                                   std::to_string(getpid()) + ".tmp"))
                              .string();
  if (png_image_write_to_file(&png, tmp.c_str(), 0, rgb.data(), image.width * 3, nullptr) == 0) {
    const std::string why = png.message;
    png_image_free(&png);
    std::remove(tmp.c_str());
    Fail(path, "cannot write PNG: " + why);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    std::remove(tmp.c_str());
    Fail(path, std::string("cannot write PNG: ") + std::strerror(err));
  }
}

Image ReadPng(const std::string& path) {
  png_image png;
  std::memset(&png, 0, sizeof(png));
  png.version = PNG_IMAGE_VERSION;
  if (png_image_begin_read_from_file(&png, path.c_str()) == 0) {
    const std::string why = png.message;
    png_image_free(&png);
    Fail(path, "cannot read PNG: " + why);
  }
  png.format = PNG_FORMAT_RGBA;
  Image image(static_cast<int>(png.width), static_cast<int>(png.height));
  if (png_image_finish_read(&png, nullptr, image.rgba.data(), 0, nullptr) == 0) {
    const std::string why = png.message;
    png_image_free(&png);
    Fail(path, "cannot read PNG: " + why);
  }
  return image;
}

}  // namespace lama::render
