#pragma once
// The report of a DEM preparation as JSON (`granmod prepare --json`, the study's cache entries):
// target, route, friction, pressure, stress, coordination, residuals, steps and every trial.
#include "granmod/io/json_output.hpp"
#include "granmod/preparation/prepare.hpp"

namespace granmod::io {

Json prepare_report_json(const preparation::PrepareResult& result, double target);

}  // namespace granmod::io
