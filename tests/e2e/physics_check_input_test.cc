// End-to-end: `lama physics-check` refuses bad input with exit code 2.

#include <gtest/gtest.h>

#include "tests/e2e/cli_runner.h"

namespace lama::testing {
namespace {

TEST(PhysicsCheckCliInputTest, BadInputExitsWithTwo) {
  const CliResult bad_seed = RunLama({"physics-check", "--seed", "many"});
  EXPECT_EQ(bad_seed.exit_code, 2);
  const CliResult missing = RunLama({"physics-check", "--scenario", "no/such/file.yaml"});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("no/such/file.yaml"), std::string::npos) << missing.err;
}

}  // namespace
}  // namespace lama::testing
