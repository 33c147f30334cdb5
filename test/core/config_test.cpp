#include "ris/core/config.h"

#include <gtest/gtest.h>

#include <fstream>

#include "support/test_util.h"

namespace ris::config {
namespace {

enum class Shape { disc, square };
inline constexpr auto kShapes = enum_table<Shape>({{"disc", Shape::disc}, {"square", Shape::square}});

struct Inner {
  double radius_m = 0.01;
  template <class V>
  void fields(V& v) {
    v("radius_m", radius_m);
  }
};

struct Params {
  int count = 3;
  std::uint64_t seed = 1;
  double scale = 0.5;
  bool on = false;
  std::string name = "a";
  Shape shape = Shape::disc;
  std::optional<double> target;
  std::vector<int> sizes = {1, 2};
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::VectorXd weights;
  Inner inner;
  std::vector<Inner> parts;
  void validate() const {
    if (count < 0) throw InputError("params: count must be >= 0");
  }
  template <class V>
  void fields(V& v) {
    v("count", count)("seed", seed)("scale", scale)("on", on)("name", name)("shape", shape, kShapes)("target", target)(
        "sizes", sizes)("origin", origin)("weights", weights)("inner", inner)("parts", parts);
  }
};

Params changed() {
  Params p;
  p.count = 7;
  p.seed = 18446744073709551615ull;
  p.scale = -2.25;
  p.on = true;
  p.name = "b";
  p.shape = Shape::square;
  p.target = 0.125;
  p.sizes = {4};
  p.origin = Eigen::Vector3d(1, 2, 3);
  p.weights = Eigen::Vector2d(0.5, 4);
  p.inner.radius_m = 0.2;
  p.parts = {Inner{0.3}, Inner{0.4}};
  return p;
}

TEST(Config, WritesAndReadsEveryFieldTheStructLists) {
  const Params p = changed();
  const nlohmann::json j = to_json(p);
  EXPECT_EQ(j["shape"], "square");
  EXPECT_EQ(j["inner"]["radius_m"], 0.2);
  EXPECT_EQ(j["origin"], nlohmann::json::array({1, 2, 3}));
  const Params q = from_json<Params>(j, "params");
  EXPECT_EQ(to_json(q), j);
  EXPECT_EQ(q.seed, p.seed);
  EXPECT_EQ(q.shape, Shape::square);
  EXPECT_EQ(q.origin, p.origin);
  EXPECT_EQ(q.weights, p.weights);
  ASSERT_EQ(q.parts.size(), 2u);
  EXPECT_EQ(q.parts[1].radius_m, 0.4);
  // null is an empty optional.
  EXPECT_EQ(to_json(Params{})["target"], nullptr);
  EXPECT_FALSE(from_json<Params>(nlohmann::json{{"target", nullptr}}, "params").target);
}

TEST(Config, AFieldLeftOutKeepsTheValueItHad) {
  Params base = changed();
  read_into(nlohmann::json{{"count", 9}, {"inner", nlohmann::json::object()}}, "params", base);
  EXPECT_EQ(base.count, 9);
  EXPECT_EQ(base.name, "b");
  EXPECT_EQ(base.inner.radius_m, 0.2);
  EXPECT_EQ(from_json<Params>(nlohmann::json::object(), "params").count, 3);
}

TEST(Config, EveryErrorNamesThePathWhatWasExpectedAndWhatCame) {
  const auto bad = [](const nlohmann::json& j) { return from_json<Params>(j, "params"); };
  RIS_EXPECT_THROW_MSG(bad({{"count", 2.5}}), InputError, "params.count: expected an integer in [", "got 2.5");
  RIS_EXPECT_THROW_MSG(bad({{"seed", -1}}), InputError, "params.seed: expected an integer in [0, 18446744073709551615]",
                       "got -1");
  RIS_EXPECT_THROW_MSG(bad({{"count", 3000000000}}), InputError, "params.count", "got 3000000000");
  RIS_EXPECT_THROW_MSG(bad({{"scale", "big"}}), InputError, "params.scale: expected a number, got 'big'");
  RIS_EXPECT_THROW_MSG(bad({{"on", "yes"}}), InputError, "params.on: expected true or false, got 'yes'");
  RIS_EXPECT_THROW_MSG(bad({{"name", 3}}), InputError, "params.name: expected a string, got 3");
  RIS_EXPECT_THROW_MSG(bad({{"shape", "ring"}}), InputError, "params.shape: expected disc or square, got 'ring'");
  RIS_EXPECT_THROW_MSG(bad({{"shape", 1}}), InputError, "params.shape: expected disc or square, got 1");
  RIS_EXPECT_THROW_MSG(bad({{"sizes", {1, "x"}}}), InputError, "params.sizes[1]: expected an integer");
  RIS_EXPECT_THROW_MSG(bad({{"origin", {1, 2}}}), InputError, "params.origin: expected an array of 3 numbers");
  RIS_EXPECT_THROW_MSG(bad({{"inner", {{"radius", 1}}}}), InputError, "params.inner.radius: expected one of the fields radius_m",
                       "unknown field 'radius'");
  RIS_EXPECT_THROW_MSG(bad({{"parts", {{{"radius_m", "x"}}}}}), InputError, "params.parts[0].radius_m: expected a number");
  RIS_EXPECT_THROW_MSG(bad({{"cuont", 1}}), InputError, "params.cuont", "count, seed, scale", "unknown field 'cuont'");
  RIS_EXPECT_THROW_MSG(bad(nlohmann::json::array()), InputError, "params: expected an object, got []");
  // What was read is validated.
  RIS_EXPECT_THROW_MSG(bad({{"count", -1}}), InputError, "count must be >= 0");
}

struct Intrinsics {
  double fx = 0;
  template <class V>
  void fields(V& v) {
    v("fx", fx, required);
  }
};

TEST(Config, ARequiredFieldMustBeThere) {
  RIS_EXPECT_THROW_MSG(from_json<Intrinsics>(nlohmann::json::object(), "intrinsics"), InputError,
                       "intrinsics.fx: expected a value (the field is required), got missing");
  EXPECT_EQ(from_json<Intrinsics>(nlohmann::json{{"fx", 525}}, "intrinsics").fx, 525.0);
  EXPECT_EQ(to_json(Intrinsics{2.0}), (nlohmann::json{{"fx", 2.0}}));
}

TEST(Config, EnumTablesNameParseAndListTheirValues) {
  EXPECT_EQ(kShapes.name(Shape::square), "square");
  EXPECT_EQ(kShapes.find("disc"), Shape::disc);
  EXPECT_FALSE(kShapes.find("ring"));
  EXPECT_EQ(kShapes.names(), (std::vector<std::string>{"disc", "square"}));
  RIS_EXPECT_THROW_MSG(kShapes.parse("ring", "shape"), InputError, "shape: expected disc or square, got 'ring'");
  EXPECT_EQ(either({"a"}), "a");
  EXPECT_EQ(either({"a", "b", "c"}), "a, b or c");
}

TEST(Config, JsonFilesAreReadOrNamed) {
  const test::TempDir dir;
  std::ofstream(dir / "good.json") << R"({"count": 4})";
  std::ofstream(dir / "bad.json") << "{count: 4";
  EXPECT_EQ(from_json<Params>(read_json_file(dir / "good.json"), "params").count, 4);
  RIS_EXPECT_THROW_MSG(read_json_file(dir / "bad.json"), InputError, "bad.json", "not valid JSON");
  RIS_EXPECT_THROW_MSG(read_json_file(dir / "none.json"), InputError, "cannot read", "none.json");
}

}  // namespace
}  // namespace ris::config

TEST(Config, ANumberBeyondADoubleIsBadJsonNotAnInternalError) {
  const ris::test::TempDir dir;
  std::ofstream(dir / "big.json") << R"({"window": 1e400})";
  RIS_EXPECT_THROW_MSG(ris::config::read_json_file(dir / "big.json"), ris::InputError, "big.json", "is not valid JSON");
}
