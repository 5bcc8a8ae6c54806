#include "engine/common/error.h"

namespace lama {

std::string SourceLocation::ToString() const {
  std::string out = file.empty() ? std::string("<input>") : file;
  if (line > 0) {
    out += ":" + std::to_string(line);
    if (col > 0) out += ":" + std::to_string(col);
  }
  return out;
}

void ThrowCheckFailure(const char* condition, const char* file, int line,
                       const std::string& detail) {
  std::string what = std::string("internal check failed: ") + condition + " at " + file + ":" +
                     std::to_string(line);
  if (!detail.empty()) what += " (" + detail + ")";
  throw InternalError(what);
}

}  // namespace lama
