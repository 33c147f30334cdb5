// Persistent knowledge store: the Semantic Point Cloud kept in an SQLite database.
//
// Guarantees:
//  - WAL journal, synchronous=FULL, and one transaction per push: a push that push() returned from is
//    committed and survives the process being killed at any later point.
//  - Every push keeps its provenance (source, UTC time, optional image path) and a checksum of its contents,
//    verified whenever it is read: a push changed outside ris (or by a damaged disk) is reported, never used.
//    The schema and the cloud totals have a checksum too, and a query checks that it found every point the word
//    counts promise. Stores up to StoreOptions::check_max_bytes also pass SQLite's integrity_check on every open;
//    verify() checks any store wholly.
//  - The file carries an application id and a format version; opening a corrupt file, a foreign SQLite
//    database or a newer format version throws StoreError naming the file and the problem, and never
//    modifies the file. A store of an older format version opened writable is upgraded to the current one in
//    one transaction; opened read-only it is read as it is.
//  - A query reads only what it needs: schema(), dictionary() and push_count() come from counts the store keeps,
//    cloud_of(words) reads only the pushes of those words (with an index by word), and push() reads nothing but
//    the schema and the cloud-wide totals. cloud() reads everything, once, when first asked.
//  - Several processes may share a file: one writer at a time holds the write lock (BEGIN IMMEDIATE, waiting
//    up to busy_timeout_ms). Each write first catches up with what other connections have committed (their
//    pushes, schema, forgets), so ids never collide.
//  - Forgetting (forget_push, forget_word) removes pushes or words and records what was forgotten, when, by
//    whom and why, in the store (forgotten()); ids are never reused.
//  - Read-only access works where the folder cannot be written (no -shm or -wal can be created): the store is
//    then read as an immutable file when it has no write-ahead log, or from a private copy of the file and
//    its log (access() says which).
//
// An empty file (0 bytes) or an SQLite database without tables is an uninitialized store: opening it
// writable initializes it, opening it read-only throws.
//
// Layout (format version 4): feature_defs(position, name, unit, lo, hi, periodic);
// pushes(id, time_utc, source, image_path, features = little-endian IEEE-754 float64 BLOB, checksum, words =
// the words joined by spaces); word_index(word, first_id, ids = the ids of up to 1024 pushes that hold the
// word, from first_id on, as varint differences); word_counts(word, points); cloud_totals(id = 1, data =
// CloudTotals::encode(), checksum of data and schema); forgotten(push_id, word, pushed_utc, push_source, words,
// forgotten_utc, forgotten_by, reason); pronunciations(word, phones, source, time_utc, checksum), which version 3
// did not have. Version 2 kept the words as rows of push_words(push_id, position, word)
// with an SQLite index by word; version 1 had no checksums, counts or totals. Opening an older store writable
// upgrades it in one transaction; read-only, it is read whole, as it is.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ris/grounding/semantic_point_cloud.h"

struct sqlite3;

namespace ris::grounding {

namespace detail {
/// Closes an SQLite connection (sqlite3_close_v2).
struct SqliteCloser {
  void operator()(sqlite3* db) const;
};
}  // namespace detail

struct StoreOptions {
  bool create_if_missing = true;  ///< Create a new empty store when the file does not exist.
  bool read_only = false;         ///< Open without write access (push(), set_schema(), append() throw StoreError).
  int busy_timeout_ms = 5000;     ///< How long to wait for another process holding the write lock [ms].
  /// Run SQLite's integrity_check on opening a store whose file and log hold at most this many bytes [bytes]; a
  /// larger store would take longer than a command should, and relies on the checksums and verify().
  std::uint64_t check_max_bytes = 4ull << 20;
};

/// How a read-only Store reads its file.
enum class StoreAccess {
  shared,        ///< As an SQLite WAL reader beside any writers (the usual way; also every writable Store).
  immutable,     ///< The folder is not writable and there is no write-ahead log: the file alone, unlocked.
  private_copy,  ///< The folder is not writable and a write-ahead log exists: a private copy of both, removed on close.
};
std::string to_string(StoreAccess access);

/// What a forget removed, as the store keeps it.
struct ForgetRecord {
  std::int64_t push_id = 0;
  std::string word;           ///< The word removed from the push; empty when the whole push was forgotten.
  std::string pushed_utc;     ///< The push's provenance.
  std::string push_source;
  std::string words;          ///< The push's words as they were, joined by spaces (not UTF-8 shown as \xNN).
  std::string forgotten_utc;  ///< When it was forgotten.
  std::string forgotten_by;   ///< Who forgot it: "cli", a user name, ...
  std::string reason;         ///< Why, as given.
};

/// A word's pronunciation in the recognizer's phones, kept for a word that no pronouncing dictionary has, or as
/// the person said it (issue 17).
struct Pronunciation {
  std::string word;
  std::string phones;    ///< Upper-case phone names separated by single spaces ("K R IH M Z AH N").
  std::string source;    ///< Who gave it: "heard", "spelled", "cli", ...
  std::string time_utc;  ///< When it was kept.
};

/// Removes the store file at `path` and SQLite's companions (-wal, -shm), for an experiment that rewrites its own
/// store; a missing file is not an error. Throws InputError naming the file that cannot be removed.
void remove_store(const std::filesystem::path& path);

class Store {
 public:
  /// The store's format version, written in PRAGMA user_version.
  static constexpr int kSchemaVersion = 4;
  /// PRAGMA application_id of a ris store ("RIS1").
  static constexpr int kApplicationId = 0x52495331;

  /// Opens (or creates) the store at `path`, reading its schema and totals (not its pushes).
  /// Throws StoreError on a corrupt, foreign or too-new file, or when the file is missing and
  /// create_if_missing is false.
  explicit Store(const std::filesystem::path& path, const StoreOptions& options = {});
  ~Store();
  Store(const Store&) = delete;
  Store& operator=(const Store&) = delete;

  const std::filesystem::path& path() const { return path_; }
  StoreAccess access() const { return access_; }

  /// The feature schema, as of opening or this Store's last write or read.
  const features::FeatureSchema& schema() const { return header_.schema; }
  std::size_t dimension() const { return header_.schema.size(); }
  /// Pushes stored, as of opening or this Store's last write or read.
  std::size_t push_count() const { return header_.totals.pushes; }
  bool empty() const { return push_count() == 0; }
  /// Every word with its number of points, sorted, from the counts the store keeps (read now).
  std::vector<std::pair<std::string, std::size_t>> dictionary() const;
  /// The words alone, sorted (read now).
  std::vector<std::string> words() const;

  /// The whole cloud: read when first asked for, then kept in step with this Store's writes (each of which
  /// first catches up with other connections). A long-running process keeps it, and its predictors cache
  /// their per-word models on it.
  const SemanticPointCloud& cloud() const;
  /// The pushes that hold any of `words`, read now, as a part of the whole cloud (CloudTotals): every
  /// predictor gives for a query of these words what it would give on cloud(). Throws InputError for a word
  /// that cannot be one, UnknownWordError for a word the store does not know (suggesting the nearest it does).
  SemanticPointCloud cloud_of(const std::vector<std::string>& words) const;

  /// Validates like SemanticPointCloud::check (InputError), commits the push in one transaction, then adds it
  /// to cloud() if that was read. On any failure nothing is written. Returns the push id. Throws StoreError when
  /// the store is read-only, locked past busy_timeout_ms, or the write fails.
  std::int64_t push(const std::vector<std::string>& words, const Eigen::Ref<const Eigen::VectorXd>& features,
                    Provenance provenance = {}, const PushOptions& options = {});

  /// Declares the feature schema (its length must match the dimension unless the store is empty, else
  /// InputError). Throws StoreError when the store is read-only or the write fails.
  void set_schema(const features::FeatureSchema& schema);

  /// Makes sure the store works in `wanted`, as every path that teaches from a sensor needs: a store without a
  /// schema declares it (true); one that already has it is left alone (false, also when read-only); any other
  /// schema throws InputError naming the store, its features and the first one that differs (a store keeps one
  /// schema). The check and the declaration are one transaction, so two writers cannot both declare. Throws
  /// StoreError when a read-only store would have to declare.
  bool ensure_schema(const features::FeatureSchema& wanted);

  /// Appends every push of `cloud` in one transaction (ids renumbered after the last id, empty times filled
  /// with the current time) and, when the store is empty, adopts its schema. Into a non-empty store the
  /// store's schema is kept: a feature of `cloud` must have the store's name (or be an identity name f<i>),
  /// and when `cloud` describes it (a unit, a range other than 0..1, or periodic) the same description, else
  /// InputError naming the feature. All pushes are validated before anything is written. Returns the number of
  /// pushes added.
  std::size_t append(const SemanticPointCloud& cloud, const PushOptions& options = {});

  /// Forgets push `id` (InputError if there is none), recording it in forgotten(). Returns 1. A damaged push
  /// (its checksum does not match) is removed from the index of every word, and the word counts are counted
  /// again, so that the store is sound afterwards.
  std::size_t forget_push(std::int64_t id, const std::string& by, const std::string& reason);
  /// Removes `word` from every push that holds it, and forgets the pushes left without words (and damaged ones
  /// whole), recording each in forgotten(). `word` is matched as taught, or as dictionary() shows it
  /// (printable(), for a word taught before words were checked strictly). InputError when no push holds it.
  /// Returns the pushes changed.
  std::size_t forget_word(const std::string& word, const std::string& by, const std::string& reason);
  /// What was forgotten, oldest first.
  std::vector<ForgetRecord> forgotten() const;

  /// Keeps `phones` as `word`'s pronunciation (the word as pushes keep it: lower case), replacing the one it had,
  /// in one transaction. InputError for a word that is empty or holds a space, or phones that are not 1 to 64
  /// upper-case phone names (A-Z, at most 3 letters) separated by single spaces. forget_word removes it too, also
  /// once no push holds the word (forget_word then returns 0).
  void set_pronunciation(const std::string& word, const std::string& phones, const std::string& source);
  /// Every kept pronunciation, in word order (none in a store of format version 3 or older opened read-only).
  /// StoreError names a row that does not match its checksum.
  std::vector<Pronunciation> pronunciations() const;

  /// Checks the whole store: SQLite's integrity_check, every push's checksum, the index by word, the word counts
  /// and the cloud totals. Returns the problems found (none for a sound store).
  std::vector<std::string> verify() const;

 private:
  struct Header {
    features::FeatureSchema schema;
    CloudTotals totals;
    std::int64_t last_id = 0;  // highest id ever used, forgotten ones included
    std::int64_t forgets = 0;  // rows of forgotten: a change means pushes were removed
  };
  [[noreturn]] void fail(const std::string& problem) const;
  void require_writable(const char* operation) const;
  // Inside a transaction: re-reads the header when another connection has committed, and brings a cloud()
  // that was read up to date.
  void refresh() const;
  void reread_cloud() const;
  // Writes `schema` in one transaction over the latest committed state when `accept` (which sees that state,
  // and may throw) says so; true when written.
  bool write_schema_if(const features::FeatureSchema& schema, const std::function<bool(const Header&)>& accept);
  // Forgets the pushes `ids`, and `word` (when not empty) from every push that holds it as of the transaction,
  // recording each; one transaction.
  std::size_t forget(const std::vector<std::int64_t>& ids, const std::string& word, const std::string& by,
                     const std::string& reason);

  std::filesystem::path path_;
  StoreOptions options_;
  StoreAccess access_ = StoreAccess::shared;
  std::filesystem::path private_copy_;  // folder of the private copy, removed on close
  std::unique_ptr<sqlite3, detail::SqliteCloser> db_;
  bool legacy_ = false;          // version 1 or 2 opened read-only (version 1: no counts, totals or checksums)
  bool has_pronunciations_ = true;  // false for version 3 or older opened read-only
  bool legacy_checked_ = false;  // ... of version 2, whose pushes have checksums
  mutable Header header_;
  mutable std::optional<SemanticPointCloud> cloud_;
  mutable std::int64_t cloud_forgets_ = 0;
  // PRAGMA data_version as of header_: a different value means another connection has committed since.
  mutable std::int64_t data_version_ = -1;
};

}  // namespace ris::grounding
