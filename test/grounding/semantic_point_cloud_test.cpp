#include "ris/grounding/semantic_point_cloud.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <regex>

#include "support/test_util.h"
#include "ris/core/error.h"

using ris::InputError;
using ris::UnknownWordError;
using ris::features::FeatureSchema;
using ris::grounding::Provenance;
using ris::grounding::PushOptions;
using ris::grounding::SemanticPointCloud;
using ris::grounding::WordId;
using ris::test::vec;

namespace {

std::vector<std::string> words_of(const SemanticPointCloud& cloud, const std::vector<WordId>& ids) {
  std::vector<std::string> out;
  for (WordId id : ids) out.push_back(cloud.word(id));
  return out;
}

}  // namespace

TEST(SemanticPointCloud, PushAddsOnePointPerWordAtThePushCoordinates) {
  SemanticPointCloud cloud;
  EXPECT_EQ(cloud.dimension(), 0u);
  const Eigen::VectorXd f = vec({0.25, 3.5, -1.0});
  EXPECT_EQ(cloud.push({"Red", "LARGE", "square"}, f), 1);
  EXPECT_EQ(cloud.push({"blue", "square"}, vec({1, 2, 3})), 2);

  EXPECT_EQ(cloud.dimension(), 3u);
  EXPECT_TRUE(cloud.schema() == FeatureSchema::identity(3));
  ASSERT_EQ(cloud.points().size(), 5u);
  ASSERT_EQ(cloud.pushes().size(), 2u);
  EXPECT_EQ(cloud.pushes()[0].words, (std::vector<std::string>{"red", "large", "square"}));  // lower-cased
  for (std::uint32_t p = 0; p < 3; ++p) {
    EXPECT_EQ(cloud.points()[p].push, 0u);
    EXPECT_EQ(cloud.features(p), f) << "point " << p;
  }
  EXPECT_EQ(cloud.word(cloud.points()[1].word), "large");
  EXPECT_EQ(cloud.points_of(cloud.word_id("square")), (std::vector<std::uint32_t>{2, 4}));
  EXPECT_EQ(words_of(cloud, cloud.push_word_ids(1)), (std::vector<std::string>{"blue", "square"}));
  EXPECT_EQ(cloud.dictionary(), (std::vector<std::pair<std::string, std::size_t>>{
                                    {"blue", 1}, {"large", 1}, {"red", 1}, {"square", 2}}));
  const Eigen::MatrixXd square = cloud.normalized_points(cloud.word_id("square"));
  ASSERT_EQ(square.rows(), 2);
  EXPECT_EQ(Eigen::VectorXd(square.row(0).transpose()), f);
  EXPECT_EQ(Eigen::VectorXd(square.row(1).transpose()), vec({1, 2, 3}));
}

TEST(SemanticPointCloud, AccompanyingWordsAreTheOtherWordsOfThePush) {
  SemanticPointCloud cloud;
  cloud.push({"red", "large", "square"}, vec({1, 2}));
  cloud.push({"red", "circle"}, vec({3, 4}));
  EXPECT_EQ(words_of(cloud, cloud.accompanying(0)), (std::vector<std::string>{"large", "square"}));
  EXPECT_EQ(words_of(cloud, cloud.accompanying(1)), (std::vector<std::string>{"red", "square"}));
  EXPECT_EQ(words_of(cloud, cloud.accompanying(2)), (std::vector<std::string>{"red", "large"}));
  EXPECT_EQ(words_of(cloud, cloud.accompanying(3)), (std::vector<std::string>{"circle"}));
  EXPECT_EQ(words_of(cloud, cloud.accompanying(4)), (std::vector<std::string>{"red"}));
}

TEST(SemanticPointCloud, DuplicateWordGivesTwoPointsAndCountsOncePerOtherOccurrence) {
  SemanticPointCloud cloud;
  cloud.push({"big", "Big", "box"}, vec({1}));
  ASSERT_EQ(cloud.points().size(), 3u);
  const WordId big = cloud.word_id("big");
  EXPECT_EQ(cloud.points_of(big).size(), 2u);
  EXPECT_EQ(cloud.word_count(), 2u);
  EXPECT_EQ(words_of(cloud, cloud.accompanying(0)), (std::vector<std::string>{"big", "box"}));
  EXPECT_EQ(words_of(cloud, cloud.accompanying(1)), (std::vector<std::string>{"big", "box"}));
  EXPECT_EQ(words_of(cloud, cloud.accompanying(2)), (std::vector<std::string>{"big", "big"}));
  EXPECT_EQ(cloud.dictionary(), (std::vector<std::pair<std::string, std::size_t>>{{"big", 2}, {"box", 1}}));
}

TEST(SemanticPointCloud, DimensionMismatchNamesBothLengthsAndChangesNothing) {
  SemanticPointCloud cloud;
  cloud.push({"red"}, vec({1, 2, 3}));
  const std::uint64_t revision = cloud.revision();
  RIS_EXPECT_THROW_MSG(cloud.push({"blue"}, vec({1, 2})), InputError, "push has 2 features",
                       "Feature Space has dimension 3");
  RIS_EXPECT_THROW_MSG(cloud.push({"blue"}, vec({1, 2, 3, 4})), InputError, "push has 4 features",
                       "dimension 3", "allow growth");
  EXPECT_EQ(cloud.pushes().size(), 1u);
  EXPECT_EQ(cloud.points().size(), 1u);
  EXPECT_FALSE(cloud.contains("blue"));
  EXPECT_EQ(cloud.revision(), revision);
  EXPECT_EQ(cloud.dimension(), 3u);
}

TEST(SemanticPointCloud, DeclaredSchemaFixesTheFirstPushLength) {
  SemanticPointCloud cloud(FeatureSchema({{"x", "px", 0, 100, false}, {"y", "px", 0, 100, false}}));
  EXPECT_EQ(cloud.dimension(), 2u);
  RIS_EXPECT_THROW_MSG(cloud.push({"red"}, vec({1, 2, 3})), InputError, "push has 3 features",
                       "declared schema has 2");
  EXPECT_EQ(cloud.push({"red"}, vec({50, 25})), 1);
  EXPECT_EQ(cloud.normalized_points(0), Eigen::RowVector2d(0.5, 0.25));
  RIS_EXPECT_THROW_MSG(cloud.set_schema(FeatureSchema::identity(1)), InputError, "schema has 1 features",
                       "dimension 2");
  // A longer schema grows the Feature Space, as a longer push would: the missing feature is imputed.
  cloud.set_schema(FeatureSchema({{"x", "px", 0, 100, false}, {"y", "px", 0, 100, false}, {"z", "px", 0, 10, false}}));
  EXPECT_EQ(cloud.dimension(), 3u);
  cloud.push({"red"}, vec({50, 25, 4}));
  EXPECT_EQ(cloud.features(cloud.points_of(cloud.word_id("red"))[0]), vec({50, 25, 4}));
}

TEST(SemanticPointCloud, GrowthImputesMissingFeaturesWithWordThenCloudMeans) {
  SemanticPointCloud cloud(FeatureSchema({{"x", "px", 0, 10, false}, {"y", "px", 0, 10, false}}));
  const PushOptions grow{.allow_growth = true};
  cloud.push({"green"}, vec({7, 8}));              // push 0: before growth
  cloud.push({"red"}, vec({1, 2}));                // push 1: before growth
  cloud.push({"red"}, vec({3, 4, 5}), {}, grow);   // push 2: grows to n = 3
  cloud.push({"blue", "red"}, vec({0, 0, 11}));    // push 3
  cloud.push({"blue"}, vec({0, 0, 20}));           // push 4
  RIS_EXPECT_THROW_MSG(cloud.push({"x"}, vec({1, 2, 3, 4})), InputError, "allow growth");

  ASSERT_EQ(cloud.dimension(), 3u);
  EXPECT_EQ(cloud.schema()[0].name, "x");
  EXPECT_EQ(cloud.schema()[2].name, "f2");
  EXPECT_EQ(cloud.schema()[0].hi, 10.0);  // the declared features keep their definition
  EXPECT_EQ(cloud.pushes()[1].features.size(), 2);  // old points keep what they were measured with

  // red's push 1 lacks feature 2: the mean over red's points that have it, (5 + 11) / 2.
  const std::uint32_t red_old = cloud.points_of(cloud.word_id("red"))[0];
  EXPECT_EQ(cloud.points()[red_old].push, 1u);
  EXPECT_EQ(cloud.features(red_old), vec({1, 2, 8}));
  // No green point has feature 2: the mean over every push that has it, (5 + 11 + 20) / 3.
  const std::uint32_t green = cloud.points_of(cloud.word_id("green"))[0];
  EXPECT_EQ(cloud.features(green), vec({7, 8, 12}));

  const Eigen::MatrixXd red = cloud.normalized_points(cloud.word_id("red"));
  ASSERT_EQ(red.rows(), 3);
  ASSERT_EQ(red.cols(), 3);
  EXPECT_TRUE(red.row(0).isApprox(Eigen::RowVector3d(0.1, 0.2, 8.0))) << red;
  EXPECT_TRUE(red.row(1).isApprox(Eigen::RowVector3d(0.3, 0.4, 5.0))) << red;
  // Pushes are imputed with cloud means.
  const Eigen::MatrixXd all = cloud.normalized_pushes();
  ASSERT_EQ(all.rows(), 5);
  EXPECT_TRUE(all.row(0).isApprox(Eigen::RowVector3d(0.7, 0.8, 12.0))) << all;
  EXPECT_TRUE(all.row(1).isApprox(Eigen::RowVector3d(0.1, 0.2, 12.0))) << all;
  EXPECT_TRUE(all.row(4).isApprox(Eigen::RowVector3d(0.0, 0.0, 20.0))) << all;
}

TEST(SemanticPointCloud, NonFiniteFeatureErrorNamesItsIndexAndName) {
  SemanticPointCloud named(FeatureSchema({{"x", "px", 0, 1, false}, {"hue", "deg", 0, 180, true}}));
  RIS_EXPECT_THROW_MSG(named.push({"red"}, vec({1, std::nan("")})), InputError, "feature 1 ('hue')", "nan",
                       "expected a finite number");
  SemanticPointCloud anonymous;
  RIS_EXPECT_THROW_MSG(anonymous.push({"red"}, vec({1, 2, std::numeric_limits<double>::infinity()})), InputError,
                       "feature 2 is inf", "expected a finite number");
  EXPECT_TRUE(named.empty());
  EXPECT_TRUE(anonymous.empty());
}

TEST(SemanticPointCloud, RejectsMissingOrMalformedWords) {
  SemanticPointCloud cloud;
  RIS_EXPECT_THROW_MSG(cloud.push({}, vec({1})), InputError, "at least one word");
  RIS_EXPECT_THROW_MSG(cloud.push({"red", ""}, vec({1})), InputError, "a word is empty");
  RIS_EXPECT_THROW_MSG(cloud.push({"red square"}, vec({1})), InputError, "'red square'", "whitespace");
  RIS_EXPECT_THROW_MSG(cloud.push({"tab\tword"}, vec({1})), InputError, "whitespace or a control character");
  RIS_EXPECT_THROW_MSG(cloud.push({"red"}, Eigen::VectorXd()), InputError, "at least one feature");
  EXPECT_TRUE(cloud.empty());
}

TEST(SemanticPointCloud, UnknownWordErrorSuggestsTheNearestWords) {
  SemanticPointCloud cloud;
  cloud.push({"red", "square"}, vec({1}));
  cloud.push({"green", "circle"}, vec({2}));
  cloud.push({"blue", "triangle"}, vec({3}));
  try {
    cloud.word_id("Gren");
    FAIL() << "word_id did not throw";
  } catch (const UnknownWordError& e) {
    EXPECT_EQ(e.word(), "gren");
    const std::string message = e.what();
    EXPECT_PRED_FORMAT2(::testing::IsSubstring, "unknown word 'gren'", message);
    EXPECT_PRED_FORMAT2(::testing::IsSubstring, "nearest known words: green", message);
  }
  EXPECT_EQ(cloud.nearest_words("gren", 1), std::vector<std::string>{"green"});
  EXPECT_EQ(cloud.nearest_words("rad", 2), (std::vector<std::string>{"red", "blue"}));
  EXPECT_EQ(cloud.nearest_words("x", 10).size(), 6u);
  EXPECT_TRUE(cloud.contains("GREEN"));
  EXPECT_FALSE(cloud.contains("gren"));
  EXPECT_FALSE(cloud.contains("not a word"));
}

TEST(SemanticPointCloud, EmptyDictionaryMessageSaysNothingWasTaught) {
  const SemanticPointCloud cloud;
  RIS_EXPECT_THROW_MSG(cloud.word_id("red"), UnknownWordError, "unknown word 'red'", "the dictionary is empty");
}

TEST(SemanticPointCloud, RestoreKeepsIdsThatMustIncrease) {
  SemanticPointCloud cloud;
  ris::grounding::Push p;
  p.id = 5;
  p.words = {"Red"};
  p.features = vec({1, 2});
  p.provenance = {"store", "2026-01-02T03:04:05.678Z", "img.png"};
  cloud.restore(p);
  EXPECT_EQ(cloud.pushes()[0].id, 5);
  EXPECT_EQ(cloud.pushes()[0].words, std::vector<std::string>{"red"});
  EXPECT_EQ(cloud.pushes()[0].provenance.time_utc, "2026-01-02T03:04:05.678Z");  // kept, not refilled
  EXPECT_EQ(cloud.push({"blue"}, vec({3, 4})), 6);
  RIS_EXPECT_THROW_MSG(cloud.restore(p), InputError, "push id 5 is not above the last id 6");
  SemanticPointCloud fresh;
  p.id = 0;
  RIS_EXPECT_THROW_MSG(fresh.restore(p), InputError, "push id 0 is not positive");
}

TEST(SemanticPointCloud, PushFillsAnEmptyTimeWithTheCurrentUtcTime) {
  SemanticPointCloud cloud;
  cloud.push({"red"}, vec({1}), Provenance{"cli", "", "a.png"});
  cloud.push({"red"}, vec({1}), Provenance{"cli", "1999-12-31T23:59:59.000Z", ""});
  const std::regex iso(R"(\d{4}-\d{2}-\d{2}T\d{2}:\d{2}:\d{2}\.\d{3}Z)");
  EXPECT_TRUE(std::regex_match(cloud.pushes()[0].provenance.time_utc, iso)) << cloud.pushes()[0].provenance.time_utc;
  EXPECT_EQ(cloud.pushes()[0].provenance.source, "cli");
  EXPECT_EQ(cloud.pushes()[0].provenance.image_path, "a.png");
  EXPECT_EQ(cloud.pushes()[1].provenance.time_utc, "1999-12-31T23:59:59.000Z");
}

TEST(SemanticPointCloud, RevisionsCountChanges) {
  SemanticPointCloud cloud;
  cloud.push({"red", "square"}, vec({1}));
  const WordId red = cloud.word_id("red");
  const WordId square = cloud.word_id("square");
  const std::uint64_t r0 = cloud.revision(), red0 = cloud.revision(red), square0 = cloud.revision(square);
  cloud.push({"red"}, vec({2}));
  EXPECT_GT(cloud.revision(), r0);
  EXPECT_GT(cloud.revision(red), red0);
  EXPECT_EQ(cloud.revision(square), square0);  // no new point for "square"
  const std::uint64_t r1 = cloud.revision(), square1 = cloud.revision(square);
  cloud.set_schema(FeatureSchema({{"size", "px", 0, 2, false}}));
  EXPECT_GT(cloud.revision(), r1);
  EXPECT_GT(cloud.revision(square), square1);  // its normalized points changed
  EXPECT_EQ(cloud.normalized_points(square), Eigen::MatrixXd::Constant(1, 1, 0.5));
}

TEST(SemanticPointCloud, CanonicalWordLowerCasesAndValidates) {
  EXPECT_EQ(SemanticPointCloud::canonical_word("ReD"), "red");
  EXPECT_EQ(SemanticPointCloud::canonical_word("your-front-right"), "your-front-right");
  RIS_EXPECT_THROW_MSG(SemanticPointCloud::canonical_word("a\nb"), InputError, "control character");
  EXPECT_EQ(SemanticPointCloud::canonical_word("Gr\xc3\xbcn"), "gr\xc3\xbcn");  // UTF-8 kept
  RIS_EXPECT_THROW_MSG(SemanticPointCloud::canonical_word("caf\xe9"), InputError, "not valid UTF-8");
  RIS_EXPECT_THROW_MSG(SemanticPointCloud::canonical_word("\xc3"), InputError, "not valid UTF-8");
  // Strictly: overlong forms, surrogates and code points above U+10FFFF are not UTF-8; the message shows the
  // bytes escaped.
  RIS_EXPECT_THROW_MSG(SemanticPointCloud::canonical_word("a\xc0\xaf"), InputError, "'a\\xC0\\xAF'", "byte 1");
  RIS_EXPECT_THROW_MSG(SemanticPointCloud::canonical_word("\xe0\x80\xaf"), InputError, "not valid UTF-8");
  RIS_EXPECT_THROW_MSG(SemanticPointCloud::canonical_word("\xed\xa0\x80"), InputError, "not valid UTF-8");
  RIS_EXPECT_THROW_MSG(SemanticPointCloud::canonical_word("\xf4\x90\x80\x80"), InputError, "not valid UTF-8");
  EXPECT_EQ(SemanticPointCloud::canonical_word("c\xc3\xadrculo"), "c\xc3\xadrculo");         // círculo
  EXPECT_EQ(SemanticPointCloud::canonical_word("\xe8\xb5\xa4"), "\xe8\xb5\xa4");                 // 赤
  EXPECT_EQ(SemanticPointCloud::canonical_word("\xf0\x9f\x94\xb4"), "\xf0\x9f\x94\xb4");       // U+1F534
  // A word has at most 256 bytes; the message shows its start, not all of it.
  const std::string huge(100000, 'x');
  const std::string message = ris::test::message_of<InputError>([&] { SemanticPointCloud::canonical_word(huge); });
  EXPECT_NE(message.find("longer than 256 bytes"), std::string::npos) << message;
  EXPECT_LT(message.size(), 200u);
  EXPECT_EQ(SemanticPointCloud::canonical_word(std::string(256, 'y')).size(), 256u);
  SemanticPointCloud cloud;
  cloud.push({"red"}, vec({1, 2}));
  const auto unknown = ris::test::message_of<InputError>([&] { cloud.word_id(huge); });
  EXPECT_LT(unknown.size(), 200u) << "no suggestions run over a 100k-character word";
}

TEST(SemanticPointCloud, AStoredPushKeepsTheWordsItWasTaughtWith) {
  // Taught before UTF-8 was checked strictly: read back from the store, it still loads.
  SemanticPointCloud cloud;
  ris::grounding::Push p;
  p.id = 1;
  p.words = {"a\xc0\xaf", "red"};
  p.features = vec({1, 2});
  RIS_EXPECT_THROW_MSG(cloud.restore(p), InputError, "not valid UTF-8");
  EXPECT_TRUE(cloud.empty());
  cloud.restore(p, PushOptions{.stored = true});
  EXPECT_EQ(cloud.pushes()[0].words, (std::vector<std::string>{"a\xc0\xaf", "red"}));
  EXPECT_EQ(cloud.word_count(), 2u);
  p.id = 2;
  p.words = {""};
  RIS_EXPECT_THROW_MSG(cloud.restore(p, PushOptions{.stored = true}), InputError, "a word is empty");
}

TEST(SemanticPointCloud, FeaturesBeyondAThousandMillionRangesAreRefusedNamingTheFeature) {
  SemanticPointCloud named(FeatureSchema({{"x", "px", 0, 100, false}, {"hue", "deg", 0, 180, true}}));
  RIS_EXPECT_THROW_MSG(named.push({"red"}, vec({1e160, 3})), InputError, "feature 0 ('x')", "1e+160",
                       "range 0..100", "check its unit");
  RIS_EXPECT_THROW_MSG(named.push({"red"}, vec({1, -1e12})), InputError, "feature 1 ('hue')");
  named.push({"red"}, vec({1e10, -1e10}));  // far, but within 1e9 ranges of 100 and 180
  SemanticPointCloud anonymous;  // an undeclared feature spans 0..1
  RIS_EXPECT_THROW_MSG(anonymous.push({"red"}, vec({2e9})), InputError, "feature 0 is 2000000000");
  anonymous.push({"red"}, vec({9e8}));
  constexpr std::int64_t kMaxPushId = std::int64_t{1} << 62;  // the largest id a cloud takes
  SemanticPointCloud ids;
  RIS_EXPECT_THROW_MSG(ids.restore({kMaxPushId + 1, {"red"}, vec({1}), {}}), InputError,
                       "is above the largest");
  ids.restore({kMaxPushId, {"red"}, vec({1}), {}});
  EXPECT_EQ(ids.push({"red"}, vec({2})), kMaxPushId + 1);  // no overflow
  // A push read back from a store was accepted when taught, and is kept.
  SemanticPointCloud restored;
  restored.restore({1, {"red"}, vec({1e160}), {}}, PushOptions{.stored = true});
  EXPECT_EQ(restored.pushes().size(), 1u);
}

TEST(SemanticPointCloud, TotalsGiveTheMeansAndVarianceOfEveryPushImputed) {
  SemanticPointCloud cloud(FeatureSchema({{"x", "px", 0, 10, false}, {"hue", "deg", 0, 180, true}}));
  cloud.push({"red"}, vec({1, 10}));
  cloud.push({"blue"}, vec({4, 100}));
  cloud.push({"red", "big"}, vec({7, 170}));
  const ris::grounding::CloudTotals& t = cloud.totals();
  EXPECT_EQ(t.pushes, 3u);
  EXPECT_TRUE(t.means().isApprox(vec({4, 280.0 / 3}))) << t.means();
  // The variance of normalized_pushes(), column by column.
  const Eigen::MatrixXd all = cloud.normalized_pushes();
  const Eigen::RowVectorXd mean = all.colwise().mean();
  const Eigen::VectorXd expected = ((all.rowwise() - mean).array().square().colwise().sum() / 3.0).transpose();
  EXPECT_TRUE(cloud.normalized_variance().isApprox(expected, 1e-12)) << cloud.normalized_variance() << "\n" << expected;
  // After growth the early pushes count as the mean of the feature they lack.
  cloud.push({"tall"}, vec({2, 50, 8}), {}, PushOptions{.allow_growth = true});
  cloud.push({"tall"}, vec({3, 60, 4}));
  EXPECT_EQ(cloud.totals().count, vec({5, 5, 2}));
  const Eigen::MatrixXd grown = cloud.normalized_pushes();
  const Eigen::RowVectorXd grown_mean = grown.colwise().mean();
  const Eigen::VectorXd grown_var = ((grown.rowwise() - grown_mean).array().square().colwise().sum() / 5.0).transpose();
  EXPECT_TRUE(cloud.normalized_variance().isApprox(grown_var, 1e-12)) << cloud.normalized_variance() << "\n" << grown_var;
  // Encoded as the store keeps them, and checked against the schema when read back.
  const std::string bytes = cloud.totals().encode();
  const ris::grounding::CloudTotals back = ris::grounding::CloudTotals::decode(bytes, cloud.schema());
  EXPECT_EQ(back.encode(), bytes);
  RIS_EXPECT_THROW_MSG(ris::grounding::CloudTotals::decode(bytes, FeatureSchema::identity(2)), InputError,
                       "for a schema of 2 features");
}

TEST(SemanticPointCloud, APartOfACloudKeepsTheWholesTotalsAndCannotBeChanged) {
  SemanticPointCloud whole;
  whole.push({"red"}, vec({1, 2}));
  whole.push({"blue"}, vec({5, 6}));
  SemanticPointCloud part;
  part.restore(whole.pushes()[0]);
  part.become_part_of(whole.totals());
  EXPECT_TRUE(part.partial());
  EXPECT_EQ(part.totals().pushes, 2u);
  EXPECT_EQ(part.normalized_variance(), whole.normalized_variance());
  RIS_EXPECT_THROW_MSG(part.push({"red"}, vec({1, 2})), InputError, "only the pushes of some words");
  RIS_EXPECT_THROW_MSG(part.set_schema(FeatureSchema::identity(2)), InputError, "cannot set the schema");
  SemanticPointCloud other;
  other.push({"red"}, vec({1, 2, 3}));
  RIS_EXPECT_THROW_MSG(other.become_part_of(whole.totals()), InputError, "cannot be those of a cloud");
}
