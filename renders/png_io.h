#pragma once
// PNG files through libpng's simplified API.

#include <string>

#include "renders/image.h"

namespace lama::render {

// Writes `image` as an 8-bit RGB PNG (the alpha channel is dropped: frames are opaque). The file
// is written whole or not at all: a temporary file beside it is renamed over the target. Throws
// InputError naming the path when it cannot be written.
void WritePng(const std::string& path, const Image& image);

// Reads any PNG libpng understands, converted to 8-bit RGBA. Throws InputError naming the path
// when the file is missing or is not a PNG.
Image ReadPng(const std::string& path);

}  // namespace lama::render
