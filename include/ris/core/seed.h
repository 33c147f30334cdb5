// Seeds for everything stochastic. A component that needs several independent random streams from one user
// seed derives each with derive_seed(seed, stream), numbered or named: SplitMix64 (Steele, Lea and Flood 2014)
// over the seed, so the streams are decorrelated, the same on every platform and standard library (std::hash
// is neither), and a change of seed changes every stream.
#pragma once

#include <cstdint>
#include <string_view>

namespace ris {

/// SplitMix64's output function (Steele, Lea and Flood 2014): a bijection of 64-bit values that mixes every
/// input bit into every output bit.
constexpr std::uint64_t splitmix64_mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

/// The seed of stream `stream` of a run seeded with `seed`: output number `stream` (from 0) of a SplitMix64
/// generator seeded with `seed`.
constexpr std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream) {
  return splitmix64_mix(seed + 0x9e3779b97f4a7c15ull * (stream + 1));
}

/// A stream named by text (an action's name, a word): FNV-1a of its bytes, the same everywhere.
constexpr std::uint64_t stream_id(std::string_view name) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (char c : name) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ull;
  }
  return h;
}

/// The seed of the stream named `name`.
constexpr std::uint64_t derive_seed(std::uint64_t seed, std::string_view name) {
  return derive_seed(seed, stream_id(name));
}

}  // namespace ris
