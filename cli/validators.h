#pragma once
// Range checks for numeric command-line options, with messages that name the bound: CLI11's
// PositiveNumber prints its range as 0 to DBL_MAX in full, and its Range lets NaN through.
// A failed check is a CLI::ValidationError: exit 2 with "--option: message".

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string>

namespace lama::cli {

namespace detail {
inline bool ParseNumber(const std::string& text, double* v) {
  char* end = nullptr;
  *v = std::strtod(text.c_str(), &end);
  return end != text.c_str() && *end == '\0';
}
inline std::string Number(double v) {
  std::string s = std::to_string(v);
  s.erase(s.find_last_not_of('0') + 1);
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}
}  // namespace detail

// A finite number in [lo, hi] (lo_open: in (lo, hi]).
inline CLI::Validator FiniteIn(double lo, double hi, bool lo_open = false) {
  const std::string range = (lo_open ? "(" : "[") + detail::Number(lo) + ", " +
                            (std::isinf(hi) ? std::string("inf)") : detail::Number(hi) + "]");
  return CLI::Validator(
      [lo, hi, lo_open, range](std::string& text) -> std::string {
        double v = 0;
        if (!detail::ParseNumber(text, &v)) return "expected a number, got '" + text + "'";
        if (!std::isfinite(v) || v > hi || v < lo || (lo_open && v == lo))
          return "expected a finite number in " + range + ", got " + text;
        return {};
      },
      "NUMBER in " + range);
}

// A whole number of at least `lo` (a count).
inline CLI::Validator WholeAtLeast(long long lo) {
  return CLI::Validator(
      [lo](std::string& text) -> std::string {
        char* end = nullptr;
        errno = 0;
        const long long v = std::strtoll(text.c_str(), &end, 10);
        if (end == text.c_str() || *end != '\0' || errno == ERANGE)
          return "expected a whole number, got '" + text + "'";
        if (v < lo)
          return "expected a whole number of at least " + std::to_string(lo) + ", got " + text;
        return {};
      },
      "INT >= " + std::to_string(lo));
}

// A seed: a whole number in [0, 2^64 - 1]. (CLI11 reads "-1" into an unsigned option as 2^64 - 1.)
inline CLI::Validator SeedNumber() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const bool digits =
            !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
        errno = 0;
        if (digits) (void)std::strtoull(text.c_str(), nullptr, 10);
        if (!digits || errno == ERANGE)
          return "expected a whole number in [0, 18446744073709551615], got '" + text + "'";
        return {};
      },
      "SEED");
}

}  // namespace lama::cli
