#include "ris/grounding/store.h"

#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <thread>

#include "support/raw_db.h"
#include "support/test_util.h"
#include "ris/core/error.h"

namespace fs = std::filesystem;
using ris::InputError;
using ris::StoreError;
using ris::features::FeatureSchema;
using ris::grounding::Provenance;
using ris::grounding::PushOptions;
using ris::grounding::SemanticPointCloud;
using ris::grounding::Store;
using ris::grounding::StoreOptions;
using ris::test::RawDb;
using ris::test::TempDir;
using ris::test::vec;

namespace {

// What `teach` pushes into a new store at `path`, the store closed again: the cloud it held.
template <class Teach>
SemanticPointCloud written(const fs::path& path, Teach&& teach) {
  Store store(path);
  teach(store);
  return store.cloud();
}

FeatureSchema color_schema() {
  return FeatureSchema({{"x", "px", 0.0, 640.0, false}, {"hue", "deg", 0.0, 180.0, true}});
}

std::string random_bytes(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::string out(n, '\0');
  for (char& c : out) c = static_cast<char>(rng() & 0xff);
  return out;
}

}  // namespace

TEST(Store, CreatesTheFileWithItsParentDirectoriesAndPragmas) {
  const TempDir dir;
  const fs::path path = dir / "a/b/knowledge.db";
  {
    Store store(path);
    EXPECT_TRUE(store.cloud().empty());
    EXPECT_EQ(store.path(), path);
  }
  ASSERT_TRUE(fs::exists(path));
  RawDb db(path, SQLITE_OPEN_READONLY);
  EXPECT_EQ(db.integer("PRAGMA application_id"), Store::kApplicationId);
  EXPECT_EQ(db.integer("PRAGMA user_version"), Store::kSchemaVersion);
  EXPECT_EQ(db.text("PRAGMA journal_mode"), "wal");
  EXPECT_EQ(db.integer("SELECT count(*) FROM sqlite_schema WHERE type = 'table' AND name IN "
                       "('feature_defs', 'pushes', 'word_index', 'word_counts', 'cloud_totals', 'forgotten')"),
            6);
  EXPECT_EQ(db.integer("SELECT count(*) FROM sqlite_schema WHERE name = 'push_words'"), 0);
}

TEST(Store, RoundTripsPushesProvenanceAndSchemaAcrossReopen) {
  const TempDir dir;
  const fs::path path = dir / "store.db";
  SemanticPointCloud expected;
  {
    Store store(path);
    store.set_schema(color_schema());
    EXPECT_EQ(store.push({"Red", "square"}, vec({0.1, 179.0}), Provenance{"camera:0", "", "/img/1.png"}), 1);
    EXPECT_EQ(store.push({"red", "red", "circle"}, vec({1.0 / 3.0, -0.0}), Provenance{"cli", "2026-01-01T00:00:00.000Z", ""}), 2);
    EXPECT_EQ(store.push({"blue"}, vec({1e-310, 1.7976931348623157e11}), Provenance{"a 'quoted' source", "", ""}), 3);
    expected = store.cloud();
    EXPECT_FALSE(expected.pushes()[0].provenance.time_utc.empty());  // filled in with the push time
    EXPECT_EQ(expected.pushes()[0].words, (std::vector<std::string>{"red", "square"}));
  }
  const Store reopened(path);
  ris::test::expect_same_cloud(expected, reopened.cloud());
  EXPECT_TRUE(reopened.cloud().schema() == color_schema());
  EXPECT_EQ(reopened.cloud().pushes()[1].provenance.time_utc, "2026-01-01T00:00:00.000Z");
  EXPECT_EQ(reopened.cloud().pushes()[0].provenance.image_path, "/img/1.png");
  EXPECT_TRUE(std::signbit(reopened.cloud().pushes()[1].features[1]));
}

TEST(Store, GrownCloudReloadsWithItsImputation) {
  const TempDir dir;
  const fs::path path = dir / "store.db";
  const SemanticPointCloud expected = written(path, [&](Store& store) {
    store.push({"green"}, vec({7, 8}));
    RIS_EXPECT_THROW_MSG(store.push({"red"}, vec({3, 4, 5})), InputError, path.string(), "allow growth");
    store.push({"red"}, vec({3, 4, 5}), {}, PushOptions{.allow_growth = true});
    store.push({"red"}, vec({1, 2, 9}));
  });
  const Store reopened(path);
  ris::test::expect_same_cloud(expected, reopened.cloud());
  ASSERT_EQ(reopened.cloud().dimension(), 3u);
  EXPECT_EQ(reopened.cloud().pushes()[0].features.size(), 2);
  EXPECT_EQ(reopened.cloud().features(0), vec({7, 8, 7}));  // the mean over pushes that have feature 2
  EXPECT_EQ(reopened.cloud().normalized_pushes(), expected.normalized_pushes());
}

TEST(Store, SetSchemaPersistsAndChecksTheLength) {
  const TempDir dir;
  const fs::path path = dir / "store.db";
  {
    Store store(path);
    store.set_schema(color_schema());  // declared before any push
  }
  {
    Store store(path);
    EXPECT_TRUE(store.cloud().schema() == color_schema());
    RIS_EXPECT_THROW_MSG(store.push({"red"}, vec({1, 2, 3})), InputError, path.string(), "declared schema has 2");
    store.push({"red"}, vec({320, 0}));
    RIS_EXPECT_THROW_MSG(store.set_schema(FeatureSchema::identity(3)), InputError, path.string(),
                         "the schema has 3 features but the Feature Space has dimension 2");
    store.set_schema(FeatureSchema({{"x", "mm", 0, 100, false}, {"hue", "deg", 0, 360, true}}));
  }
  const Store store(path);
  EXPECT_EQ(store.cloud().schema()[0].unit, "mm");
  EXPECT_EQ(store.cloud().schema()[1].hi, 360.0);
}

TEST(Store, EnsureSchemaDeclaresOnceAndRefusesAnother) {
  const TempDir dir;
  const fs::path path = dir / "store.db";
  {
    Store store(path);
    EXPECT_TRUE(store.ensure_schema(color_schema()));
    EXPECT_FALSE(store.ensure_schema(color_schema())) << "already declared";
    store.push({"red"}, vec({320, 0}));
    const FeatureSchema other({{"x", "px", 0, 320, false}, {"hue", "deg", 0, 180, true}});
    RIS_EXPECT_THROW_MSG(store.ensure_schema(other), InputError, path.string(), "holds the features x, hue",
                         "feature 1 is 'x' (px, 0..640)", "not 'x' (px, 0..320)", "a store keeps one schema");
  }
  // A reader may ask for the schema it has, not declare one.
  Store reader(path, {.create_if_missing = false, .read_only = true});
  EXPECT_FALSE(reader.ensure_schema(color_schema()));
  const fs::path empty = dir / "empty.db";
  { Store create(empty); }
  Store read_only(empty, {.create_if_missing = false, .read_only = true});
  EXPECT_THROW(read_only.ensure_schema(color_schema()), StoreError);
  EXPECT_TRUE(read_only.cloud().schema().empty());
}

TEST(Store, MissingFileWithoutCreateIsAnErrorAndCreatesNothing) {
  const TempDir dir;
  const fs::path path = dir / "sub/missing.db";
  RIS_EXPECT_THROW_MSG(Store(path, StoreOptions{.create_if_missing = false}), StoreError, path.string(),
                       "does not exist");
  RIS_EXPECT_THROW_MSG(Store(path, StoreOptions{.read_only = true}), StoreError, path.string(), "does not exist");
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(dir / "sub"));
}

TEST(Store, RandomBytesAreNotAStoreAndAreLeftUntouched) {
  const TempDir dir;
  const fs::path path = dir / "noise.db";
  const std::string noise = random_bytes(8192, 7);
  ris::test::write_bytes(path, noise);
  RIS_EXPECT_THROW_MSG(Store{path}, StoreError, path.string(), "not a ris store");
  RIS_EXPECT_THROW_MSG(Store(path, StoreOptions{.read_only = true}), StoreError, path.string(), "not a ris store");
  EXPECT_EQ(ris::test::read_bytes(path), noise);
  EXPECT_FALSE(fs::exists(dir / "noise.db-wal"));
  EXPECT_FALSE(fs::exists(dir / "noise.db-journal"));
  // A short text file too.
  const fs::path text = dir / "notes.db";
  ris::test::write_bytes(text, "hello\n");
  RIS_EXPECT_THROW_MSG(Store{text}, StoreError, text.string(), "not a ris store");
  EXPECT_EQ(ris::test::read_bytes(text), "hello\n");
}

TEST(Store, CorruptStoreIsRejectedAndLeftUntouched) {
  const TempDir dir;
  const fs::path path = dir / "store.db";
  {
    Store store(path);
    for (int i = 0; i < 50; ++i) store.push({"red", ris::test::label("w", i)}, vec({double(i), 2.0 * i}));
  }
  ASSERT_FALSE(fs::exists(dir / "store.db-wal")) << "closing the store should checkpoint its WAL";
  // Keep the 100-byte header (so SQLite reads it as a database) and scramble everything after it.
  std::string bytes = ris::test::read_bytes(path);
  ASSERT_GT(bytes.size(), 4096u);
  const std::string noise = random_bytes(bytes.size() - 100, 11);
  bytes.replace(100, noise.size(), noise);
  ris::test::write_bytes(path, bytes);

  RIS_EXPECT_THROW_MSG(Store{path}, StoreError, path.string(), "corrupt");
  RIS_EXPECT_THROW_MSG(Store(path, StoreOptions{.read_only = true}), StoreError, path.string(), "corrupt");
  EXPECT_EQ(ris::test::read_bytes(path), bytes);
}

TEST(Store, InvalidRowsAreReportedAsCorrupt) {
  const TempDir dir;
  // A NaN feature (0x7ff8000000000000, little-endian), written behind the store's back.
  const fs::path nan_path = dir / "nan.db";
  { Store(nan_path).push({"red"}, vec({1, 2, 3})); }
  {
    RawDb db(nan_path);
    db.exec("UPDATE pushes SET features = x'0000000000000000000000000000F03F000000000000F87F' WHERE id = 1");
  }
  const std::string nan_bytes = ris::test::read_bytes(nan_path);
  RIS_EXPECT_THROW_MSG(Store{nan_path}.cloud(), StoreError, nan_path.string(), "corrupt", "push id 1",
                       "does not match its checksum");
  EXPECT_EQ(ris::test::read_bytes(nan_path), nan_bytes);

  // The index by word names a push that does not exist, or one that does not hold the word.
  const fs::path ghost_path = dir / "ghost.db";
  {
    Store store(ghost_path);
    store.push({"red"}, vec({1}));
    store.push({"blue"}, vec({2}));
  }
  const std::string ghost_bytes = ris::test::read_bytes(ghost_path);
  RawDb(ghost_path).exec("UPDATE word_index SET first_id = 99 WHERE word = 'red'");
  RIS_EXPECT_THROW_MSG(Store{ghost_path}.cloud_of({"red"}), StoreError, ghost_path.string(), "corrupt",
                       "names push id 99, which does not exist");
  ris::test::write_bytes(ghost_path, ghost_bytes);
  RawDb(ghost_path).exec("UPDATE word_index SET first_id = 2 WHERE word = 'red'");
  RIS_EXPECT_THROW_MSG(Store{ghost_path}.cloud_of({"red"}), StoreError, "corrupt",
                       "names push id 2 for a word it does not hold");
  EXPECT_FALSE(Store(ghost_path, StoreOptions{.read_only = true}).verify().empty());
  // Ids that are not a row of the index: a cut varint, a difference of zero.
  for (const char* ids : {"x'80'", "x'00'"}) {
    ris::test::write_bytes(ghost_path, ghost_bytes);
    RawDb(ghost_path).exec(std::string("UPDATE word_index SET ids = ") + ids + " WHERE word = 'red'");
    RIS_EXPECT_THROW_MSG(Store{ghost_path}.cloud_of({"red"}), StoreError, "corrupt", "the index by word, row of 'red'");
  }
}

TEST(Store, ForeignSqliteDatabaseIsRejectedAndLeftUntouched) {
  const TempDir dir;
  const fs::path path = dir / "contacts.db";
  {
    RawDb db(path);
    db.exec("CREATE TABLE contacts(name TEXT, phone TEXT); INSERT INTO contacts VALUES ('ada', '123');");
  }
  const std::string bytes = ris::test::read_bytes(path);
  RIS_EXPECT_THROW_MSG(Store{path}, StoreError, path.string(), "foreign", "not a ris store", "1 tables");
  RIS_EXPECT_THROW_MSG(Store(path, StoreOptions{.read_only = true}), StoreError, "foreign");
  EXPECT_EQ(ris::test::read_bytes(path), bytes);

  // Another application's id, even without tables.
  const fs::path other = dir / "other.db";
  {
    RawDb db(other);
    db.exec("PRAGMA application_id = 1234");
  }
  const std::string other_bytes = ris::test::read_bytes(other);
  RIS_EXPECT_THROW_MSG(Store{other}, StoreError, other.string(), "foreign", "0x000004d2");
  EXPECT_EQ(ris::test::read_bytes(other), other_bytes);
}

TEST(Store, NewerFormatVersionIsRejectedNamingBothVersions) {
  const TempDir dir;
  const fs::path path = dir / "store.db";
  { Store(path).push({"red"}, vec({1})); }
  {
    RawDb db(path);
    db.exec("PRAGMA user_version = 7");
  }
  const std::string bytes = ris::test::read_bytes(path);
  RIS_EXPECT_THROW_MSG(Store{path}, StoreError, path.string(), "newer", "version 7", "version 4");
  RIS_EXPECT_THROW_MSG(Store(path, StoreOptions{.read_only = true}), StoreError, "version 7");
  EXPECT_EQ(ris::test::read_bytes(path), bytes);
}

TEST(Store, EmptyFileIsInitializedWhenWritable) {
  const TempDir dir;
  const fs::path path = dir / "empty.db";
  ris::test::write_bytes(path, "");
  RIS_EXPECT_THROW_MSG(Store(path, StoreOptions{.read_only = true}), StoreError, path.string(), "uninitialized");
  EXPECT_EQ(fs::file_size(path), 0u);
  {
    Store store(path);
    EXPECT_EQ(store.push({"red"}, vec({1})), 1);
  }
  EXPECT_EQ(Store(path).cloud().pushes().size(), 1u);
}

TEST(Store, InvalidPushLeavesNothing) {
  const TempDir dir;
  const fs::path path = dir / "store.db";
  {
    Store store(path);
    store.set_schema(color_schema());
    store.push({"red"}, vec({1, 2}));
    const std::uint64_t revision = store.cloud().revision();
    RIS_EXPECT_THROW_MSG(store.push({"blue"}, vec({1, std::nan("")})), InputError, path.string(),
                         "feature 1 ('hue') is nan");
    RIS_EXPECT_THROW_MSG(store.push({"two words"}, vec({1, 2})), InputError, path.string(), "whitespace");
    EXPECT_EQ(store.cloud().pushes().size(), 1u);
    EXPECT_EQ(store.cloud().revision(), revision);
  }
  RawDb db(path, SQLITE_OPEN_READONLY);
  EXPECT_EQ(db.integer("SELECT count(*) FROM pushes"), 1);
  EXPECT_EQ(db.integer("SELECT count(*) FROM word_index"), 1);
}

TEST(Store, FailureInsideTheTransactionRollsBackEverything) {
  const TempDir dir;
  const fs::path path = dir / "store.db";
  { Store{path}; }
  {
    // Make the indexing of the word "boom" fail after its push row and earlier words were written.
    RawDb db(path);
    db.exec("CREATE TRIGGER fail_on_boom BEFORE INSERT ON word_index WHEN NEW.word = 'boom' "
            "BEGIN SELECT RAISE(ABORT, 'injected failure'); END;");
  }
  {
    Store store(path);
    // The first push would also write the schema: nothing of it may remain.
    RIS_EXPECT_THROW_MSG(store.push({"red", "boom"}, vec({1, 2})), StoreError, path.string(), "injected failure");
    EXPECT_TRUE(store.cloud().empty());
    EXPECT_EQ(store.cloud().dimension(), 0u);
    EXPECT_EQ(store.push({"red"}, vec({1, 2, 3})), 1);
    RIS_EXPECT_THROW_MSG(store.push({"blue", "boom"}, vec({4, 5, 6})), StoreError, "injected failure");
    EXPECT_EQ(store.cloud().pushes().size(), 1u);
    EXPECT_FALSE(store.cloud().contains("blue"));
    EXPECT_EQ(store.push({"blue"}, vec({4, 5, 6})), 2);  // the failed push used no id
  }
  {
    RawDb db(path, SQLITE_OPEN_READONLY);
    EXPECT_EQ(db.integer("SELECT count(*) FROM pushes"), 2);
    EXPECT_EQ(db.integer("SELECT count(*) FROM word_index"), 2);
    EXPECT_EQ(db.integer("SELECT count(*) FROM word_index WHERE word = 'boom'"), 0);
    EXPECT_EQ(db.integer("SELECT count(*) FROM pushes WHERE words LIKE '%boom%'"), 0);
    EXPECT_EQ(db.integer("SELECT count(*) FROM feature_defs"), 3);
  }
  const Store reopened(path);
  EXPECT_EQ(reopened.cloud().dictionary(), (std::vector<std::pair<std::string, std::size_t>>{{"blue", 1}, {"red", 1}}));
}

TEST(Store, ReadOnlyStoreLoadsButRefusesWrites) {
  const TempDir dir;
  const fs::path path = dir / "store.db";
  const SemanticPointCloud expected = written(path, [](Store& store) {
    store.push({"red"}, vec({1, 2}));
    store.push({"blue"}, vec({3, 4}));
  });
  const std::string bytes = ris::test::read_bytes(path);
  {
    Store store(path, StoreOptions{.read_only = true});
    ris::test::expect_same_cloud(expected, store.cloud());
    RIS_EXPECT_THROW_MSG(store.push({"green"}, vec({5, 6})), StoreError, path.string(), "read-only");
    RIS_EXPECT_THROW_MSG(store.set_schema(FeatureSchema::identity(2)), StoreError, path.string(), "read-only");
    RIS_EXPECT_THROW_MSG(store.append(expected), StoreError, path.string(), "read-only");
    EXPECT_EQ(store.cloud().pushes().size(), 2u);
  }
  EXPECT_EQ(ris::test::read_bytes(path), bytes);
}

TEST(Store, WriterCatchesUpWithOtherConnectionsBeforeWriting) {
  const TempDir dir;
  const fs::path path = dir / "store.db";
  Store a(path);
  Store b(path);
  EXPECT_TRUE(b.cloud().empty());  // read now, and kept from here on by b's own writes
  EXPECT_EQ(a.push({"red"}, vec({1, 2})), 1);
  EXPECT_EQ(a.push({"red"}, vec({2, 3})), 2);
  EXPECT_TRUE(b.cloud().empty());  // b has not written since a did
  EXPECT_EQ(b.push_count(), 0u);
  EXPECT_EQ(b.dictionary().size(), 1u);  // read from the file now
  const std::uint64_t revision = b.cloud().revision();
  // b's push lands after a's, and b's cloud now holds all three.
  EXPECT_EQ(b.push({"blue"}, vec({3, 4})), 3);
  ASSERT_EQ(b.cloud().pushes().size(), 3u);
  EXPECT_EQ(b.cloud().pushes()[1].features, vec({2, 3}));
  EXPECT_GT(b.cloud().revision(), revision);  // revisions only grow, for caches keyed on them
  // b grows the Feature Space: a's 2-feature push fits a's stale view but not the file, so it fails; a's
  // cloud has caught up with what was committed.
  EXPECT_EQ(a.cloud().pushes().size(), 3u);
  EXPECT_EQ(b.push({"big"}, vec({1, 2, 3}), {}, PushOptions{.allow_growth = true}), 4);
  RIS_EXPECT_THROW_MSG(a.push({"green"}, vec({5, 6})), InputError, path.string(), "push has 2 features",
                       "dimension 3");
  EXPECT_EQ(a.cloud().pushes().size(), 4u);
  b.set_schema(FeatureSchema({{"x", "px", 0, 10, false}, {"y", "px", 0, 10, false}, {"z", "px", 0, 10, false}}));
  EXPECT_EQ(a.push({"green"}, vec({5, 6, 7})), 5);
  EXPECT_EQ(a.cloud().pushes().size(), 5u);
  EXPECT_EQ(a.cloud().schema()[2].name, "z");  // b's schema
  const Store c(path);
  ris::test::expect_same_cloud(a.cloud(), c.cloud());
}

TEST(Store, PushesRemovedBehindTheStoresBackAreReportedAsCorrupt) {
  const TempDir dir;
  const fs::path path = dir / "store.db";
  Store store(path);
  store.push({"red"}, vec({1}));
  store.push({"blue"}, vec({2}));
  {
    RawDb db(path);
    db.exec("DELETE FROM pushes WHERE id = 1;");
  }
  RIS_EXPECT_THROW_MSG(Store(path).cloud(), StoreError, path.string(), "counts 2 pushes but holds 1", "ris check");
  EXPECT_FALSE(Store(path, StoreOptions{.read_only = true}).verify().empty());
}

TEST(Store, WriteLockHeldElsewhereTimesOutWithAStoreError) {
  const TempDir dir;
  const fs::path path = dir / "store.db";
  Store store(path, StoreOptions{.busy_timeout_ms = 50});
  RawDb other(path);
  other.exec("BEGIN IMMEDIATE");
  RIS_EXPECT_THROW_MSG(store.push({"red"}, vec({1})), StoreError, path.string(), "locked");
  EXPECT_TRUE(store.cloud().empty());
  other.exec("ROLLBACK");
  EXPECT_EQ(store.push({"red"}, vec({1})), 1);
}

TEST(Store, AppendRenumbersAdoptsTheSchemaAndIsAtomic) {
  const TempDir dir;
  const fs::path path = dir / "store.db";
  SemanticPointCloud imported(FeatureSchema({{"x", "px", 0, 100, false}, {"y", "px", 0, 100, false}}));
  for (std::int64_t id : {10, 20, 30}) {
    ris::grounding::Push p;
    p.id = id;
    p.words = {ris::test::label("w", id)};
    p.features = vec({double(id), 1.0});
    p.provenance.source = "import";
    imported.restore(p);
  }
  {
    Store store(path);
    EXPECT_EQ(store.append(imported), 3u);
    EXPECT_EQ(store.append(imported), 3u);
    ASSERT_EQ(store.cloud().pushes().size(), 6u);
    for (std::size_t i = 0; i < 6; ++i) EXPECT_EQ(store.cloud().pushes()[i].id, std::int64_t(i) + 1);
    EXPECT_EQ(store.cloud().pushes()[4].words, std::vector<std::string>{"w20"});
    EXPECT_FALSE(store.cloud().pushes()[0].provenance.time_utc.empty());
    EXPECT_TRUE(store.cloud().schema() == imported.schema());

    // Validation of every push precedes any write: a cloud of another dimension adds nothing.
    SemanticPointCloud wide;
    wide.push({"ok"}, vec({1, 2}));
    wide.push({"ok"}, vec({1, 2, 3}), {}, PushOptions{.allow_growth = true});
    RIS_EXPECT_THROW_MSG(store.append(wide), InputError, path.string(), "cannot append push 1 (id 2)",
                         "allow growth");
    EXPECT_EQ(store.cloud().pushes().size(), 6u);

    SemanticPointCloud renamed(FeatureSchema({{"x", "", 0, 1, false}, {"size", "", 0, 1, false}}));
    renamed.push({"big"}, vec({1, 2}));
    RIS_EXPECT_THROW_MSG(store.append(renamed), InputError, path.string(),
                         "feature 1 is named 'size' in the appended cloud but 'y' in the store");
    EXPECT_EQ(store.cloud().pushes().size(), 6u);
    // Identity names are accepted: the store's schema is kept.
    EXPECT_EQ(store.append(wide, PushOptions{.allow_growth = true}), 2u);
    EXPECT_EQ(store.cloud().schema()[0].name, "x");
    EXPECT_EQ(store.cloud().dimension(), 3u);
  }
  const Store reopened(path);
  ASSERT_EQ(reopened.cloud().pushes().size(), 8u);
  EXPECT_EQ(reopened.cloud().schema()[1].name, "y");
  EXPECT_EQ(reopened.cloud().schema()[2].name, "f2");
  EXPECT_EQ(reopened.cloud().pushes()[7].features, vec({1, 2, 3}));
}

// ---- Kill safety ---------------------------------------------------------------------------------------

namespace {

// What push `id` holds, so that the parent can check what the child wrote.
std::vector<std::string> kill_words(std::int64_t id) {
  return {ris::test::label("w", id % 7), ris::test::label("c", id % 3)};
}
Eigen::VectorXd kill_features(std::int64_t id) {
  return vec({double(id), std::sin(double(id)), 1.0 / double(id + 1)});
}

// The child: pushes in a tight loop, writing each id to `fd` once push() has returned. Never returns.
[[noreturn]] void push_forever(const fs::path& path, int fd) {
  try {
    Store store(path);
    for (;;) {
      const std::int64_t expected = store.cloud().empty() ? 1 : store.cloud().pushes().back().id + 1;
      const std::int64_t id = store.push(kill_words(expected), kill_features(expected), Provenance{"kill-test", "", ""});
      if (id != expected) _exit(3);
      if (write(fd, &id, sizeof id) != static_cast<ssize_t>(sizeof id)) _exit(4);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kill-test child: %s\n", e.what());
  }
  _exit(2);
}

class PushingChild {
 public:
  explicit PushingChild(const fs::path& path) {
    int fds[2];
    if (pipe(fds) != 0) throw std::runtime_error("pipe failed");
    pid_ = fork();
    if (pid_ < 0) throw std::runtime_error("fork failed");
    if (pid_ == 0) {
      close(fds[0]);
      push_forever(path, fds[1]);
    }
    close(fds[1]);
    fd_ = fds[0];
  }
  ~PushingChild() {
    if (pid_ > 0) kill_and_reap();
    if (fd_ >= 0) close(fd_);
  }
  PushingChild(const PushingChild&) = delete;
  PushingChild& operator=(const PushingChild&) = delete;

  // Reads acknowledged ids until `count` more arrived; false if the child stopped or 10 s passed.
  bool read_acks(std::size_t count, std::vector<std::int64_t>& acks) {
    const std::size_t target = acks.size() + count;
    while (acks.size() < target) {
      pollfd p{fd_, POLLIN, 0};
      if (poll(&p, 1, 10000) <= 0) return false;
      if (!read_one(acks)) return false;
    }
    return true;
  }

  // SIGKILLs the child, then collects the ids it acknowledged before dying. Returns the wait status.
  int kill_and_reap(std::vector<std::int64_t>* acks = nullptr) {
    kill(pid_, SIGKILL);
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
    std::vector<std::int64_t> ignored;
    while (read_one(acks ? *acks : ignored)) {
    }
    return status;
  }

 private:
  bool read_one(std::vector<std::int64_t>& acks) {
    std::int64_t id = 0;
    std::size_t got = 0;
    auto* bytes = reinterpret_cast<char*>(&id);
    while (got < sizeof id) {
      const ssize_t n = read(fd_, bytes + got, sizeof id - got);
      if (n <= 0) return false;
      got += static_cast<std::size_t>(n);
    }
    acks.push_back(id);
    return true;
  }

  pid_t pid_ = -1;
  int fd_ = -1;
};

std::string describe(int status) {
  if (WIFSIGNALED(status)) return ris::test::label("killed by signal ", WTERMSIG(status));
  if (WIFEXITED(status)) return ris::test::label("exited with status ", WEXITSTATUS(status));
  return ris::test::label("status ", status);
}

// Every acknowledged push is in the store, complete and exact; at most one more (pushed, not yet
// acknowledged) follows; the database passes its integrity check.
void expect_survived(const fs::path& path, const std::vector<std::int64_t>& acks) {
  {
    RawDb db(path);
    EXPECT_EQ(db.text("PRAGMA integrity_check"), "ok");
  }
  const Store store(path);
  const std::vector<ris::grounding::Push>& pushes = store.cloud().pushes();
  const std::int64_t last_ack = acks.empty() ? 0 : acks.back();
  ASSERT_GE(static_cast<std::int64_t>(pushes.size()), last_ack) << "acknowledged pushes were lost";
  EXPECT_LE(static_cast<std::int64_t>(pushes.size()), last_ack + 1);
  for (std::size_t i = 0; i < acks.size(); ++i) {
    ASSERT_EQ(acks[i], static_cast<std::int64_t>(i) + 1) << "acknowledgements out of sequence";
  }
  for (std::size_t i = 0; i < pushes.size(); ++i) {
    const std::int64_t id = static_cast<std::int64_t>(i) + 1;
    ASSERT_EQ(pushes[i].id, id);
    EXPECT_EQ(pushes[i].words, kill_words(id)) << "push " << id;
    EXPECT_EQ(pushes[i].features, kill_features(id)) << "push " << id;
    EXPECT_EQ(pushes[i].provenance.source, "kill-test") << "push " << id;
  }
}

}  // namespace

TEST(StoreKillSafety, AcknowledgedPushesSurviveSigkill) {
  const TempDir dir;
  const fs::path path = dir / "store.db";
  std::vector<std::int64_t> acks;
  {
    PushingChild child(path);
    ASSERT_TRUE(child.read_acks(200, acks)) << "the child stopped pushing: " << describe(child.kill_and_reap());
    const int status = child.kill_and_reap(&acks);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << describe(status);
  }
  EXPECT_GE(acks.size(), 200u);
  expect_survived(path, acks);
}

TEST(StoreKillSafety, SurvivesKillsAtRandomMomentsAcrossReopens) {
  const TempDir dir;
  const fs::path path = dir / "store.db";
  std::mt19937 rng(20261213);
  std::uniform_int_distribution<std::size_t> ack_count(0, 40);
  std::uniform_int_distribution<int> delay_us(0, 3000);
  std::vector<std::int64_t> acks;
  for (int round = 0; round < 6; ++round) {
    SCOPED_TRACE(ris::test::label("round ", round));
    {
      // Round 0 may kill the child while it creates the store; later rounds while it recovers the WAL.
      PushingChild child(path);
      ASSERT_TRUE(child.read_acks(ack_count(rng), acks)) << "the child stopped pushing";
      std::this_thread::sleep_for(std::chrono::microseconds(delay_us(rng)));
      const int status = child.kill_and_reap(&acks);
      EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << describe(status);
    }
    expect_survived(path, acks);
    // The next child continues after the last committed push, acknowledged or not.
    const Store store(path);
    acks.clear();
    for (const auto& p : store.cloud().pushes()) acks.push_back(p.id);
  }
  EXPECT_GT(acks.size(), 20u);
}

TEST(StoreConcurrency, ProcessesPushingTogetherLoseNothing) {
  const TempDir dir;
  const fs::path path = dir / "shared.db";  // created by whichever child gets there first
  constexpr int kChildren = 3;
  constexpr int kPushes = 60;
  std::vector<pid_t> children;
  for (int k = 0; k < kChildren; ++k) {
    const pid_t pid = fork();
    ASSERT_GE(pid, 0) << "fork failed";
    if (pid == 0) {
      try {
        Store store(path);
        for (int i = 0; i < kPushes; ++i) store.push({ris::test::label("p", k)}, vec({double(k), double(i)}));
        _exit(0);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "concurrency child %d: %s\n", k, e.what());
      }
      _exit(2);
    }
    children.push_back(pid);
  }
  for (pid_t pid : children) {
    int status = 0;
    waitpid(pid, &status, 0);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << describe(status);
  }
  {
    RawDb db(path);
    EXPECT_EQ(db.text("PRAGMA integrity_check"), "ok");
  }
  const Store store(path);
  ASSERT_EQ(store.cloud().pushes().size(), std::size_t{kChildren * kPushes});
  std::vector<int> next(kChildren, 0);  // each child's pushes appear in its own order
  for (std::size_t i = 0; i < store.cloud().pushes().size(); ++i) {
    const ris::grounding::Push& p = store.cloud().pushes()[i];
    EXPECT_EQ(p.id, static_cast<std::int64_t>(i) + 1);
    const int k = static_cast<int>(p.features[0]);
    ASSERT_TRUE(k >= 0 && k < kChildren) << "push " << p.id;
    EXPECT_EQ(p.words, std::vector<std::string>{ris::test::label("p", k)});
    EXPECT_EQ(p.features[1], next[k]++) << "push " << p.id;
  }
  for (int k = 0; k < kChildren; ++k) EXPECT_EQ(next[k], kPushes);
}
