#pragma once
// An RGBA image in memory (8 bits per channel, rows top to bottom), the drawing primitives the
// overlays need, and the comparison the golden tests use.

#include <cstdint>
#include <string>
#include <vector>

namespace lama::render {

struct Rgba {
  std::uint8_t r = 0, g = 0, b = 0, a = 255;
};

// A color from components in [0, 1] (clamped), as the palette writes them.
Rgba ColorFromUnit(double r, double g, double b, double a = 1.0);

struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  // width * height * 4 bytes, row 0 at the top

  Image() = default;
  Image(int w, int h, Rgba fill = {});

  bool empty() const { return width == 0 || height == 0; }
  std::uint8_t* pixel(int x, int y) {
    return rgba.data() + (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                          static_cast<std::size_t>(x)) *
                             4;
  }
  const std::uint8_t* pixel(int x, int y) const {
    return rgba.data() + (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                          static_cast<std::size_t>(x)) *
                             4;
  }
  Rgba At(int x, int y) const;
  // Blends `c` over the pixel with c.a as opacity; pixels outside the image are ignored.
  void Blend(int x, int y, Rgba c);
};

// Filled axis-aligned rectangle [x0, x1) x [y0, y1), blended with c.a, clipped to the image.
void FillRect(Image* image, int x0, int y0, int x1, int y1, Rgba c);
// One-pixel rectangle outline.
void StrokeRect(Image* image, int x0, int y0, int x1, int y1, Rgba c);
// Filled disc and ring (ring: outer radius r, `width` pixels wide), centered at (cx, cy) in pixels.
void FillDisc(Image* image, double cx, double cy, double r, Rgba c);
void StrokeRing(Image* image, double cx, double cy, double r, double width, Rgba c);

// How two images of the same size differ.
struct ImageDiff {
  bool same_size = false;
  double mean_abs_diff = 0.0;     // per channel (r, g, b), averaged over pixels, 0-255
  double differing_fraction = 0;  // pixels whose largest channel difference exceeds the threshold
  int max_channel_diff = 0;       // largest channel difference anywhere
};

// `pixel_threshold`: a pixel differs when one of its r, g, b channels differs by more.
ImageDiff CompareImages(const Image& expected, const Image& actual, int pixel_threshold);

// A picture of the difference for a human: the actual image dimmed to grey, with differing pixels
// (as CompareImages counts them) in red, brighter for larger differences.
Image DiffImage(const Image& expected, const Image& actual, int pixel_threshold);

}  // namespace lama::render
