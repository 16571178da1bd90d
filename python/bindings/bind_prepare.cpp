// Preparation of a static packing at a target load-bearing coordination number (the paper's
// DEM routes; docs/dem.md). The only file that names the preparation layer: its header and
// namespace are the two lines below.
#include "granmod/preparation/prepare.hpp"
namespace prep = granmod::preparation;

#include <optional>

#include <fmt/format.h>
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "convert.hpp"
#include "granmod/core/error.hpp"
#include "granmod/io/output_paths.hpp"
#include "granmod/io/prepare_json.hpp"
#include "interruption.hpp"

namespace granmod::python {

namespace {

py::dict progress_dict(const prep::PrepareProgress& p) {
  py::dict d;
  d["trial"] = p.trial;
  d["stage"] = p.stage;
  d["area_fraction"] = p.area_fraction;
  d["coordination_load_bearing"] = p.gamma_lb;
  d["pressure"] = p.pressure;
  d["residual"] = p.residual;
  d["steps"] = p.steps;
  d["max_steps"] = p.max_steps;
  return d;
}

// Runs the preparation without the GIL. Ctrl-C (a pending Python signal) and an exception in
// the progress callback stop the run at the next poll and are re-raised afterwards.
py::tuple prepare(const PackingPtr& start, double target, double tolerance,
                  const std::string& route, std::optional<double> friction, double kn,
                  double kt_over_kn, std::optional<double> start_area_fraction,
                  double force_tolerance, std::int64_t max_steps, int max_trials,
                  std::optional<py::function> progress, std::optional<std::string> progress_file) {
  const packing::Packing& pk = checked(*start);
  prep::PrepareParameters p;
  p.target = target;
  p.tolerance = tolerance;
  p.route = prep::parse_route(route);
  p.friction = friction.value_or(-1.0);
  if (friction && prep::resolved_route(p) == prep::Route::frictionless) {
    throw InputError(fmt::format(
        "friction applies to the frictional route only (target {} takes the frictionless route)",
        target));
  }
  p.kn = kn;
  p.kt_over_kn = kt_over_kn;
  p.start_area_fraction = start_area_fraction.value_or(-1.0);
  p.force_tolerance = force_tolerance;
  p.max_steps = max_steps;
  p.max_trials = max_trials;
  p.progress_file = progress_file.value_or("");
  if (progress_file) io::check_output_paths({{"progress_file", *progress_file}});  // before work
  Interruption interruption;
  p.stop = [&] { return interruption.stop(); };
  if (progress) {
    p.progress = [&](const prep::PrepareProgress& pr) {
      if (pr.relaxing) return;  // after each trial only
      interruption.call(*progress, [&] { return progress_dict(pr); });
    };
  }
  std::optional<prep::PrepareResult> r;
  {
    py::gil_scoped_release release;
    r.emplace(prep::prepare_packing(pk, p));
  }
  interruption.rethrow();
  auto data = std::make_shared<io::PackingData>();
  data->packing = r->packing;
  return py::make_tuple(data, to_python_as_written(io::prepare_report_json(*r, target)));
}

}  // namespace

void bind_prepare(py::module_& m) {
  m.def("prepare_packing", &prepare, py::arg("start").none(false), py::arg("target"),
        py::arg("tolerance") = 0.02, py::arg("route") = "auto", py::arg("friction") = py::none(),
        py::arg("kn") = 1.0, py::arg("kt_over_kn") = 0.5,
        py::arg("start_area_fraction") = py::none(), py::arg("force_tolerance") = 5e-10,
        py::arg("max_steps") = 4'000'000, py::arg("max_trials") = 60,
        py::arg("progress") = py::none(), py::arg("progress_file") = py::none(),
        R"doc(Prepare a static packing from `start` at the target Gamma_lb (low level; see
granmod.prepare). Returns (packing, report), the report being the `prepare` object of
`granmod prepare --json` (reached, message, route, friction, pressure, coordination, trials...);
an unreached target is not an error here. progress(dict) is called after each trial;
progress_file keeps the progress for a resumed call (as `granmod prepare --progress-file`).)doc");
}

}  // namespace granmod::python
