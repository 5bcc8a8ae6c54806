#include "engine/common/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <vector>

#include "engine/common/error.h"

namespace lama {
namespace {

// The process's file-creation mask, read once: umask() can only be read by setting it.
mode_t CreationMask() {
  static const mode_t mask = [] {
    const mode_t m = ::umask(022);
    ::umask(m);
    return m;
  }();
  return mask;
}

}  // namespace

void WriteFileAtomically(const std::string& path, const std::string& contents) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  fs::path dir = target.parent_path();
  if (dir.empty()) dir = ".";
  std::string tmpl = (dir / ("." + target.filename().string() + ".XXXXXX")).string();
  std::vector<char> name(tmpl.begin(), tmpl.end());
  name.push_back('\0');
  const int fd = mkstemp(name.data());
  if (fd < 0) {
    throw InputError(SourceLocation{path, 0, 0},
                     std::string("cannot write file: ") + std::strerror(errno));
  }
  // mkstemp creates the file 0600; a results file gets the mode any new file would (0666 less the
  // umask), so that reports can be shared and served.
  ::fchmod(fd, 0666 & ~CreationMask());
  std::size_t done = 0;
  while (done < contents.size()) {
    const ssize_t n = ::write(fd, contents.data() + done, contents.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      ::unlink(name.data());
      throw InputError(SourceLocation{path, 0, 0},
                       std::string("cannot write file: ") + std::strerror(err));
    }
    done += static_cast<std::size_t>(n);
  }
  ::fsync(fd);
  ::close(fd);
  if (std::rename(name.data(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(name.data());
    throw InputError(SourceLocation{path, 0, 0},
                     std::string("cannot write file: ") + std::strerror(err));
  }
}

}  // namespace lama
