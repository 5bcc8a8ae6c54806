#pragma once
// The results of a Monte-Carlo run, exported from its trial store (trial_store.h): trials.csv,
// summary.json and report.html (docs/montecarlo.md). Each is a function of the stored trials and
// the study alone - except summary.json's throughput figures - so the same seed gives the same
// files whatever --jobs, however often the run was interrupted, and however it was sharded.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "montecarlo/trial_store.h"

namespace lama::montecarlo {

// The Wilson score interval of a binomial proportion at 95% (z = 1.96): [low, high]. Unlike the
// normal approximation it stays within [0, 1] and is informative at 0 or N successes.
std::pair<double, double> WilsonInterval(std::int64_t successes, std::int64_t trials);

// `study` is the run's fingerprint (study.h's Fingerprint) parsed: the parameter names, the arms
// and the grid come from it, so lama merge needs nothing but the stores.
std::string TrialsCsv(const nlohmann::json& study, const std::vector<TrialRecord>& trials);

// `expected`: trials the store should hold (the shard's share of the study).
nlohmann::json Summary(const nlohmann::json& study, const std::vector<TrialRecord>& trials,
                       const std::vector<SessionRecord>& sessions, std::int64_t expected);

std::string ReportHtml(const nlohmann::json& study, const std::vector<TrialRecord>& trials,
                       const nlohmann::json& summary);

// The summary for the terminal: the success rate with its interval, per arm and cell, the main
// failures and the throughput.
std::string SummaryText(const nlohmann::json& summary);

// Writes DIR/trials.csv, DIR/summary.json and DIR/report.html from `store`, each whole or not at
// all; returns the summary.
nlohmann::json ExportResults(const TrialStore& store, std::int64_t expected,
                             const std::string& dir);

}  // namespace lama::montecarlo
