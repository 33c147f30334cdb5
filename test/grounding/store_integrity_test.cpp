// The store's defences against a damaged or hand-edited file (checksums, SQLite's integrity check, verify())
// and its upgrade from format version 1.
#include "ris/grounding/store.h"

#include <gtest/gtest.h>

#include <random>

#include "ris/core/error.h"
#include "support/raw_db.h"
#include "support/test_util.h"

namespace fs = std::filesystem;
using ris::InputError;
using ris::StoreError;
using ris::features::FeatureSchema;
using ris::grounding::SemanticPointCloud;
using ris::grounding::Store;
using ris::grounding::StoreOptions;
using ris::test::RawDb;
using ris::test::TempDir;
using ris::test::vec;

namespace {

// What a store answers: its whole cloud, a query's part and its dictionary.
struct Answers {
  SemanticPointCloud cloud, part;
  std::vector<std::pair<std::string, std::size_t>> dictionary;
};

Answers ask(const fs::path& path, const StoreOptions& options) {
  const Store store(path, options);
  return Answers{store.cloud(), store.cloud_of({"w1", "w4"}), store.dictionary()};
}

}  // namespace

TEST(StoreIntegrity, AChangedFeatureIsReportedNotUsed) {
  const TempDir dir;
  const fs::path path = dir / "store.db";
  {
    Store store(path);
    store.push({"red"}, vec({0.185, 1}));
    store.push({"blue"}, vec({0.5, 2}));
  }
  {
    // -12152.0 as little-endian float64 in the first feature of push 1, as a flipped byte could leave it.
    RawDb db(path);
    db.exec("UPDATE pushes SET features = x'0000000000bcc7c0000000000000f03f' WHERE id = 1");
  }
  RIS_EXPECT_THROW_MSG(Store(path, StoreOptions{.read_only = true}).cloud(), StoreError, path.string(),
                       "push id 1 does not match its checksum", "ris forget --push 1");
  RIS_EXPECT_THROW_MSG(Store(path).cloud_of({"red"}), StoreError, "push id 1 does not match its checksum");
  EXPECT_EQ(Store(path).cloud_of({"blue"}).pushes().size(), 1u);  // the other pushes still answer
  const std::vector<std::string> problems = Store(path, StoreOptions{.read_only = true}).verify();
  ASSERT_EQ(problems.size(), 2u);  // the push, and the totals that no longer add up
  EXPECT_NE(problems[0].find("push id 1 does not match its checksum"), std::string::npos) << problems[0];
  EXPECT_NE(problems[1].find("the cloud totals"), std::string::npos) << problems[1];
  // Forgetting the damaged push makes the store sound again.
  Store store(path);
  store.forget_push(1, "cli", "damaged");
  EXPECT_TRUE(store.verify().empty());
  EXPECT_EQ(store.cloud().pushes().size(), 1u);
}

TEST(StoreIntegrity, ChangedWordsSchemaTotalsAndCountsAreReported) {
  const TempDir dir;
  const fs::path path = dir / "store.db";
  {
    Store store(path);
    store.set_schema(FeatureSchema({{"x", "px", 0, 100, false}, {"hue", "deg", 0, 180, true}}));
    store.push({"red", "box"}, vec({10, 1}));
    store.push({"blue"}, vec({20, 2}));
  }
  const std::string original = ris::test::read_bytes(path);
  const auto tampered = [&](const std::string& sql) {
    ris::test::write_bytes(path, original);
    RawDb(path).exec(sql);
  };
  tampered("UPDATE push_words SET word = 'rad' WHERE word = 'red'");
  RIS_EXPECT_THROW_MSG(Store(path).cloud(), StoreError, "push id 1 does not match its checksum");
  tampered("UPDATE feature_defs SET hi = 360 WHERE name = 'hue'");
  RIS_EXPECT_THROW_MSG(Store{path}, StoreError, "the feature schema or the cloud totals do not match their checksum");
  tampered("UPDATE word_counts SET points = 7 WHERE word = 'blue'");
  RIS_EXPECT_THROW_MSG(Store(path).dictionary(), StoreError, "the count of the word 'blue' does not match");
  tampered("DELETE FROM push_words WHERE word = 'box'");
  RIS_EXPECT_THROW_MSG(Store(path).cloud_of({"box"}), StoreError, "the word 'box' has 0 points, but 1 were counted");
  EXPECT_FALSE(Store(path, StoreOptions{.read_only = true}).verify().empty());
}

TEST(StoreIntegrity, ByteFlippedStoresRefuseToOpenOrAnswerAsBefore) {
  const TempDir dir;
  const fs::path path = dir / "store.db";
  {
    const SemanticPointCloud cloud = ris::test::random_cloud(11, 8, 60, 3);
    Store store(path);
    for (const auto& p : cloud.pushes()) store.push(p.words, p.features, p.provenance);
  }
  const Answers before = ask(path, StoreOptions{.read_only = true});
  const std::string original = ris::test::read_bytes(path);
  std::mt19937 rng(20261217);
  std::uniform_int_distribution<std::size_t> offset(100, original.size() - 1);  // past SQLite's header
  int refused = 0;
  for (int trial = 0; trial < 48; ++trial) {
    std::string bytes = original;
    const std::size_t at = offset(rng);
    bytes[at] = static_cast<char>(bytes[at] ^ (1 << (trial % 8)));
    ris::grounding::remove_store(path);  // with any companions a reader left
    ris::test::write_bytes(path, bytes);
    SCOPED_TRACE(ris::test::label("byte ", at));
    try {
      const Answers after = ask(path, StoreOptions{.read_only = true});
      ris::test::expect_same_cloud(before.cloud, after.cloud);
      ris::test::expect_same_cloud(before.part, after.part);
      EXPECT_EQ(before.part.totals().encode(), after.part.totals().encode());
      EXPECT_EQ(before.dictionary, after.dictionary);
    } catch (const StoreError&) {
      ++refused;
    }
    EXPECT_EQ(ris::test::read_bytes(path), bytes) << "a damaged store was modified";
  }
  EXPECT_GT(refused, 0);
}

TEST(StoreIntegrity, AFormatVersion1StoreIsReadAsItIsAndUpgradedWhenWritable) {
  const TempDir dir;
  const fs::path path = dir / "v1.db";
  {
    // The layout ris wrote before checksums, counts and totals, with a word from before words were checked
    // strictly (an overlong '/').
    RawDb db(path);
    db.exec(R"sql(
PRAGMA journal_mode = WAL;
CREATE TABLE feature_defs(position INTEGER PRIMARY KEY CHECK (position >= 0), name TEXT NOT NULL UNIQUE,
  unit TEXT NOT NULL, lo REAL NOT NULL, hi REAL NOT NULL, periodic INTEGER NOT NULL CHECK (periodic IN (0, 1)));
CREATE TABLE pushes(id INTEGER PRIMARY KEY CHECK (id > 0), time_utc TEXT NOT NULL, source TEXT NOT NULL,
  image_path TEXT NOT NULL, features BLOB NOT NULL);
CREATE TABLE push_words(push_id INTEGER NOT NULL REFERENCES pushes(id), position INTEGER NOT NULL,
  word TEXT NOT NULL, PRIMARY KEY (push_id, position)) WITHOUT ROWID;
CREATE INDEX push_words_by_word ON push_words(word);
INSERT INTO feature_defs VALUES (0, 'x', 'px', 0, 100, 0);
INSERT INTO pushes VALUES (1, '2026-01-01T00:00:00.000Z', 'cli', '', x'0000000000002440');
INSERT INTO pushes VALUES (2, '2026-01-01T00:00:01.000Z', 'cli', '', x'0000000000003440');
INSERT INTO push_words VALUES (1, 0, 'red'), (1, 1, CAST(x'c0af' AS TEXT)), (2, 0, 'blue');
PRAGMA application_id = 1380537137;
PRAGMA user_version = 1;
)sql");
  }
  const std::string v1 = ris::test::read_bytes(path);
  {
    const Store store(path, StoreOptions{.read_only = true});
    EXPECT_EQ(store.push_count(), 2u);
    EXPECT_EQ(store.cloud().pushes()[0].features, vec({10}));
    EXPECT_EQ(store.dictionary().size(), 3u);
    EXPECT_EQ(store.cloud_of({"blue"}).pushes().size(), 2u);  // a version 1 store answers from its whole cloud
  }
  EXPECT_EQ(ris::test::read_bytes(path), v1) << "reading a version 1 store changed it";
  Store store(path);
  EXPECT_EQ(RawDb(path).integer("PRAGMA user_version"), 2);
  EXPECT_TRUE(store.verify().empty());
  EXPECT_EQ(store.dictionary(),
            (std::vector<std::pair<std::string, std::size_t>>{{"blue", 1}, {"red", 1}, {"\xC0\xAF", 1}}));
  // The word that is not UTF-8 is forgotten as ris words shows it.
  EXPECT_EQ(store.forget_word("\\xC0\\xAF", "cli", "not UTF-8"), 1u);
  EXPECT_EQ(store.cloud().pushes()[0].words, std::vector<std::string>{"red"});
  EXPECT_EQ(store.forgotten()[0].word, "\\xC0\\xAF");
  EXPECT_EQ(store.push({"green"}, vec({30})), 3);
  EXPECT_TRUE(store.verify().empty());
}
