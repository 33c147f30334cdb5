#include "ris/grounding/store.h"

#include <sqlite3.h>

#include <array>
#include <bit>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <fmt/format.h>
#include <fstream>
#include <optional>
#include <system_error>
#include <thread>
#include <utility>

#include "ris/core/error.h"

namespace ris::grounding {

void detail::SqliteCloser::operator()(sqlite3* db) const { sqlite3_close_v2(db); }

namespace {

namespace fs = std::filesystem;
using Connection = std::unique_ptr<sqlite3, detail::SqliteCloser>;

// Pushes are restored exactly as they were accepted, including those that grew the Feature Space.
constexpr PushOptions kRestoreOptions{.allow_growth = true, .stored = true};

constexpr const char* kCreateTables = R"sql(
CREATE TABLE feature_defs(
  position INTEGER PRIMARY KEY CHECK (position >= 0),
  name TEXT NOT NULL UNIQUE,
  unit TEXT NOT NULL,
  lo REAL NOT NULL,
  hi REAL NOT NULL,
  periodic INTEGER NOT NULL CHECK (periodic IN (0, 1)));
CREATE TABLE pushes(
  id INTEGER PRIMARY KEY CHECK (id > 0),
  time_utc TEXT NOT NULL,
  source TEXT NOT NULL,
  image_path TEXT NOT NULL,
  features BLOB NOT NULL CHECK (typeof(features) = 'blob' AND length(features) > 0 AND length(features) % 8 = 0));
CREATE TABLE push_words(
  push_id INTEGER NOT NULL REFERENCES pushes(id),
  position INTEGER NOT NULL CHECK (position >= 0),
  word TEXT NOT NULL,
  PRIMARY KEY (push_id, position)) WITHOUT ROWID;
CREATE INDEX push_words_by_word ON push_words(word);
)sql";

[[noreturn]] void throw_store(const fs::path& path, const std::string& problem) {
  throw StoreError(fmt::format("store '{}': {}", path.string(), problem));
}

struct StmtCloser {
  void operator()(sqlite3_stmt* s) const { sqlite3_finalize(s); }
};
using Stmt = std::unique_ptr<sqlite3_stmt, StmtCloser>;

std::string column_text(sqlite3_stmt* s, int i) {
  const auto* t = reinterpret_cast<const char*>(sqlite3_column_text(s, i));
  return t ? std::string(t, static_cast<std::size_t>(sqlite3_column_bytes(s, i))) : std::string();
}

// A connection paired with its file path, so that every error names the file.
class Sql {
 public:
  Sql(sqlite3* db, const fs::path& path) : db_(db), path_(path) {}
  sqlite3* db() const { return db_; }
  const fs::path& path() const { return path_; }

  [[noreturn]] void fail(const std::string& operation) const {
    const int code = sqlite3_errcode(db_) & 0xff;
    const std::string message = sqlite3_errmsg(db_);
    if (code == SQLITE_CORRUPT || code == SQLITE_NOTADB) {
      throw_store(path_, fmt::format("corrupt, not a usable ris store ({} failed: {})", operation, message));
    }
    if (code == SQLITE_BUSY || code == SQLITE_LOCKED) {
      throw_store(path_, fmt::format("locked by another connection ({} failed: {})", operation, message));
    }
    throw_store(path_, fmt::format("{} failed: {}", operation, message));
  }
  [[noreturn]] void corrupt(const std::string& problem) const { throw_store(path_, "corrupt: " + problem); }

  void exec(const char* sql) const {
    if (sqlite3_exec(db_, sql, nullptr, nullptr, nullptr) != SQLITE_OK) fail(sql);
  }
  Stmt prepare(const char* sql) const {
    sqlite3_stmt* raw = nullptr;
    if (sqlite3_prepare_v2(db_, sql, -1, &raw, nullptr) != SQLITE_OK) fail(sql);
    return Stmt(raw);
  }
  // True while the statement yields rows.
  bool step(sqlite3_stmt* s, const char* operation) const {
    const int rc = sqlite3_step(s);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    fail(operation);
  }
  void run(sqlite3_stmt* s, const char* operation) const {
    if (step(s, operation)) fail(operation);
    sqlite3_reset(s);
  }
  void check_bind(int rc, const char* operation) const {
    if (rc != SQLITE_OK) fail(operation);
  }
  std::int64_t integer(const char* sql) const {
    Stmt s = prepare(sql);
    if (!step(s.get(), sql)) throw_store(path_, fmt::format("{} returned no row", sql));
    return sqlite3_column_int64(s.get(), 0);
  }
  std::string text(const char* sql) const {
    Stmt s = prepare(sql);
    if (!step(s.get(), sql)) throw_store(path_, fmt::format("{} returned no row", sql));
    return column_text(s.get(), 0);
  }

 private:
  sqlite3* db_;
  const fs::path& path_;
};

// A transaction that rolls back unless committed.
class Transaction {
 public:
  Transaction(const Sql& sql, const char* begin) : sql_(sql) { sql_.exec(begin); }
  ~Transaction() {
    if (!sqlite3_get_autocommit(sql_.db())) sqlite3_exec(sql_.db(), "ROLLBACK", nullptr, nullptr, nullptr);
  }
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  void commit() { sql_.exec("COMMIT"); }

 private:
  const Sql& sql_;
};

void bind_text(const Sql& sql, sqlite3_stmt* s, int i, const std::string& value) {
  sql.check_bind(sqlite3_bind_text(s, i, value.data(), static_cast<int>(value.size()), SQLITE_TRANSIENT),
                 "binding a text value");
}

// Features as little-endian IEEE-754 float64, 8 bytes each: exact and independent of the host.
std::string encode_features(const Eigen::VectorXd& f) {
  std::string out(static_cast<std::size_t>(f.size()) * 8, '\0');
  for (Eigen::Index i = 0; i < f.size(); ++i) {
    const auto bits = std::bit_cast<std::uint64_t>(f[i]);
    for (int b = 0; b < 8; ++b) out[static_cast<std::size_t>(i) * 8 + b] = static_cast<char>((bits >> (8 * b)) & 0xff);
  }
  return out;
}

Eigen::VectorXd decode_features(const unsigned char* bytes, std::size_t size) {
  Eigen::VectorXd f(static_cast<Eigen::Index>(size / 8));
  for (Eigen::Index i = 0; i < f.size(); ++i) {
    std::uint64_t bits = 0;
    for (int b = 0; b < 8; ++b) bits |= std::uint64_t{bytes[static_cast<std::size_t>(i) * 8 + b]} << (8 * b);
    f[i] = std::bit_cast<double>(bits);
  }
  return f;
}

Connection open_connection(const fs::path& path, bool writable, int busy_timeout_ms) {
  sqlite3* raw = nullptr;
  const int flags = writable ? SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE : SQLITE_OPEN_READONLY;
  const int rc = sqlite3_open_v2(path.c_str(), &raw, flags, nullptr);
  Connection db(raw);
  if (rc != SQLITE_OK) {
    throw_store(path, fmt::format("cannot be opened{}: {}", writable ? " for writing" : "",
                                  raw ? sqlite3_errmsg(raw) : sqlite3_errstr(rc)));
  }
  sqlite3_busy_timeout(raw, busy_timeout_ms);
  return db;
}

// Rejects a file that is not empty and does not start with the SQLite header, before SQLite touches it.
void check_header(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw_store(path, fmt::format("cannot be read: {}", std::strerror(errno)));
  std::array<char, 100> header{};
  in.read(header.data(), static_cast<std::streamsize>(header.size()));
  const std::streamsize got = in.gcount();
  if (got == 0) return;  // an empty file is an uninitialized store
  static constexpr char kMagic[] = "SQLite format 3";  // 16 bytes with its NUL
  if (got < static_cast<std::streamsize>(header.size()) || std::memcmp(header.data(), kMagic, sizeof kMagic) != 0) {
    throw_store(path, "not a ris store (the file is not an SQLite database, or it is corrupt)");
  }
}

// Checks application id, format version and tables. Returns false for an uninitialized store (an empty
// database); throws for a foreign, newer or inconsistent one.
bool inspect(const Sql& sql) {
  const std::int64_t app = sql.integer("PRAGMA application_id");
  const std::int64_t version = sql.integer("PRAGMA user_version");
  const std::int64_t tables =
      sql.integer("SELECT count(*) FROM sqlite_schema WHERE type = 'table' AND name NOT LIKE 'sqlite\\_%' ESCAPE '\\'");
  if (app != Store::kApplicationId) {
    if (app == 0 && version == 0 && tables == 0) return false;
    throw_store(sql.path(), fmt::format("a foreign SQLite database, not a ris store (application_id 0x{:08x}, "
                                        "expected 0x{:08x}; {} tables)",
                                        static_cast<std::uint32_t>(app),
                                        static_cast<std::uint32_t>(Store::kApplicationId), tables));
  }
  if (version > Store::kSchemaVersion) {
    throw_store(sql.path(), fmt::format("written by a newer ris: store format version {}, but this build reads "
                                        "version {} at most; upgrade ris to open it",
                                        version, Store::kSchemaVersion));
  }
  if (version < 1) sql.corrupt(fmt::format("ris application id but store format version {}", version));
  return true;
}

features::FeatureSchema read_schema(const Sql& sql) {
  Stmt s = sql.prepare("SELECT position, name, unit, lo, hi, periodic FROM feature_defs ORDER BY position");
  std::vector<features::FeatureDef> defs;
  while (sql.step(s.get(), "reading the feature schema")) {
    const std::int64_t position = sqlite3_column_int64(s.get(), 0);
    if (position != static_cast<std::int64_t>(defs.size())) {
      sql.corrupt(fmt::format("feature schema position {} where {} was expected", position, defs.size()));
    }
    defs.push_back(features::FeatureDef{column_text(s.get(), 1), column_text(s.get(), 2), sqlite3_column_double(s.get(), 3),
                              sqlite3_column_double(s.get(), 4), sqlite3_column_int64(s.get(), 5) != 0});
  }
  try {
    return features::FeatureSchema(std::move(defs));
  } catch (const InputError& e) {
    sql.corrupt(fmt::format("feature schema: {}", e.what()));
  }
}

// Reads the pushes with an id above `after`, in id order, with their words.
std::vector<Push> read_pushes(const Sql& sql, std::int64_t after) {
  std::vector<Push> pushes;
  {
    Stmt s = sql.prepare("SELECT id, time_utc, source, image_path, features FROM pushes WHERE id > ?1 ORDER BY id");
    sql.check_bind(sqlite3_bind_int64(s.get(), 1, after), "binding a push id");
    while (sql.step(s.get(), "reading pushes")) {
      Push p;
      p.id = sqlite3_column_int64(s.get(), 0);
      p.provenance.time_utc = column_text(s.get(), 1);
      p.provenance.source = column_text(s.get(), 2);
      p.provenance.image_path = column_text(s.get(), 3);
      const auto* blob = static_cast<const unsigned char*>(sqlite3_column_blob(s.get(), 4));
      const auto bytes = static_cast<std::size_t>(sqlite3_column_bytes(s.get(), 4));
      if (sqlite3_column_type(s.get(), 4) != SQLITE_BLOB || bytes == 0 || bytes % 8 != 0) {
        sql.corrupt(fmt::format("push id {}: the features hold {} bytes, expected a positive multiple of 8", p.id,
                                bytes));
      }
      p.features = decode_features(blob, bytes);
      pushes.push_back(std::move(p));
    }
  }
  Stmt s = sql.prepare("SELECT push_id, position, word FROM push_words WHERE push_id > ?1 ORDER BY push_id, position");
  sql.check_bind(sqlite3_bind_int64(s.get(), 1, after), "binding a push id");
  std::size_t i = 0;
  while (sql.step(s.get(), "reading push words")) {
    const std::int64_t id = sqlite3_column_int64(s.get(), 0);
    const std::int64_t position = sqlite3_column_int64(s.get(), 1);
    while (i < pushes.size() && pushes[i].id < id) ++i;
    if (i == pushes.size() || pushes[i].id != id) {
      sql.corrupt(fmt::format("a word belongs to push id {}, which does not exist", id));
    }
    if (position != static_cast<std::int64_t>(pushes[i].words.size())) {
      sql.corrupt(fmt::format("push id {}: word position {} where {} was expected", id, position,
                              pushes[i].words.size()));
    }
    pushes[i].words.push_back(column_text(s.get(), 2));
  }
  return pushes;
}

// Adds to `cloud` the pushes stored after its last one, then applies the stored schema.
void read_into(const Sql& sql, SemanticPointCloud& cloud) {
  for (Push& p : read_pushes(sql, cloud.empty() ? 0 : cloud.pushes().back().id)) {
    const std::int64_t id = p.id;
    try {
      cloud.restore(std::move(p), kRestoreOptions);
    } catch (const InputError& e) {
      sql.corrupt(fmt::format("push id {}: {}", id, e.what()));
    }
  }
  features::FeatureSchema schema = read_schema(sql);
  if (!schema.empty() && !(schema == cloud.schema())) {
    try {
      cloud.set_schema(std::move(schema));
    } catch (const InputError& e) {
      sql.corrupt(fmt::format("the stored feature schema does not fit the pushes: {}", e.what()));
    }
  }
}

// Reads the whole cloud; the caller holds a read transaction.
SemanticPointCloud read_cloud(const Sql& sql) {
  SemanticPointCloud cloud;
  read_into(sql, cloud);
  return cloud;
}

// True when the file holds the same pushes and schema as `cloud` (it was loaded from it).
bool holds(const Sql& sql, const SemanticPointCloud& cloud) {
  Stmt s = sql.prepare("SELECT count(*), coalesce(max(id), 0) FROM pushes");
  if (!sql.step(s.get(), "counting pushes")) return false;
  const std::int64_t last = cloud.empty() ? 0 : cloud.pushes().back().id;
  return sqlite3_column_int64(s.get(), 0) == static_cast<std::int64_t>(cloud.pushes().size()) &&
         sqlite3_column_int64(s.get(), 1) == last && read_schema(sql) == cloud.schema();
}

// Inside a write transaction: when another connection has committed since `known_version` (PRAGMA
// data_version), returns a copy of `cloud` brought up to date with the file; otherwise nothing. Sets
// `version` to the current data_version.
std::optional<SemanticPointCloud> catch_up(const Sql& sql, const SemanticPointCloud& cloud, std::int64_t known_version,
                                           std::int64_t& version) {
  version = sql.integer("PRAGMA data_version");
  if (version == known_version) return std::nullopt;
  // Another writer can only have appended pushes or replaced the schema; anything else needs a reopen.
  const std::int64_t last = cloud.empty() ? 0 : cloud.pushes().back().id;
  Stmt s = sql.prepare("SELECT count(*) FROM pushes WHERE id <= ?1");
  sql.check_bind(sqlite3_bind_int64(s.get(), 1, last), "binding a push id");
  if (!sql.step(s.get(), "counting pushes") ||
      sqlite3_column_int64(s.get(), 0) != static_cast<std::int64_t>(cloud.pushes().size())) {
    throw_store(sql.path(), "changed by another connection in a way this Store cannot follow (pushes were "
                            "removed); reopen the store");
  }
  SemanticPointCloud fresh = cloud;
  read_into(sql, fresh);
  return fresh;
}

// Switches the file to the WAL journal. SQLite reports a concurrent switch (two processes creating the same
// store) as SQLITE_BUSY without waiting, so retry until the busy timeout.
void enable_wal(const Sql& sql, int busy_timeout_ms) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(busy_timeout_ms);
  for (;;) {
    std::string mode;
    int code = SQLITE_OK;
    {
      Stmt s = sql.prepare("PRAGMA journal_mode = WAL");
      const int rc = sqlite3_step(s.get());
      if (rc == SQLITE_ROW) {
        mode = column_text(s.get(), 0);
      } else {
        code = rc & 0xff;
      }
    }
    if (mode == "wal") return;
    const bool busy = code == SQLITE_BUSY || code == SQLITE_LOCKED || (code == SQLITE_OK && mode != "wal");
    if (!busy) sql.fail("PRAGMA journal_mode = WAL");
    if (std::chrono::steady_clock::now() >= deadline) {
      throw_store(sql.path(), fmt::format("cannot switch to the WAL journal within {} ms (journal mode '{}'{})",
                                          busy_timeout_ms, mode, code ? ": the database is locked" : ""));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

// Creates the tables unless another connection has just done so; the file is known to hold no tables.
void initialize(const Sql& sql) {
  Transaction tx(sql, "BEGIN IMMEDIATE");
  if (!inspect(sql)) {
    sql.exec(kCreateTables);
    sql.exec(fmt::format("PRAGMA application_id = {}; PRAGMA user_version = {};", Store::kApplicationId,
                         Store::kSchemaVersion)
                 .c_str());
  }
  tx.commit();
}

void insert_push(const Sql& sql, const Push& p) {
  Stmt s = sql.prepare("INSERT INTO pushes(id, time_utc, source, image_path, features) VALUES (?1, ?2, ?3, ?4, ?5)");
  sql.check_bind(sqlite3_bind_int64(s.get(), 1, p.id), "binding a push id");
  bind_text(sql, s.get(), 2, p.provenance.time_utc);
  bind_text(sql, s.get(), 3, p.provenance.source);
  bind_text(sql, s.get(), 4, p.provenance.image_path);
  const std::string blob = encode_features(p.features);
  sql.check_bind(sqlite3_bind_blob(s.get(), 5, blob.data(), static_cast<int>(blob.size()), SQLITE_TRANSIENT),
                 "binding the features");
  sql.run(s.get(), "inserting a push");

  Stmt w = sql.prepare("INSERT INTO push_words(push_id, position, word) VALUES (?1, ?2, ?3)");
  for (std::size_t i = 0; i < p.words.size(); ++i) {
    sql.check_bind(sqlite3_bind_int64(w.get(), 1, p.id), "binding a push id");
    sql.check_bind(sqlite3_bind_int64(w.get(), 2, static_cast<std::int64_t>(i)), "binding a word position");
    bind_text(sql, w.get(), 3, p.words[i]);
    sql.run(w.get(), "inserting a push word");
  }
}

void write_schema(const Sql& sql, const features::FeatureSchema& schema) {
  sql.exec("DELETE FROM feature_defs");
  Stmt s = sql.prepare("INSERT INTO feature_defs(position, name, unit, lo, hi, periodic) VALUES (?1, ?2, ?3, ?4, ?5, ?6)");
  for (std::size_t i = 0; i < schema.size(); ++i) {
    const features::FeatureDef& d = schema[i];
    sql.check_bind(sqlite3_bind_int64(s.get(), 1, static_cast<std::int64_t>(i)), "binding a feature position");
    bind_text(sql, s.get(), 2, d.name);
    bind_text(sql, s.get(), 3, d.unit);
    sql.check_bind(sqlite3_bind_double(s.get(), 4, d.lo), "binding a feature bound");
    sql.check_bind(sqlite3_bind_double(s.get(), 5, d.hi), "binding a feature bound");
    sql.check_bind(sqlite3_bind_int(s.get(), 6, d.periodic ? 1 : 0), "binding a periodic flag");
    sql.run(s.get(), "writing the feature schema");
  }
}

}  // namespace

Store::Store(const fs::path& path, const StoreOptions& options) : path_(path), options_(options) {
  std::error_code ec;
  const fs::file_status status = fs::status(path_, ec);
  bool initialized = false;
  if (status.type() == fs::file_type::not_found) {
    if (options_.read_only) fail("does not exist (a store opened read-only is never created)");
    if (!options_.create_if_missing) fail("does not exist (and create_if_missing is false)");
    if (path_.has_parent_path()) {
      fs::create_directories(path_.parent_path(), ec);
      if (ec) fail(fmt::format("cannot create its directory '{}': {}", path_.parent_path().string(), ec.message()));
    }
  } else {
    if (ec) fail(fmt::format("cannot be accessed: {}", ec.message()));
    if (status.type() != fs::file_type::regular) fail("not a regular file, so not a ris store");
    check_header(path_);
    // Inspect and load through a read-only connection, so that a file failing any check is never written.
    Connection ro = open_connection(path_, false, options_.busy_timeout_ms);
    const Sql sql(ro.get(), path_);
    {
      Transaction tx(sql, "BEGIN");
      initialized = inspect(sql);
      if (initialized) cloud_ = read_cloud(sql);
      tx.commit();
    }
    if (options_.read_only) {
      if (!initialized) fail("an empty, uninitialized store; open it writable once to initialize it");
      db_ = std::move(ro);
      return;
    }
  }

  db_ = open_connection(path_, true, options_.busy_timeout_ms);
  const Sql sql(db_.get(), path_);
  if (sql.text("PRAGMA journal_mode") != "wal") enable_wal(sql, options_.busy_timeout_ms);
  sql.exec("PRAGMA synchronous = FULL; PRAGMA foreign_keys = ON;");
  if (!initialized) initialize(sql);
  // Reload if the file changed between the inspection and now (another writer, or a fresh store).
  Transaction tx(sql, "BEGIN");
  if (!initialized || !holds(sql, cloud_)) cloud_ = read_cloud(sql);
  data_version_ = sql.integer("PRAGMA data_version");
  tx.commit();
}

Store::~Store() = default;

void Store::fail(const std::string& problem) const { throw_store(path_, problem); }

void Store::require_writable(const char* operation) const {
  if (options_.read_only) fail(fmt::format("opened read-only, cannot {}", operation));
}

std::int64_t Store::push(const std::vector<std::string>& words, const Eigen::Ref<const Eigen::VectorXd>& features,
                         Provenance provenance, const PushOptions& options) {
  require_writable("push");
  if (provenance.time_utc.empty()) provenance.time_utc = utc_now();
  const auto length = static_cast<std::size_t>(features.size());

  const Sql sql(db_.get(), path_);
  Transaction tx(sql, "BEGIN IMMEDIATE");
  std::int64_t version = 0;
  std::optional<SemanticPointCloud> fresh = catch_up(sql, cloud_, data_version_, version);
  SemanticPointCloud& base = fresh ? *fresh : cloud_;
  // Validated against the cloud as it is on disk now, before anything is written.
  try {
    base.check(words, features, options);
  } catch (const InputError& e) {
    throw InputError(fmt::format("store '{}': cannot push: {}", path_.string(), e.what()));
  }
  Push p;
  p.id = base.empty() ? 1 : base.pushes().back().id + 1;
  for (const std::string& w : words) p.words.push_back(SemanticPointCloud::canonical_word(w));
  p.features = features;
  p.provenance = std::move(provenance);
  insert_push(sql, p);
  // The first push, or growth, extends the schema exactly as the cloud will.
  if (length > base.dimension()) write_schema(sql, base.schema().extended(length));
  tx.commit();

  base.restore(std::move(p), options);  // cannot throw: check() passed on the same cloud
  if (fresh) cloud_ = std::move(*fresh);
  data_version_ = version;
  return cloud_.pushes().back().id;
}

bool Store::write_schema_if(const features::FeatureSchema& schema,
                            const std::function<bool(const SemanticPointCloud&)>& accept) {
  const Sql sql(db_.get(), path_);
  Transaction tx(sql, "BEGIN IMMEDIATE");
  std::int64_t version = 0;
  std::optional<SemanticPointCloud> fresh = catch_up(sql, cloud_, data_version_, version);
  SemanticPointCloud& base = fresh ? *fresh : cloud_;
  const bool write = accept(base);
  if (write) {
    if (!base.empty() && schema.size() != base.dimension()) {
      throw InputError(fmt::format("store '{}': the schema has {} features but the Feature Space has dimension {}",
                                   path_.string(), schema.size(), base.dimension()));
    }
    write_schema(sql, schema);
  }
  tx.commit();
  if (write) base.set_schema(schema);
  if (fresh) cloud_ = std::move(*fresh);
  data_version_ = version;
  return write;
}

void Store::set_schema(const features::FeatureSchema& schema) {
  require_writable("set the schema");
  write_schema_if(schema, [](const SemanticPointCloud&) { return true; });
}

namespace {

std::string describe_schema_difference(const features::FeatureSchema& have, const features::FeatureSchema& wanted) {
  const auto def = [](const features::FeatureDef& d) {
    return fmt::format("'{}' ({}{}..{}{})", d.name, d.unit.empty() ? "" : d.unit + ", ", d.lo, d.hi,
                       d.periodic ? ", periodic" : "");
  };
  const std::size_t n = std::min(have.size(), wanted.size());
  for (std::size_t i = 0; i < n; ++i)
    if (!(have[i].name == wanted[i].name && have[i].unit == wanted[i].unit && have[i].lo == wanted[i].lo &&
          have[i].hi == wanted[i].hi && have[i].periodic == wanted[i].periodic))
      return fmt::format("feature {} is {}, not {}", i + 1, def(have[i]), def(wanted[i]));
  return fmt::format("it has {} features, not {}", have.size(), wanted.size());
}

std::string names_of(const features::FeatureSchema& schema) {
  std::string out;
  for (const auto& d : schema.defs()) out += (out.empty() ? "" : ", ") + d.name;
  return out;
}

}  // namespace

bool Store::ensure_schema(const features::FeatureSchema& wanted) {
  const auto mismatch = [&](const features::FeatureSchema& have) {
    return InputError(fmt::format("store '{}' holds the features {}, but {} are wanted: {}; a store keeps one schema, "
                                  "use another store",
                                  path_.string(), names_of(have), names_of(wanted), describe_schema_difference(have, wanted)));
  };
  if (cloud_.schema() == wanted) return false;
  if (!cloud_.schema().empty()) throw mismatch(cloud_.schema());
  require_writable("declare the schema");
  return write_schema_if(wanted, [&](const SemanticPointCloud& base) {
    if (base.schema() == wanted) return false;  // another writer declared it meanwhile
    if (!base.schema().empty()) throw mismatch(base.schema());
    return true;
  });
}

std::size_t Store::append(const SemanticPointCloud& cloud, const PushOptions& options) {
  require_writable("append");
  const Sql sql(db_.get(), path_);
  Transaction tx(sql, "BEGIN IMMEDIATE");
  std::int64_t version = 0;
  std::optional<SemanticPointCloud> fresh = catch_up(sql, cloud_, data_version_, version);
  const SemanticPointCloud& base = fresh ? *fresh : cloud_;

  const features::FeatureSchema& mine = base.schema();
  const features::FeatureSchema& theirs = cloud.schema();
  const bool adopt = base.empty() && !theirs.empty();
  if (!base.empty()) {
    for (std::size_t i = 0; i < std::min(mine.size(), theirs.size()); ++i) {
      if (theirs[i].name != mine[i].name && theirs[i].name != fmt::format("f{}", i)) {
        throw InputError(fmt::format("store '{}': cannot append: feature {} is named '{}' in the appended cloud but "
                                     "'{}' in the store",
                                     path_.string(), i, theirs[i].name, mine[i].name));
      }
    }
  }
  // Build the resulting cloud first: every push is validated before anything is written.
  SemanticPointCloud next = base;  // a copy continues the revision counters, which caches rely on
  if (adopt) next.set_schema(features::FeatureSchema());  // the first appended push sets the dimension
  std::int64_t id = base.empty() ? 0 : base.pushes().back().id;
  std::vector<Push> added;
  added.reserve(cloud.pushes().size());
  for (std::size_t i = 0; i < cloud.pushes().size(); ++i) {
    Push p = cloud.pushes()[i];
    p.id = ++id;
    if (p.provenance.time_utc.empty()) p.provenance.time_utc = utc_now();
    try {
      next.restore(p, options);
    } catch (const InputError& e) {
      throw InputError(fmt::format("store '{}': cannot append push {} (id {}): {}", path_.string(), i,
                                   cloud.pushes()[i].id, e.what()));
    }
    added.push_back(std::move(p));
  }
  if (adopt) next.set_schema(theirs);  // fits: the appended cloud's schema matches its own dimension

  for (const Push& p : added) insert_push(sql, p);
  if (!(next.schema() == base.schema())) write_schema(sql, next.schema());
  tx.commit();
  cloud_ = std::move(next);
  data_version_ = version;
  return added.size();
}

void remove_store(const std::filesystem::path& path) {
  for (const char* suffix : {"", "-wal", "-shm"}) {
    std::error_code ec;
    std::filesystem::remove(path.string() + suffix, ec);
    if (ec) throw InputError("cannot replace '" + path.string() + suffix + "': " + ec.message());
  }
}

}  // namespace ris::grounding
