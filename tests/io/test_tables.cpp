// CSV tables, LAMMPS dump snapshots and dump local, parsed back.
#include <bit>
#include <cmath>
#include <sstream>

#include <gtest/gtest.h>

#include "granmod/core/error.hpp"
#include "granmod/io/csv.hpp"
#include "granmod/io/lammps_dump.hpp"
#include "granmod/io/text_reader.hpp"
#include "io_test_helpers.hpp"

namespace granmod::io {
namespace {

using test_support::ScratchDir;
using test_support::slurp;

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

TEST(Csv, FullPrecisionRoundTrip) {
  ScratchDir dir;
  const std::vector<double> v = {0.1,    1.0 / 3.0,     -0.0,
                                 1e-310, 6.02214076e23, std::nextafter(1.0, 2.0)};
  write_csv(dir / "t.csv", {Column::integer("id", {1, 2, 3, 4, 5, 6}), Column::real("value", v),
                            Column::real("f", std::vector<double>(18, 2.5), 3)});
  const auto rows = lines(slurp(dir / "t.csv"));
  ASSERT_EQ(rows.size(), 7u);
  EXPECT_EQ(rows[0], "id,value,f_x,f_y,f_z");
  for (std::size_t r = 0; r < v.size(); ++r) {
    std::vector<std::string_view> f;
    std::string_view s = rows[r + 1];
    for (std::size_t c; (c = s.find(',')) != std::string_view::npos; s.remove_prefix(c + 1))
      f.push_back(s.substr(0, c));
    f.push_back(s);
    ASSERT_EQ(f.size(), 5u);
    EXPECT_EQ(*parse_int(f[0]), std::int64_t(r) + 1);
    EXPECT_EQ(std::bit_cast<std::uint64_t>(*parse_double(f[1])),
              std::bit_cast<std::uint64_t>(v[r]));
  }
}

// A note (provenance) heads the table as "# " comment lines, one per line of the note; the
// header row and the rows follow unchanged.
TEST(Csv, NoteLinesComeFirstAsComments) {
  ScratchDir dir;
  write_csv(dir / "n.csv", {Column::integer("id", {7})},
            "granmod 1.0\ngranmod moduli p.data --kn 2");
  EXPECT_EQ(
      lines(slurp(dir / "n.csv")),
      (std::vector<std::string>{"# granmod 1.0", "# granmod moduli p.data --kn 2", "id", "7"}));
  // a '\r' (a line end for some readers) or another control character is written '?'; empty
  // note lines stay comment lines, a final newline adds none
  write_csv(dir / "r.csv", {Column::integer("id", {7})}, "a\rb\x1b\n\nc\n");
  EXPECT_EQ(lines(slurp(dir / "r.csv")),
            (std::vector<std::string>{"# a?b?", "# ", "# c", "id", "7"}));
  write_csv(dir / "plain.csv", {Column::integer("id", {7})});
  EXPECT_EQ(lines(slurp(dir / "plain.csv")), (std::vector<std::string>{"id", "7"}));
}

TEST(Dump, TriclinicSnapshotBoundsAndWrappedAtoms) {
  packing::Packing p;
  p.cell = core::Cell(core::Mat2{10.0, -3.0, 0.0, 8.0});
  p.particles.push_back(5, 0.5, 1.0, 1.0);
  p.particles.push_back(9, 0.7, 25.0, -1.0);  // outside the box
  const std::vector<double> vx = {1, 2}, vy = {3, 4}, om = {5, 6}, fx = {7, 8}, fy = {9, 10};
  std::ostringstream os;
  write_dump_frame(os, 1200, p, {vx, vy, om, fx, fy});
  const auto l = lines(os.str());
  ASSERT_EQ(l.size(), 11u);
  EXPECT_EQ(l[0], "ITEM: TIMESTEP");
  EXPECT_EQ(l[1], "1200");
  EXPECT_EQ(l[3], "2");
  EXPECT_EQ(l[4], "ITEM: BOX BOUNDS xy xz yz pp pp pp");
  EXPECT_EQ(l[5], "-3 10 -3");  // xlo + min(0, xy), xhi + max(0, xy), xy
  EXPECT_EQ(l[6], "0 8 0");
  EXPECT_EQ(l[8], "ITEM: ATOMS id type radius x y z vx vy vz fx fy fz omegaz");
  EXPECT_EQ(l[9], "5 1 0.5 1 1 0 1 3 0 7 9 0 5");
  const auto f = split_fields(l[10]);
  ASSERT_EQ(f.size(), 13u);
  const double x = *parse_double(f[3]), y = *parse_double(f[4]);
  // Wrapped into the cell: fractional coordinates in [0, 1), same point up to a lattice vector.
  const core::Vec2 s = p.cell.to_fractional({x, y});
  EXPECT_GE(s.x, 0.0);
  EXPECT_LT(s.x, 1.0);
  EXPECT_GE(s.y, 0.0);
  EXPECT_LT(s.y, 1.0);
  const core::Vec2 n = p.cell.to_fractional(core::Vec2{25.0, -1.0} - core::Vec2{x, y});
  EXPECT_NEAR(n.x, std::nearbyint(n.x), 1e-12);
  EXPECT_NEAR(n.y, std::nearbyint(n.y), 1e-12);
}

TEST(Dump, TrajectoryIsAtomicAndAppendable) {
  ScratchDir dir;
  packing::Packing p;
  p.cell = core::Cell::rectangle(4.0, 4.0);
  p.particles.push_back(1, 0.5, 1.0, 1.0);
  {
    DumpTrajectory t(dir / "traj.dump");
    t.append(0, p);
    t.append(10, p);
  }  // not closed: nothing written
  EXPECT_EQ(dir.entries(), 0u);
  {
    DumpTrajectory t(dir / "traj.dump");
    t.append(0, p);
    t.append(10, p);
    t.close();
  }
  {
    DumpTrajectory t(dir / "traj.dump", AtomicFile::Mode::append);
    t.append(20, p);
    t.close();
  }
  const auto l = lines(slurp(dir / "traj.dump"));
  ASSERT_EQ(l.size(), 30u);
  EXPECT_EQ(l[4], "ITEM: BOX BOUNDS pp pp pp");
  EXPECT_EQ(l[5], "0 4");
  EXPECT_EQ(l[9], "1 1 0.5 1 1 0 0 0 0 0 0 0 0");
  EXPECT_EQ(l[11], "10");
  EXPECT_EQ(l[21], "20");
}

TEST(Dump, ContinuedTrajectoryKeepsTheFramesUpToItsStep) {
  ScratchDir dir;
  packing::Packing p;
  p.cell = core::Cell::rectangle(4.0, 4.0);
  p.particles.push_back(1, 0.5, 1.0, 1.0);
  {
    DumpTrajectory t(dir / "traj.dump");
    for (std::int64_t step : {0, 10, 20, 30}) t.append(step, p);
    t.close();
  }
  std::string frame[4];
  for (int k = 0; k < 4; ++k) {
    std::ostringstream os;
    write_dump_frame(os, 10 * k, p);
    frame[k] = os.str();
  }
  const std::string all = slurp(dir / "traj.dump");
  ASSERT_EQ(all, frame[0] + frame[1] + frame[2] + frame[3]);
  EXPECT_EQ(dump_frames_through(dir / "traj.dump", 30), all);
  EXPECT_EQ(dump_frames_through(dir / "traj.dump", 25), frame[0] + frame[1] + frame[2]);
  EXPECT_EQ(dump_frames_through(dir / "traj.dump", -1), "");
  {
    DumpTrajectory t(dir / "traj.dump", std::int64_t{10});  // resumed at step 10
    t.append(20, p);
    t.append(30, p);
    t.close();
  }
  EXPECT_EQ(slurp(dir / "traj.dump"), all);
  {
    DumpTrajectory t(dir / "new.dump", std::int64_t{10});  // nothing to continue
    t.append(20, p);
    t.close();
  }
  EXPECT_EQ(slurp(dir / "new.dump"), frame[2]);
  test_support::spit(dir / "bad.dump", "id x y\n");
  EXPECT_THROW(dump_frames_through(dir / "bad.dump", 0), InputError);
}

TEST(Dump, LocalEntriesHaveNamedColumns) {
  ScratchDir dir;
  write_dump_local(dir / "c.local", 3, core::Cell::rectangle(5.0, 6.0),
                   {Column::integer("id1", {1, 2}), Column::integer("id2", {2, 3}),
                    Column::real("fn", {0.25, 1e-20}), Column::real("n", {1, 0, 0, 0, 1, 0}, 3)});
  const auto l = lines(slurp(dir / "c.local"));
  ASSERT_EQ(l.size(), 11u);
  EXPECT_EQ(l[2], "ITEM: NUMBER OF ENTRIES");
  EXPECT_EQ(l[3], "2");
  EXPECT_EQ(l[8], "ITEM: ENTRIES id1 id2 fn n[1] n[2] n[3]");
  EXPECT_EQ(l[9], "1 2 0.25 1 0 0");
  EXPECT_EQ(l[10], "2 3 1e-20 0 1 0");
}

}  // namespace
}  // namespace granmod::io
