// The offscreen renderer: golden pictures of fixed scenes, determinism, and what a user must be
// able to see (a pin inside a hole once the part is cut open).

#include "renders/renderer.h"

#include <gtest/gtest.h>

#include "engine/model/loader.h"
#include "renders/palette.h"
#include "tests/render/golden_util.h"
#include "tests/render/insertion_fixture.h"

namespace lama::render {
namespace {

using testing::InsertionFixture;
using testing::MatchesGolden;

RenderOptions Small() {
  RenderOptions o;
  o.width = 320;
  o.height = 240;
  return o;
}

// Which of two part colors a pixel's hue is nearer to (shading scales a color, so colors are
// compared as directions in RGB).
bool NearerTo(Rgba px, const Color3& a, const Color3& b) {
  const Eigen::Vector3d p(px.r, px.g, px.b);
  auto cosine = [&p](const Color3& c) {
    return p.normalized().dot(Eigen::Vector3d(c[0], c[1], c[2]).normalized());
  };
  return cosine(a) > cosine(b);
}

TEST(RendererTest, CloseupOfTheInsertionMatchesTheGolden) {
  const InsertionFixture fx;
  Renderer r(fx.scenario.scene, &fx.scenario.robot, Small());
  const Image image = r.Render(fx.At(0.6), CameraOptions::Closeup());
  EXPECT_TRUE(MatchesGolden(image, "rod_on_pin_closeup"));
}

TEST(RendererTest, OverviewOfThePistonStartMatchesTheGolden) {
  const Scenario s = LoadScenario(std::string(LAMA_SOURCE_DIR) + "/scenarios/piston_assembly.yaml");
  RenderOptions o = Small();
  o.overlays.title = "piston-assembly";
  Renderer r(s.scene, &s.robot, o);
  const Image image = r.Render(InitialSnapshot(s.scene, &s.robot), CameraOptions::Overview());
  EXPECT_TRUE(MatchesGolden(image, "piston_start_overview"));
}

TEST(RendererTest, GoldenComparisonCatchesASmallMotion) {
  // The tolerance is not so loose that the rod 0.02 in further along goes unnoticed.
  const InsertionFixture fx;
  Renderer r(fx.scenario.scene, &fx.scenario.robot, Small());
  const Image a = r.Render(fx.At(0.6), CameraOptions::Closeup());
  const Image b = r.Render(fx.At(0.6 + 0.02 / fx.travel_in), CameraOptions::Closeup());
  const testing::GoldenTolerance tol;
  const ImageDiff d = CompareImages(a, b, tol.pixel_threshold);
  EXPECT_GT(d.differing_fraction, 4 * tol.max_differing_fraction);
}

TEST(RendererTest, SameSnapshotSamePixels) {
  const InsertionFixture fx;
  const RenderSnapshot s = fx.At(0.4);
  Renderer r1(fx.scenario.scene, &fx.scenario.robot, Small());
  const Image a = r1.Render(s, CameraOptions::Closeup());
  r1.Render(fx.At(0.9), CameraOptions::Overview());  // state left behind must not leak
  const Image b = r1.Render(s, CameraOptions::Closeup());
  Renderer r2(fx.scenario.scene, &fx.scenario.robot, Small());
  const Image c = r2.Render(s, CameraOptions::Closeup());
  EXPECT_EQ(a.rgba, b.rgba);
  EXPECT_EQ(a.rgba, c.rgba);
}

TEST(RendererTest, CutawayShowsThePinInsideTheHole) {
  // At the end of the motion the rod's small-end hole is over the pin. Cut open, the pin is seen
  // at the hole's axis; drawn whole, the rod's small end hides it.
  const InsertionFixture fx;
  const RenderSnapshot s = fx.At(fx.duration_s);
  const Eigen::Vector3d hole_center_T =
      s.parts[static_cast<std::size_t>(fx.rod)].X_TP *
      fx.scenario.scene.part(fx.rod)
          .component(fx.scenario.scene.part(fx.rod).FindComponent("PIN-END-HOLE"))
          .X_PC.translation();
  const Color3 pin = palette::PartColor(static_cast<std::size_t>(fx.pin));
  const Color3 rod = palette::PartColor(static_cast<std::size_t>(fx.rod));
  for (bool cutaway : {true, false}) {
    RenderOptions o = Small();
    o.cutaway = cutaway;
    Renderer r(fx.scenario.scene, &fx.scenario.robot, o);
    const Image image = r.Render(s, CameraOptions::Closeup());
    const auto px = r.ViewFor(s, CameraOptions::Closeup()).Project(hole_center_T, 320, 240);
    ASSERT_TRUE(px.has_value());
    const Rgba c = image.At(static_cast<int>(px->x()), static_cast<int>(px->y()));
    EXPECT_EQ(NearerTo(c, pin, rod), cutaway)
        << "cutaway " << cutaway << ": pixel " << int{c.r} << "," << int{c.g} << "," << int{c.b};
  }
}

TEST(RendererTest, MissingPartsAreNotDrawn) {
  const InsertionFixture fx;
  RenderOptions o = Small();
  o.overlays = {};
  o.overlays.time = o.overlays.statement = o.overlays.forces = o.overlays.contacts = false;
  Renderer r(fx.scenario.scene, &fx.scenario.robot, o);
  RenderSnapshot s = fx.At(0.0);
  const Image with = r.Render(s, CameraOptions::Closeup());
  s.parts[static_cast<std::size_t>(fx.pin)].present = false;
  const Image without = r.Render(s, CameraOptions::Closeup());
  EXPECT_GT(CompareImages(with, without, 24).differing_fraction, 0.02);
}

TEST(RendererTest, SizeAndSamplesAreHonoured) {
  const InsertionFixture fx;
  RenderOptions o;
  o.width = 96;
  o.height = 64;
  o.samples = 0;
  Renderer r(fx.scenario.scene, &fx.scenario.robot, o);
  const Image image = r.Render(fx.At(0), CameraOptions::Overview());
  EXPECT_EQ(image.width, 96);
  EXPECT_EQ(image.height, 64);
  EXPECT_NE(r.gl_renderer().find("llvmpipe"), std::string::npos) << r.gl_renderer();
}

TEST(RendererTest, TinyPicturesAndStrayMarkersAreSafe) {
  // Overlays larger than the picture are clipped; markers behind the eye, in its plane or far
  // off the picture are skipped.
  const InsertionFixture fx;
  RenderOptions o;
  o.width = o.height = 16;
  Renderer r(fx.scenario.scene, &fx.scenario.robot, o);
  RenderSnapshot s = fx.At(0.7);
  const View view = r.ViewFor(s, CameraOptions::Closeup());
  for (const Eigen::Vector3d& p :
       {Eigen::Vector3d(view.eye_T + 1e-9 * view.Forward()), Eigen::Vector3d(view.eye_T),
        Eigen::Vector3d(view.eye_T - view.Forward()), Eigen::Vector3d(1e6, 1e6, 0)}) {
    s.contacts.push_back({p, ContactMarker::Kind::kObserved});
  }
  s.statement = std::string(300, 'M');
  const Image image = r.Render(s, CameraOptions::Closeup());
  EXPECT_EQ(image.width, 16);
}

TEST(RendererTest, RejectsBadOptions) {
  RenderOptions o;
  o.width = 8;
  EXPECT_NE(Validate(o), "");
  o = {};
  o.samples = 3;
  EXPECT_NE(Validate(o), "");
  o = {};
  o.overlays.force_full_scale_n = 0;
  EXPECT_NE(Validate(o), "");
  EXPECT_EQ(Validate(RenderOptions{}), "");
  const InsertionFixture fx;
  o = {};
  o.height = 100000;
  EXPECT_THROW(Renderer(fx.scenario.scene, &fx.scenario.robot, o), InternalError);
}

TEST(RendererTest, DrawsWithoutARobot) {
  const InsertionFixture fx;
  Renderer r(fx.scenario.scene, nullptr, Small());
  EXPECT_FALSE(r.scene().hand.has_value());
  const Image image =
      r.Render(InitialSnapshot(fx.scenario.scene, nullptr), CameraOptions::Overview());
  EXPECT_EQ(image.width, 320);
}

}  // namespace
}  // namespace lama::render
