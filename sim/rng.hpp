// Deterministic random numbers for the simulator.
//
// Every noise draw comes from a counter-seeded splitmix64 stream keyed on (seed, frame, sensor,
// row), so a dataset is byte-identical for a given seed whatever the thread count or the order
// in which TBB runs image rows. std::normal_distribution is avoided on purpose: its algorithm is
// implementation-defined, and datasets must not change with the standard library.
#pragma once

#include <cmath>
#include <cstdint>

namespace lintel::sim {

inline std::uint64_t splitmix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// Seed of one noise stream, e.g. stream_seed(seed, frame, kDepthStream, row).
inline std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t a, std::uint64_t b = 0,
                                 std::uint64_t c = 0) {
  return splitmix64(splitmix64(splitmix64(seed ^ 0x6c696e74656cULL) ^ a) ^ (b * 0x100000001b3ULL)) ^
         splitmix64(c + 0x51ed2701ULL);
}

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}

  std::uint64_t next() {
    state_ += 0x9e3779b97f4a7c15ULL;
    return splitmix64(state_);
  }
  // Uniform in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  // Standard normal (Box-Muller; the second value of each pair is kept for the next call).
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u1 = uniform();
    if (u1 < 1e-300) u1 = 1e-300;
    const double u2 = uniform();
    const double radius = std::sqrt(-2.0 * std::log(u1));
    constexpr double kTwoPi = 6.283185307179586476925;
    spare_ = radius * std::sin(kTwoPi * u2);
    has_spare_ = true;
    return radius * std::cos(kTwoPi * u2);
  }
  double normal(double sigma) { return sigma * normal(); }

 private:
  std::uint64_t state_;
  double spare_ = 0;
  bool has_spare_ = false;
};

// Stream ids, one per sensor kind, so sensors never share noise.
enum Stream : std::uint64_t {
  kDepthStream = 1,
  kLaserStream = 2,
  kColorStream = 3,
  kLeftStream = 4,
  kRightStream = 5,
  kOdometryStream = 6,
};

}  // namespace lintel::sim
