#include "ris/core/seed.h"

#include <gtest/gtest.h>

#include <set>

namespace ris {
namespace {

TEST(Seed, StreamsAreSplitMix64sOutputs) {
  // The first outputs of SplitMix64 seeded with 0 (the reference implementation's).
  EXPECT_EQ(derive_seed(0, 0), 0xe220a8397b1dcdafull);
  EXPECT_EQ(derive_seed(0, 1), 0x6e789e6aa1b965f4ull);
  EXPECT_EQ(derive_seed(0, 2), 0x06c45d188009454full);
  static_assert(derive_seed(0, 0) == 0xe220a8397b1dcdafull, "derived at compile time too");
}

TEST(Seed, NamedStreamsAreTheSameEverywhere) {
  // FNV-1a, not std::hash: the same value under any standard library.
  EXPECT_EQ(stream_id(""), 0xcbf29ce484222325ull);
  EXPECT_EQ(stream_id("a"), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(derive_seed(1, "wax"), derive_seed(1, stream_id("wax")));
  EXPECT_NE(derive_seed(1, "wax"), derive_seed(1, "push"));
  EXPECT_NE(derive_seed(1, "wax"), derive_seed(2, "wax"));
}

TEST(Seed, NearbySeedsAndStreamsGiveDistinctSeeds) {
  std::set<std::uint64_t> seen;
  for (std::uint64_t seed = 0; seed < 100; ++seed)
    for (std::uint64_t stream = 0; stream < 100; ++stream) seen.insert(derive_seed(seed * 1000003, stream));
  EXPECT_EQ(seen.size(), 10000u);
}

}  // namespace
}  // namespace ris
