#include "renders/progress.h"

#include <fmt/format.h>
#include <unistd.h>

namespace lama::render {

Progress::Progress(std::ostream& out, bool interactive, std::string label, int total)
    : out_(out), interactive_(interactive), label_(std::move(label)), total_(total) {}

bool Progress::IsTerminal(std::FILE* stream) { return isatty(fileno(stream)) != 0; }

std::string Progress::Line(int done, const std::string& detail) const {
  std::string line = total_ > 0 ? fmt::format("{} {}/{} ({:3d}%)", label_, done, total_,
                                              static_cast<int>(100.0 * done / total_))
                                : fmt::format("{} {}", label_, done);
  if (!detail.empty()) line += "  " + detail;
  return line;
}

void Progress::Update(int done, const std::string& detail) {
  if (interactive_) {
    const auto now = std::chrono::steady_clock::now();
    if (drawn_ && now - last_draw_ < std::chrono::milliseconds(100)) return;
    last_draw_ = now;
    drawn_ = true;
    out_ << "\r" << Line(done, detail) << "\x1b[K" << std::flush;
    return;
  }
  const int step = total_ > 0 ? std::max(1, total_ / 10) : 100;
  const bool last = total_ > 0 && done == total_;
  if (!last && last_printed_ >= 0 && done / step == last_printed_ / step) return;
  last_printed_ = done;
  out_ << Line(done, detail) << "\n" << std::flush;
}

void Progress::Finish(const std::string& summary) {
  if (interactive_) {
    out_ << "\r" << label_ << ": " << summary << "\x1b[K\n" << std::flush;
  } else {
    out_ << label_ << ": " << summary << "\n" << std::flush;
  }
}

}  // namespace lama::render
