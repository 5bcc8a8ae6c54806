#pragma once
// Seeded random streams for the simulator. One run seed drives everything random in a run; each
// purpose ("axis-error", "placement", "sensor", ...) draws from its own stream derived from the
// seed and the purpose's name, so that adding a draw in one place does not shift the others.
//
// The generator is SplitMix64 and the distributions are written out here (not <random>'s, whose
// algorithms the standard leaves to the library), so a seed gives the same numbers everywhere.

#include <cstdint>
#include <string_view>

namespace lama {

class RandomStream {
 public:
  RandomStream(std::uint64_t run_seed, std::string_view purpose);

  std::uint64_t NextU64();
  double Uniform01();                    // [0, 1)
  double Uniform(double lo, double hi);  // [lo, hi)
  double Gaussian();                     // mean 0, standard deviation 1 (Box-Muller)

 private:
  std::uint64_t state_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace lama
