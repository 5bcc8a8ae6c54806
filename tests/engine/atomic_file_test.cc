#include "engine/common/atomic_file.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "engine/common/error.h"

namespace lama {
namespace {

namespace fs = std::filesystem;

fs::path FreshDir(const std::string& name) {
  const fs::path dir = fs::path(LAMA_BINARY_DIR) / "tmp" / "atomic_file_test" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string Read(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(AtomicFileTest, ReplacesTheFileWholeAndLeavesNoTemporary) {
  const fs::path dir = FreshDir("replace");
  const fs::path f = dir / "result.json";
  WriteFileAtomically(f.string(), "first");
  WriteFileAtomically(f.string(), "second, longer");
  EXPECT_EQ(Read(f), "second, longer");
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 1);
}

TEST(AtomicFileTest, TheFileGetsTheModeOfAnyNewFile) {
  // mkstemp's 0600 would keep a report from being shared or served.
  const mode_t mask = ::umask(022);
  const fs::path f = FreshDir("mode") / "report.html";
  WriteFileAtomically(f.string(), "<html></html>");
  ::umask(mask);
  struct stat st {};
  ASSERT_EQ(::stat(f.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0666u & ~mask);
}

TEST(AtomicFileTest, AnUnwritableDirectoryIsAnErrorNamingThePath) {
  const std::string f = (FreshDir("missing") / "no-such-dir" / "trials.csv").string();
  try {
    WriteFileAtomically(f, "x");
    FAIL() << "wrote into a directory that does not exist";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no-such-dir/trials.csv"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace lama
