// The store's defences against a damaged or hand-edited file (checksums, SQLite's integrity check, verify())
// and its upgrade from format version 1.
#include "ris/grounding/store.h"

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <random>
#include <thread>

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
  tampered("UPDATE pushes SET words = 'rad box' WHERE id = 1");
  RIS_EXPECT_THROW_MSG(Store(path).cloud(), StoreError, "push id 1 does not match its checksum");
  tampered("UPDATE feature_defs SET hi = 360 WHERE name = 'hue'");
  RIS_EXPECT_THROW_MSG(Store{path}, StoreError, "the feature schema or the cloud totals do not match their checksum");
  tampered("UPDATE word_counts SET points = 7 WHERE word = 'blue'");
  RIS_EXPECT_THROW_MSG(Store(path).dictionary(), StoreError, "the count of the word 'blue' does not match");
  tampered("DELETE FROM word_index WHERE word = 'box'");
  RIS_EXPECT_THROW_MSG(Store(path).cloud_of({"box"}), StoreError, "the word 'box' has 0 points, but 1 were counted");
  EXPECT_FALSE(Store(path, StoreOptions{.read_only = true}).verify().empty());
  // One damaged row of the index is reported once, and the words after it are still checked.
  tampered("UPDATE word_index SET ids = x'80' WHERE word = 'blue'");
  const std::vector<std::string> problems = Store(path, StoreOptions{.read_only = true}).verify();
  ASSERT_EQ(problems.size(), 1u) << (problems.empty() ? std::string() : problems[0]);
  EXPECT_NE(problems[0].find("row of 'blue'"), std::string::npos) << problems[0];
  // Forgetting the damaged word mends it.
  Store(path).forget_word("blue", "cli", "damaged index");
  EXPECT_TRUE(Store(path).verify().empty());
}

TEST(StoreIntegrity, ForgettingADamagedPushLeavesASoundStore) {
  const TempDir dir;
  const fs::path path = dir / "store.db";
  {
    Store store(path);
    store.push({"red", "box"}, vec({10}));
    store.push({"red", "ball"}, vec({20}));
    store.push({"blue", "box"}, vec({30}));
  }
  const std::string original = ris::test::read_bytes(path);
  // Words changed outside ris (the index still names push 1 under 'red' and 'box'), and words that do not even
  // decode: ris check names the push, and forgetting it as the message says leaves a sound store.
  for (const char* words : {"rad box", "red  box"}) {
    SCOPED_TRACE(words);
    ris::grounding::remove_store(path);
    ris::test::write_bytes(path, original);
    RawDb(path).exec(std::string("UPDATE pushes SET words = '") + words + "' WHERE id = 1");
    EXPECT_FALSE(Store(path, StoreOptions{.read_only = true}).verify().empty());
    Store store(path);
    EXPECT_EQ(store.forget_push(1, "cli", "damaged"), 1u);
    EXPECT_TRUE(store.verify().empty()) << store.verify().front();
    EXPECT_EQ(store.cloud_of({"red"}).pushes().size(), 1u);
    EXPECT_EQ(store.cloud_of({"box"}).pushes().size(), 1u);
    EXPECT_EQ(store.dictionary(), (std::vector<std::pair<std::string, std::size_t>>{
                                      {"ball", 1}, {"blue", 1}, {"box", 1}, {"red", 1}}));
    EXPECT_EQ(store.forgotten().at(0).push_id, 1);
  }
  // forget_word on a damaged push forgets it whole: its other words cannot be trusted either.
  ris::grounding::remove_store(path);
  ris::test::write_bytes(path, original);
  RawDb(path).exec("UPDATE pushes SET words = 'red bax' WHERE id = 1");
  Store store(path);
  EXPECT_EQ(store.forget_word("red", "cli", ""), 2u);
  EXPECT_TRUE(store.verify().empty());
  EXPECT_EQ(store.cloud().pushes().size(), 2u);
  EXPECT_EQ(store.cloud().pushes()[0].words, std::vector<std::string>{"ball"});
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
  EXPECT_EQ(RawDb(path).integer("PRAGMA user_version"), Store::kSchemaVersion);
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

namespace {

// Rewrites a store of the current format as format version 2 wrote it: each push's words as rows of
// push_words(push_id, position, word) with an SQLite index by word, no words column and no word_index.
void rewrite_as_version_2(const fs::path& path) {
  RawDb db(path);
  db.exec(R"sql(
CREATE TABLE push_words(push_id INTEGER NOT NULL REFERENCES pushes(id), position INTEGER NOT NULL
  CHECK (position >= 0), word TEXT NOT NULL, PRIMARY KEY (push_id, position)) WITHOUT ROWID;
CREATE INDEX push_words_by_word ON push_words(word);
WITH RECURSIVE split(push_id, position, word, rest) AS (
  SELECT id, -1, '', words || ' ' FROM pushes
  UNION ALL
  SELECT push_id, position + 1, substr(rest, 1, instr(rest, ' ') - 1), substr(rest, instr(rest, ' ') + 1)
  FROM split WHERE rest != '')
INSERT INTO push_words SELECT push_id, position, word FROM split WHERE position >= 0;
ALTER TABLE pushes DROP COLUMN words;
DROP TABLE word_index;
PRAGMA user_version = 2;
)sql");
}

// A store of `pushes` pushes of 3 words out of 40 (some twice in a push), rewritten as format version 2.
SemanticPointCloud version_2_store(const fs::path& path, int pushes) {
  SemanticPointCloud cloud = ris::test::random_cloud(20261217, 40, pushes, 4);
  {
    Store store(path);
    store.append(cloud);
    store.push({"twice", "twice", "w1"}, vec({1, 2, 3, 4}));
    store.forget_push(store.push({"gone"}, vec({4, 3, 2, 1})), "cli", "a test");  // a record of version 2
    cloud = store.cloud();
  }
  rewrite_as_version_2(path);
  return cloud;
}

}  // namespace

TEST(StoreIntegrity, AFormatVersion2StoreIsReadAsItIsAndUpgradedInOneTransaction) {
  const TempDir dir;
  const fs::path path = dir / "v2.db";
  const SemanticPointCloud expected = version_2_store(path, 3000);
  ASSERT_EQ(RawDb(path).integer("SELECT count(*) FROM push_words"), 9003);
  const std::string v2 = ris::test::read_bytes(path);
  {
    const Store store(path, StoreOptions{.read_only = true});
    ris::test::expect_same_cloud(expected, store.cloud());
    EXPECT_EQ(store.cloud_of({"twice"}).pushes().size(), 3001u);  // read-only, it answers from its whole cloud
    EXPECT_TRUE(store.verify().empty());
    ASSERT_EQ(store.forgotten().size(), 1u);
    EXPECT_EQ(store.forgotten()[0].reason, "a test");
  }
  EXPECT_EQ(ris::test::read_bytes(path), v2) << "reading a version 2 store changed it";

  // A failure in the middle of the upgrade leaves version 2 whole.
  RawDb(path).exec("CREATE TRIGGER fail_at_2000 BEFORE UPDATE OF words ON pushes WHEN NEW.id = 2000 "
                   "BEGIN SELECT RAISE(ABORT, 'injected failure'); END;");
  RIS_EXPECT_THROW_MSG(Store{path}, StoreError, path.string(), "injected failure");
  EXPECT_EQ(RawDb(path).integer("PRAGMA user_version"), 2);
  EXPECT_EQ(RawDb(path).integer("SELECT count(*) FROM push_words"), 9003);
  RawDb(path).exec("DROP TRIGGER fail_at_2000");

  Store store(path);
  EXPECT_EQ(RawDb(path).integer("PRAGMA user_version"), Store::kSchemaVersion);
  EXPECT_EQ(RawDb(path).integer("SELECT count(*) FROM sqlite_schema WHERE name LIKE 'push_words%'"), 0);
  EXPECT_TRUE(store.verify().empty());
  ris::test::expect_same_cloud(expected, store.cloud());
  const SemanticPointCloud part = store.cloud_of({"w1", "twice"});
  std::size_t holding = 0;
  for (const auto& p : expected.pushes()) {
    const auto has = [&](const char* w) { return std::find(p.words.begin(), p.words.end(), w) != p.words.end(); };
    if (has("w1") || has("twice")) ++holding;
  }
  EXPECT_EQ(part.pushes().size(), holding);
  EXPECT_EQ(store.dictionary(), expected.dictionary());
}

TEST(StoreIntegrity, AKilledUpgradeLeavesVersion2OrTheUpgradedStoreWithEveryPush) {
  const TempDir dir;
  const fs::path path = dir / "v2.db";
  const SemanticPointCloud expected = version_2_store(path, 20000);
  const std::string v2 = ris::test::read_bytes(path);
  const auto restore = [&] {
    ris::grounding::remove_store(path);
    ris::test::write_bytes(path, v2);
  };
  // Kills spread over the time one upgrade takes and beyond (a child starts later and runs slower than this
  // process, whose caches are warm).
  const auto start = std::chrono::steady_clock::now();
  { Store{path}; }
  const auto upgrade_us =
      std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now() - start).count();
  std::mt19937 rng(20261218);
  std::uniform_int_distribution<long> delay_us(0, upgrade_us * 5 / 2);
  int kept = 0, upgraded = 0;
  for (int round = 0; round < 10; ++round) {
    SCOPED_TRACE(ris::test::label("round ", round));
    restore();
    const pid_t pid = fork();
    ASSERT_GE(pid, 0) << "fork failed";
    if (pid == 0) {
      try {
        Store store(path);
        _exit(0);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "upgrade child: %s\n", e.what());
      }
      _exit(2);
    }
    std::this_thread::sleep_for(std::chrono::microseconds(delay_us(rng)));
    kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    EXPECT_TRUE(WIFSIGNALED(status) || (WIFEXITED(status) && WEXITSTATUS(status) == 0));
    const std::int64_t version = RawDb(path).integer("PRAGMA user_version");
    ASSERT_TRUE(version == 2 || version == Store::kSchemaVersion) << "version " << version;
    ++(version == 2 ? kept : upgraded);
    Store store(path);
    ris::test::expect_same_cloud(expected, store.cloud());
    EXPECT_TRUE(store.verify().empty());
  }
  std::printf("upgrade of 20001 pushes: %ld us; killed before its commit %d times, after %d\n", upgrade_us, kept,
              upgraded);
  EXPECT_GT(kept, 0);
}
