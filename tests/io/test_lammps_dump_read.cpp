// LAMMPS dump frames read back: orthogonal and tilted boxes (bounding-box convention), scaled
// and unwrapped coordinates, any column order, missing columns, truncated and corrupted input,
// frame selection, and granmod's own dump writer read back.
#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "granmod/core/error.hpp"
#include "granmod/io/lammps_dump.hpp"
#include "granmod/io/lammps_dump_read.hpp"
#include "granmod/io/packing_file.hpp"
#include "granmod/packing/contact_network.hpp"
#include "granmod/packing/random_gas.hpp"
#include "io_test_helpers.hpp"

namespace granmod::io {
namespace {

using test_support::ScratchDir;
using test_support::spit;

std::optional<DumpFrame> first_frame(const std::string& text) {
  std::istringstream in(text);
  DumpReader r(in, "t.dump");
  return r.next();
}

std::string error_of(const std::string& text) {
  try {
    std::istringstream in(text);
    DumpReader r(in, "t.dump");
    while (r.next()) {
    }
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

std::string frame_text(long step, const std::string& box, const std::string& columns,
                       const std::string& rows, int atoms) {
  return "ITEM: TIMESTEP\n" + std::to_string(step) + "\nITEM: NUMBER OF ATOMS\n" +
         std::to_string(atoms) + "\n" + box + "ITEM: ATOMS " + columns + "\n" + rows;
}

const std::string kOrtho = "ITEM: BOX BOUNDS pp pp pp\n0 10\n0 8\n-0.5 0.5\n";
// xlo 0, xhi 10, xy 3: the bounding box is 0 .. 13
const std::string kTilted = "ITEM: BOX BOUNDS xy xz yz pp pp pp\n0 13 3\n0 8 0\n-0.5 0.5 0\n";
const std::string kRows = "3 1 2.5 1 0.6 0\n1 1 1.0 2 0.5 0\n2 2 7.0 5 0.4 0\n";

TEST(DumpRead, OrthogonalAnyColumnOrderSortedById) {
  const auto f = first_frame(frame_text(7, kOrtho, "id type x y radius z", kRows, 3));
  ASSERT_TRUE(f);
  EXPECT_EQ(f->step, 7);
  const auto& p = f->data.packing.particles;
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p.id[0], 1);
  EXPECT_EQ(p.id[2], 3);
  EXPECT_EQ(p.x[0], 1.0);
  EXPECT_EQ(p.y[0], 2.0);
  EXPECT_EQ(p.radius[0], 0.5);
  EXPECT_EQ(p.x[2], 2.5);
  EXPECT_EQ(p.density[1], 1.0);
  const core::Mat2& h = f->data.packing.cell.h();
  EXPECT_EQ(h.xx, 10.0);
  EXPECT_EQ(h.yy, 8.0);
  EXPECT_EQ(h.xy, 0.0);
  EXPECT_FALSE(f->data.velocities);
}

TEST(DumpRead, TiltedBoundingBoxConverted) {
  for (double xy : {3.0, -2.5}) {
    const std::string box =
        "ITEM: BOX BOUNDS xy xz yz pp pp pp\n" +
        fmt::format("{} {} {}\n", 1.0 + std::min(0.0, xy), 11.0 + std::max(0.0, xy), xy) +
        "-1 7 0\n-0.5 0.5 0\n";
    const auto f = first_frame(frame_text(0, box, "id radius x y", "1 0.5 2 3\n", 1));
    ASSERT_TRUE(f);
    const core::Mat2& h = f->data.packing.cell.h();
    EXPECT_EQ(h.xx, 10.0) << xy;
    EXPECT_EQ(h.xy, xy);
    EXPECT_EQ(h.yy, 8.0);
    EXPECT_EQ(h.yx, 0.0);
  }
}

TEST(DumpRead, ScaledCoordinatesInATiltedBox) {
  const auto f =
      first_frame(frame_text(0, kTilted, "id diameter xs ys", "1 1 0.5 0.25\n2 0.8 0.0 0.5\n", 2));
  ASSERT_TRUE(f);
  const auto& p = f->data.packing.particles;
  EXPECT_DOUBLE_EQ(p.x[0], 0.5 * 10 + 0.25 * 3);
  EXPECT_DOUBLE_EQ(p.y[0], 0.25 * 8);
  EXPECT_DOUBLE_EQ(p.x[1], 0.5 * 3);
  EXPECT_EQ(p.radius[1], 0.4);
}

TEST(DumpRead, UnwrappedPreferredAndImageFlags) {
  const auto both =
      first_frame(frame_text(0, kOrtho, "id radius x y xu yu", "1 0.5 1 2 11 -6\n", 1));
  ASSERT_TRUE(both);
  EXPECT_EQ(both->data.packing.particles.x[0], 11.0);
  EXPECT_EQ(both->data.packing.particles.y[0], -6.0);
  const auto flags =
      first_frame(frame_text(0, kTilted, "id radius x y ix iy", "1 0.5 1 2 1 -1\n", 1));
  ASSERT_TRUE(flags);
  EXPECT_EQ(flags->data.packing.particles.x[0], 1.0 + 10 - 3);
  EXPECT_EQ(flags->data.packing.particles.y[0], 2.0 - 8);
}

TEST(DumpRead, MassAndVelocities) {
  const auto f = first_frame(
      frame_text(0, kOrtho, "id radius x y mass vx vy omegaz", "1 0.5 1 2 0.5 0.25 -1 3\n", 1));
  ASSERT_TRUE(f);
  EXPECT_DOUBLE_EQ(f->data.packing.particles.density[0], 0.5 / (std::numbers::pi * 0.25));
  ASSERT_TRUE(f->data.velocities);
  EXPECT_EQ(f->data.velocities->vx[0], 0.25);
  EXPECT_EQ(f->data.velocities->vy[0], -1.0);
  EXPECT_EQ(f->data.velocities->omega[0], 3.0);
}

TEST(DumpRead, MissingColumnsNamed) {
  EXPECT_EQ(error_of(frame_text(0, kOrtho, "id type x y z", "1 1 1 2 0\n", 1)),
            "t.dump:9: ATOMS: no 'radius' or 'diameter' column (columns: id type x y z)");
  EXPECT_EQ(error_of(frame_text(0, kOrtho, "type radius x y", "1 1 1 2\n", 1)),
            "t.dump:9: ATOMS: no 'id' column (columns: type radius x y)");
  EXPECT_EQ(error_of(frame_text(0, kOrtho, "id radius x z", "1 1 1 2\n", 1)),
            "t.dump:9: ATOMS: no position columns, need x y, xu yu, xs ys or xsu ysu "
            "(columns: id radius x z)");
}

TEST(DumpRead, BadValuesAndBoxes) {
  EXPECT_EQ(error_of(frame_text(0, kOrtho, "id radius x y", "1 0.5 1 2\n1 0.5 3 4\n", 2)),
            "t.dump:11: ATOMS: duplicate atom id 1 (first on line 10)");
  EXPECT_EQ(error_of(frame_text(0, kOrtho, "id radius x y", "1 nan 1 2\n", 1)),
            "t.dump:10: ATOMS: radius 'nan' is not a positive finite number (atom id 1)");
  EXPECT_EQ(error_of(frame_text(0, kOrtho, "id radius x y", "1 0.5 1\n", 1)),
            "t.dump:10: ATOMS: expected 4 columns, found 3");
  EXPECT_NE(error_of(frame_text(0, "ITEM: BOX BOUNDS ff pp pp\n0 10\n0 8\n-1 1\n", "id radius x y",
                                "1 0.5 1 2\n", 1))
                .find("BOX BOUNDS: boundaries 'ff pp' are not periodic"),
            std::string::npos);
  EXPECT_EQ(error_of(frame_text(0, "ITEM: BOX BOUNDS xy xz yz pp pp pp\n0 10 0\n0 8 1\n-1 1 0\n",
                                "id radius x y", "1 0.5 1 2\n", 1)),
            "t.dump:7: BOX BOUNDS: xz and yz tilts must be 0 for 2D");
  EXPECT_NE(
      error_of(frame_text(0, kOrtho, "id radius x y", "1 6 1 2\n", 1)).find("t.dump:9: ATOMS"),
      std::string::npos);
  // Found by fuzzing: a box whose reduction overflows (core::Cell), with the item's line.
  EXPECT_EQ(
      error_of(frame_text(0, "ITEM: BOX BOUNDS xy xz yz pp pp pp\n0 3.8e14 0.5\n0 30.7 0\n-1 1 0\n",
                          "id radius x y", "1 0.5 1 2\n", 1)),
      "t.dump:5: BOX BOUNDS: cell matrix is too elongated to reduce (more than 1e9 cell "
      "vectors)");
  EXPECT_EQ(error_of("ITEM: TIMESTEP\n0\nITEM: ATOMS id radius x y\n"),
            "t.dump:3: ATOMS: frame without ITEM: NUMBER OF ATOMS before its atoms");
  EXPECT_EQ(error_of("ITEM: TIMESTEP\nzero\n"),
            "t.dump:2: TIMESTEP: step 'zero' is not a non-negative integer");
}

TEST(DumpRead, TruncatedAndOversizedCounts) {
  const std::string good = frame_text(0, kOrtho, "id radius x y", "1 0.5 1 2\n2 0.5 5 5\n", 2);
  EXPECT_EQ(error_of(good.substr(0, good.size() - 10)),
            "t.dump:10: ATOMS: file ends after 1 of 2 declared atoms (truncated file?)");
  // Cut inside the last number: the row still has its 4 columns.
  EXPECT_EQ(error_of(frame_text(0, kOrtho, "id radius x y", "1 0.5 1 2\n2 0.5 5 5.7", 2)),
            "t.dump:11: ATOMS: the last row has no end of line (truncated file?)");
  EXPECT_EQ(error_of(frame_text(0, kOrtho, "id radius x y", "", 0)),
            "t.dump:9: ATOMS: packing has no particles");
  // A declared count far beyond the file: an error, not an allocation.
  EXPECT_EQ(error_of(frame_text(0, kOrtho, "id radius x y", "1 0.5 1 2\n", 1000000000)),
            "t.dump:10: ATOMS: file ends after 1 of 1000000000 declared atoms (truncated file?)");
  EXPECT_EQ(error_of(good + good.substr(0, 30)), "t.dump:14: dump: unknown item 'ITEM: NUMBER'");
  EXPECT_EQ(error_of(frame_text(0, kOrtho, "id radius x y", "1 0.5 1 2\n", 2) + good),
            "t.dump:11: ATOMS: frame ends after 1 of 2 declared atoms");
  // Every prefix and every one-byte corruption: a frame or an InputError, nothing else.
  const std::string two = good + frame_text(5, kTilted, "id radius xs ys ix iy",
                                            "1 0.5 0.1 0.2 0 1\n2 0.5 0.5 0.5 -1 0\n", 2);
  for (std::size_t cut = 0; cut <= two.size(); ++cut) {
    const std::string e = error_of(two.substr(0, cut));
    EXPECT_TRUE(e == "no error" || e.starts_with("t.dump:")) << cut << ": " << e;
  }
  for (std::size_t at = 0; at < two.size(); ++at) {
    for (char c : {'\n', ' ', '9', '-', 'e', 'x', '\0'}) {
      std::string t = two;
      t[at] = c;
      const std::string e = error_of(t);
      EXPECT_TRUE(e == "no error" || e.starts_with("t.dump:")) << at << ": " << e;
      EXPECT_EQ(e.find('\n'), std::string::npos);
    }
  }
}

TEST(DumpRead, FrameSelection) {
  ScratchDir dir;
  std::string text;
  for (int k = 0; k < 3; ++k) {
    text += frame_text(100 * k, kOrtho, "id radius x y", fmt::format("1 0.5 {} 2\n", k + 1), 1);
  }
  spit(dir / "t.dump", text);
  EXPECT_EQ(read_dump_frame(dir / "t.dump", 0).step, 0);
  EXPECT_EQ(read_dump_frame(dir / "t.dump", 2).step, 200);
  EXPECT_EQ(read_dump_frame(dir / "t.dump", -1).step, 200);
  EXPECT_EQ(read_dump_frame(dir / "t.dump", -3).step, 0);
  EXPECT_EQ(read_packing_file(dir / "t.dump", 1).packing.particles.x[0], 2.0);
  EXPECT_EQ(read_packing_file(dir / "t.dump").packing.particles.x[0], 3.0);
  const std::string where = (dir / "t.dump").string();
  for (long bad : {3L, -4L}) {
    try {
      read_dump_frame(dir / "t.dump", bad);
      ADD_FAILURE() << bad;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()),
                fmt::format("{}: frame {} is out of range: the dump has 3 frames (0 to 2, or -3 "
                            "to -1)",
                            where, bad));
    }
  }
  // A data file holds one packing: frame 0 or -1 only.
  PackingData d;
  d.packing = read_dump_frame(dir / "t.dump", 0).data.packing;
  write_packing_file(dir / "p.data", d, PackingFormat::lammps_data);
  EXPECT_EQ(read_packing_file(dir / "p.data", 0).packing.particles.size(), 1u);
  EXPECT_THROW(read_packing_file(dir / "p.data", 1), InputError);
}

TEST(DumpRead, WriterRoundTrip) {
  packing::GasParameters g;
  g.particles = 60;
  g.seed = 3;
  g.area_fraction = 0.6;
  packing::Packing p = packing::random_gas(g);
  for (double& r : p.particles.radius) r *= 1.2;  // overlaps: contacts to compare
  for (const core::Mat2& strain :
       {core::Mat2{0.0, 0.3, 0.0, 0.0}, core::Mat2{0.0, 0.2, 0.1, 0.0}}) {
    packing::apply_affine_strain(p, strain);  // tilted, then not of the LAMMPS form (rotated)
    std::ostringstream os;
    write_dump_frame(os, 12, p);
    write_dump_frame(os, 13, p);
    std::istringstream in(os.str());
    DumpReader r(in, "rt.dump");
    const auto f = r.next();
    ASSERT_TRUE(f);
    EXPECT_EQ(f->step, 12);
    const packing::Packing& q = f->data.packing;
    EXPECT_NEAR(q.cell.area(), p.cell.area(), 1e-12 * p.cell.area());
    ASSERT_EQ(q.particles.size(), p.particles.size());
    EXPECT_EQ(q.particles.radius, p.particles.radius);
    const auto a = packing::find_contacts(p), b = packing::find_contacts(q);
    ASSERT_EQ(a.size(), b.size());
    ASSERT_GT(a.size(), 0u);
    for (std::size_t c = 0; c < a.size(); ++c) {
      EXPECT_EQ(a.p[c], b.p[c]);
      EXPECT_EQ(a.q[c], b.q[c]);
      EXPECT_NEAR(a.length[c], b.length[c], 1e-12);
    }
    EXPECT_TRUE(r.skip());
    EXPECT_FALSE(r.next());
    EXPECT_EQ(r.frames(), 2u);
  }
}

}  // namespace
}  // namespace granmod::io
