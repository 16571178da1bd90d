// granmod theory: the homogenisation predictions of the moduli (uniform strain, 1PF, PF,
// shell(m), pair_shell(m)) and their fluctuation coefficients, optionally next to the exact
// linear response, as JSON (DESIGN.md section 3 `theory` keys) and per-contact CSV tables.
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <sstream>

#include <fmt/format.h>

#include "cli_common.hpp"
#include "contact_table.hpp"
#include "granmod/analysis/fluctuation_coefficients.hpp"
#include "granmod/core/error.hpp"
#include "granmod/elasticity/linear_response.hpp"
#include "granmod/io/csv.hpp"
#include "granmod/io/info_json.hpp"
#include "granmod/io/moduli_json.hpp"
#include "granmod/io/output_paths.hpp"
#include "granmod/io/results_json.hpp"
#include "granmod/packing/geometry_stats.hpp"
#include "granmod/theory/predictions.hpp"
#include "mechanisms_line.hpp"
#include "subcommands.hpp"

namespace granmod::cli {

namespace {

struct TheoryOptions {
  std::string packing;
  std::int64_t frame = -1;  // of a LAMMPS dump
  double kt_over_kn = 0.5;
  double kn = 1.0;
  std::string methods = "uniform,1pf,pf";
  std::size_t bins = 18;
  std::string json;
  std::string contacts_csv;
};

/// One requested method: name and shell count ("exact" is the exact response, for comparison).
struct Method {
  std::string kind;  // uniform, 1pf, pf, shell, pair_shell, exact
  int shells = 0;
  /// The name of its results (TheoryResult::method, the JSON key, PREFIX_<key>.csv).
  std::string key() const { return shells > 0 ? fmt::format("{}_{}", kind, shells) : kind; }
};

std::vector<Method> parse_methods(const std::string& list) {
  std::vector<Method> out;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty()) continue;
    const auto colon = item.find(':');
    const std::string kind = item.substr(0, colon);
    if (colon == std::string::npos) {
      if (kind != "uniform" && kind != "1pf" && kind != "pf" && kind != "exact") {
        throw InputError(fmt::format(
            "--methods: unknown method '{}' (use uniform, 1pf, pf, shell:M, pair_shell:M, exact)",
            item));
      }
      out.push_back({kind, 0});
      continue;
    }
    if (kind != "shell" && kind != "pair_shell") {
      throw InputError(fmt::format("--methods: '{}' takes no shell count", item));
    }
    // shell:M or shell:M1-M2
    const std::string range = item.substr(colon + 1);
    int lo = 0, hi = 0;
    try {
      const auto dash = range.find('-');
      std::size_t used = 0;
      lo = std::stoi(range.substr(0, dash), &used);
      if (used != (dash == std::string::npos ? range.size() : dash)) throw std::exception();
      hi = dash == std::string::npos ? lo : std::stoi(range.substr(dash + 1), &used);
      if (dash != std::string::npos && used != range.size() - dash - 1) throw std::exception();
    } catch (const std::exception&) {
      throw InputError(fmt::format("--methods: '{}': the shell count must be M or M1-M2", item));
    }
    if (lo < 1 || hi > 20) {
      throw InputError(
          fmt::format("--methods: '{}': shell counts must satisfy 1 <= M <= 20", item));
    }
    if (hi < lo) {
      throw InputError(fmt::format("--methods: '{}': expected M1-M2 with M1 <= M2", item));
    }
    for (int m = lo; m <= hi; ++m) out.push_back({kind, m});
  }
  if (out.empty()) throw InputError("--methods: no method given");
  for (std::size_t a = 0; a < out.size(); ++a) {
    for (std::size_t b = 0; b < a; ++b) {
      if (out[a].kind == out[b].kind && out[a].shells == out[b].shells) {
        throw InputError(fmt::format(
            "--methods: '{}' given twice",
            out[a].shells > 0 ? fmt::format("{}:{}", out[a].kind, out[a].shells) : out[a].kind));
      }
    }
  }
  return out;
}

/// The analysis inputs of a predicted response (unit amplitude: eps0 = 1).
analysis::ContactFluctuations contact_data(const packing::ContactNetwork& net,
                                           const std::vector<double>& n,
                                           const std::vector<double>& tu,
                                           const std::vector<double>& tw) {
  return {net.theta, net.length, n, tu, tw, {}};
}

struct MethodOutput {
  std::string key;
  double K = 0, G = 0, G_avg = 0;
  elasticity::Voigt voigt{};
  analysis::FluctuationCoefficients coefficients;
  analysis::IdentityCheck identities;
  analysis::FluctuationHistograms histograms;
  io::Json extra = io::Json::object();
};

template <class Response>
MethodOutput analyse(std::string key, const packing::ContactNetwork& net, double area,
                     const TheoryOptions& o, double K, double G, double G_avg,
                     const elasticity::Voigt& voigt, const Response& iso, const Response& shear) {
  MethodOutput out{std::move(key), K, G, G_avg, voigt, {}, {}, {}, io::Json::object()};
  const auto iso_data = contact_data(net, iso.fluct_n, iso.fluct_t_u, iso.fluct_t_w);
  const auto shear_data = contact_data(net, shear.fluct_n, shear.fluct_t_u, shear.fluct_t_w);
  out.coefficients = analysis::fluctuation_coefficients(iso_data, shear_data, 1.0, o.bins);
  out.identities = analysis::check_identities(out.coefficients.slope, shear_data, area, o.kn,
                                              o.kn * o.kt_over_kn, K, G);
  out.histograms = analysis::fluctuation_histograms(iso_data, shear_data);
  return out;
}

void run_theory(const CLI::App& sub, const TheoryOptions& o) {
  if (!(o.kn > 0.0)) throw InputError("--kn must be positive");
  if (!(o.kt_over_kn >= 0.0)) throw InputError("--kt-over-kn must be non-negative");
  const std::vector<Method> methods = parse_methods(o.methods);
  std::vector<io::NamedPath> files{{"--json", o.json}};
  for (const Method& m : methods) {
    if (!o.contacts_csv.empty()) {
      files.push_back({"--contacts-csv", o.contacts_csv + "_" + m.key() + ".csv"});
    }
  }
  io::check_output_paths(files, {{"the input packing", o.packing}});
  const io::PackingData data = read_packing(o.packing, o.frame);
  const packing::Packing& packing = data.packing;
  const packing::ContactNetwork contacts = packing::find_contacts(packing);
  const double kt = o.kn * o.kt_over_kn;
  const packing::ContactNetwork net = theory::load_bearing_network(contacts, kt);
  const packing::RattlerMask mask = packing::remove_rattlers(contacts, kt > 0.0 ? 2 : 3);
  const packing::GeometryStats stats = packing::geometry_stats(packing, contacts, mask, o.bins);
  const theory::TheoryInput in{packing, net, o.kn, kt};
  const double area = packing.cell.area();

  std::vector<MethodOutput> outputs;
  // per-contact tables, written only once every method has succeeded
  std::vector<theory::TheoryResult> for_csv;
  std::optional<elasticity::ModuliResult> exact_for_csv;
  std::optional<double> exact_bulk, exact_shear;
  elasticity::FloppyReport exact_modes;
  for (const Method& m : methods) {
    const auto t0 = std::chrono::steady_clock::now();
    if (m.kind == "exact") {
      elasticity::ModuliOptions mo;
      mo.kn = o.kn;
      mo.kt = kt;
      const auto r = elasticity::compute_moduli(packing, contacts, mo);
      outputs.push_back(
          analyse("exact", r.network, area, o, r.K, r.G, r.G_avg, r.voigt, r.isotropic, r.shear));
      io::add_zero_modes(outputs.back().extra, r.mechanisms, packing.particles.id);
      exact_modes = r.mechanisms;
      exact_bulk = r.K;
      exact_shear = r.G;
      if (!o.contacts_csv.empty()) exact_for_csv = r;
    } else {
      const theory::TheoryResult r = m.kind == "uniform" ? theory::uniform_strain(in)
                                     : (m.kind == "1pf" || m.kind == "shell")
                                         ? theory::particle_fluctuation(in, m.shells)
                                         : theory::pair_fluctuation(in, m.shells);
      MethodOutput out =
          analyse(r.method, net, area, o, r.K, r.G, r.G_avg, r.voigt, r.isotropic, r.shear);
      out.extra["local_systems"] = r.local_systems;
      out.extra["singular_systems"] = r.singular_systems;
      out.extra["whole_network_systems"] = r.whole_network_systems;
      out.extra["mean_subassembly_particles"] = r.mean_members;
      out.extra["asymmetry"] = r.shear.stress.asymmetry;
      if (m.kind == "uniform") {
        const auto iso = theory::isotropic_uniform_strain(stats, o.kn, kt);
        out.extra["isotropic_formula"] = {{"K", iso.K}, {"G", iso.G}};
      }
      outputs.push_back(std::move(out));
      if (!o.contacts_csv.empty()) for_csv.push_back(r);
    }
    outputs.back().extra["seconds"] =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

  fmt::print("{}: {} load-bearing particles, {} contacts, Gamma_lb {:.4f}, kt/kn = {}\n", o.packing,
             mask.load_bearing_particles, net.size(), stats.coordination_load_bearing,
             o.kt_over_kn);
  fmt::print("{:>14} {:>12} {:>12} {:>12} {:>9} {:>9} {:>9} {:>9}\n", "method", "K/kn", "G/kn",
             "G_avg/kn", "beta_n", "alpha_n", "alpha_t", "time_s");
  for (const MethodOutput& m : outputs) {
    fmt::print("{:>14} {:>12.6g} {:>12.6g} {:>12.6g} {:>9.4f} {:>9.4f} {:>9.4f} {:>9.3f}", m.key,
               m.K / o.kn, m.G / o.kn, m.G_avg / o.kn, m.coefficients.slope.beta_n,
               m.coefficients.slope.alpha_n, m.coefficients.slope.alpha_t,
               m.extra["seconds"].get<double>());
    if (exact_bulk && m.key != "exact") {
      fmt::print("   K/K_exact {:.4f}  G/G_exact {:.4f}", m.K / *exact_bulk, m.G / *exact_shear);
    }
    fmt::print("\n");
  }
  print_mechanisms(exact_modes, packing.particles.id);
  for (const MethodOutput& m : outputs) {
    if (!m.extra.contains("whole_network_systems")) continue;
    const auto whole = m.extra["whole_network_systems"].get<std::size_t>();
    const auto all = m.extra["local_systems"].get<std::size_t>();
    if (whole == 0) continue;
    fmt::print(
        "note: {}: {} of {} subassemblies hold the whole load-bearing network (solved "
        "once: the exact response){}\n",
        m.key, whole, all, whole == all ? "; more shells change nothing" : "");
  }

  const std::string note = o.contacts_csv.empty() ? std::string() : output_note(sub);
  for (const theory::TheoryResult& r : for_csv) {
    const std::string path = o.contacts_csv + "_" + r.method + ".csv";
    write_contact_table(path, note, packing, net, r.isotropic, r.shear, 1.0);
    fmt::print("wrote {}\n", path);
  }
  if (exact_for_csv) {  // the exact response per unit strain, on the solver's contact network
    const std::string path = o.contacts_csv + "_exact.csv";
    write_contact_table(path, note, packing, exact_for_csv->network, exact_for_csv->isotropic,
                        exact_for_csv->shear, 1.0);
    fmt::print("wrote {}\n", path);
  }
  if (!o.json.empty()) {
    io::Json doc = io::provenance_json(provenance(sub, std::nullopt, true));
    doc["kn"] = o.kn;
    doc["kt"] = kt;
    doc["info"] = io::info_json(stats, packing::overlap_stress(area, contacts, o.kn), o.kn);
    io::Json theory = io::Json::object();
    for (const MethodOutput& m : outputs) {
      io::Json j{{"K", m.K},
                 {"G", m.G},
                 {"G_avg", m.G_avg},
                 {"voigt", io::voigt_json(m.voigt)},
                 {"fluctuations", io::fluctuations_json(m.coefficients)},
                 {"identities", io::identities_json(m.identities)},
                 {"histograms", io::histograms_json(m.histograms)}};
      for (const auto& [k, v] : m.extra.items()) j[k] = v;
      theory[m.key] = std::move(j);
    }
    doc["theory"] = std::move(theory);
    io::write_json(o.json, std::move(doc));
    fmt::print("wrote {}\n", o.json);
  }
}

}  // namespace

void add_theory(CLI::App& app) {
  auto opts = std::make_shared<TheoryOptions>();
  CLI::App* sub = app.add_subcommand(
      "theory", "Predict K, G and C by uniform strain, 1PF, PF and shell(m) subassemblies");
  sub->add_option("packing", opts->packing, "Packing file (LAMMPS data, native or LAMMPS dump)")
      ->required();
  add_frame_option(sub, opts->frame);
  sub->add_option("--kt-over-kn", opts->kt_over_kn, "Tangential over normal stiffness")
      ->capture_default_str()
      ->check(non_negative());
  sub->add_option("--kn", opts->kn, "Normal contact stiffness")
      ->capture_default_str()
      ->check(positive());
  sub->add_option("--methods", opts->methods,
                  "Comma-separated: uniform, 1pf, pf, shell:M, pair_shell:M (M or M1-M2), exact")
      ->capture_default_str();
  sub->add_option("--bins", opts->bins, "Orientation bins of [0, pi) for the group averages")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  sub->add_option("--json", opts->json, "Write the results as JSON (`theory` keys)");
  sub->add_option("--contacts-csv", opts->contacts_csv,
                  "Write PREFIX_<method>.csv with the predicted relative displacements");
  sub->callback([sub, opts] { naming_the_input(opts->packing, [&] { run_theory(*sub, *opts); }); });
}

}  // namespace granmod::cli
