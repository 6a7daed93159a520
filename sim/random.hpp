#pragma once
// Reproducible random draws: xoshiro256** (32 bytes of state, so a State stays cheap to copy)
// and a Box-Muller normal, both written here, so the same seed gives the same numbers with
// any standard library. Each error source has its own stream, so switching one source on does
// not shift the draws of another.

#include <cmath>
#include <cstdint>
#include <numbers>

namespace vservo {

// Independent stream seeds from one scenario seed (SplitMix64 of seed and stream id).
inline std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

enum class Stream : std::uint64_t { image_noise = 1, link_length = 2, sensors = 3, cameras = 4, calibration = 5, scene = 6, tracker = 7, force = 8, mount = 9 };

class Rng {
 public:
  Rng() = default;
  Rng(std::uint64_t seed, Stream s) {
    std::uint64_t x = stream_seed(seed, static_cast<std::uint64_t>(s));
    for (auto& w : s_) w = x = stream_seed(x, 0);  // never all zero
  }

  // xoshiro256** (Blackman and Vigna, 2018)
  std::uint64_t next() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  // Uniform in (0, 1]: never 0, so log() below is finite.
  double uniform() { return (static_cast<double>(next() >> 11) + 1.0) * 0x1.0p-53; }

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
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4] = {1, 2, 3, 4};
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace vservo
