// Writes the binary seeds of fuzz_checkpoint and fuzz_progress_file (record bodies,
// record_body.hpp) into DIR/checkpoint and DIR/progress_file: small states with and without a
// neighbour list, velocities and bonded rest overlaps. Usage: fuzz_write_seeds DIR
#include <cstdio>
#include <filesystem>
#include <string>

#include "fuzz_support.hpp"
#include "granmod/dem/checkpoint.hpp"
#include "granmod/dem/neighbour_list.hpp"
#include "granmod/packing/lattice.hpp"
#include "granmod/preparation/progress_file.hpp"
#include "record_body.hpp"

namespace {

using namespace granmod;

dem::State small_state(bool list, bool bonded) {
  dem::State s = dem::state_from_packing(packing::triangular_lattice(3, 4, 1.0, 0.01));
  for (std::size_t i = 0; i < s.size(); ++i) s.vx[i] = 0.01 * static_cast<double>(i);
  s.step = 7;
  s.time = 0.7;
  if (list) {
    dem::build_list(s, 0.3);
    for (std::size_t k = 0; k < s.list.spring.size(); ++k) s.list.spring[k] = 1e-3;
  }
  if (bonded) s.list.rest.assign(s.list.j.size(), 0.01);
  return s;
}

void save_body(const std::filesystem::path& file, const std::string& scratch) {
  std::FILE* f = std::fopen(file.c_str(), "wb");
  const std::string body = fuzz::body_of(fuzz::read_bytes(scratch));
  std::fwrite(body.data(), 1, body.size(), f);
  std::fclose(f);
  std::filesystem::remove(scratch);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz_write_seeds DIR\n");
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  const std::string scratch = fuzz::scratch_path("granmod-fuzz-seed");
  std::filesystem::create_directories(dir / "checkpoint");
  std::filesystem::create_directories(dir / "progress_file");
  dem::write_checkpoint(scratch, small_state(false, false), "");
  save_body(dir / "checkpoint" / "no_list.bin", scratch);
  dem::write_checkpoint(scratch, small_state(true, false), "kn = 1\ndt = 0.01\n");
  save_body(dir / "checkpoint" / "list.bin", scratch);
  dem::write_checkpoint(scratch, small_state(true, true), "bonded = true\n");
  save_body(dir / "checkpoint" / "bonded.bin", scratch);

  preparation::PreparationProgress g;
  g.fingerprint = "target=4.5\nseed=1\n";
  g.frictionless.s = small_state(true, false);
  g.frictionless.phi = 0.84;
  g.frictionless.trial = 2;
  g.frictionless.prev = std::make_pair(0.83, 0.25);
  preparation::PrepareTrial t;
  t.stage = "frictionless compression";
  t.stopped_by = "converged";
  g.trials = {t, t};
  preparation::write_progress_file(scratch, g);
  save_body(dir / "progress_file" / "frictionless.bin", scratch);
  g.route = preparation::Route::frictional;
  g.frictionless.jammed = std::make_pair(small_state(false, false), 0.85);
  g.frictional.pre_compressed = true;
  g.frictional.pre = small_state(true, false);
  g.frictional.attempt_started = true;
  g.frictional.s = small_state(true, false);
  g.best = small_state(false, false);
  g.best_miss = 0.1;
  preparation::write_progress_file(scratch, g);
  save_body(dir / "progress_file" / "frictional.bin", scratch);
  return 0;
}
