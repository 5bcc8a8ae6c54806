#include "montecarlo/trial_store.h"

#include <sqlite3.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "engine/common/error.h"

namespace lama::montecarlo {
namespace {

class Statement {
 public:
  Statement(sqlite3* db, const char* sql, const std::string& path) : path_(path) {
    if (sqlite3_prepare_v2(db, sql, -1, &stmt_, nullptr) != SQLITE_OK) {
      throw InputError(SourceLocation{path_}, std::string("trial store: ") + sqlite3_errmsg(db));
    }
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  sqlite3_stmt* get() const { return stmt_; }
  void Text(int i, const std::string& s) {
    sqlite3_bind_text(stmt_, i, s.c_str(), static_cast<int>(s.size()), SQLITE_TRANSIENT);
  }
  void Int(int i, std::int64_t v) { sqlite3_bind_int64(stmt_, i, v); }
  void Real(int i, double v) { sqlite3_bind_double(stmt_, i, v); }
  void Null(int i) { sqlite3_bind_null(stmt_, i); }
  bool Step() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    throw InputError(SourceLocation{path_},
                     std::string("trial store: ") + sqlite3_errmsg(sqlite3_db_handle(stmt_)));
  }
  std::string ColText(int i) const {
    const unsigned char* t = sqlite3_column_text(stmt_, i);
    return t == nullptr ? "" : reinterpret_cast<const char*>(t);
  }
  std::int64_t ColInt(int i) const { return sqlite3_column_int64(stmt_, i); }
  double ColReal(int i) const { return sqlite3_column_double(stmt_, i); }
  bool ColNull(int i) const { return sqlite3_column_type(stmt_, i) == SQLITE_NULL; }

 private:
  sqlite3_stmt* stmt_ = nullptr;
  std::string path_;
};

constexpr const char* kSchema = R"sql(
CREATE TABLE IF NOT EXISTS meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS trials(
  trial INTEGER PRIMARY KEY, arm TEXT NOT NULL, cell INTEGER NOT NULL,
  replicate INTEGER NOT NULL, seed TEXT NOT NULL, vals TEXT NOT NULL,
  success INTEGER NOT NULL, goal_met INTEGER, failing_statement TEXT NOT NULL,
  location TEXT NOT NULL, message TEXT NOT NULL, termination TEXT NOT NULL,
  predicted INTEGER NOT NULL, observed INTEGER NOT NULL, matched INTEGER NOT NULL,
  unexpected INTEGER NOT NULL, missed INTEGER NOT NULL, sim_time_s REAL NOT NULL,
  wall_time_s REAL NOT NULL);
CREATE TABLE IF NOT EXISTS sessions(
  id INTEGER PRIMARY KEY AUTOINCREMENT, shard TEXT NOT NULL, jobs INTEGER NOT NULL,
  trials INTEGER NOT NULL, elapsed_s REAL NOT NULL);
)sql";

std::string Meta(sqlite3* db, const std::string& path, const char* key) {
  Statement s(db, "SELECT value FROM meta WHERE key = ?", path);
  s.Text(1, key);
  return s.Step() ? s.ColText(0) : "";
}

}  // namespace

TrialStore::TrialStore(sqlite3* db, std::string path) : db_(db), path_(std::move(path)) {}

TrialStore::TrialStore(TrialStore&& o) noexcept
    : db_(o.db_),
      path_(std::move(o.path_)),
      fingerprint_(std::move(o.fingerprint_)),
      shard_(std::move(o.shard_)) {
  o.db_ = nullptr;
}

TrialStore::~TrialStore() {
  if (db_ != nullptr) sqlite3_close(db_);
}

void TrialStore::Exec(const std::string& sql) const {
  char* error = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &error) != SQLITE_OK) {
    const std::string message = error != nullptr ? error : "unknown error";
    sqlite3_free(error);
    throw InputError(SourceLocation{path_}, "trial store: " + message);
  }
}

TrialStore TrialStore::Open(const std::string& path, const std::string& fingerprint,
                            const std::string& shard) {
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) !=
      SQLITE_OK) {
    const std::string message = db != nullptr ? sqlite3_errmsg(db) : "cannot open";
    sqlite3_close(db);
    throw InputError(SourceLocation{path}, "cannot open the trial store: " + message);
  }
  TrialStore store(db, path);
  sqlite3_busy_timeout(db, 60'000);
  // WAL: readers do not block the writer; synchronous FULL: a committed trial survives a power
  // failure too, not only a killed process.
  store.Exec("PRAGMA journal_mode=WAL; PRAGMA synchronous=FULL;");
  store.Exec(std::string("BEGIN IMMEDIATE;") + kSchema);
  const std::string stored = Meta(db, path, "fingerprint");
  const std::string stored_shard = Meta(db, path, "shard");
  if (stored.empty()) {
    Statement s(db, "INSERT INTO meta(key, value) VALUES ('fingerprint', ?), ('shard', ?)", path);
    s.Text(1, fingerprint);
    s.Text(2, shard);
    s.Step();
  }
  store.Exec("COMMIT;");
  if (!stored.empty() && (stored != fingerprint || stored_shard != shard)) {
    throw InputError(SourceLocation{path},
                     "holds the trials of a different run (other scenario, programs, seed, "
                     "trials, distributions or shard); resume with the same arguments or use "
                     "another --out");
  }
  store.fingerprint_ = fingerprint;
  store.shard_ = shard;
  return store;
}

TrialStore TrialStore::OpenExisting(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) {
    throw InputError(SourceLocation{path}, "no trial store (run lama montecarlo --out first)");
  }
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE, nullptr) != SQLITE_OK) {
    sqlite3_close(db);
    throw InputError(SourceLocation{path}, "cannot open the trial store");
  }
  TrialStore store(db, path);
  sqlite3_busy_timeout(db, 60'000);
  try {
    store.fingerprint_ = Meta(db, path, "fingerprint");
    store.shard_ = Meta(db, path, "shard");
  } catch (const InputError&) {
    throw InputError(SourceLocation{path}, "not a trial store of lama montecarlo");
  }
  if (store.fingerprint_.empty()) {
    throw InputError(SourceLocation{path}, "not a trial store of lama montecarlo");
  }
  return store;
}

void TrialStore::Insert(const TrialRecord& r) {
  nlohmann::json vals = nlohmann::json::object();
  for (const auto& [name, v] : r.values) vals[name] = v;
  Statement s(
      db_,
      "INSERT OR IGNORE INTO trials VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, "
      "?, ?, ?)",
      path_);
  s.Int(1, r.trial);
  s.Text(2, r.arm);
  s.Int(3, r.cell);
  s.Int(4, r.replicate);
  s.Text(5, std::to_string(r.seed));
  s.Text(6, vals.dump());
  s.Int(7, r.success ? 1 : 0);
  if (r.goal_met) {
    s.Int(8, *r.goal_met ? 1 : 0);
  } else {
    s.Null(8);
  }
  s.Text(9, r.failing_statement);
  s.Text(10, r.location);
  s.Text(11, r.message);
  s.Text(12, r.termination);
  s.Int(13, r.predicted);
  s.Int(14, r.observed);
  s.Int(15, r.matched);
  s.Int(16, r.unexpected);
  s.Int(17, r.missed);
  s.Real(18, r.sim_time_s);
  s.Real(19, r.wall_time_s);
  s.Step();  // autocommit: one transaction per trial
}

void TrialStore::AddSession(const SessionRecord& r) {
  Statement s(db_, "INSERT INTO sessions(shard, jobs, trials, elapsed_s) VALUES (?, ?, ?, ?)",
              path_);
  s.Text(1, r.shard);
  s.Int(2, r.jobs);
  s.Int(3, r.trials);
  s.Real(4, r.elapsed_s);
  s.Step();
}

void TrialStore::InsertAll(const std::vector<TrialRecord>& records,
                           const std::vector<SessionRecord>& sessions) {
  Exec("BEGIN IMMEDIATE;");
  try {
    for (const TrialRecord& r : records) Insert(r);
    for (const SessionRecord& r : sessions) AddSession(r);
  } catch (...) {
    Exec("ROLLBACK;");
    throw;
  }
  Exec("COMMIT;");
}

std::set<std::int64_t> TrialStore::FinishedTrials() const {
  Statement s(db_, "SELECT trial FROM trials", path_);
  std::set<std::int64_t> out;
  while (s.Step()) out.insert(s.ColInt(0));
  return out;
}

std::int64_t TrialStore::Count() const {
  Statement s(db_, "SELECT COUNT(*) FROM trials", path_);
  return s.Step() ? s.ColInt(0) : 0;
}

std::vector<TrialRecord> TrialStore::Trials() const {
  Statement s(db_, "SELECT * FROM trials ORDER BY trial", path_);
  std::vector<TrialRecord> out;
  while (s.Step()) {
    TrialRecord r;
    r.trial = s.ColInt(0);
    r.arm = s.ColText(1);
    r.cell = static_cast<int>(s.ColInt(2));
    r.replicate = static_cast<int>(s.ColInt(3));
    r.seed = std::stoull(s.ColText(4));
    // Object keys come back sorted; the exporter orders the columns by the study.
    const nlohmann::json vals = nlohmann::json::parse(s.ColText(5));
    for (auto it = vals.begin(); it != vals.end(); ++it) {
      r.values.emplace_back(it.key(), it.value().get<double>());
    }
    r.success = s.ColInt(6) != 0;
    if (!s.ColNull(7)) r.goal_met = s.ColInt(7) != 0;
    r.failing_statement = s.ColText(8);
    r.location = s.ColText(9);
    r.message = s.ColText(10);
    r.termination = s.ColText(11);
    r.predicted = static_cast<int>(s.ColInt(12));
    r.observed = static_cast<int>(s.ColInt(13));
    r.matched = static_cast<int>(s.ColInt(14));
    r.unexpected = static_cast<int>(s.ColInt(15));
    r.missed = static_cast<int>(s.ColInt(16));
    r.sim_time_s = s.ColReal(17);
    r.wall_time_s = s.ColReal(18);
    out.push_back(std::move(r));
  }
  return out;
}

std::vector<SessionRecord> TrialStore::Sessions() const {
  Statement s(db_, "SELECT shard, jobs, trials, elapsed_s FROM sessions ORDER BY id", path_);
  std::vector<SessionRecord> out;
  while (s.Step()) {
    out.push_back(
        SessionRecord{s.ColText(0), static_cast<int>(s.ColInt(1)), s.ColInt(2), s.ColReal(3)});
  }
  return out;
}

}  // namespace lama::montecarlo
