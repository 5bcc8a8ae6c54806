#pragma once
// The durable record of a Monte-Carlo run: DIR/trials.db, an SQLite database in WAL mode with one
// row per finished trial, each written in its own transaction and synced, so that a run killed at
// any moment (even SIGKILL) loses at most the trials that were running. Started again with the
// same arguments, the run skips the recorded trials. trials.csv and summary.json are exported
// from it (export.h); users can query it too (docs/montecarlo.md lists the schema).
//
// Several processes may write one store at once (lama montecarlo's workers do): SQLite serializes
// the writers; each waits up to a minute for the lock.

#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "montecarlo/varied_parameter.h"

struct sqlite3;

namespace lama::montecarlo {

// What a trial gave.
struct TrialRecord {
  std::int64_t trial = 0;
  std::string arm;
  int cell = 0;
  int replicate = 0;
  std::uint64_t seed = 0;
  ParameterValues values;
  bool success = false;           // the program finished and the goal is met
  std::optional<bool> goal_met;   // none without a goal
  std::string failing_statement;  // the statement that raised (or "(goal)"), "" on success
  std::string location;           // its FILE:LINE:COL
  std::string message;            // the ERROR's message, the goal's explanation, ...
  std::string termination;        // the last motion's: POSITION, FORCE, TIME ("" none)
  int predicted = 0;              // contacts (validation, docs/run.md)
  int observed = 0;
  int matched = 0;
  int unexpected = 0;
  int missed = 0;
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;  // not deterministic: kept out of trials.csv
};

// A session: one invocation of lama montecarlo on the store.
struct SessionRecord {
  std::string shard;  // "K/N" or ""
  int jobs = 0;
  std::int64_t trials = 0;  // trials it ran
  double elapsed_s = 0.0;
};

class TrialStore {
 public:
  // Opens (creating) DIR/trials.db. `fingerprint` (study.h) must equal the stored one when the
  // store exists: otherwise InputError (the directory holds a different run).
  static TrialStore Open(const std::string& path, const std::string& fingerprint,
                         const std::string& shard);
  // Opens an existing store read-only for lama merge; InputError when it is not one.
  static TrialStore OpenExisting(const std::string& path);
  TrialStore(TrialStore&& other) noexcept;
  TrialStore& operator=(TrialStore&&) = delete;
  TrialStore(const TrialStore&) = delete;
  ~TrialStore();

  const std::string& fingerprint() const { return fingerprint_; }
  const std::string& shard() const { return shard_; }

  // Records a finished trial durably (one transaction). Recording a trial twice keeps the first.
  void Insert(const TrialRecord& record);
  void AddSession(const SessionRecord& session);
  // Many trials and sessions in one transaction (lama merge).
  void InsertAll(const std::vector<TrialRecord>& records,
                 const std::vector<SessionRecord>& sessions);

  std::set<std::int64_t> FinishedTrials() const;
  std::int64_t Count() const;
  std::vector<TrialRecord> Trials() const;  // by trial index
  std::vector<SessionRecord> Sessions() const;

 private:
  TrialStore(sqlite3* db, std::string path);
  void Exec(const std::string& sql) const;
  sqlite3* db_ = nullptr;
  std::string path_;
  std::string fingerprint_;
  std::string shard_;
};

}  // namespace lama::montecarlo
