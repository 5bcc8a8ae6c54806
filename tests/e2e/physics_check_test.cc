// End-to-end: `lama physics-check` on the shipped rod-on-pin scenario (slow under ASan: every
// check runs).

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/e2e/cli_runner.h"

namespace lama::testing {
namespace {

TEST(PhysicsCheckCliTest, JsonHasEveryCheckAndTheRealtimeFactor) {
  const CliResult r = RunLama({"physics-check", "--json", "--seed", "3"});
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* name : {"tight_fit", "rim_landing", "table_touch", "overforce", "force_reading",
                           "noise", "slip", "determinism"}) {
    ASSERT_TRUE(j.contains(name)) << name;
    EXPECT_TRUE(j.at(name).at("pass").get<bool>()) << name << ": " << j.at(name).at("summary");
  }
  EXPECT_GT(j.at("realtime_factor").get<double>(), 0.0);
  EXPECT_EQ(j.at("seed").get<int>(), 3);
  EXPECT_TRUE(j.at("pass").get<bool>());
}

TEST(PhysicsCheckCliTest, TextPrintsOneLinePerCheck) {
  const CliResult r = RunLama({"physics-check"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* name : {"tight_fit ", "rim_landing ", "table_touch ", "overforce ",
                           "force_reading ", "noise ", "slip ", "determinism "}) {
    const std::size_t at = r.out.find(std::string(name));
    ASSERT_NE(at, std::string::npos) << name;
    EXPECT_NE(r.out.substr(at, 30).find("PASS"), std::string::npos) << name;
  }
  EXPECT_NE(r.out.find("realtime_factor"), std::string::npos);
}

}  // namespace
}  // namespace lama::testing
