// Fixtures shared by the cloud tests.
#pragma once

#include <iostream>
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <random>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <pcl/io/pcd_io.h>
#include "reference/reference.h"
#include "ris/core/error.h"
#include "ris/cloud/features.h"
#include "ris/cloud/io.h"
#include "ris/cloud/segmentation.h"
#include "ris/cloud/synthetic_tabletop.h"
#include "support/test_util.h"

namespace ris::cloud {

// The default 640 × 480 tabletop shrunk by `factor`: the same field of view at 1/factor of the resolution.
inline SyntheticTabletopParams small_tabletop_params(int factor) {
  SyntheticTabletopParams sp;
  sp.width = 640 / factor;
  sp.height = 480 / factor;
  sp.intrinsics = {525.0 / factor, 525.0 / factor, 0.5 * (640 / factor - 1), 0.5 * (480 / factor - 1)};
  return sp;
}

// One scene per seed, generated once for the whole file.
inline const SyntheticTabletop& scene(std::uint64_t seed) {
  static std::map<std::uint64_t, SyntheticTabletop> cache;
  auto it = cache.find(seed);
  if (it == cache.end()) {
    SyntheticTabletopParams p;
    p.seed = seed;
    it = cache.emplace(seed, make_synthetic_tabletop(p)).first;
  }
  return it->second;
}

inline bool bitwise_equal_cloud(const ColorCloud& a, const ColorCloud& b) {
  if (a.width != b.width || a.height != b.height || a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const auto& p = a[i];
    const auto& q = b[i];
    const auto same = [](float x, float y) { return std::bit_cast<std::uint32_t>(x) == std::bit_cast<std::uint32_t>(y); };
    if (!same(p.x, q.x) || !same(p.y, q.y) || !same(p.z, q.z) || p.rgba != q.rgba) return false;
  }
  return true;
}

}  // namespace ris::cloud
