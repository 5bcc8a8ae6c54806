#pragma once
// report.html (issue #9): one self-contained page per run, viewable offline from the run's
// directory - the plan, the program with each motion's predicted and observed outcome, a contact
// timeline and force plots (SVG images beside the page), the video and key frames.
//
// The page carries a small script that records, on <body>, whether the video loaded and played
// (data-video: "loading", "loaded", "playing", "error") and which resources failed to load
// (data-failed: space-separated URLs), so that a headless browser can check it
// (tests/render/report_browser_test.cc).

#include <optional>
#include <string>
#include <vector>

namespace lama::render {

// The wrist readings over time, for the force plot.
struct ForceSample {
  double t = 0.0;                    // s
  double x = 0.0, y = 0.0, z = 0.0;  // N, along T's axes (robots/robot.h)
  double r = 0.0;                    // N m about z
};

struct ReportContact {
  std::string a, b;     // PART/COMPONENT/FEATURE
  double time_s = 0;    // when it began (observed) or the motion's end (missed)
  std::string verdict;  // "matched", "standing", "unexpected", "missed"
};

struct ReportMotion {
  int index = 0;
  int line = 0;  // in the program
  int col = 0;
  double start_s = 0.0, end_s = 0.0;
  std::string statement;
  std::string step;      // the plan / strategy step, when predicted
  std::string expected;  // "FORCE", "POSITION|FORCE", "" when not predicted
  std::string observed;  // the termination
  bool termination_ok = true;
  std::vector<ReportContact> contacts;
  std::string keyframe;  // relative path of the picture at the motion's end, or ""
};

struct ReportData {
  std::string title;
  std::vector<std::pair<std::string, std::string>> summary;  // label, value (shown in order)
  bool success = false;
  std::string plan;                  // S-expressions, one step per line; "" when none
  std::vector<std::string> program;  // the program's lines
  std::optional<int> error_line;     // the ERROR form that fired
  std::string error_message;
  std::vector<ReportMotion> motions;
  std::vector<ForceSample> forces;
  std::string video;  // relative path of the MP4, or ""
};

// Text escaped for HTML and SVG (&, <, >, ").
std::string Escape(const std::string& text);

// The force plot and the contact timeline as SVG documents.
std::string ForcePlotSvg(const ReportData& data);
std::string ContactTimelineSvg(const ReportData& data);
// The page; it refers to forces.svg, contacts.svg, the video and the key frames by relative path.
std::string ReportHtml(const ReportData& data);

// Writes DIR/report.html, DIR/forces.svg and DIR/contacts.svg, each whole or not at all.
void WriteReport(const ReportData& data, const std::string& dir);

}  // namespace lama::render
