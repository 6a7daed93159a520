#pragma once
// Reproducible random draws: std::mt19937_64 (its output sequence is fixed by the standard)
// and a Box-Muller normal written here, so the same seed gives the same numbers with any
// standard library. Each error source has its own stream, so switching one source on does not
// shift the draws of another.

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

namespace vservo {

// Independent stream seeds from one scenario seed (SplitMix64 of seed and stream id).
inline std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

enum class Stream : std::uint64_t { image_noise = 1, link_length = 2 };

class Rng {
 public:
  Rng() = default;
  Rng(std::uint64_t seed, Stream s) : eng_(stream_seed(seed, static_cast<std::uint64_t>(s))) {}

  // Uniform in (0, 1]: never 0, so log() below is finite.
  double uniform() {
    return (static_cast<double>(eng_() >> 11) + 1.0) * 0x1.0p-53;
  }

  // Standard normal (Box-Muller, both values used).
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double r = std::sqrt(-2.0 * std::log(uniform()));
    const double a = 2.0 * std::numbers::pi * uniform();
    spare_ = r * std::sin(a);
    has_spare_ = true;
    return r * std::cos(a);
  }

  // Normal with standard deviation sigma, clipped to [-max, max].
  double clipped_normal(double sigma, double max) {
    const double v = sigma * normal();
    return v > max ? max : (v < -max ? -max : v);
  }

 private:
  std::mt19937_64 eng_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace vservo
