// report.html in a real browser (issue #9): headless Chromium (Debian's `chromium`, installed by
// scripts/setup.sh) opens a run's report from disk; the page's own script records on <body>
// whether the video loaded and played and which resources failed. A screenshot is kept in the
// build tree (tmp/report_browser_test/KeepsAScreenshot/screenshot.png).

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/e2e/cli_runner.h"

namespace lama::testing {
namespace {

namespace fs = std::filesystem;

const char* kChromium = "/usr/bin/chromium";

// Chromium without a display, a sandbox, a GPU or network chatter (the machine has no network),
// with a fresh profile; video may start without a user gesture.
std::string Chromium(const fs::path& profile) {
  return std::string("timeout 120 ") + kChromium +
         " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run"
         " --disable-background-networking --disable-component-update --disable-sync"
         " --autoplay-policy=no-user-gesture-required --user-data-dir=" +
         profile.string();
}

std::string Slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The <body ...> tag of the page after its scripts ran for five seconds of virtual time.
std::string BodyAfterLoading(const fs::path& page, const fs::path& work) {
  const fs::path dom = work / "dom.html";
  const std::string cmd = Chromium(work / "profile_dom") +
                          " --virtual-time-budget=5000 --dump-dom file://" + page.string() + " > " +
                          dom.string() + " 2> " + (work / "chromium.log").string();
  EXPECT_EQ(std::system(cmd.c_str()), 0) << Slurp(work / "chromium.log");
  const std::string text = Slurp(dom);
  // std::regex is avoided: GCC 12 warns (maybe-uninitialized) inside <regex> at -O2.
  const auto begin = text.find("<body");
  if (begin == std::string::npos) return "";
  const auto end = text.find('>', begin);
  if (end == std::string::npos) return "";
  return text.substr(begin, end - begin + 1);
}

// Each test runs its own `lama run` in its own folder (ctest runs them in parallel).
class ReportBrowserTest : public ::testing::Test {
 protected:
  void SetUp() override {
    work_ = fs::path(LAMA_BINARY_DIR) / "tmp" / "report_browser_test" /
            ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(work_);
    fs::create_directories(work_);
    run_ = RunLama({"run", "scenarios/rod_on_pin.yaml", "--program", "tests/data/run/land.llama",
                    "--predictions", "tests/data/run/land_predictions.json", "--out",
                    (work_ / "run").string(), "--video", "--size", "320x240", "--fps", "10"});
  }
  fs::path work_;
  CliResult run_;
};

TEST_F(ReportBrowserTest, TheVideoPlaysAndNothingFailsToLoad) {
  ASSERT_TRUE(fs::exists(kChromium)) << "headless tests need Debian's chromium (scripts/setup.sh)";
  ASSERT_EQ(run_.exit_code, 1) << run_.err;  // the landing alone does not meet the goal
  const fs::path page = work_ / "run" / "report.html";
  ASSERT_TRUE(fs::exists(page));
  const std::string body = BodyAfterLoading(page, work_);
  EXPECT_NE(body.find("data-video=\"playing\""), std::string::npos) << body;
  EXPECT_NE(body.find("data-failed=\"\""), std::string::npos) << body;
}

TEST_F(ReportBrowserTest, AMissingResourceIsReported) {
  ASSERT_TRUE(fs::exists(kChromium));
  // A copy of the report without its video and one key frame: the page must say so.
  const fs::path copy = work_ / "broken";
  fs::remove_all(copy);
  fs::copy(work_ / "run", copy, fs::copy_options::recursive);
  fs::remove(copy / "video.mp4");
  fs::remove(copy / "keyframes" / "motion_002.png");
  const std::string body = BodyAfterLoading(copy / "report.html", work_);
  EXPECT_NE(body.find("data-video=\"error\""), std::string::npos) << body;
  EXPECT_NE(body.find("motion_002.png"), std::string::npos) << body;
  EXPECT_NE(body.find("video.mp4"), std::string::npos) << body;
}

TEST_F(ReportBrowserTest, KeepsAScreenshot) {
  ASSERT_TRUE(fs::exists(kChromium));
  const fs::path shot = work_ / "screenshot.png";
  const std::string cmd = Chromium(work_ / "profile_shot") +
                          " --window-size=1200,1600 --screenshot=" + shot.string() + " file://" +
                          (work_ / "run" / "report.html").string() + " > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  ASSERT_TRUE(fs::exists(shot));
  EXPECT_GT(fs::file_size(shot), 20000u);  // a page with pictures, not a blank one
}

}  // namespace
}  // namespace lama::testing
