// The words' pronunciations in the knowledge store (format version 4): kept, replaced, persisted, forgotten with
// their word, checked, and an older store upgraded or read as it is.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include "ris/core/error.h"
#include "ris/grounding/store.h"
#include "support/raw_db.h"
#include "support/test_util.h"

namespace fs = std::filesystem;

namespace ris::grounding {
namespace {

using test::RawDb;
using test::TempDir;

features::FeatureSchema schema() { return features::FeatureSchema({{"hue", "deg", 0.0, 180.0, true}}); }

TEST(StorePronunciations, AreKeptReplacedAndPersistAcrossReopen) {
  const TempDir dir;
  const fs::path path = dir / "store.db";
  {
    Store store(path);
    EXPECT_TRUE(store.pronunciations().empty());
    store.set_pronunciation("zorb", "Z AO R B", "heard");
    store.set_pronunciation("crimson", "K R IH M Z AH N", "spelled");
    store.set_pronunciation("zorb", "Z AO R P", "heard");  // replaced
  }
  const Store reopened(path, StoreOptions{.read_only = true});
  const auto p = reopened.pronunciations();
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0].word, "crimson");  // word order
  EXPECT_EQ(p[0].phones, "K R IH M Z AH N");
  EXPECT_EQ(p[0].source, "spelled");
  EXPECT_EQ(p[1].word, "zorb");
  EXPECT_EQ(p[1].phones, "Z AO R P");
  EXPECT_FALSE(p[1].time_utc.empty());
  EXPECT_TRUE(reopened.verify().empty());
}

TEST(StorePronunciations, BadWordsAndPhonesAreNamedAndNothingIsWritten) {
  const TempDir dir;
  Store store(dir / "store.db");
  RIS_EXPECT_THROW_MSG(store.set_pronunciation("", "Z AO", "heard"), InputError, "one word");
  RIS_EXPECT_THROW_MSG(store.set_pronunciation("two words", "Z AO", "heard"), InputError, "'two words'");
  for (const std::string bad : {"", "z ao r b", "Z  AO", " Z AO", "Z AO ", "ZZZZ", "Z1 AO"})
    RIS_EXPECT_THROW_MSG(store.set_pronunciation("zorb", bad, "heard"), InputError, "upper-case phone names");
  std::string long_one = "AA";
  for (int k = 0; k < 64; ++k) long_one += " AA";
  RIS_EXPECT_THROW_MSG(store.set_pronunciation("zorb", long_one, "heard"), InputError, "1 to 64");
  EXPECT_TRUE(store.pronunciations().empty());
  RIS_EXPECT_THROW_MSG(Store(dir / "store.db", StoreOptions{.read_only = true}).set_pronunciation("zorb", "Z AO", "cli"),
                       StoreError, "read-only");
}

TEST(StorePronunciations, GoWithTheirForgottenWordOnly) {
  const TempDir dir;
  Store store(dir / "store.db");
  store.set_schema(schema());
  store.push({"zorb", "square"}, test::vec({10.0}), Provenance{"cli", "", ""});
  store.push({"bouba"}, test::vec({20.0}), Provenance{"cli", "", ""});
  store.set_pronunciation("zorb", "Z AO R B", "heard");
  store.set_pronunciation("bouba", "B UW B AH", "heard");
  store.forget_word("zorb", "test", "a misheard word");
  const auto p = store.pronunciations();
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].word, "bouba");
  store.forget_push(2, "test", "gone");  // a push forgotten leaves the pronunciation (the word may come back)
  EXPECT_EQ(store.pronunciations().size(), 1u);
  // ... until the word is forgotten: no push holds it, so only the pronunciation goes.
  EXPECT_EQ(store.forget_word("bouba", "test", "not a word of ours"), 0u);
  EXPECT_TRUE(store.pronunciations().empty());
  RIS_EXPECT_THROW_MSG(store.forget_word("bouba", "test", "again"), InputError, "bouba");
  // Kept as pushes keep words: lower case, so "Zorb" is forgotten as "zorb".
  store.set_pronunciation("Zorb", "Z AO R B", "heard");
  EXPECT_EQ(store.pronunciations().at(0).word, "zorb");
  EXPECT_EQ(store.forget_word("zorb", "test", "gone"), 0u);
  EXPECT_TRUE(store.pronunciations().empty());
}

TEST(StorePronunciations, ARowChangedOutsideRisIsReportedNeverUsed) {
  const TempDir dir;
  const fs::path path = dir / "store.db";
  {
    Store store(path);
    store.set_pronunciation("zorb", "Z AO R B", "heard");
  }
  RawDb(path).exec("UPDATE pronunciations SET phones = 'Z AO R P' WHERE word = 'zorb'");
  const Store store(path);
  RIS_EXPECT_THROW_MSG(store.pronunciations(), StoreError, "corrupt", "'zorb'", "checksum");
  const auto problems = store.verify();
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("'zorb'"), std::string::npos) << problems[0];
}

TEST(StorePronunciations, AVersion3StoreIsUpgradedWritableAndReadAsItIsReadOnly) {
  const TempDir dir;
  const fs::path path = dir / "store.db";
  {
    Store store(path);
    store.set_schema(schema());
    store.push({"red"}, test::vec({1.0}), Provenance{"cli", "", ""});
  }
  {  // what format version 3 was: the same without the pronunciations
    RawDb db(path);
    db.exec("DROP TABLE pronunciations; PRAGMA user_version = 3;");
  }
  {
    const Store old(path, StoreOptions{.read_only = true});
    EXPECT_TRUE(old.pronunciations().empty());
    EXPECT_EQ(old.push_count(), 1u);
    EXPECT_TRUE(old.verify().empty());
  }
  EXPECT_EQ(RawDb(path).integer("PRAGMA user_version"), 3) << "read-only leaves the file as it was";
  {
    Store upgraded(path);
    EXPECT_EQ(upgraded.push_count(), 1u);
    upgraded.set_pronunciation("red", "R EH D", "cli");
  }
  EXPECT_EQ(RawDb(path).integer("PRAGMA user_version"), Store::kSchemaVersion);
  EXPECT_EQ(Store(path, StoreOptions{.read_only = true}).pronunciations().size(), 1u);
}

}  // namespace
}  // namespace ris::grounding
