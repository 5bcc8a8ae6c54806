#include "renders/video_writer.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "engine/common/error.h"

extern char** environ;

namespace lama::render {
namespace {

std::string Tail(const std::string& path, std::size_t max_chars) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string s = ss.str();
  if (s.size() > max_chars) s = "..." + s.substr(s.size() - max_chars);
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
  return s;
}

// Writes all of `data` to the pipe. SIGPIPE is blocked meanwhile, so that a dead ffmpeg shows as
// EPIPE (and an error) instead of killing the program; a SIGPIPE raised for this thread is
// consumed before the old mask returns.
bool WriteAll(int fd, const std::uint8_t* data, std::size_t size) {
  sigset_t pipe_set, old;
  sigemptyset(&pipe_set);
  sigaddset(&pipe_set, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_set, &old);
  bool ok = true;
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = ::write(fd, data + done, size - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      ok = false;
      break;
    }
    done += static_cast<std::size_t>(n);
  }
  if (!ok && errno == EPIPE) {
    const timespec zero{0, 0};
    sigtimedwait(&pipe_set, nullptr, &zero);
  }
  pthread_sigmask(SIG_SETMASK, &old, nullptr);
  return ok;
}

}  // namespace

VideoWriter::VideoWriter(std::string path, int width, int height, double fps)
    : path_(std::move(path)), width_(width), height_(height) {
  if (width <= 0 || height <= 0 || width % 2 != 0 || height % 2 != 0) {
    throw InputError(SourceLocation{path_, 0, 0},
                     fmt::format("a video needs an even width and height (H.264, yuv420p), got "
                                 "{}x{}",
                                 width, height));
  }
  LAMA_CHECK_MSG(fps > 0 && std::isfinite(fps), "frame rate must be positive");
  const std::filesystem::path target(path_);
  const std::string stem = "." + target.filename().string() + "." + std::to_string(getpid());
  tmp_path_ = (target.parent_path() / (stem + ".tmp")).string();
  log_path_ = (target.parent_path() / (target.filename().string() + ".ffmpeg.log")).string();

  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) {
    throw std::runtime_error(std::string("cannot create a pipe to ffmpeg: ") +
                             std::strerror(errno));
  }
  const std::vector<std::string> args = {
      "ffmpeg", "-hide_banner", "-loglevel", "error", "-y",
      // Input: raw RGBA frames on standard input, rows top to bottom.
      "-f", "rawvideo", "-pix_fmt", "rgba", "-s", fmt::format("{}x{}", width, height), "-framerate",
      fmt::format("{:.6g}", fps), "-i", "-",
      // Output: H.264 in yuv420p (plays everywhere, browsers included), index at the front.
      "-an", "-c:v", "libx264", "-preset", "veryfast", "-crf", "20", "-pix_fmt", "yuv420p",
      "-movflags", "+faststart", "-f", "mp4", tmp_path_};
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[0], STDIN_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, log_path_.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, "ffmpeg", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[0]);
  if (rc != 0) {
    ::close(fds[1]);
    std::remove(log_path_.c_str());
    throw std::runtime_error(std::string("cannot start ffmpeg (") + std::strerror(rc) +
                             "): install it with scripts/setup.sh (Debian package ffmpeg)");
  }
  pid_ = pid;
  pipe_fd_ = fds[1];
}

VideoWriter::~VideoWriter() {
  if (pid_ > 0) {
    Abort();
    std::remove(log_path_.c_str());
  }
}

void VideoWriter::Abort() {
  if (pipe_fd_ >= 0) ::close(pipe_fd_);
  pipe_fd_ = -1;
  if (pid_ > 0) {
    ::kill(pid_, SIGTERM);
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    pid_ = -1;
    std::remove(tmp_path_.c_str());
  }
}

void VideoWriter::Write(const Image& frame, int /*index*/, double /*time_s*/) {
  LAMA_CHECK_MSG(pipe_fd_ >= 0, "VideoWriter::Write after Close");
  LAMA_CHECK_MSG(
      frame.width == width_ && frame.height == height_,
      fmt::format("frame is {}x{}, the video {}x{}", frame.width, frame.height, width_, height_));
  if (!WriteAll(pipe_fd_, frame.rgba.data(), frame.rgba.size())) {
    Abort();
    throw std::runtime_error("ffmpeg stopped reading frames for " + path_ + ": " +
                             Tail(log_path_, 2000) + " (log: " + log_path_ + ")");
  }
  ++frames_;
}

void VideoWriter::Close() {
  if (pid_ < 0) return;
  ::close(pipe_fd_);
  pipe_fd_ = -1;
  int status = 0;
  while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  pid_ = -1;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::remove(tmp_path_.c_str());
    throw std::runtime_error(fmt::format("ffmpeg failed ({} {}) making {}: {} (log: {})",
                                         WIFEXITED(status) ? "exit" : "signal",
                                         WIFEXITED(status) ? WEXITSTATUS(status) : WTERMSIG(status),
                                         path_, Tail(log_path_, 2000), log_path_));
  }
  if (std::rename(tmp_path_.c_str(), path_.c_str()) != 0) {
    const int err = errno;
    std::remove(tmp_path_.c_str());
    throw std::runtime_error("cannot move the video into place at " + path_ + ": " +
                             std::strerror(err));
  }
  std::remove(log_path_.c_str());
}

}  // namespace lama::render
