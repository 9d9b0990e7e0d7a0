#pragma once

#include <cstdint>
#include <initializer_list>

namespace dockpilot {

/// SplitMix64 finaliser: a well-mixed 64-bit value from any input.
inline std::uint64_t splitmix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

/// Independent stream per (seed, parts...) of the scenario generators: case k does not depend on
/// how many cases are generated.
inline std::uint64_t sub_seed(std::uint64_t seed, std::initializer_list<std::uint64_t> parts) {
  std::uint64_t h = splitmix(seed);
  for (const std::uint64_t p : parts) h = splitmix(h ^ (p + 0x632BE59BD9B4E019ULL));
  return h;
}

}  // namespace dockpilot
