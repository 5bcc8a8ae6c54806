// Images, PNG files, the embedded font, overlays and cameras.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "engine/common/error.h"
#include "engine/common/units.h"
#include "renders/camera.h"
#include "renders/font.h"
#include "renders/image.h"
#include "renders/overlay.h"
#include "renders/palette.h"
#include "renders/png_io.h"
#include "tests/render/golden_util.h"

namespace lama::render {
namespace {

Image Gradient(int w, int h) {
  Image im(w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = im.pixel(x, y);
      p[0] = static_cast<std::uint8_t>(x * 255 / (w - 1));
      p[1] = static_cast<std::uint8_t>(y * 255 / (h - 1));
      p[2] = static_cast<std::uint8_t>((x + y) % 256);
    }
  }
  return im;
}

TEST(ImageTest, PngRoundTripKeepsPixels) {
  const Image a = Gradient(37, 21);  // odd sizes: no row padding assumptions
  const std::string path = testing::TestOutputDir() + "/roundtrip.png";
  WritePng(path, a);
  const Image b = ReadPng(path);
  EXPECT_EQ(b.width, 37);
  EXPECT_EQ(b.height, 21);
  EXPECT_EQ(a.rgba, b.rgba);
}

TEST(ImageTest, ReadPngReportsTheFile) {
  try {
    ReadPng("/no/such/file.png");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, "/no/such/file.png");
  }
  const std::string bad = testing::TestOutputDir() + "/not_a.png";
  std::ofstream(bad) << "hello";
  EXPECT_THROW(ReadPng(bad), InputError);
}

TEST(ImageTest, CompareCountsDifferingPixels) {
  const Image a = Gradient(10, 10);
  Image b = a;
  EXPECT_EQ(CompareImages(a, b, 0).differing_fraction, 0.0);
  b.pixel(3, 4)[1] = static_cast<std::uint8_t>(b.pixel(3, 4)[1] ^ 0x80);  // one pixel, by 128
  b.pixel(5, 5)[0] = static_cast<std::uint8_t>(b.pixel(5, 5)[0] + 1);     // one, by 1
  const ImageDiff d = CompareImages(a, b, 10);
  EXPECT_TRUE(d.same_size);
  EXPECT_DOUBLE_EQ(d.differing_fraction, 0.01);
  EXPECT_EQ(d.max_channel_diff, 128);
  EXPECT_NEAR(d.mean_abs_diff, 129.0 / 300.0, 1e-12);
  EXPECT_FALSE(CompareImages(a, Gradient(10, 11), 10).same_size);
  // The difference picture marks exactly the pixels that differ.
  const Image diff = DiffImage(a, b, 10);
  EXPECT_GT(diff.At(3, 4).r, 128);
  EXPECT_EQ(diff.At(3, 4).g, 0);
  EXPECT_EQ(diff.At(5, 5).r, diff.At(5, 5).g);
}

TEST(ImageTest, BlendAndShapes) {
  Image im(20, 20, Rgba{0, 0, 0, 255});
  FillRect(&im, -5, -5, 5, 5, Rgba{255, 255, 255, 255});  // clipped at the corner
  EXPECT_EQ(im.At(4, 4).r, 255);
  EXPECT_EQ(im.At(5, 5).r, 0);
  FillRect(&im, 10, 10, 12, 12, Rgba{200, 100, 0, 128});
  EXPECT_NEAR(im.At(10, 10).r, 100, 1);
  Image disc(21, 21);
  FillDisc(&disc, 10.5, 10.5, 5, Rgba{255, 0, 0, 255});
  EXPECT_EQ(disc.At(10, 10).r, 255);
  EXPECT_EQ(disc.At(10, 2).r, 0);
  Image ring(21, 21);
  StrokeRing(&ring, 10.5, 10.5, 6, 2, Rgba{0, 255, 0, 255});
  EXPECT_EQ(ring.At(10, 10).g, 0);   // hollow
  EXPECT_EQ(ring.At(10, 5).g, 255);  // on the ring
}

TEST(FontTest, EveryPrintableCharacterHasAGlyph) {
  for (int c = 33; c <= 126; ++c) {
    int ink = 0;
    for (int y = 0; y < kGlyphHeight; ++y) {
      for (int x = 0; x < kGlyphWidth; ++x) ink += GlyphPixel(static_cast<char>(c), x, y);
    }
    EXPECT_GT(ink, 0) << "no ink in '" << static_cast<char>(c) << "'";
  }
  for (int x = 0; x < kGlyphWidth; ++x) EXPECT_FALSE(GlyphPixel(' ', x, 3));
  // Glyphs are what they say: 'I' has a vertical stroke, '-' a horizontal one.
  for (int y = 1; y < 6; ++y) EXPECT_TRUE(GlyphPixel('I', 2, y));
  for (int x = 0; x < 5; ++x) EXPECT_TRUE(GlyphPixel('-', x, 3));
  EXPECT_FALSE(GlyphPixel('-', 2, 1));
  // Descenders sit on the last row; capitals do not.
  EXPECT_TRUE(GlyphPixel('g', 1, 7) || GlyphPixel('g', 2, 7));
  EXPECT_FALSE(GlyphPixel('E', 0, 7));
  // Outside printable ASCII: '?'.
  for (int y = 0; y < kGlyphHeight; ++y) {
    for (int x = 0; x < kGlyphWidth; ++x) {
      EXPECT_EQ(GlyphPixel('\t', x, y), GlyphPixel('?', x, y));
    }
  }
}

TEST(FontTest, TextStaysInsideItsBox) {
  Image im(200, 40, Rgba{0, 0, 0, 255});
  const std::string text = "t = 1.250 s";
  DrawText(&im, 10, 5, text, 2, Rgba{255, 255, 255, 255});
  const int w = TextWidth(text, 2);
  EXPECT_EQ(w, (static_cast<int>(text.size()) * kCellWidth - 1) * 2);
  int ink_inside = 0, ink_outside = 0;
  for (int y = 0; y < im.height; ++y) {
    for (int x = 0; x < im.width; ++x) {
      if (im.At(x, y).r == 0) continue;
      const bool inside = x >= 10 && x < 10 + w && y >= 5 && y < 5 + LineHeight(2);
      (inside ? ink_inside : ink_outside)++;
    }
  }
  EXPECT_GT(ink_inside, 100);
  EXPECT_EQ(ink_outside, 0);
}

TEST(OverlayTest, WrapTextBreaksBetweenWordsAndTruncates) {
  EXPECT_EQ(WrapText("(MOVE  Z\n  -0.5)", 40, 2), std::vector<std::string>{"(MOVE Z -0.5)"});
  EXPECT_EQ(WrapText("aaa bbb ccc", 7, 2), (std::vector<std::string>{"aaa bbb", "ccc"}));
  EXPECT_EQ(WrapText("aaa bbb ccc ddd", 7, 2), (std::vector<std::string>{"aaa bbb", "ccc ddd"}));
  EXPECT_EQ(WrapText("aaa bbb ccc ddd eee", 7, 2), (std::vector<std::string>{"aaa bbb", "ccc..."}));
  EXPECT_EQ(WrapText("abcdefghij", 4, 3), (std::vector<std::string>{"abcd", "efgh", "ij"}));
  EXPECT_TRUE(WrapText("   ", 10, 2).empty());
  for (const std::string& l : WrapText(std::string(500, 'x'), 30, 2)) EXPECT_LE(l.size(), 30u);
}

TEST(OverlayTest, MarkersAndForcesAppearWhereExpected) {
  const View view = LookAt({0, -5, 0}, {0, 0, 0}, Degrees(30), 4.0 / 3.0, 0.1, 100);
  RenderSnapshot s;
  s.contacts.push_back({Eigen::Vector3d(0, 0, 0), ContactMarker::Kind::kObserved});
  s.contacts.push_back({Eigen::Vector3d(0.5, 0, 0.3), ContactMarker::Kind::kPredicted});
  s.forces = ForceReading{100.0, -2.5, 0, 0};  // x beyond full scale: clipped with an arrow
  OverlayOptions o;
  Image im(320, 240, Rgba{128, 128, 128, 255});
  DrawOverlays(&im, s, view, o);
  // An observed dot at the picture's center, a ring (hollow) at the predicted point.
  const Rgba center = im.At(160, 120);
  EXPECT_EQ(center.r, palette::kObserved.r);
  const auto p = view.Project({0.5, 0, 0.3}, 320, 240);
  ASSERT_TRUE(p);
  const Rgba ring_center = im.At(static_cast<int>(p->x()), static_cast<int>(p->y()));
  EXPECT_EQ(ring_center.r, 128);
  // The force panel sits top right, the time top left.
  int panel_dark = 0;
  for (int x = 200; x < 318; ++x) panel_dark += im.At(x, 20).r < 100;
  EXPECT_GT(panel_dark, 50);
  EXPECT_LT(im.At(3, 3).r, 100);
}

TEST(CameraTest, TheTargetIsAtThePictureCenter) {
  Framing f;
  f.center_T = {1, 2, 0.5};
  f.radius = 3;
  const View v = ResolveView(CameraOptions::Overview(), f, std::nullopt, 4.0 / 3.0);
  const auto c = v.Project(f.center_T, 640, 480);
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->x(), 320, 1e-6);
  EXPECT_NEAR(c->y(), 240, 1e-6);
  // Up in T is up on the picture.
  EXPECT_LT(v.Project(f.center_T + Eigen::Vector3d(0, 0, 0.5), 640, 480)->y(), 240);
  // The framing sphere fits.
  const Eigen::Vector3d right = v.Forward().cross(Eigen::Vector3d::UnitZ()).normalized();
  const auto edge = v.Project(f.center_T + right * f.radius, 640, 480);
  EXPECT_GT(edge->x(), 320);
  EXPECT_LE(edge->x(), 640);
  // Behind the eye: nothing.
  EXPECT_FALSE(v.Project(v.eye_T - v.Forward(), 640, 480).has_value());
}

TEST(CameraTest, CloseupFramesItsFieldAroundTheFocus) {
  Framing f;
  f.default_focus_T = {5, 5, 5};
  const CameraOptions cam = CameraOptions::Closeup();
  const Eigen::Vector3d focus(2.35, 0, 1.0);
  const View v = ResolveView(cam, f, focus, 4.0 / 3.0);
  EXPECT_NEAR(v.Project(focus, 640, 480)->x(), 320, 1e-6);
  const Eigen::Vector3d right = v.Forward().cross(Eigen::Vector3d::UnitZ()).normalized();
  EXPECT_NEAR(v.Project(focus + right * cam.field / 2, 640, 480)->x(), 640, 1e-6);
  // Without a focus: the scene's default.
  const View d = ResolveView(cam, f, std::nullopt, 4.0 / 3.0);
  EXPECT_NEAR(d.Project(f.default_focus_T, 640, 480)->y(), 240, 1e-6);
  // An explicit target wins over both.
  CameraOptions fixed = cam;
  fixed.target_T = Eigen::Vector3d(0, 0, 0);
  EXPECT_NEAR(ResolveView(fixed, f, focus, 4.0 / 3.0).Project({0, 0, 0}, 640, 480)->x(), 320, 1e-6);
}

TEST(CameraTest, ValidatesItsOptions) {
  CameraOptions c = CameraOptions::Overview();
  EXPECT_EQ(Validate(c), "");
  c.elevation = Degrees(90);
  EXPECT_NE(Validate(c), "");
  c = CameraOptions::Closeup();
  c.field = -1;
  EXPECT_NE(Validate(c), "");
  EXPECT_EQ(CameraKindFromString("closeup"), CameraKind::kCloseup);
  EXPECT_EQ(CameraKindFromString("overview"), CameraKind::kOverview);
  EXPECT_FALSE(CameraKindFromString("top").has_value());
}

}  // namespace
}  // namespace lama::render
