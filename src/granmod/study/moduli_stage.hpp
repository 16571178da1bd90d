#pragma once
// Stage 2 of the study: for one packing and one kt/kn, the exact moduli, every prediction
// (uniform strain, the paper's isotropic formulas, 1PF, PF, shell(m), pair_shell(m)) and the
// fluctuation coefficients of each, and the quasi-static DEM validation for the configured kt/kn,
// as rows of moduli.csv and group_averages.csv
// (docs/study-results.md).
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "granmod/elasticity/linear_response.hpp"
#include "granmod/study/packing_stage.hpp"
#include "granmod/study/table.hpp"

namespace granmod::study {

/// The column headers of moduli.csv and group_averages.csv.
std::vector<std::string> moduli_header();
std::vector<std::string> group_average_header();

struct ModuliRows {
  std::vector<std::vector<Cell>> moduli;
  std::vector<std::vector<Cell>> group_averages;
  elasticity::ModuliResult exact;  // kept for the pictures
  double seconds_exact = 0.0, seconds_theory = 0.0, seconds_dem = 0.0;
  std::vector<std::string> warnings;
  bool stopped = false;  // a stop request ended the DEM validation (no DEM row, no warning)
};

/// Every method at one kt/kn. `stop` (optional) is polled by the DEM validation.
ModuliRows moduli_rows(const StudyConfig& config, const PreparedPacking& packing, double kt_over_kn,
                       elasticity::ModuliWorkspace* workspace = nullptr,
                       const std::function<bool()>& stop = {});

}  // namespace granmod::study
