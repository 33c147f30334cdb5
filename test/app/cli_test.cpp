// End-to-end tests of the ris command-line program: exit codes and messages a user sees.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sys/wait.h>

#include <nlohmann/json.hpp>

#include "support/cli_fixture.h"

namespace {

using ris::test::Cli;
using ris::test::Result;
using ::testing::HasSubstr;

TEST_F(Cli, TeachWordsPredictRecognize) {
  ASSERT_EQ(ris("teach top left -f 20,80" + db()).code, 0);
  ASSERT_EQ(ris("teach top right -f 80,82" + db()).code, 0);
  ASSERT_EQ(ris("teach bottom left -f 18,20" + db()).code, 0);
  const Result words = ris("words" + db());
  EXPECT_EQ(words.code, 0);
  EXPECT_THAT(words.out, HasSubstr("left"));
  EXPECT_THAT(words.out, HasSubstr("4 words, 3 pushes"));
  const Result predict = ris("predict bottom right --json" + db());
  EXPECT_EQ(predict.code, 0) << predict.out;
  EXPECT_THAT(predict.out, HasSubstr("\"algorithm\": \"contextual\""));
  for (const char* a : {"basic", "enhanced"}) {
    const Result r = ris(std::string("predict top left -a ") + a + db());
    EXPECT_EQ(r.code, 0) << r.out;
    EXPECT_THAT(r.out, HasSubstr(std::string(a) + " prediction"));
  }
  std::ofstream(dir_ / "scene.json")
      << R"([{"label": "a", "features": [80, 20], "position": [0.1, 0.2, 0.0]}, {"label": "b", "features": [20, 80]}])";
  const Result rec = ris("recognize --scene " + (dir_ / "scene.json").string() + " top left" + db());
  EXPECT_EQ(rec.code, 0) << rec.out;
  EXPECT_THAT(rec.out, HasSubstr("1. b"));
}

TEST_F(Cli, ImportExportRoundTrip) {
  ASSERT_EQ(ris("teach red square -f 0.9,1 --source camera" + db()).code, 0);
  ASSERT_EQ(ris("export " + (dir_ / "k.json").string() + db()).code, 0);
  ASSERT_EQ(ris("export " + (dir_ / "k.csv").string() + db()).code, 0);
  const std::string other = " --db " + (dir_ / "other.db").string();
  ASSERT_EQ(ris("import " + (dir_ / "k.json").string() + other).code, 0);
  const Result r = ris("import " + (dir_ / "k.csv").string() + other);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_THAT(ris("words" + other).out, HasSubstr("2 pushes"));
}

TEST_F(Cli, CsvRoundTripKeepsTheSchemaSoAPeriodicHueStaysPeriodic) {
  std::ofstream(dir_ / "schema.json") << R"([{"name": "hue", "unit": "deg", "lo": 0, "hi": 180, "periodic": true}])";
  ASSERT_EQ(ris("schema " + (dir_ / "schema.json").string() + db()).code, 0);
  ASSERT_EQ(ris("teach red -f 2" + db()).code, 0);
  ASSERT_EQ(ris("teach red -f 178" + db()).code, 0);
  ASSERT_EQ(ris("export " + (dir_ / "k.csv").string() + db()).code, 0);
  const std::string other = " --db " + (dir_ / "other.db").string();
  ASSERT_EQ(ris("import " + (dir_ / "k.csv").string() + other).code, 0);
  const Result r = ris("predict red -a basic --json" + other);
  ASSERT_EQ(r.code, 0) << r.out;
  const double hue = nlohmann::json::parse(r.out)["features"]["hue"].get<double>();
  EXPECT_LT(std::min(hue, 180 - hue), 1e-6) << "a hue of 2 and 178 degrees averages to 0 (180), not " << hue;
}

TEST_F(Cli, ForgetRemovesAPushOrAWordAndKeepsARecord) {
  ASSERT_EQ(ris("teach red box -f 1,2" + db()).code, 0);
  ASSERT_EQ(ris("teach blue -f 3,4" + db()).code, 0);
  EXPECT_TRUE(fails("forget" + db(), 1, {"exactly one of --push, --word or --list"}));
  EXPECT_TRUE(fails("forget --push 9" + db(), 1, {"no push 9 to forget"}));
  EXPECT_TRUE(fails("forget --push 2 --reason mistaken --by ana" + db(), 0, {"forgot 1 push(es)", "1 remain"}));
  EXPECT_TRUE(fails("forget --word box" + db(), 0, {"forgot the word 'box' in 1 push(es)"}));
  EXPECT_TRUE(fails("words" + db(), 0, {"1 words, 1 pushes"}));
  EXPECT_TRUE(fails("forget --list" + db(), 0, {"push 2 (blue,", "by ana, because mistaken", "the word 'box'"}));
  EXPECT_TRUE(fails("check" + db(), 0, {"sound (1 pushes, 1 words)"}));
  EXPECT_TRUE(fails("teach green -f 5,6" + db(), 0, {"push 3:"}));  // ids are not reused
}

TEST_F(Cli, OutOfRangeFeaturesAndPredictionsAreNamed) {
  std::ofstream(dir_ / "schema.json") << R"([{"name": "x", "unit": "px", "lo": 0, "hi": 100},
                                             {"name": "y", "unit": "px", "lo": 0, "hi": 100}])";
  ASSERT_EQ(ris("schema " + (dir_ / "schema.json").string() + db()).code, 0);
  EXPECT_TRUE(fails("teach top -f 1e160,2" + db(), 1, {"feature 0 ('x') is 1e+160", "range 0..100"}));
  for (const char* x : {"10", "20", "30"}) {
    const double v = std::stod(x);
    ASSERT_EQ(ris("teach lower -f " + std::string(x) + "," + std::to_string(v + 10) + db()).code, 0);
    ASSERT_EQ(ris("teach upper -f " + std::string(x) + "," + std::to_string(0.9 * v + 20) + db()).code, 0);
  }
  EXPECT_TRUE(fails("predict lower upper -a basic" + db(), 0, {"warning: the predicted 'y' is 110 px, outside its range"}));
}

TEST_F(Cli, BadInputGivesClearMessagesAndExitCodes) {
  ASSERT_EQ(ris("teach top left -f 20,80" + db()).code, 0);
  Result r = ris("predict top lefft" + db());
  EXPECT_EQ(r.code, 1);
  EXPECT_THAT(r.out, HasSubstr("unknown word 'lefft'"));
  EXPECT_THAT(r.out, HasSubstr("left"));
  EXPECT_TRUE(fails("teach top -f 1,2,3" + db(), 1, {"3 features but the Feature Space has dimension 2"}));
  EXPECT_TRUE(fails("teach top -f nan,2" + db(), 1, {"feature 0"}));
  // Feature values are decimal numbers, each one there: no empty item, no hexadecimal.
  EXPECT_TRUE(fails("teach top -f 1,,2" + db(), 1, {"--features '1,,2'", "value 1 is empty"}));
  EXPECT_TRUE(fails("teach top -f 0x10,1" + db(), 1, {"value 0 '0x10' is not a decimal number"}));
  EXPECT_TRUE(fails("teach top -f 1,2," + db(), 1, {"value 2 is empty"}));
  EXPECT_TRUE(fails("predict top --db " + (dir_ / "missing.db").string(), 3, {"missing.db"}));
  EXPECT_FALSE(std::filesystem::exists(dir_ / "missing.db"));
  EXPECT_TRUE(fails("experiment spatial --seeds 3,-5", 1, {"--seeds '3,-5'"}));
  std::ofstream(dir_ / "corrupt.db") << "this is not a database, just text that is long enough to be a header....";
  EXPECT_TRUE(fails("words --db " + (dir_ / "corrupt.db").string(), 3, {"corrupt.db"}));
  r = ris("fly" + db());
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(fails("predict top -a oracle" + db(), 2, {"oracle"}));
}

TEST_F(Cli, EmptyStoreIsExplained) {
  ASSERT_EQ(ris("schema " + std::string("--help")).code, 0);
  std::ofstream(dir_ / "schema.json") << R"([{"name": "x", "unit": "px", "lo": 0, "hi": 100}])";
  ASSERT_EQ(ris("schema " + (dir_ / "schema.json").string() + db()).code, 0);
  const Result r = ris("predict top" + db());
  EXPECT_EQ(r.code, 1);
  EXPECT_THAT(r.out, HasSubstr("empty"));
}

TEST_F(Cli, SpatialExperimentJson) {
  const Result r = ris("experiment spatial --seed 3 --json --out " + (dir_ / "spatial").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr("\"cell_score\""));
  EXPECT_THAT(r.out, HasSubstr("\"possessive\""));
  EXPECT_TRUE(std::filesystem::exists(dir_ / "spatial" / "report.md"));
  EXPECT_TRUE(std::filesystem::exists(dir_ / "spatial" / "fig7_7_contextual.png"));
  // The taught knowledge is kept in stores that answer queries afterwards.
  const Result p = ris("predict your top left --db " + (dir_ / "spatial" / "possessive.db").string());
  EXPECT_EQ(p.code, 0) << p.out;
  EXPECT_THAT(p.out, HasSubstr("centroid_x"));
}

}  // namespace
