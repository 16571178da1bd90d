#pragma once
// `granmod study`: the paper's whole workflow (docs/study.md). Packings at every Gamma target
// and seed (cached), then for every kt/kn the exact moduli and every prediction, the tables of
// docs/study-results.md, the pictures' data, study.json with provenance and stage timings, and
// finally the figures and the report (python/report.py with /usr/bin/python3).
#include <filesystem>
#include <functional>
#include <string>

#include "granmod/study/study_config.hpp"

namespace granmod::study {

struct StudyProgress {
  std::string stage;  // e.g. "prepare g3.5_s1"
  std::size_t done = 0, total = 0;
  double elapsed_s = 0.0;
  // Empty when a stage starts; inside a preparation, once a second and after each trial, where
  // it is (e.g. "trial 4, residual 1.2e-03, 120000 FIRE steps")
  std::string detail;
};

struct StudyRun {
  std::filesystem::path results_dir;
  std::string command;  // the command line, for provenance
  std::function<void(const StudyProgress&)> progress;
  // Polled between stages and inside the preparations; true ends the study with a ComputeError
  // (the packings prepared so far stay cached: the same command continues from them).
  std::function<bool()> stop;
};

struct StudySummary {
  std::size_t packings = 0, cache_hits = 0, moduli_rows = 0;
  double total_seconds = 0.0;
  std::filesystem::path report;       // report.md, empty when the report is disabled
  std::vector<std::string> warnings;  // also in study.json
};

StudySummary run_study(const StudyConfig& config, const StudyRun& run);

}  // namespace granmod::study
