// Persistent knowledge store: the Semantic Point Cloud kept in an SQLite database.
//
// Guarantees:
//  - WAL journal, synchronous=FULL, and one transaction per push: a push that push() returned from is
//    committed and survives the process being killed at any later point.
//  - Every push keeps its provenance (source, UTC time, optional image path).
//  - The file carries an application id and a schema version; opening a corrupt file, a foreign SQLite
//    database or a newer schema version throws StoreError naming the file and the problem, and never
//    modifies the file.
//  - Several processes may share a file: one writer at a time holds the write lock (BEGIN IMMEDIATE, waiting
//    up to busy_timeout_ms). Each write first brings cloud() up to date with what other connections have
//    committed (their later pushes, their schema), so ids never collide. A read-only Store shows the file as it
//    was when opened.
//
// An empty file (0 bytes) or an SQLite database without tables is an uninitialized store: opening it
// writable initializes it, opening it read-only throws.
//
// Layout (format version 1): feature_defs(position, name, unit, lo, hi, periodic);
// pushes(id, time_utc, source, image_path, features = little-endian IEEE-754 float64 BLOB);
// push_words(push_id, position, word).
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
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
};

/// Removes the store file at `path` and SQLite's companions (-wal, -shm), for an experiment that rewrites its own
/// store; a missing file is not an error. Throws InputError naming the file that cannot be removed.
void remove_store(const std::filesystem::path& path);

class Store {
 public:
  /// The store's format version, written in PRAGMA user_version.
  static constexpr int kSchemaVersion = 1;
  /// PRAGMA application_id of a ris store ("RIS1").
  static constexpr int kApplicationId = 0x52495331;

  /// Opens (or creates) the store at `path` and loads its Semantic Point Cloud.
  /// Throws StoreError on a corrupt, foreign or too-new file, or when the file is missing and
  /// create_if_missing is false.
  explicit Store(const std::filesystem::path& path, const StoreOptions& options = {});
  ~Store();
  Store(const Store&) = delete;
  Store& operator=(const Store&) = delete;

  /// The in-memory cloud: what was committed on disk as of this Store's opening or its last write.
  const SemanticPointCloud& cloud() const { return cloud_; }
  const std::filesystem::path& path() const { return path_; }

  /// Validates like SemanticPointCloud::check (InputError), commits the push in one transaction, then adds it
  /// to cloud(). On any failure nothing is written and cloud() is unchanged. Returns the push id. Throws
  /// StoreError when the store is read-only, locked past busy_timeout_ms, or the write fails.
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

  /// Appends every push of `cloud` in one transaction (ids renumbered after the last stored id, empty times
  /// filled with the current time) and, when the store is empty, adopts its schema. Into a non-empty store the
  /// store's schema is kept, and a feature that `cloud` names differently (other than an identity name f<i>)
  /// throws InputError. All pushes are validated before anything is written. Returns the number of pushes added.
  std::size_t append(const SemanticPointCloud& cloud, const PushOptions& options = {});

 private:
  [[noreturn]] void fail(const std::string& problem) const;
  void require_writable(const char* operation) const;
  // Writes `schema` in one transaction over the latest committed state when `accept` (which sees that state,
  // and may throw) says so; true when written.
  bool write_schema_if(const features::FeatureSchema& schema, const std::function<bool(const SemanticPointCloud&)>& accept);

  std::filesystem::path path_;
  StoreOptions options_;
  std::unique_ptr<sqlite3, detail::SqliteCloser> db_;
  SemanticPointCloud cloud_;
  // PRAGMA data_version as of cloud_: a different value means another connection has committed since.
  std::int64_t data_version_ = 0;
};

}  // namespace ris::grounding
