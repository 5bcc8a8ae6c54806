// report.html and its SVG plots (issue #9).

#include "renders/report.h"

#include <gtest/gtest.h>

namespace lama::render {
namespace {

ReportData Sample() {
  ReportData d;
  d.title = "run <1>";
  d.summary = {{"seed", "1"}};
  d.program = {"(SETQ A 1)", "(CHANGE X BY 1 WHILE (XFORCE < 0.5))", "(ERROR \"x < y\")"};
  d.error_line = 3;
  d.error_message = "x < y";
  ReportMotion m;
  m.index = 1;
  m.line = 2;
  m.col = 1;
  m.start_s = 0.0;
  m.end_s = 0.5;
  m.observed = "FORCE";
  m.expected = "FORCE";
  m.step = "LAND";
  m.contacts = {{"ROD/END/BOTTOM", "PIN/PIN/TOP", 0.4, "matched"},
                {"ROD/BAR/LEFT", "TABLE/TOP", 0.45, "unexpected"},
                {"HAND/FINGER+/BACK", "ROD/BAR/FRONT", 0.3, "standing"},
                {"ROD/END/SIDE", "PIN/PIN/SIDE", 0.5, "missed"}};
  m.keyframe = "keyframes/motion_001.png";
  d.motions.push_back(m);
  for (int i = 0; i <= 10; ++i) d.forces.push_back({0.05 * i, 0.1 * i, -0.1 * i, 0.0, 0.001});
  d.video = "video.mp4";
  return d;
}

TEST(ReportTest, PageListsTheProgramWithOutcomesAndEscapesText) {
  const std::string h = ReportHtml(Sample());
  EXPECT_NE(h.find("<title>run &lt;1&gt;</title>"), std::string::npos);
  EXPECT_NE(h.find("(ERROR &quot;x &lt; y&quot;)"), std::string::npos);
  EXPECT_NE(h.find("class=\"fired\""), std::string::npos);  // the ERROR that fired
  EXPECT_NE(h.find("<b>#1</b> LAND"), std::string::npos);
  EXPECT_NE(h.find("1 matched, 1 standing, 1 unexpected, 1 missed"), std::string::npos);
  EXPECT_NE(h.find("<video id=\"video\" src=\"video.mp4\""), std::string::npos);
  EXPECT_NE(h.find("src=\"keyframes/motion_001.png\""), std::string::npos);
  EXPECT_NE(h.find("data-video=\"loading\""), std::string::npos);
  ReportData none = Sample();
  none.video.clear();
  EXPECT_NE(ReportHtml(none).find("data-video=\"none\""), std::string::npos);
}

TEST(ReportTest, ForcePlotHasOneLinePerChannel) {
  const std::string svg = ForcePlotSvg(Sample());
  std::size_t lines = 0;
  for (std::size_t p = svg.find("<polyline"); p != std::string::npos;
       p = svg.find("<polyline", p + 1)) {
    ++lines;
  }
  EXPECT_EQ(lines, 4u);
  EXPECT_NE(svg.find("xforce"), std::string::npos);
  EXPECT_NE(svg.find("simulated time"), std::string::npos);
}

TEST(ReportTest, TimelineHasARowPerPairAndMarksEachVerdict) {
  const std::string svg = ContactTimelineSvg(Sample());
  EXPECT_NE(svg.find("ROD/END/BOTTOM  -  PIN/PIN/TOP"), std::string::npos);
  EXPECT_NE(svg.find("ROD/BAR/LEFT  -  TABLE/TOP"), std::string::npos);
  EXPECT_NE(svg.find("matched in motion 1"), std::string::npos);
  EXPECT_NE(svg.find("unexpected in motion 1"), std::string::npos);
  EXPECT_NE(svg.find("missed in motion 1"), std::string::npos);
  ReportData empty = Sample();
  empty.motions[0].contacts.clear();
  EXPECT_NE(ContactTimelineSvg(empty).find("no contacts"), std::string::npos);
}

}  // namespace
}  // namespace lama::render
