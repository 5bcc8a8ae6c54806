#include "renders/image.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "engine/common/error.h"

namespace lama::render {

Rgba ColorFromUnit(double r, double g, double b, double a) {
  auto q = [](double v) {
    return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0));
  };
  return {q(r), q(g), q(b), q(a)};
}

Image::Image(int w, int h, Rgba fill) : width(w), height(h) {
  LAMA_CHECK(w >= 0 && h >= 0);
  rgba.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4);
  for (std::size_t i = 0; i < rgba.size(); i += 4) {
    rgba[i] = fill.r;
    rgba[i + 1] = fill.g;
    rgba[i + 2] = fill.b;
    rgba[i + 3] = fill.a;
  }
}

Rgba Image::At(int x, int y) const {
  const std::uint8_t* p = pixel(x, y);
  return {p[0], p[1], p[2], p[3]};
}

void Image::Blend(int x, int y, Rgba c) {
  if (x < 0 || y < 0 || x >= width || y >= height) return;
  std::uint8_t* p = pixel(x, y);
  const int a = c.a;
  auto mix = [a](int dst, int src) {
    return static_cast<std::uint8_t>((src * a + dst * (255 - a) + 127) / 255);
  };
  p[0] = mix(p[0], c.r);
  p[1] = mix(p[1], c.g);
  p[2] = mix(p[2], c.b);
  p[3] = 255;
}

void FillRect(Image* image, int x0, int y0, int x1, int y1, Rgba c) {
  x0 = std::max(x0, 0);
  y0 = std::max(y0, 0);
  x1 = std::min(x1, image->width);
  y1 = std::min(y1, image->height);
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) image->Blend(x, y, c);
  }
}

void StrokeRect(Image* image, int x0, int y0, int x1, int y1, Rgba c) {
  if (x1 <= x0 || y1 <= y0) return;
  FillRect(image, x0, y0, x1, y0 + 1, c);
  FillRect(image, x0, y1 - 1, x1, y1, c);
  FillRect(image, x0, y0 + 1, x0 + 1, y1 - 1, c);
  FillRect(image, x1 - 1, y0 + 1, x1, y1 - 1, c);
}

namespace {

// Coverage of the pixel (x, y) by the annulus r_in <= |p - c| <= r_out, from 4x4 samples, so that
// markers have smooth edges without depending on anything but these numbers.
double AnnulusCoverage(int x, int y, double cx, double cy, double r_in, double r_out) {
  int inside = 0;
  for (int sy = 0; sy < 4; ++sy) {
    for (int sx = 0; sx < 4; ++sx) {
      const double px = x + (sx + 0.5) / 4.0 - cx;
      const double py = y + (sy + 0.5) / 4.0 - cy;
      const double d2 = px * px + py * py;
      if (d2 <= r_out * r_out && d2 >= r_in * r_in) ++inside;
    }
  }
  return inside / 16.0;
}

void FillAnnulus(Image* image, double cx, double cy, double r_in, double r_out, Rgba c) {
  const int x0 = static_cast<int>(std::floor(cx - r_out)) - 1;
  const int x1 = static_cast<int>(std::ceil(cx + r_out)) + 1;
  const int y0 = static_cast<int>(std::floor(cy - r_out)) - 1;
  const int y1 = static_cast<int>(std::ceil(cy + r_out)) + 1;
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const double cov = AnnulusCoverage(x, y, cx, cy, r_in, r_out);
      if (cov <= 0) continue;
      Rgba s = c;
      s.a = static_cast<std::uint8_t>(std::lround(c.a * cov));
      image->Blend(x, y, s);
    }
  }
}

}  // namespace

void FillDisc(Image* image, double cx, double cy, double r, Rgba c) {
  FillAnnulus(image, cx, cy, 0.0, r, c);
}

void StrokeRing(Image* image, double cx, double cy, double r, double width, Rgba c) {
  FillAnnulus(image, cx, cy, std::max(0.0, r - width), r, c);
}

ImageDiff CompareImages(const Image& expected, const Image& actual, int pixel_threshold) {
  ImageDiff d;
  d.same_size = expected.width == actual.width && expected.height == actual.height;
  if (!d.same_size || expected.empty()) return d;
  const std::size_t n = static_cast<std::size_t>(expected.width) * expected.height;
  double sum = 0;
  std::size_t differing = 0;
  for (std::size_t i = 0; i < n; ++i) {
    int worst = 0;
    for (int ch = 0; ch < 3; ++ch) {
      const int diff = std::abs(int{expected.rgba[i * 4 + ch]} - int{actual.rgba[i * 4 + ch]});
      sum += diff;
      worst = std::max(worst, diff);
    }
    d.max_channel_diff = std::max(d.max_channel_diff, worst);
    if (worst > pixel_threshold) ++differing;
  }
  d.mean_abs_diff = sum / (3.0 * static_cast<double>(n));
  d.differing_fraction = static_cast<double>(differing) / static_cast<double>(n);
  return d;
}

Image DiffImage(const Image& expected, const Image& actual, int pixel_threshold) {
  Image out(actual.width, actual.height);
  const bool same = expected.width == actual.width && expected.height == actual.height;
  for (int y = 0; y < actual.height; ++y) {
    for (int x = 0; x < actual.width; ++x) {
      const std::uint8_t* a = actual.pixel(x, y);
      const int grey = (a[0] * 3 + a[1] * 6 + a[2]) / 10 / 3;  // dimmed luminance
      int worst = 255;
      if (same) {
        const std::uint8_t* e = expected.pixel(x, y);
        worst = 0;
        for (int ch = 0; ch < 3; ++ch) worst = std::max(worst, std::abs(int{e[ch]} - int{a[ch]}));
      }
      std::uint8_t* o = out.pixel(x, y);
      if (worst > pixel_threshold) {
        o[0] = static_cast<std::uint8_t>(std::min(255, 128 + worst));
        o[1] = 0;
        o[2] = 0;
      } else {
        o[0] = o[1] = o[2] = static_cast<std::uint8_t>(grey);
      }
      o[3] = 255;
    }
  }
  return out;
}

}  // namespace lama::render
