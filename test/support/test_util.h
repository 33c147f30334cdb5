// Helpers shared by the ris tests: a temporary directory, exception-message checks, file bytes, an exact
// comparison of two Semantic Point Clouds, and seeded random clouds.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <initializer_list>
#include <atomic>
#include <bit>
#include <chrono>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <typeinfo>
#include <vector>

#include <nlohmann/json.hpp>

#include "ris/grounding/semantic_point_cloud.h"

namespace ris::test {

/// `prefix` followed by the decimal `n`, e.g. label("w", 3) == "w3".
inline std::string label(std::string prefix, long long n) {
  prefix += std::to_string(n);
  return prefix;
}

/// A fresh directory under the system temporary directory, removed with its content on destruction.
class TempDir {
 public:
  TempDir() {
    static std::atomic<int> counter{0};
    std::string name = "ris_test";
    if (const auto* info = ::testing::UnitTest::GetInstance()->current_test_info()) {
      ((name += "_") += info->test_suite_name()) += "_";
      name += info->name();
    }
    const auto now = std::chrono::steady_clock::now().time_since_epoch().count();
    for (const long long part : {static_cast<long long>(::getpid()), static_cast<long long>(counter++),
                                 static_cast<long long>(now)}) {
      name += label("_", part);
    }
    path_ = std::filesystem::temp_directory_path() / name;
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

/// Runs `f`, expecting it to throw `E`; returns what(). Records a failure (and returns a marker that matches
/// no expected text) when nothing or another exception type is thrown.
template <class E, class F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected " << typeid(E).name() << ", got " << typeid(e).name() << ": " << e.what();
    return "<wrong exception type>";
  }
  ADD_FAILURE() << "expected " << typeid(E).name() << ", nothing was thrown";
  return "<nothing thrown>";
}

/// Expects `statement` to throw `Exception` whose message contains each of the following strings.
#define RIS_EXPECT_THROW_MSG(statement, Exception, ...)                                                 \
  do {                                                                                                  \
    const std::string ris_message_ = ::ris::test::message_of<Exception>([&] { statement; });           \
    for (const std::string& ris_part_ : std::vector<std::string>{__VA_ARGS__}) {                      \
      EXPECT_PRED_FORMAT2(::testing::IsSubstring, ris_part_, ris_message_) << "thrown by: " #statement; \
    }                                                                                                   \
  } while (false)

inline std::string read_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void write_bytes(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  ASSERT_TRUE(out.good()) << "cannot write " << path;
}

/// A vector of the given values: vec({1, 2, 3}).
inline Eigen::VectorXd vec(std::initializer_list<double> values) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (double x : values) v[i++] = x;
  return v;
}

/// Bitwise equality, so that -0.0 differs from 0.0 and every digit counts.
inline bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

/// Expects the two clouds to hold the same pushes (ids, words, bit-identical features, provenance) and,
/// when `compare_schema`, the same schema.
inline void expect_same_cloud(const grounding::SemanticPointCloud& expected, const grounding::SemanticPointCloud& actual,
                              bool compare_schema = true) {
  if (compare_schema) {
    EXPECT_TRUE(expected.schema() == actual.schema()) << "schemas differ";
  }
  ASSERT_EQ(expected.pushes().size(), actual.pushes().size());
  for (std::size_t i = 0; i < expected.pushes().size(); ++i) {
    const grounding::Push& e = expected.pushes()[i];
    const grounding::Push& a = actual.pushes()[i];
    EXPECT_EQ(e.id, a.id) << "push " << i;
    EXPECT_EQ(e.words, a.words) << "push " << i;
    EXPECT_EQ(e.provenance.source, a.provenance.source) << "push " << i;
    EXPECT_EQ(e.provenance.time_utc, a.provenance.time_utc) << "push " << i;
    EXPECT_EQ(e.provenance.image_path, a.provenance.image_path) << "push " << i;
    ASSERT_EQ(e.features.size(), a.features.size()) << "push " << i;
    for (Eigen::Index k = 0; k < e.features.size(); ++k) {
      EXPECT_TRUE(same_bits(e.features[k], a.features[k]))
          << "push " << i << " feature " << k << ": " << e.features[k] << " vs " << a.features[k];
    }
  }
  EXPECT_EQ(expected.dictionary(), actual.dictionary());
  EXPECT_EQ(expected.points().size(), actual.points().size());
}

/// A cloud of `words` words in `dim` identity-normalized dimensions: each push has `per_push` distinct
/// random words and features drawn around a per-word centre (spread `spread`), so that words differ.
inline grounding::SemanticPointCloud random_cloud(std::uint64_t seed, int words, int pushes, int dim, int per_push = 3,
                                                  double spread = 0.1) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> g(0.0, spread);
  std::vector<Eigen::VectorXd> centres;
  for (int w = 0; w < words; ++w) centres.push_back(Eigen::VectorXd::NullaryExpr(dim, [&] { return u(rng); }));
  grounding::SemanticPointCloud cloud(features::FeatureSchema::identity(static_cast<std::size_t>(dim)));
  std::uniform_int_distribution<int> pick(0, words - 1);
  for (int p = 0; p < pushes; ++p) {
    std::vector<int> ids;
    while (static_cast<int>(ids.size()) < per_push) {
      const int w = pick(rng);
      if (std::find(ids.begin(), ids.end(), w) == ids.end()) ids.push_back(w);
    }
    Eigen::VectorXd f = Eigen::VectorXd::Zero(dim);
    for (int w : ids) f += centres[static_cast<std::size_t>(w)];
    f /= per_push;
    for (int k = 0; k < dim; ++k) f[k] += g(rng);
    std::vector<std::string> names;
    for (int w : ids) names.push_back("w" + std::to_string(w));
    cloud.push(names, f, {"test", "2026-01-01T00:00:00.000Z", ""});
  }
  return cloud;
}

/// Default parameters with `set` applied: e.g. with<GaParams>([](auto& p) { p.tournament = 2; }).
template <class Params, class Set>
Params with(Set&& set) {
  Params p;
  set(p);
  return p;
}

/// Every value of `part` stands in `whole` (objects field by field, recursively; other values by equality).
inline ::testing::AssertionResult json_contains(const nlohmann::json& whole, const nlohmann::json& part,
                                                const std::string& path = "") {
  if (part.is_object() && whole.is_object()) {
    for (const auto& [key, value] : part.items()) {
      const std::string at = path.empty() ? key : path + "." + key;
      if (!whole.contains(key)) return ::testing::AssertionFailure() << at << " is missing";
      if (auto r = json_contains(whole[key], value, at); !r) return r;
    }
    return ::testing::AssertionSuccess();
  }
  if (whole == part) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << (path.empty() ? "the value" : path) << " is " << whole.dump() << ", expected "
                                       << part.dump();
}

/// Parameters read from `given` (fields it does not name keep their defaults, and validate() runs): writing
/// them gives back every given value, and reading what they write gives the same parameters. Returns them for
/// further checks.
template <class Params>
Params expect_json_round_trip(const nlohmann::json& given) {
  const Params p = Params::from_json(given);
  const nlohmann::json written = p.to_json();
  EXPECT_TRUE(json_contains(written, given));
  EXPECT_EQ(Params::from_json(written).to_json(), written);
  return p;
}

}  // namespace ris::test
