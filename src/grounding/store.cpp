#include "ris/grounding/store.h"

#include <sqlite3.h>
#include <stdlib.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <fmt/format.h>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <system_error>
#include <thread>
#include <utility>

#include "ris/core/error.h"
#include "ris/core/text.h"
#include "word_index.h"

namespace ris::grounding {

void detail::SqliteCloser::operator()(sqlite3* db) const { sqlite3_close_v2(db); }

std::string to_string(StoreAccess access) {
  switch (access) {
    case StoreAccess::shared: return "shared";
    case StoreAccess::immutable: return "immutable";
    case StoreAccess::private_copy: return "private copy";
  }
  return "unknown";
}

namespace {

namespace fs = std::filesystem;
using Connection = std::unique_ptr<sqlite3, detail::SqliteCloser>;

// Pushes are restored exactly as they were accepted, including those that grew the Feature Space.
constexpr PushOptions kRestoreOptions{.allow_growth = true, .stored = true};

// The tables of format version 3 that version 2 did not have in this form (see the header for the layout).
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
  features BLOB NOT NULL CHECK (typeof(features) = 'blob' AND length(features) > 0 AND length(features) % 8 = 0),
  checksum INTEGER NOT NULL DEFAULT 0,
  words TEXT NOT NULL DEFAULT '');
)sql";

// The index by word (format version 3; word_index.h has the encoding of ids).
constexpr const char* kCreateWordIndex = R"sql(
CREATE TABLE word_index(
  word TEXT NOT NULL,
  first_id INTEGER NOT NULL CHECK (first_id > 0),
  ids BLOB NOT NULL,
  PRIMARY KEY (word, first_id)) WITHOUT ROWID;
)sql";

// What format version 2 adds to version 1 (the checksum column is added by ALTER TABLE when upgrading).
constexpr const char* kCreateTablesV2 = R"sql(
CREATE TABLE word_counts(
  word TEXT PRIMARY KEY,
  points INTEGER NOT NULL CHECK (points > 0),
  checksum INTEGER NOT NULL) WITHOUT ROWID;
CREATE TABLE cloud_totals(
  id INTEGER PRIMARY KEY CHECK (id = 1),
  data BLOB NOT NULL,
  checksum INTEGER NOT NULL);
CREATE TABLE forgotten(
  push_id INTEGER NOT NULL,
  word TEXT NOT NULL,
  pushed_utc TEXT NOT NULL,
  push_source TEXT NOT NULL,
  words TEXT NOT NULL,
  forgotten_utc TEXT NOT NULL,
  forgotten_by TEXT NOT NULL,
  reason TEXT NOT NULL);
)sql";

// What format version 4 adds to version 3: the words' pronunciations.
constexpr const char* kCreatePronunciations = R"sql(
CREATE TABLE IF NOT EXISTS pronunciations(
  word TEXT PRIMARY KEY,
  phones TEXT NOT NULL,
  source TEXT NOT NULL,
  time_utc TEXT NOT NULL,
  checksum INTEGER NOT NULL) WITHOUT ROWID;
)sql";

// The format version of the index by word (word_index) and of a push's words in its own row.
constexpr int kIndexedVersion = 3;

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

std::string column_blob(sqlite3_stmt* s, int i) {
  const auto* b = static_cast<const char*>(sqlite3_column_blob(s, i));
  return b ? std::string(b, static_cast<std::size_t>(sqlite3_column_bytes(s, i))) : std::string();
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
    if (code == SQLITE_FULL) throw_store(path_, fmt::format("the disk is full ({} failed); nothing was written", operation));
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
  // Text and blobs are bound without a copy: `value` must outlive the statement's next step.
  void bind_text(sqlite3_stmt* s, int i, const std::string& value) const {
    check_bind(sqlite3_bind_text(s, i, value.data(), static_cast<int>(value.size()), SQLITE_STATIC),
               "binding a text value");
  }
  void bind_blob(sqlite3_stmt* s, int i, const std::string& value) const {
    check_bind(sqlite3_bind_blob(s, i, value.data(), static_cast<int>(value.size()), SQLITE_STATIC),
               "binding a blob");
  }
  void bind_text(sqlite3_stmt*, int, std::string&&) const = delete;  // a temporary would be gone at the step
  void bind_blob(sqlite3_stmt*, int, std::string&&) const = delete;
  void bind_int(sqlite3_stmt* s, int i, std::int64_t value) const {
    check_bind(sqlite3_bind_int64(s, i, value), "binding an integer");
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

// Features as little-endian IEEE-754 float64, 8 bytes each: exact and independent of the host.
void encode_features(const Eigen::VectorXd& f, std::string& out) {
  out.resize(static_cast<std::size_t>(f.size()) * 8);
  for (Eigen::Index i = 0; i < f.size(); ++i) {
    const auto bits = std::bit_cast<std::uint64_t>(f[i]);
    for (int b = 0; b < 8; ++b) out[static_cast<std::size_t>(i) * 8 + b] = static_cast<char>((bits >> (8 * b)) & 0xff);
  }
}

std::string encode_features(const Eigen::VectorXd& f) {
  std::string out;
  encode_features(f, out);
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

// FNV-1a over the push's id, provenance, feature bytes and words, each text preceded by its length, so that no
// two different pushes serialize alike. Not a defence against an attacker, but against a damaged or hand-edited
// file: any changed byte of a push changes it.
class Checksum {
 public:
  void bytes(std::string_view b) {
    for (unsigned char c : b) hash_ = (hash_ ^ c) * 0x100000001b3ull;
  }
  void number(std::uint64_t v) {
    for (int b = 0; b < 8; ++b) {
      hash_ = (hash_ ^ ((v >> (8 * b)) & 0xff)) * 0x100000001b3ull;
    }
  }
  void text(std::string_view t) {
    number(t.size());
    bytes(t);
  }
  std::int64_t value() const { return std::bit_cast<std::int64_t>(hash_); }

 private:
  std::uint64_t hash_ = 0xcbf29ce484222325ull;
};

// The checksum of a push up to its words (what a row of pushes holds), and with them.
Checksum push_checksum_head(const Push& p, std::string_view feature_bytes) {
  Checksum c;
  c.number(static_cast<std::uint64_t>(p.id));
  c.text(p.provenance.time_utc);
  c.text(p.provenance.source);
  c.text(p.provenance.image_path);
  c.text(feature_bytes);
  return c;
}

std::int64_t push_checksum(Checksum c, const std::vector<std::string>& words) {
  c.number(words.size());
  for (const std::string& w : words) c.text(w);
  return c.value();
}

std::int64_t push_checksum(const Push& p, std::string_view feature_bytes) {
  return push_checksum(push_checksum_head(p, feature_bytes), p.words);
}

std::int64_t pronunciation_checksum(const Pronunciation& p) {
  Checksum c;
  c.text(p.word);
  c.text(p.phones);
  c.text(p.source);
  c.text(p.time_utc);
  return c.value();
}

// Every row of pronunciations, in word order, each with whether it matches its checksum.
std::vector<std::pair<Pronunciation, bool>> read_pronunciations(const Sql& sql) {
  std::vector<std::pair<Pronunciation, bool>> rows;
  Stmt s = sql.prepare("SELECT word, phones, source, time_utc, checksum FROM pronunciations ORDER BY word");
  while (sql.step(s.get(), "reading the pronunciations")) {
    Pronunciation p{column_text(s.get(), 0), column_text(s.get(), 1), column_text(s.get(), 2), column_text(s.get(), 3)};
    const bool sound = pronunciation_checksum(p) == sqlite3_column_int64(s.get(), 4);
    rows.emplace_back(std::move(p), sound);
  }
  return rows;
}

int open_flags(bool writable) { return writable ? SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE : SQLITE_OPEN_READONLY; }

Connection open_connection(const fs::path& path, int flags, int busy_timeout_ms, const char* name = nullptr) {
  sqlite3* raw = nullptr;
  const int rc = sqlite3_open_v2(name ? name : path.c_str(), &raw, flags, nullptr);
  Connection db(raw);
  if (rc != SQLITE_OK) {
    throw_store(path, fmt::format("cannot be opened{}: {}", (flags & SQLITE_OPEN_READWRITE) ? " for writing" : "",
                                  raw ? sqlite3_errmsg(raw) : sqlite3_errstr(rc)));
  }
  sqlite3_busy_timeout(raw, busy_timeout_ms);
  return db;
}

// An SQLite URI naming `path` (percent-encoded) with `query`.
std::string file_uri(const fs::path& path, const char* query) {
  std::string uri = "file:";
  for (unsigned char c : fs::absolute(path).string()) {
    if (std::isalnum(c) || c == '/' || c == '-' || c == '_' || c == '.' || c == '~') {
      uri.push_back(static_cast<char>(c));
    } else {
      uri += fmt::format("%{:02X}", c);
    }
  }
  return uri + "?" + query;
}

// True when the connection can read the file's schema; false when SQLite cannot open its WAL companions (a
// read-only folder); other errors throw.
bool can_read(const Sql& sql) {
  const int rc = sqlite3_exec(sql.db(), "SELECT count(*) FROM sqlite_schema", nullptr, nullptr, nullptr);
  if (rc == SQLITE_OK) return true;
  const int code = sqlite3_extended_errcode(sql.db());
  if ((code & 0xff) == SQLITE_CANTOPEN || (code & 0xff) == SQLITE_READONLY) return false;
  sql.fail("reading the store");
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

std::uintmax_t file_size_or_zero(const fs::path& path) {
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(path, ec);
  return ec ? 0 : size;
}

// SQLite's integrity_check: the structure of every page and that every index matches its table (the contents of
// the rows are the checksums' part).
void integrity_check(const Sql& sql) {
  Stmt s = sql.prepare("PRAGMA integrity_check(5)");
  std::vector<std::string> problems;
  while (sql.step(s.get(), "PRAGMA integrity_check")) problems.push_back(column_text(s.get(), 0));
  if (problems.size() == 1 && problems[0] == "ok") return;
  std::string list;
  for (const std::string& p : problems) list += (list.empty() ? "" : "; ") + p;
  sql.corrupt(fmt::format("SQLite's integrity_check failed: {}", list));
}

// Checks application id, format version and tables. Returns the format version, or 0 for an uninitialized
// store (an empty database); throws for a foreign, newer or inconsistent one.
int inspect(const Sql& sql) {
  const std::int64_t app = sql.integer("PRAGMA application_id");
  const std::int64_t version = sql.integer("PRAGMA user_version");
  const std::int64_t tables =
      sql.integer("SELECT count(*) FROM sqlite_schema WHERE type = 'table' AND name NOT LIKE 'sqlite\\_%' ESCAPE '\\'");
  if (app != Store::kApplicationId) {
    if (app == 0 && version == 0 && tables == 0) return 0;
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
  return static_cast<int>(version);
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

// Which pushes read_pushes() reads: those after an id, in id order, or those of a list of ids.
struct Selection {
  std::int64_t after = 0;
  const std::vector<std::int64_t>* ids = nullptr;  // when set: these ids, increasing, each of which must exist
};

Selection after_id(std::int64_t after) { return Selection{after, nullptr}; }

// The columns read_push() reads, in its order.
constexpr const char* kPushColumns = "id, time_utc, source, image_path, features, checksum, words";

// The push of a row of kPushColumns, checking its checksum (`checked`). With `damaged`, a push whose words do
// not decode (they are left empty) or whose checksum does not match sets it instead of throwing.
// Reads the columns "id, time_utc, source, image_path, features" (the first five of every layout) into `p`;
// returns the feature bytes, valid until the statement steps again.
std::string_view read_push_head(const Sql& sql, sqlite3_stmt* s, Push& p) {
  p.id = sqlite3_column_int64(s, 0);
  p.provenance.time_utc = column_text(s, 1);
  p.provenance.source = column_text(s, 2);
  p.provenance.image_path = column_text(s, 3);
  const auto* blob = static_cast<const unsigned char*>(sqlite3_column_blob(s, 4));
  const auto size = static_cast<std::size_t>(sqlite3_column_bytes(s, 4));
  if (sqlite3_column_type(s, 4) != SQLITE_BLOB || size == 0 || size % 8 != 0) {
    sql.corrupt(fmt::format("push id {}: the features hold {} bytes, expected a positive multiple of 8", p.id, size));
  }
  p.features = decode_features(blob, size);
  return std::string_view(reinterpret_cast<const char*>(blob), size);
}

Push read_push(const Sql& sql, sqlite3_stmt* s, bool checked, bool* damaged = nullptr) {
  Push p;
  const std::string_view feature_bytes = read_push_head(sql, s, p);
  try {
    p.words = detail::decode_words(column_text(s, 6));
  } catch (const std::invalid_argument& e) {
    if (damaged) {
      *damaged = true;
      return p;
    }
    sql.corrupt(fmt::format("push id {}: its words hold {}", p.id, e.what()));
  }
  const bool matches = push_checksum(p, feature_bytes) == sqlite3_column_int64(s, 5);
  if (damaged) {
    *damaged = !matches;
    return p;
  }
  if (checked && !matches) {
    sql.corrupt(fmt::format("push id {} does not match its checksum: the file was changed outside ris or damaged "
                            "(ris check lists every such push; ris forget --push {} removes it)",
                            p.id, p.id));
  }
  return p;
}

// Reads the selected pushes in id order with their words, checking each one's checksum (`checked`).
std::vector<Push> read_pushes(const Sql& sql, const Selection& selection, bool checked) {
  std::vector<Push> pushes;
  if (!selection.ids) {
    Stmt s = sql.prepare(fmt::format("SELECT {} FROM pushes WHERE id > ?1 ORDER BY id", kPushColumns).c_str());
    sql.bind_int(s.get(), 1, selection.after);
    while (sql.step(s.get(), "reading pushes")) pushes.push_back(read_push(sql, s.get(), checked));
    return pushes;
  }
  Stmt s = sql.prepare(fmt::format("SELECT {} FROM pushes WHERE id = ?1", kPushColumns).c_str());
  pushes.reserve(selection.ids->size());
  for (const std::int64_t id : *selection.ids) {
    sql.bind_int(s.get(), 1, id);
    if (!sql.step(s.get(), "reading a push")) {
      sql.corrupt(fmt::format("the index by word names push id {}, which does not exist (ris check)", id));
    }
    pushes.push_back(read_push(sql, s.get(), checked));
    sqlite3_reset(s.get());
  }
  return pushes;
}

// Push `id`, or none, and whether it is damaged (its checksum does not match, or its words do not decode): a
// damaged push is what one forgets, so it is returned all the same.
std::optional<Push> find_push(const Sql& sql, std::int64_t id, bool& damaged) {
  Stmt s = sql.prepare(fmt::format("SELECT {} FROM pushes WHERE id = ?1", kPushColumns).c_str());
  sql.bind_int(s.get(), 1, id);
  if (!sql.step(s.get(), "reading a push")) return std::nullopt;
  return read_push(sql, s.get(), false, &damaged);
}

// Resets a statement when the scope ends, also by an exception, so that it can be bound again.
struct ResetOnExit {
  sqlite3_stmt* s;
  ~ResetOnExit() { sqlite3_reset(s); }
};

// Every push of a format version 1 or 2 store (read-only, or being upgraded), whose words are rows of
// push_words(push_id, position, word); `checked`: version 2, whose pushes have checksums.
std::vector<Push> read_pushes_v2(const Sql& sql, bool checked) {
  std::vector<Push> pushes;
  std::vector<std::int64_t> sums;
  std::vector<Checksum> heads;
  {
    const std::string query = fmt::format("SELECT id, time_utc, source, image_path, features{} FROM pushes ORDER BY id",
                                          checked ? ", checksum" : "");
    Stmt s = sql.prepare(query.c_str());
    while (sql.step(s.get(), "reading pushes")) {
      Push p;
      const std::string_view feature_bytes = read_push_head(sql, s.get(), p);
      if (checked) {
        sums.push_back(sqlite3_column_int64(s.get(), 5));
        heads.push_back(push_checksum_head(p, feature_bytes));
      }
      pushes.push_back(std::move(p));
    }
  }
  Stmt s = sql.prepare("SELECT push_id, position, word FROM push_words ORDER BY push_id, position");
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
  if (checked) {
    for (std::size_t k = 0; k < pushes.size(); ++k) {
      if (push_checksum(heads[k], pushes[k].words) != sums[k]) {
        sql.corrupt(fmt::format("push id {} does not match its checksum: the file was changed outside ris or damaged "
                                "(ris check lists every such push)",
                                pushes[k].id));
      }
    }
  }
  return pushes;
}

// The index by word (word_index.h): reads the ids of a word, adds new pushes' ids, removes forgotten ones.
class WordIndex {
 public:
  explicit WordIndex(const Sql& sql) : sql_(sql) {}

  // Appends the ids of the pushes that hold `word` to `out`, increasing.
  void ids_of(const std::string& word, std::vector<std::int64_t>& out) {
    if (!rows_) rows_ = sql_.prepare("SELECT first_id, ids FROM word_index WHERE word = ?1 ORDER BY first_id");
    const ResetOnExit reset{rows_.get()};
    sql_.bind_text(rows_.get(), 1, word);
    std::int64_t previous = 0;
    while (sql_.step(rows_.get(), "reading the index by word")) {
      const std::size_t from = out.size();
      decode(word, rows_.get(), out);
      if (out[from] <= previous) {
        sql_.corrupt(fmt::format("the index by word has overlapping rows for '{}' at push id {} (ris check)",
                                 printable(word), out[from]));
      }
      previous = out.back();
    }
  }

  // Adds `ids` (increasing, each above every id indexed for the word) to each word's rows.
  void add(const std::map<std::string, std::vector<std::int64_t>>& added) {
    for (const auto& [word, ids] : added) {
      row_.clear();
      if (last_row(word, std::numeric_limits<std::int64_t>::max())) {
        if (row_.back() >= ids.front()) {
          sql_.corrupt(fmt::format("the index by word lists push id {} for '{}', at or after the new push {}",
                                   row_.back(), printable(word), ids.front()));
        }
        if (row_.size() >= detail::kIdsPerRow) row_.clear();  // full: the new ids start a row
      }
      for (std::size_t i = 0; i < ids.size();) {
        const std::size_t take = std::min(detail::kIdsPerRow - row_.size(), ids.size() - i);
        row_.insert(row_.end(), ids.begin() + static_cast<std::ptrdiff_t>(i),
                    ids.begin() + static_cast<std::ptrdiff_t>(i + take));
        i += take;
        put(word);
        row_.clear();
      }
    }
  }

  // Removes push `id` from the rows of `word` (nothing when it is not there).
  void remove(const std::string& word, std::int64_t id) {
    row_.clear();
    if (!last_row(word, id)) return;
    const auto at = std::find(row_.begin(), row_.end(), id);
    if (at == row_.end()) return;
    if (!drop_) drop_ = sql_.prepare("DELETE FROM word_index WHERE word = ?1 AND first_id = ?2");
    sql_.bind_text(drop_.get(), 1, word);
    sql_.bind_int(drop_.get(), 2, row_.front());
    sql_.run(drop_.get(), "removing a row of the index by word");
    row_.erase(at);
    if (!row_.empty()) put(word);
  }

  // Removes push `id` from the rows of every word, whatever the push's words say (for a damaged push).
  void remove_everywhere(std::int64_t id) {
    Stmt s = sql_.prepare("SELECT DISTINCT word FROM word_index WHERE first_id <= ?1");
    sql_.bind_int(s.get(), 1, id);
    std::vector<std::string> words;
    while (sql_.step(s.get(), "reading the index by word")) words.push_back(column_text(s.get(), 0));
    for (const std::string& w : words) remove(w, id);
  }

 private:
  // Reads into row_ the last row of `word` that starts at or before `id`; false when there is none.
  bool last_row(const std::string& word, std::int64_t id) {
    if (!last_) {
      last_ = sql_.prepare("SELECT first_id, ids FROM word_index WHERE word = ?1 AND first_id <= ?2 "
                           "ORDER BY first_id DESC LIMIT 1");
    }
    const ResetOnExit reset{last_.get()};
    sql_.bind_text(last_.get(), 1, word);
    sql_.bind_int(last_.get(), 2, id);
    const bool found = sql_.step(last_.get(), "reading the index by word");
    if (found) decode(word, last_.get(), row_);
    return found;
  }
  void decode(const std::string& word, sqlite3_stmt* s, std::vector<std::int64_t>& out) const {
    const std::int64_t first = sqlite3_column_int64(s, 0);
    if (sqlite3_column_type(s, 1) != SQLITE_BLOB) {
      sql_.corrupt(fmt::format("the index by word, row of '{}' from push id {}: its ids are not a blob", printable(word),
                               first));
    }
    try {
      detail::decode_ids(first, column_blob(s, 1), out);
    } catch (const std::invalid_argument& e) {
      sql_.corrupt(fmt::format("the index by word, row of '{}' from push id {}: {} (ris check)", printable(word), first,
                               e.what()));
    }
  }
  // Writes row_ as the row of `word` starting at its first id.
  void put(const std::string& word) {
    if (!put_) put_ = sql_.prepare("INSERT OR REPLACE INTO word_index(word, first_id, ids) VALUES (?1, ?2, ?3)");
    bytes_ = detail::encode_ids(row_);
    sql_.bind_text(put_.get(), 1, word);
    sql_.bind_int(put_.get(), 2, row_.front());
    sql_.bind_blob(put_.get(), 3, bytes_);
    sql_.run(put_.get(), "writing the index by word");
  }

  const Sql& sql_;
  Stmt rows_, last_, drop_, put_;
  std::vector<std::int64_t> row_;
  std::string bytes_;
};

// The ids of the pushes that hold any of `words` (canonical), increasing.
std::vector<std::int64_t> ids_holding(const Sql& sql, const std::vector<std::string>& words) {
  std::vector<std::int64_t> ids;
  WordIndex index(sql);
  for (const std::string& w : words) index.ids_of(w, ids);
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  return ids;
}

// The checksum of the totals and the schema they were computed under, which are written together.
std::int64_t totals_checksum(const std::string& data, const features::FeatureSchema& schema) {
  Checksum c;
  c.text(data);
  c.number(schema.size());
  for (const features::FeatureDef& d : schema.defs()) {
    c.text(d.name);
    c.text(d.unit);
    c.number(std::bit_cast<std::uint64_t>(d.lo));
    c.number(std::bit_cast<std::uint64_t>(d.hi));
    c.number(d.periodic ? 1 : 0);
  }
  return c.value();
}

CloudTotals read_totals(const Sql& sql, const features::FeatureSchema& schema) {
  Stmt s = sql.prepare("SELECT data, checksum FROM cloud_totals WHERE id = 1");
  if (!sql.step(s.get(), "reading the cloud totals")) {
    if (sql.integer("SELECT EXISTS (SELECT 1 FROM pushes)")) sql.corrupt("the cloud totals are missing");
    return CloudTotals(schema);
  }
  const std::string data = column_blob(s.get(), 0);
  if (totals_checksum(data, schema) != sqlite3_column_int64(s.get(), 1)) {
    sql.corrupt("the feature schema or the cloud totals do not match their checksum (the file was changed outside "
                "ris or damaged)");
  }
  try {
    return CloudTotals::decode(data, schema);
  } catch (const InputError& e) {
    sql.corrupt(e.what());
  }
}

// The totals of every stored push under `schema`, in id order (as a cloud holding them computes them).
CloudTotals compute_totals(const Sql& sql, const features::FeatureSchema& schema) {
  CloudTotals totals(schema);
  Stmt s = sql.prepare("SELECT id, features FROM pushes ORDER BY id");
  while (sql.step(s.get(), "reading the features")) {
    const auto size = static_cast<std::size_t>(sqlite3_column_bytes(s.get(), 1));
    if (sqlite3_column_type(s.get(), 1) != SQLITE_BLOB || size == 0 || size % 8 != 0 || size / 8 > schema.size()) {
      sql.corrupt(fmt::format("push id {}: the features hold {} bytes, not 8 for each of at most {} features",
                              sqlite3_column_int64(s.get(), 0), size, schema.size()));
    }
    totals.add(schema, decode_features(static_cast<const unsigned char*>(sqlite3_column_blob(s.get(), 1)), size));
  }
  return totals;
}

void write_totals(const Sql& sql, const features::FeatureSchema& schema, const CloudTotals& totals) {
  Stmt s = sql.prepare("INSERT OR REPLACE INTO cloud_totals(id, data, checksum) VALUES (1, ?1, ?2)");
  const std::string data = totals.encode();
  sql.bind_blob(s.get(), 1, data);
  sql.bind_int(s.get(), 2, totals_checksum(data, schema));
  sql.run(s.get(), "writing the cloud totals");
}

std::int64_t last_id(const Sql& sql) {
  return sql.integer("SELECT max(coalesce((SELECT max(id) FROM pushes), 0), "
                     "coalesce((SELECT max(push_id) FROM forgotten), 0))");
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

std::int64_t count_checksum(const std::string& word, std::int64_t points) {
  Checksum c;
  c.text(word);
  c.number(static_cast<std::uint64_t>(points));
  return c.value();
}

// Adds `delta` points to each word's count (a word reaching 0 is removed).
void write_counts(const Sql& sql, const std::map<std::string, std::int64_t>& delta) {
  Stmt get = sql.prepare("SELECT points FROM word_counts WHERE word = ?1");
  Stmt put = sql.prepare("INSERT OR REPLACE INTO word_counts(word, points, checksum) VALUES (?1, ?2, ?3)");
  Stmt drop = sql.prepare("DELETE FROM word_counts WHERE word = ?1");
  for (const auto& [word, n] : delta) {
    sql.bind_text(get.get(), 1, word);
    const std::int64_t points = (sql.step(get.get(), "reading a word count") ? sqlite3_column_int64(get.get(), 0) : 0) + n;
    sqlite3_reset(get.get());
    if (points <= 0) {
      sql.bind_text(drop.get(), 1, word);
      sql.run(drop.get(), "removing a word count");
      continue;
    }
    sql.bind_text(put.get(), 1, word);
    sql.bind_int(put.get(), 2, points);
    sql.bind_int(put.get(), 3, count_checksum(word, points));
    sql.run(put.get(), "counting words");
  }
}

// The ids of the pushes whose own words hold `word`, read from every push (where the index cannot be used).
std::vector<std::int64_t> ids_by_words(const Sql& sql, const std::string& word) {
  std::vector<std::int64_t> ids;
  Stmt s = sql.prepare("SELECT id, words FROM pushes ORDER BY id");
  while (sql.step(s.get(), "reading the pushes' words")) {
    try {
      const std::vector<std::string> words = detail::decode_words(column_text(s.get(), 1));
      if (std::find(words.begin(), words.end(), word) != words.end()) ids.push_back(sqlite3_column_int64(s.get(), 0));
    } catch (const std::invalid_argument&) {
    }
  }
  return ids;
}

// Counts the words of every push again (after forgetting a damaged push, whose words cannot say which counts it
// had); a push whose words do not decode counts nothing until it is forgotten too.
void recount_words(const Sql& sql) {
  std::map<std::string, std::int64_t> counts;
  Stmt s = sql.prepare("SELECT words FROM pushes");
  while (sql.step(s.get(), "reading the pushes' words")) {
    try {
      for (const std::string& w : detail::decode_words(column_text(s.get(), 0))) ++counts[w];
    } catch (const std::invalid_argument&) {
    }
  }
  sql.exec("DELETE FROM word_counts");
  write_counts(sql, counts);
}

// Writes the pushes of one transaction, with its statement prepared once; counts their words and collects
// their ids by word, which finish() writes.
class PushWriter {
 public:
  explicit PushWriter(const Sql& sql)
      : sql_(sql),
        push_(sql.prepare("INSERT INTO pushes(id, time_utc, source, image_path, features, checksum, words) "
                          "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)")) {}

  void insert(const Push& p) {
    encode_features(p.features, blob_);
    words_ = detail::encode_words(p.words);
    sql_.bind_int(push_.get(), 1, p.id);
    sql_.bind_text(push_.get(), 2, p.provenance.time_utc);
    sql_.bind_text(push_.get(), 3, p.provenance.source);
    sql_.bind_text(push_.get(), 4, p.provenance.image_path);
    sql_.bind_blob(push_.get(), 5, blob_);
    sql_.bind_int(push_.get(), 6, push_checksum(p, blob_));
    sql_.bind_text(push_.get(), 7, words_);
    sql_.run(push_.get(), "inserting a push");
    for (const std::string& w : p.words) {
      ++counts_[w];
      detail::index_id(ids_[w], p.id);
    }
  }
  // Adds the pushes' ids to the index by word and their words to word_counts.
  void finish() {
    WordIndex(sql_).add(ids_);
    grounding::write_counts(sql_, counts_);
    ids_.clear();
    counts_.clear();
  }

 private:
  const Sql& sql_;
  Stmt push_;
  std::map<std::string, std::int64_t> counts_;
  std::map<std::string, std::vector<std::int64_t>> ids_;
  std::string blob_, words_;  // reused: an import writes many pushes
};

void write_schema(const Sql& sql, const features::FeatureSchema& schema) {
  sql.exec("DELETE FROM feature_defs");
  Stmt s = sql.prepare("INSERT INTO feature_defs(position, name, unit, lo, hi, periodic) VALUES (?1, ?2, ?3, ?4, ?5, ?6)");
  for (std::size_t i = 0; i < schema.size(); ++i) {
    const features::FeatureDef& d = schema[i];
    sql.bind_int(s.get(), 1, static_cast<std::int64_t>(i));
    sql.bind_text(s.get(), 2, d.name);
    sql.bind_text(s.get(), 3, d.unit);
    sql.check_bind(sqlite3_bind_double(s.get(), 4, d.lo), "binding a feature bound");
    sql.check_bind(sqlite3_bind_double(s.get(), 5, d.hi), "binding a feature bound");
    sql.check_bind(sqlite3_bind_int(s.get(), 6, d.periodic ? 1 : 0), "binding a periodic flag");
    sql.run(s.get(), "writing the feature schema");
  }
}

// Creates the tables unless another connection has just done so; the file is known to hold no tables.
void initialize(const Sql& sql) {
  Transaction tx(sql, "BEGIN IMMEDIATE");
  if (inspect(sql) == 0) {
    sql.exec(kCreateTables);
    sql.exec(kCreateWordIndex);
    sql.exec(kCreateTablesV2);
    sql.exec(kCreatePronunciations);
    write_totals(sql, features::FeatureSchema(), CloudTotals());
    sql.exec(fmt::format("PRAGMA application_id = {}; PRAGMA user_version = {};", Store::kApplicationId,
                         Store::kSchemaVersion)
                 .c_str());
  }
  tx.commit();
}

// An older format version to 4 in one transaction, so that a kill leaves the old version whole. Version 1 or 2
// to 3 first. From version 1:
// checksums, word counts and totals computed from the pushes (version 2). Then each push's words move from the
// rows of push_words into its own row, and the index by word is built from them (version 3). The checksums of
// version 2 are kept as they are: they cover the words, which do not change.
void upgrade(const Sql& sql) {
  Transaction tx(sql, "BEGIN IMMEDIATE");
  const int version = inspect(sql);
  if (version > 0 && version < kIndexedVersion) {
    const std::vector<Push> pushes = read_pushes_v2(sql, false);
    std::map<std::string, std::vector<std::int64_t>> ids;
    for (const Push& p : pushes) {
      for (const std::string& w : p.words) {
        if (w.empty() || w.find(' ') != std::string::npos) {
          throw_store(sql.path(), fmt::format("cannot upgrade to store format version {}: push id {} holds the word "
                                              "'{}', which is empty or holds a space; forget that push with the ris "
                                              "that wrote the store (ris forget --push {}), then open it again",
                                              Store::kSchemaVersion, p.id, printable(w), p.id));
        }
        detail::index_id(ids[w], p.id);
      }
    }
    if (version == 1) {
      sql.exec("ALTER TABLE pushes ADD COLUMN checksum INTEGER NOT NULL DEFAULT 0");
      sql.exec(kCreateTablesV2);
      std::map<std::string, std::int64_t> counts;
      for (const Push& p : pushes)
        for (const std::string& w : p.words) ++counts[w];
      write_counts(sql, counts);
      Stmt update = sql.prepare("UPDATE pushes SET checksum = ?1 WHERE id = ?2");
      for (const Push& p : pushes) {
        sql.bind_int(update.get(), 1, push_checksum(p, encode_features(p.features)));
        sql.bind_int(update.get(), 2, p.id);
        sql.run(update.get(), "writing a checksum");
      }
      const features::FeatureSchema schema = read_schema(sql);
      write_totals(sql, schema, compute_totals(sql, schema));
    }
    sql.exec("ALTER TABLE pushes ADD COLUMN words TEXT NOT NULL DEFAULT ''");
    {
      Stmt update = sql.prepare("UPDATE pushes SET words = ?1 WHERE id = ?2");
      std::string words;
      for (const Push& p : pushes) {
        words = detail::encode_words(p.words);
        sql.bind_text(update.get(), 1, words);
        sql.bind_int(update.get(), 2, p.id);
        sql.run(update.get(), "moving a push's words");
      }
    }
    sql.exec("DROP TABLE push_words");  // and its index
    sql.exec(kCreateWordIndex);
    WordIndex(sql).add(ids);
  }
  if (version > 0 && version < Store::kSchemaVersion) {
    sql.exec(kCreatePronunciations);  // version 3 to 4
    sql.exec(fmt::format("PRAGMA user_version = {}", Store::kSchemaVersion).c_str());
  }
  tx.commit();
}

// `pushes` (read from the file) added to `cloud`, which then takes the stored schema.
void restore_into(const Sql& sql, SemanticPointCloud& cloud, std::vector<Push> pushes,
                  const features::FeatureSchema& schema) {
  for (Push& p : pushes) {
    const std::int64_t id = p.id;
    try {
      cloud.restore(std::move(p), kRestoreOptions);
    } catch (const InputError& e) {
      sql.corrupt(fmt::format("push id {}: {}", id, e.what()));
    }
  }
  if (!schema.empty() && !(schema == cloud.schema())) {
    try {
      cloud.set_schema(schema);
    } catch (const InputError& e) {
      sql.corrupt(fmt::format("the stored feature schema does not fit the pushes: {}", e.what()));
    }
  }
}

// `pushes` (read from the file) restored into a cloud with the stored schema.
SemanticPointCloud cloud_from(const Sql& sql, std::vector<Push> pushes, const features::FeatureSchema& schema) {
  SemanticPointCloud cloud;
  restore_into(sql, cloud, std::move(pushes), schema);
  return cloud;
}

// A whole cloud read from the file holds as many pushes as the totals count (rows deleted outside ris do not).
void check_count(const Sql& sql, const SemanticPointCloud& cloud, const CloudTotals& totals) {
  if (cloud.pushes().size() != totals.pushes) {
    sql.corrupt(fmt::format("the store counts {} pushes but holds {} (rows were changed outside ris; ris check)",
                            totals.pushes, cloud.pushes().size()));
  }
}

std::string describe(const features::FeatureDef& d) {
  return fmt::format("'{}' ({}{}..{}{})", d.name, d.unit.empty() ? "" : d.unit + ", ", d.lo, d.hi,
                     d.periodic ? ", periodic" : "");
}

bool same_def(const features::FeatureDef& a, const features::FeatureDef& b) {
  return a.name == b.name && a.unit == b.unit && a.lo == b.lo && a.hi == b.hi && a.periodic == b.periodic;
}

std::string describe_schema_difference(const features::FeatureSchema& have, const features::FeatureSchema& wanted) {
  const std::size_t n = std::min(have.size(), wanted.size());
  for (std::size_t i = 0; i < n; ++i)
    if (!same_def(have[i], wanted[i]))
      return fmt::format("feature {} is {}, not {}", i + 1, describe(have[i]), describe(wanted[i]));
  return fmt::format("it has {} features, not {}", have.size(), wanted.size());
}

std::string names_of(const features::FeatureSchema& schema) {
  std::string out;
  for (const auto& d : schema.defs()) out += (out.empty() ? "" : ", ") + d.name;
  return out;
}

// A feature described no further than an identity feature: no unit, 0..1, not periodic.
bool undescribed(const features::FeatureDef& d) { return d.unit.empty() && d.lo == 0.0 && d.hi == 1.0 && !d.periodic; }

}  // namespace

Store::Store(const fs::path& path, const StoreOptions& options) : path_(path), options_(options) {
  std::error_code ec;
  const fs::file_status status = fs::status(path_, ec);
  int version = 0;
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
    // Inspect through a read-only connection, so that a file failing any check is never written.
    Connection ro = open_connection(path_, open_flags(false), options_.busy_timeout_ms);
    if (options_.read_only && !can_read(Sql(ro.get(), path_))) {
      // The folder cannot be written, so SQLite cannot create the WAL's shared memory beside the file.
      const fs::path wal = path_.string() + "-wal";
      if (file_size_or_zero(wal) == 0) {
        // Without a log the file holds every commit: read it alone.
        access_ = StoreAccess::immutable;
        ro = open_connection(path_, SQLITE_OPEN_READONLY | SQLITE_OPEN_URI, options_.busy_timeout_ms,
                             file_uri(path_, "immutable=1").c_str());
      } else {
        // Commits may wait in the log: read a private copy of the file and its log.
        access_ = StoreAccess::private_copy;
        std::string templ = (fs::temp_directory_path() / "ris-store-XXXXXX").string();
        if (!mkdtemp(templ.data())) fail(fmt::format("cannot make a private copy: {}", std::strerror(errno)));
        private_copy_ = templ;
        const fs::path copy = private_copy_ / path_.filename();
        fs::copy_file(path_, copy, ec);
        if (!ec) fs::copy_file(wal, copy.string() + "-wal", ec);
        if (ec) fail(fmt::format("cannot make a private copy in '{}': {}", private_copy_.string(), ec.message()));
        ro = open_connection(copy, open_flags(false), options_.busy_timeout_ms);
      }
      if (!can_read(Sql(ro.get(), path_))) fail("cannot be read, even as an immutable file or a private copy");
    }
    const Sql sql(ro.get(), path_);
    {
      Transaction tx(sql, "BEGIN");
      version = inspect(sql);
      const std::uintmax_t bytes = file_size_or_zero(path_) + file_size_or_zero(path_.string() + "-wal");
      if (version > 0 && bytes <= options_.check_max_bytes) integrity_check(sql);
      tx.commit();
    }
    if (options_.read_only) {
      if (version == 0) fail("an empty, uninitialized store; open it writable once to initialize it");
      db_ = std::move(ro);
      legacy_ = version < kIndexedVersion;
      legacy_checked_ = version >= 2;
      has_pronunciations_ = version >= 4;
      Transaction tx(sql, "BEGIN");
      if (legacy_) {
        // An older format, which is not upgraded when read-only: its whole cloud is read (version 1 keeps no
        // counts or totals, version 2 no index that this build reads).
        reread_cloud();
        header_.schema = cloud_->schema();
        header_.totals = cloud_->totals();
        header_.last_id = cloud_->empty() ? 0 : cloud_->pushes().back().id;
      } else {
        refresh();
      }
      tx.commit();
      return;
    }
  }

  db_ = open_connection(path_, open_flags(true), options_.busy_timeout_ms);
  const Sql sql(db_.get(), path_);
  // A new store gets pages of 16 KiB (SQLite's default is 4 KiB): an import writes a quarter of the frames to
  // the log, for about a third less commit time. It must be set before the file's first write, the WAL switch;
  // an existing file keeps its page size.
  if (version == 0) sql.exec("PRAGMA page_size = 16384");
  if (sql.text("PRAGMA journal_mode") != "wal") enable_wal(sql, options_.busy_timeout_ms);
  // A larger page cache than SQLite's 2 MB keeps an import's pages in memory [KiB when negative]; statement
  // journals stay in memory too.
  sql.exec("PRAGMA synchronous = FULL; PRAGMA foreign_keys = ON; PRAGMA cache_size = -32768; "
           "PRAGMA temp_store = MEMORY;");
  if (version == 0) initialize(sql);
  if (version > 0 && version < kSchemaVersion) upgrade(sql);
  Transaction tx(sql, "BEGIN");
  refresh();
  tx.commit();
}

Store::~Store() {
  db_.reset();
  if (!private_copy_.empty()) {
    std::error_code ec;
    fs::remove_all(private_copy_, ec);
  }
}

void Store::fail(const std::string& problem) const { throw_store(path_, problem); }

void Store::require_writable(const char* operation) const {
  if (options_.read_only) fail(fmt::format("opened read-only, cannot {}", operation));
}

void Store::refresh() const {
  if (legacy_) return;  // read-only: the cloud read on opening is the store
  const Sql sql(db_.get(), path_);
  const std::int64_t version = sql.integer("PRAGMA data_version");
  if (version == data_version_) return;
  Header header;
  header.schema = read_schema(sql);
  header.totals = read_totals(sql, header.schema);
  header.last_id = last_id(sql);
  header.forgets = sql.integer("SELECT count(*) FROM forgotten");
  header_ = std::move(header);
  data_version_ = version;
  if (!cloud_) return;
  if (header_.forgets != cloud_forgets_ || cloud_->pushes().size() > header_.totals.pushes) {
    reread_cloud();
    return;
  }
  // Other writers only appended pushes or replaced the schema: read what is new into a copy, then keep it.
  SemanticPointCloud next = *cloud_;  // a copy continues the revision counters, which caches rely on
  restore_into(sql, next, read_pushes(sql, after_id(next.empty() ? 0 : next.pushes().back().id), true), header_.schema);
  check_count(sql, next, header_.totals);
  *cloud_ = std::move(next);
}

void Store::reread_cloud() const {
  const Sql sql(db_.get(), path_);
  SemanticPointCloud whole =
      cloud_from(sql, legacy_ ? read_pushes_v2(sql, legacy_checked_) : read_pushes(sql, after_id(0), true),
                 read_schema(sql));
  if (!legacy_) check_count(sql, whole, header_.totals);
  // Assigned in place, so that references to cloud() stay valid.
  if (cloud_) {
    *cloud_ = std::move(whole);
  } else {
    cloud_.emplace(std::move(whole));
  }
  cloud_forgets_ = header_.forgets;
}

const SemanticPointCloud& Store::cloud() const {
  if (!cloud_) {
    const Sql sql(db_.get(), path_);
    Transaction tx(sql, "BEGIN");
    refresh();
    if (!cloud_) reread_cloud();
    tx.commit();
  }
  return *cloud_;
}

std::vector<std::pair<std::string, std::size_t>> Store::dictionary() const {
  if (legacy_) return cloud_->dictionary();
  const Sql sql(db_.get(), path_);
  Stmt s = sql.prepare("SELECT word, points, checksum FROM word_counts ORDER BY word");
  std::vector<std::pair<std::string, std::size_t>> out;
  while (sql.step(s.get(), "reading the word counts")) {
    std::string word = column_text(s.get(), 0);
    const std::int64_t points = sqlite3_column_int64(s.get(), 1);
    if (count_checksum(word, points) != sqlite3_column_int64(s.get(), 2) || points <= 0)
      sql.corrupt(fmt::format("the count of the word '{}' does not match its checksum (ris check)", printable(word)));
    out.emplace_back(std::move(word), static_cast<std::size_t>(points));
  }
  return out;
}

std::vector<std::string> Store::words() const {
  std::vector<std::string> out;
  for (auto& [word, points] : dictionary()) out.push_back(std::move(word));
  return out;
}

SemanticPointCloud Store::cloud_of(const std::vector<std::string>& query) const {
  std::vector<std::string> wanted;
  for (const std::string& w : query) wanted.push_back(SemanticPointCloud::canonical_word(w));
  std::sort(wanted.begin(), wanted.end());
  wanted.erase(std::unique(wanted.begin(), wanted.end()), wanted.end());
  if (legacy_) return *cloud_;
  const Sql sql(db_.get(), path_);
  Transaction tx(sql, "BEGIN");
  refresh();
  if (header_.totals.pushes == 0) {
    tx.commit();
    return SemanticPointCloud(header_.schema);  // the predictors say the store is empty
  }
  std::vector<std::int64_t> counts;
  {
    Stmt s = sql.prepare("SELECT points, checksum FROM word_counts WHERE word = ?1");
    for (const std::string& w : wanted) {
      sql.bind_text(s.get(), 1, w);
      const bool known = sql.step(s.get(), "looking up a word");
      counts.push_back(known ? sqlite3_column_int64(s.get(), 0) : 0);
      if (known && count_checksum(w, counts.back()) != sqlite3_column_int64(s.get(), 1))
        sql.corrupt(fmt::format("the count of the word '{}' does not match its checksum (ris check)", printable(w)));
      sqlite3_reset(s.get());
      if (!known) throw_unknown_word(w, words());
    }
  }
  const std::vector<std::int64_t> ids = ids_holding(sql, wanted);
  std::vector<Push> pushes = read_pushes(sql, Selection{0, &ids}, true);
  for (const Push& p : pushes) {
    if (std::none_of(p.words.begin(), p.words.end(),
                     [&](const std::string& w) { return std::binary_search(wanted.begin(), wanted.end(), w); })) {
      sql.corrupt(fmt::format("the index by word names push id {} for a word it does not hold (ris check)", p.id));
    }
  }
  SemanticPointCloud part = cloud_from(sql, std::move(pushes), header_.schema);
  // The index by word found every point the counts promise (a damaged index would drop some silently).
  for (std::size_t i = 0; i < wanted.size(); ++i) {
    const std::size_t found = part.contains(wanted[i]) ? part.points_of(part.word_id(wanted[i])).size() : 0;
    if (found != static_cast<std::size_t>(counts[i])) {
      sql.corrupt(fmt::format("the word '{}' has {} points, but {} were counted (ris check)", printable(wanted[i]), found,
                              counts[i]));
    }
  }
  const CloudTotals totals = header_.totals;
  tx.commit();
  try {
    part.become_part_of(totals);
  } catch (const InputError& e) {
    sql.corrupt(e.what());
  }
  return part;
}

std::int64_t Store::push(const std::vector<std::string>& words, const Eigen::Ref<const Eigen::VectorXd>& features,
                         Provenance provenance, const PushOptions& options) {
  require_writable("push");
  if (provenance.time_utc.empty()) provenance.time_utc = utc_now();
  const auto length = static_cast<std::size_t>(features.size());

  const Sql sql(db_.get(), path_);
  Transaction tx(sql, "BEGIN IMMEDIATE");
  refresh();
  // Validated against the store as it is on disk now, before anything is written.
  try {
    SemanticPointCloud::check_push(header_.schema, header_.totals.pushes == 0, words, features, options);
  } catch (const InputError& e) {
    throw InputError(fmt::format("store '{}': cannot push: {}", path_.string(), e.what()));
  }
  Push p;
  p.id = header_.last_id + 1;
  for (const std::string& w : words) p.words.push_back(SemanticPointCloud::canonical_word(w));
  p.features = features;
  p.provenance = std::move(provenance);
  PushWriter writer(sql);
  writer.insert(p);
  writer.finish();
  Header next = header_;
  next.last_id = p.id;
  if (length > header_.schema.size()) {
    // The first push, or growth, extends the schema exactly as the cloud does, and the totals with it.
    next.schema = header_.schema.extended(length);
    write_schema(sql, next.schema);
    next.totals = compute_totals(sql, next.schema);
  } else {
    next.totals.add(next.schema, p.features);
  }
  write_totals(sql, next.schema, next.totals);
  tx.commit();

  header_ = std::move(next);
  if (cloud_) cloud_->restore(std::move(p), options);  // cannot throw: check_push passed on the same state
  return header_.last_id;
}

bool Store::write_schema_if(const features::FeatureSchema& schema, const std::function<bool(const Header&)>& accept) {
  const Sql sql(db_.get(), path_);
  Transaction tx(sql, "BEGIN IMMEDIATE");
  refresh();
  const bool write = accept(header_);
  Header next = header_;
  if (write) {
    if (header_.totals.pushes > 0 && schema.size() != header_.schema.size()) {
      throw InputError(fmt::format("store '{}': the schema has {} features but the Feature Space has dimension {}",
                                   path_.string(), schema.size(), header_.schema.size()));
    }
    write_schema(sql, schema);
    next.schema = schema;
    next.totals = compute_totals(sql, schema);
    write_totals(sql, next.schema, next.totals);
  }
  tx.commit();
  header_ = std::move(next);
  if (write && cloud_) cloud_->set_schema(schema);
  return write;
}

void Store::set_schema(const features::FeatureSchema& schema) {
  require_writable("set the schema");
  write_schema_if(schema, [](const Header&) { return true; });
}

bool Store::ensure_schema(const features::FeatureSchema& wanted) {
  const auto mismatch = [&](const features::FeatureSchema& have) {
    return InputError(fmt::format("store '{}' holds the features {}, but {} are wanted: {}; a store keeps one schema, "
                                  "use another store",
                                  path_.string(), names_of(have), names_of(wanted), describe_schema_difference(have, wanted)));
  };
  if (header_.schema == wanted) return false;
  if (!header_.schema.empty()) throw mismatch(header_.schema);
  require_writable("declare the schema");
  return write_schema_if(wanted, [&](const Header& base) {
    if (base.schema == wanted) return false;  // another writer declared it meanwhile
    if (!base.schema.empty()) throw mismatch(base.schema);
    return true;
  });
}

std::size_t Store::append(const SemanticPointCloud& cloud, const PushOptions& options) {
  require_writable("append");
  const Sql sql(db_.get(), path_);
  Transaction tx(sql, "BEGIN IMMEDIATE");
  refresh();

  const features::FeatureSchema& mine = header_.schema;
  const features::FeatureSchema& theirs = cloud.schema();
  const bool empty = header_.totals.pushes == 0;
  const bool adopt = empty && !theirs.empty();
  if (!empty) {
    for (std::size_t i = 0; i < std::min(mine.size(), theirs.size()); ++i) {
      if (theirs[i].name != mine[i].name && theirs[i].name != fmt::format("f{}", i)) {
        throw InputError(fmt::format("store '{}': cannot append: feature {} is named '{}' in the appended cloud but "
                                     "'{}' in the store",
                                     path_.string(), i, theirs[i].name, mine[i].name));
      }
      if (!undescribed(theirs[i]) && !same_def(theirs[i], mine[i])) {
        throw InputError(fmt::format("store '{}': cannot append: feature {} is {} in the appended cloud but {} in the "
                                     "store; convert the values, or import into another store",
                                     path_.string(), i, describe(theirs[i]), describe(mine[i])));
      }
    }
  }
  // Each push is validated against the schema as the pushes before it leave it, then written; a bad one rolls
  // the whole transaction back, so nothing of the append is kept.
  features::FeatureSchema running = adopt ? features::FeatureSchema() : mine;
  std::int64_t id = header_.last_id;
  const std::string now = utc_now();
  PushWriter writer(sql);
  Push p;
  bool full = true;  // every push has the final schema's length
  for (std::size_t i = 0; i < cloud.pushes().size(); ++i) {
    const Push& source = cloud.pushes()[i];
    try {
      SemanticPointCloud::check_push(running, empty && i == 0, source.words, source.features, options);
    } catch (const InputError& e) {
      throw InputError(fmt::format("store '{}': cannot append push {} (id {}): {}", path_.string(), i, source.id,
                                   e.what()));
    }
    p.id = ++id;
    p.words.resize(source.words.size());
    for (std::size_t k = 0; k < source.words.size(); ++k) p.words[k] = SemanticPointCloud::canonical_word(source.words[k]);
    p.features = source.features;
    p.provenance = source.provenance;
    if (p.provenance.time_utc.empty()) p.provenance.time_utc = now;
    writer.insert(p);
    if (static_cast<std::size_t>(p.features.size()) > running.size()) running = running.extended(p.features.size());
  }
  writer.finish();
  const std::size_t added = cloud.pushes().size();
  Header next = header_;
  next.last_id = id;
  if (adopt) running = theirs;  // fits: the appended cloud's schema matches its own dimension
  for (const Push& q : cloud.pushes()) full = full && static_cast<std::size_t>(q.features.size()) == running.size();
  // The totals are sums in id order under the final schema: added push by push when every push was measured
  // under it, else computed again from the file.
  if (!(running == mine)) {
    write_schema(sql, running);
    next.schema = running;
    if (header_.totals.pushes == 0 && full) {
      next.totals = CloudTotals(running);
      for (const Push& q : cloud.pushes()) next.totals.add(running, q.features);
    } else {
      next.totals = compute_totals(sql, running);
    }
  } else {
    for (const Push& q : cloud.pushes()) next.totals.add(running, q.features);
  }
  write_totals(sql, next.schema, next.totals);
  tx.commit();

  const std::int64_t first = header_.last_id + 1;
  header_ = std::move(next);
  if (cloud_) {
    for (std::size_t i = 0; i < added; ++i) {
      Push q = cloud.pushes()[i];
      q.id = first + static_cast<std::int64_t>(i);
      for (std::string& w : q.words) w = SemanticPointCloud::canonical_word(w);
      if (q.provenance.time_utc.empty()) q.provenance.time_utc = now;
      cloud_->restore(std::move(q), kRestoreOptions);
    }
    if (!(cloud_->schema() == header_.schema)) cloud_->set_schema(header_.schema);
  }
  return added;
}

std::size_t Store::forget_push(std::int64_t id, const std::string& by, const std::string& reason) {
  require_writable("forget");
  return forget({id}, "", by, reason);
}

std::size_t Store::forget_word(const std::string& word, const std::string& by, const std::string& reason) {
  require_writable("forget");
  // The word as taught, canonical, or as printable() shows it.
  const std::vector<std::pair<std::string, std::size_t>> dict = dictionary();
  std::string canonical = word;
  try {
    canonical = SemanticPointCloud::canonical_word(word);
  } catch (const InputError&) {
  }
  std::optional<std::string> match;
  for (const std::string& candidate : {word, canonical}) {
    for (const auto& [w, n] : dict)
      if (!match && w == candidate) match = w;
  }
  for (const auto& [w, n] : dict)
    if (!match && printable(w, SIZE_MAX) == word) match = w;
  if (!match) {
    // A word that no push holds any more may still have a pronunciation: that goes, and nothing else changes.
    if (has_pronunciations_) {
      const Sql sql(db_.get(), path_);
      Transaction tx(sql, "BEGIN IMMEDIATE");
      Stmt drop = sql.prepare("DELETE FROM pronunciations WHERE word = ?1");
      sql.bind_text(drop.get(), 1, canonical);
      sql.run(drop.get(), "removing the word's pronunciation");
      const bool removed = sqlite3_changes(db_.get()) > 0;
      tx.commit();
      if (removed) return 0;
    }
    throw_unknown_word(printable(word, SIZE_MAX), words());
  }
  return forget({}, *match, by, reason);
}

std::size_t Store::forget(const std::vector<std::int64_t>& ids, const std::string& word, const std::string& by,
                          const std::string& reason) {
  const Sql sql(db_.get(), path_);
  Transaction tx(sql, "BEGIN IMMEDIATE");
  refresh();
  const std::string now = utc_now();
  Stmt record = sql.prepare("INSERT INTO forgotten(push_id, word, pushed_utc, push_source, words, forgotten_utc, "
                            "forgotten_by, reason) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)");
  std::map<std::string, std::int64_t> uncounted;
  Stmt drop_push = sql.prepare("DELETE FROM pushes WHERE id = ?1");
  Stmt rewrite = sql.prepare("UPDATE pushes SET words = ?1, checksum = ?2 WHERE id = ?3");
  WordIndex index(sql);
  std::size_t changed = 0;
  bool removed_any = false;  // a whole push: the totals change
  bool recount = false;      // a damaged push: its words cannot say which counts it had
  // Forgets push `id` whole, or (`entire` false) `word` from it; the whole push when that would leave it without
  // words, or when it is damaged.
  const auto handle = [&](std::int64_t id, bool entire) {
    bool damaged = false;
    const std::optional<Push> found = find_push(sql, id, damaged);
    if (!found && !entire) {
      index.remove(word, id);  // a damaged index named a push that does not exist: now it does not
      return;
    }
    if (!found) {
      throw InputError(fmt::format("store '{}': there is no push {} to forget (the last id is {}{})", path_.string(), id,
                                   header_.last_id, header_.forgets ? "; ris forget --list shows what was forgotten" : ""));
    }
    const Push& p = *found;
    if (!entire) {
      entire = damaged || std::all_of(p.words.begin(), p.words.end(), [&](const std::string& w) { return w == word; });
    }
    std::vector<std::string> shown;
    for (const std::string& w : p.words) shown.push_back(printable(w, SIZE_MAX));
    sql.bind_int(record.get(), 1, p.id);
    const std::string removed = entire ? "" : printable(word, SIZE_MAX);
    const std::string words = join_words(shown);
    sql.bind_text(record.get(), 2, removed);
    sql.bind_text(record.get(), 3, p.provenance.time_utc);
    sql.bind_text(record.get(), 4, p.provenance.source);
    sql.bind_text(record.get(), 5, words);
    sql.bind_text(record.get(), 6, now);
    sql.bind_text(record.get(), 7, by);
    sql.bind_text(record.get(), 8, reason);
    sql.run(record.get(), "recording a forget");
    if (damaged) {
      index.remove_everywhere(p.id);
      recount = true;
    } else {
      for (const std::string& w : p.words) {
        if (!entire && w != word) continue;
        --uncounted[w];
        index.remove(w, p.id);  // once per word: a second time finds nothing
      }
    }
    if (entire) {
      sql.bind_int(drop_push.get(), 1, p.id);
      sql.run(drop_push.get(), "removing a push");
      removed_any = true;
    } else {
      Push kept = p;
      kept.words.erase(std::remove(kept.words.begin(), kept.words.end(), word), kept.words.end());
      const std::string kept_words = detail::encode_words(kept.words);
      sql.bind_text(rewrite.get(), 1, kept_words);
      sql.bind_int(rewrite.get(), 2, push_checksum(kept, encode_features(kept.features)));
      sql.bind_int(rewrite.get(), 3, kept.id);
      sql.run(rewrite.get(), "rewriting a push's words");
    }
    ++changed;
  };
  for (std::int64_t id : ids) handle(id, true);
  // The pushes of the word as they are now, under the write lock; when the word's rows of the index are damaged,
  // from the pushes' own words, and the rows go.
  if (!word.empty()) {
    std::vector<std::int64_t> holding;
    try {
      holding = ids_holding(sql, {word});
    } catch (const StoreError&) {
      holding = ids_by_words(sql, word);
      Stmt drop = sql.prepare("DELETE FROM word_index WHERE word = ?1");
      sql.bind_text(drop.get(), 1, word);
      sql.run(drop.get(), "removing the damaged rows of the index by word");
    }
    for (std::int64_t id : holding) handle(id, false);
  }
  if (!word.empty()) {  // the word's pronunciation goes with it
    Stmt drop = sql.prepare("DELETE FROM pronunciations WHERE word = ?1");
    sql.bind_text(drop.get(), 1, word);
    sql.run(drop.get(), "removing the word's pronunciation");
  }
  if (recount) {
    recount_words(sql);
  } else {
    write_counts(sql, uncounted);
  }
  if (removed_any) write_totals(sql, header_.schema, compute_totals(sql, header_.schema));
  tx.commit();
  data_version_ = -1;  // our own commit: re-read the header (and the cloud, if read) now
  Transaction reread(sql, "BEGIN");
  refresh();
  reread.commit();
  return changed;
}

void Store::set_pronunciation(const std::string& word_as_given, const std::string& phones, const std::string& source) {
  require_writable("keep a pronunciation");
  if (word_as_given.empty() || word_as_given.find_first_of(" \t\n") != std::string::npos)
    throw InputError(fmt::format("store: the word '{}' of a pronunciation must be one word", printable(word_as_given)));
  const std::string word = SemanticPointCloud::canonical_word(word_as_given);  // as pushes keep it ("Zorb": "zorb")
  int count = 0;
  bool good = !phones.empty() && phones.front() != ' ' && phones.back() != ' ';
  for (std::size_t at = 0; good && at <= phones.size();) {
    const std::size_t end = std::min(phones.find(' ', at), phones.size());
    const std::string_view phone(phones.data() + at, end - at);
    good = !phone.empty() && phone.size() <= 3 &&
           std::all_of(phone.begin(), phone.end(), [](char c) { return c >= 'A' && c <= 'Z'; });
    ++count;
    at = end + 1;
  }
  if (!good || count > 64)
    throw InputError(fmt::format("store: the pronunciation '{}' of '{}' must be 1 to 64 upper-case phone names "
                                 "separated by single spaces",
                                 printable(phones), printable(word)));
  const Sql sql(db_.get(), path_);
  Transaction tx(sql, "BEGIN IMMEDIATE");
  const Pronunciation p{word, phones, source, utc_now()};
  Stmt put = sql.prepare("INSERT OR REPLACE INTO pronunciations(word, phones, source, time_utc, checksum) "
                         "VALUES (?1, ?2, ?3, ?4, ?5)");
  sql.bind_text(put.get(), 1, p.word);
  sql.bind_text(put.get(), 2, p.phones);
  sql.bind_text(put.get(), 3, p.source);
  sql.bind_text(put.get(), 4, p.time_utc);
  sql.bind_int(put.get(), 5, pronunciation_checksum(p));
  sql.run(put.get(), "keeping a pronunciation");
  tx.commit();
}

std::vector<Pronunciation> Store::pronunciations() const {
  std::vector<Pronunciation> out;
  if (!has_pronunciations_) return out;
  const Sql sql(db_.get(), path_);
  for (auto& [p, sound] : read_pronunciations(sql)) {
    if (!sound) sql.corrupt(fmt::format("the pronunciation of '{}' does not match its checksum", printable(p.word)));
    out.push_back(std::move(p));
  }
  return out;
}

std::vector<ForgetRecord> Store::forgotten() const {
  std::vector<ForgetRecord> out;
  if (legacy_ && !legacy_checked_) return out;  // version 1 kept no record
  const Sql sql(db_.get(), path_);
  Stmt s = sql.prepare("SELECT push_id, word, pushed_utc, push_source, words, forgotten_utc, forgotten_by, reason "
                       "FROM forgotten ORDER BY rowid");
  while (sql.step(s.get(), "reading what was forgotten")) {
    out.push_back(ForgetRecord{sqlite3_column_int64(s.get(), 0), column_text(s.get(), 1), column_text(s.get(), 2),
                               column_text(s.get(), 3), column_text(s.get(), 4), column_text(s.get(), 5),
                               column_text(s.get(), 6), column_text(s.get(), 7)});
  }
  return out;
}

std::vector<std::string> Store::verify() const {
  const Sql sql(db_.get(), path_);
  std::vector<std::string> problems;
  Transaction tx(sql, "BEGIN");
  {
    Stmt s = sql.prepare("PRAGMA integrity_check(20)");
    while (sql.step(s.get(), "PRAGMA integrity_check")) {
      const std::string line = column_text(s.get(), 0);
      if (line != "ok") problems.push_back("SQLite: " + line);
    }
  }
  if (!problems.empty()) return problems;  // the rows cannot be trusted further
  const features::FeatureSchema schema = read_schema(sql);
  std::vector<Push> pushes;
  try {
    pushes = legacy_ ? read_pushes_v2(sql, false) : read_pushes(sql, after_id(0), false);
  } catch (const StoreError& e) {
    problems.push_back(e.what());
    return problems;
  }
  if (!legacy_) {
    // The index by word lists exactly the pushes that hold each word.
    std::map<std::string, std::vector<std::int64_t>> expected;
    for (const Push& p : pushes) {
      for (const std::string& w : p.words) detail::index_id(expected[w], p.id);
    }
    std::vector<std::string> indexed;
    Stmt w = sql.prepare("SELECT DISTINCT word FROM word_index ORDER BY word");
    while (sql.step(w.get(), "reading the index by word")) indexed.push_back(column_text(w.get(), 0));
    WordIndex index(sql);
    for (const std::string& word : indexed) {
      std::vector<std::int64_t> ids;
      try {
        index.ids_of(word, ids);
      } catch (const StoreError& e) {
        problems.push_back(e.what());
        expected.erase(word);  // reported once
        continue;
      }
      const auto it = expected.find(word);
      if (it == expected.end() || it->second != ids) {
        const std::vector<std::int64_t> none;
        const std::vector<std::int64_t>& holding = it == expected.end() ? none : it->second;
        const auto differ = std::mismatch(ids.begin(), ids.end(), holding.begin(), holding.end());
        const std::int64_t first = differ.first != ids.end() ? *differ.first : *differ.second;
        problems.push_back(fmt::format("the index by word lists {} pushes for '{}', but {} hold it (the first that "
                                       "differs is push id {}; ris forget --word repairs it)",
                                       ids.size(), printable(word), holding.size(), first));
      }
      if (it != expected.end()) expected.erase(it);
    }
    for (const auto& [word, ids] : expected) {
      problems.push_back(fmt::format("the index by word lists no push for '{}', but {} hold it", printable(word),
                                     ids.size()));
    }
  }
  if (!legacy_ || legacy_checked_) {
    std::map<std::int64_t, const Push*> by_id;
    for (const Push& p : pushes) by_id[p.id] = &p;
    Stmt s = sql.prepare("SELECT id, features, checksum FROM pushes ORDER BY id");
    while (sql.step(s.get(), "reading checksums")) {
      const Push& p = *by_id.at(sqlite3_column_int64(s.get(), 0));
      if (push_checksum(p, column_blob(s.get(), 1)) != sqlite3_column_int64(s.get(), 2))
        problems.push_back(fmt::format("push id {} does not match its checksum (ris forget --push {} removes it)", p.id,
                                       p.id));
    }
    std::map<std::string, std::int64_t> counted;
    for (const Push& p : pushes)
      for (const std::string& w : p.words) ++counted[w];
    std::map<std::string, std::int64_t> kept;
    Stmt c = sql.prepare("SELECT word, points FROM word_counts");
    while (sql.step(c.get(), "reading the word counts")) kept[column_text(c.get(), 0)] = sqlite3_column_int64(c.get(), 1);
    if (counted != kept) problems.push_back("the word counts differ from the pushes' words");
    const CloudTotals stored = read_totals(sql, schema);
    const CloudTotals actual = compute_totals(sql, schema);
    if (stored.pushes != actual.pushes || stored.encode() != actual.encode())
      problems.push_back(fmt::format("the cloud totals (of {} pushes) differ from the {} pushes stored", stored.pushes,
                                     actual.pushes));
  }
  if (has_pronunciations_)
    for (const auto& [p, sound] : read_pronunciations(sql))
      if (!sound) problems.push_back(fmt::format("the pronunciation of '{}' does not match its checksum", printable(p.word)));
  try {
    cloud_from(sql, std::move(pushes), schema);
  } catch (const StoreError& e) {
    problems.push_back(e.what());
  }
  tx.commit();
  return problems;
}

void remove_store(const std::filesystem::path& path) {
  for (const char* suffix : {"", "-wal", "-shm"}) {
    std::error_code ec;
    std::filesystem::remove(path.string() + suffix, ec);
    if (ec) throw InputError("cannot replace '" + path.string() + suffix + "': " + ec.message());
  }
}

}  // namespace ris::grounding
