#pragma once
// Progress of a long job (frames rendered, video encoded) for the user: one line rewritten in
// place on a terminal, plain lines now and then otherwise (logs, CI).

#include <chrono>
#include <cstdio>
#include <ostream>
#include <string>

namespace lama::render {

class Progress {
 public:
  // `interactive`: rewrite one line with '\r' (a terminal) rather than print lines. `total`: the
  // number of items expected, or 0 when unknown.
  Progress(std::ostream& out, bool interactive, std::string label, int total = 0);

  // Whether `stream` is a terminal.
  static bool IsTerminal(std::FILE* stream);

  void set_total(int total) { total_ = total; }
  // `done` items so far; `detail` is appended ("t = 1.250 s"). On a terminal the line is redrawn
  // at most ten times a second; otherwise a line is printed at every tenth of the total (every
  // 100 items when the total is unknown).
  void Update(int done, const std::string& detail = "");
  // The last line, with `summary` ("120 frames in 4.1 s"), and a newline.
  void Finish(const std::string& summary);

 private:
  std::string Line(int done, const std::string& detail) const;

  std::ostream& out_;
  bool interactive_;
  std::string label_;
  int total_;
  int last_printed_ = -1;
  std::chrono::steady_clock::time_point last_draw_{};
  bool drawn_ = false;
};

}  // namespace lama::render
