#pragma once
// Comparing a rendered picture with a checked-in golden PNG (tests/render/golden/).
//
// The same snapshot gives the same pixels on the same machine, but another CPU may round the
// software rasterizer's arithmetic differently, so pictures are compared within a tolerance: the
// mean absolute difference per channel and the fraction of pixels that differ by more than a
// threshold. On failure the actual picture and a difference picture (differing pixels in red) are
// written to build/.../test_output/render/ for a human to look at.
// LAMA_UPDATE_GOLDEN=1 rewrites the golden files instead (look at them before committing).

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "renders/image.h"
#include "renders/png_io.h"

namespace lama::render::testing {

struct GoldenTolerance {
  int pixel_threshold = 24;        // a pixel differs when a channel differs by more (0-255)
  double max_mean_abs_diff = 1.5;  // per channel, over the picture (0-255)
  double max_differing_fraction = 0.005;
};

inline std::string GoldenPath(const std::string& name) {
  return std::string(LAMA_SOURCE_DIR) + "/tests/render/golden/" + name + ".png";
}

inline std::string TestOutputDir() {
  const std::string dir = std::string(LAMA_BINARY_DIR) + "/test_output/render";
  std::filesystem::create_directories(dir);
  return dir;
}

inline ::testing::AssertionResult MatchesGolden(const Image& actual, const std::string& name,
                                                const GoldenTolerance& tol = {}) {
  const std::string golden = GoldenPath(name);
  const char* update = std::getenv("LAMA_UPDATE_GOLDEN");
  if (update != nullptr && std::string(update) == "1") {
    WritePng(golden, actual);
    return ::testing::AssertionSuccess() << "updated " << golden;
  }
  if (!std::filesystem::exists(golden)) {
    const std::string out = TestOutputDir() + "/" + name + ".actual.png";
    WritePng(out, actual);
    return ::testing::AssertionFailure() << "no golden picture " << golden << "; the actual one is "
                                         << out << " (LAMA_UPDATE_GOLDEN=1 creates it)";
  }
  const Image expected = ReadPng(golden);
  const ImageDiff d = CompareImages(expected, actual, tol.pixel_threshold);
  if (d.same_size && d.mean_abs_diff <= tol.max_mean_abs_diff &&
      d.differing_fraction <= tol.max_differing_fraction) {
    return ::testing::AssertionSuccess();
  }
  const std::string base = TestOutputDir() + "/" + name;
  WritePng(base + ".actual.png", actual);
  WritePng(base + ".diff.png", DiffImage(expected, actual, tol.pixel_threshold));
  return ::testing::AssertionFailure()
         << name << " differs from " << golden << ": " << (d.same_size ? "" : "different size; ")
         << "mean abs diff " << d.mean_abs_diff << " (max " << tol.max_mean_abs_diff
         << "), differing pixels " << d.differing_fraction * 100 << "% (max "
         << tol.max_differing_fraction * 100 << "%), largest channel difference "
         << d.max_channel_diff << ". See " << base << ".actual.png and " << base << ".diff.png";
}

}  // namespace lama::render::testing
