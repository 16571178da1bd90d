// Bad packing files at the library level: one-line InputError messages naming the file, the
// line and the problem (the CLI test checks the same through the binary).
#include <string>

#include <gtest/gtest.h>

#include "granmod/core/error.hpp"
#include "granmod/io/lammps_data.hpp"
#include "granmod/io/native_format.hpp"
#include "granmod/io/packing_file.hpp"

namespace granmod::io {
namespace {

// A valid 3-atom data file; line numbers: atoms on lines 11-13.
const std::string kHeader =
    "title\n\n3 atoms\n1 atom types\n\n0 5 xlo xhi\n0 5 ylo yhi\n-0.5 0.5 zlo zhi\n\n"
    "Atoms # sphere\n";
const std::string kRows = "1 1 1 1 1 1 0\n2 1 1 1 3 1 0\n3 1 1 1 1 3 0\n";

std::string error_of(const std::string& text, const std::string& name = "p.data") {
  try {
    if (detect_packing_format(text) == PackingFormat::native) {
      parse_native_packing(text, name);
    } else {
      parse_lammps_data(text, name);
    }
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(BadInput, ValidFileParses) {
  EXPECT_EQ(error_of(kHeader + "\n" + kRows), "no error");
}

TEST(BadInput, LammpsMessagesNameFileLineAndProblem) {
  EXPECT_EQ(error_of(kHeader + "\n1 1 1 1 1 1 0\n2 1 nan 1 3 1 0\n3 1 1 1 1 3 0\n"),
            "p.data:13: Atoms: diameter 'nan' is not a positive finite number (atom id 2)");
  EXPECT_EQ(error_of(kHeader + "\n1 1 1 1 1 1 0\n2 1 -0.5 1 3 1 0\n3 1 1 1 1 3 0\n"),
            "p.data:13: Atoms: diameter '-0.5' is not a positive finite number (atom id 2)");
  EXPECT_EQ(error_of(kHeader + "\n1 1 1 1 1 1 0\n1 1 1 1 3 1 0\n3 1 1 1 1 3 0\n"),
            "p.data:13: Atoms: duplicate atom id 1 (first on line 12)");
  EXPECT_EQ(error_of(kHeader + "\n1 1 1 1 1 1 0\n2 1 1 1 3 1 0\n"),
            "p.data:13: Atoms: file ends after 2 of 3 declared atoms (truncated file?)");
  EXPECT_EQ(error_of(kHeader + "\n" + kRows + "4 1 1 1 2 2 0\n"),
            "p.data:15: Atoms: more rows than the 3 atoms declared in the header");
  EXPECT_EQ(error_of(kHeader + "\n1 1 1 1 1 1 0\n2 1 1 1 3 1 0 1\n3 1 1 1 1 3 0\n"),
            "p.data:13: Atoms: expected 7 or 10 columns (id type diameter density x y z [ix iy "
            "iz]), found 8");
  EXPECT_EQ(error_of("title\n\n3 atoms\n0 5 xlo xhi\n0 5 ylo yhi\n-0.5 0.5 zlo zhi\n\nAtoms # "
                     "ellipsoid\n\n" +
                     kRows),
            "p.data:8: Atoms: atom_style 'ellipsoid' is not supported (need sphere)");
  EXPECT_EQ(error_of("title\n\n3 atoms\n0 0.9 xlo xhi\n0 5 ylo yhi\n-0.5 0.5 zlo zhi\n\nAtoms\n\n" +
                     kRows),
            "p.data:4: header: box (width 0.9) is not larger than the largest diameter 1 (atom id "
            "1, line 10)");
  EXPECT_EQ(
      error_of("title\n\n3 atoms\n0 5 xlo xhi\n0 5 ylo yhi\n0 1 zlo zhi\n\nAtoms\n\n" + kRows),
      "p.data:6: header: zlo zhi (0 1) must contain z = 0 for a 2D packing");
  EXPECT_EQ(error_of("title\n\n3 atomz\n"), "p.data:3: header: unrecognised line '3 atomz'");
  EXPECT_EQ(error_of("title\n\n2 bonds\n"),
            "p.data:3: header: '2 bonds' is not supported by atom_style sphere");
  EXPECT_EQ(error_of("   \n\n"), "p.data: file is empty");
  EXPECT_EQ(error_of(kHeader),
            "p.data:10: Atoms: file ends after 0 of 3 declared atoms (truncated file?)");
}

TEST(BadInput, NativeMessagesNameFileLineAndProblem) {
  const std::string head =
      "granmod-packing 1\ncell 5 0 0 5\nparticles 2\ncolumns id radius x y rotation density\n";
  EXPECT_EQ(error_of(head + "1 0.5 1 1 0 1\n2 0.5 3 3 0 1\nend\n", "p.gmp"), "no error");
  EXPECT_EQ(error_of(head + "1 0.5 1 1 0 1\n2 nan 3 3 0 1\nend\n", "p.gmp"),
            "p.gmp:6: radius 'nan' is not a positive finite number (particle id 2)");
  EXPECT_EQ(error_of(head + "1 0.5 1 1 0 1\n1 0.5 3 3 0 1\nend\n", "p.gmp"),
            "p.gmp:6: duplicate particle id 1 (first on line 5)");
  EXPECT_EQ(error_of(head + "1 0.5 1 1 0 1\n2 0.5 1 1 0 1\nend\n", "p.gmp"),
            "p.gmp: particles 1 and 2 have the same centre (1, 1)");
  EXPECT_EQ(error_of(head + "1 0.5 1 1 0 1\n2 0.5 6 -4 0 1\nend\n", "p.gmp"),
            "p.gmp: particles 1 and 2 have the same centre (6, -4)");  // a periodic image
  EXPECT_EQ(error_of(head + "1 0.5 1 1 0 1\n2 0.5 1.000000001 1 0 1\nend\n", "p.gmp"),
            "no error");  // overlapping, but with a defined normal
  EXPECT_EQ(error_of(head + "1 0.5 1 1 0 1\n2 0.5 3 3 0 1\n", "p.gmp"),
            "p.gmp:6: file ends where 'end' was expected (truncated file?)");
  EXPECT_EQ(error_of(head + "1 0.5 1 1 0 1\nend\n", "p.gmp"),
            "p.gmp:6: particle row has 1 columns, expected 6 (fewer rows than declared: truncated "
            "file?)");
  EXPECT_EQ(error_of(head + "1 0.5 1 1 0 1\n2 0.5 3 3e 0 1\nend\n", "p.gmp"),
            "p.gmp:6: value '3e' is not a number");
  EXPECT_EQ(error_of("granmod-packing 1\ncell 1 0 0 1\nparticles 1\ncolumns id radius x y rotation "
                     "density\n1 0.5 0 0 0 1\nend\n",
                     "p.gmp"),
            "p.gmp:2: cell (width 1) is not larger than the largest diameter 1");
  EXPECT_EQ(error_of("granmod-packing 1\ncell 1 2 2 4\n", "p.gmp").substr(0, 14), "p.gmp:2: cell:");
}

TEST(BadInput, NativeIdsRadiiAndCounts) {
  const std::string head =
      "granmod-packing 1\ncell 5 0 0 5\nparticles 2\ncolumns id radius x y rotation density\n";
  EXPECT_EQ(error_of(head + "0 0.5 1 1 0 1\n2 0.5 3 3 0 1\nend\n", "p.gmp"),
            "p.gmp:5: id 0 is not positive (ids start at 1)");
  EXPECT_EQ(error_of(head + "1 0.5 1 1 0 1\n-2 0.5 3 3 0 1\nend\n", "p.gmp"),
            "p.gmp:6: id -2 is not positive (ids start at 1)");
  // a subnormal radius: no mass, no time step
  EXPECT_EQ(error_of(head + "1 0.5 1 1 0 1\n2 2e-320 3 3 0 1\nend\n", "p.gmp"),
            "p.gmp:6: radius '2e-320' is subnormal (below 2.225e-308; particle id 2)");
  // a declared count far beyond the file: no allocation for it, a truncation error
  std::string big =
      "granmod-packing 1\ncell 5 0 0 5\nparticles 200000000\ncolumns id radius x y "
      "rotation density\n1 0.5 1 1 0 1\nend\n";
  EXPECT_EQ(error_of(big, "p.gmp"),
            "p.gmp:6: particle row has 1 columns, expected 6 (fewer rows than declared: truncated "
            "file?)");
  EXPECT_EQ(error_of("title\n\n200000000 atoms\n1 atom types\n\n0 5 xlo xhi\n0 5 ylo yhi\n-0.5 "
                     "0.5 zlo zhi\n\nAtoms # sphere\n\n1 1 1 1 1 1 0\n"),
            "p.data:12: Atoms: file ends after 1 of 200000000 declared atoms (truncated file?)");
}

TEST(BadInput, QuotedTextIsEscapedAndShort) {
  const std::string head =
      "granmod-packing 1\ncell 5 0 0 5\nparticles 1\ncolumns id radius x y rotation density\n";
  const std::string msg = error_of(head + "1 0.5 1 \x1b[31m 0 1\nend\n", "p.gmp");
  EXPECT_EQ(msg, "p.gmp:5: value '\\x1b[31m' is not a number");
  const std::string huge(5000, '7');
  const std::string long_msg = error_of(head + "1 0.5 1 " + huge + "x 0 1\nend\n", "p.gmp");
  EXPECT_LT(long_msg.size(), 120u) << long_msg;
  EXPECT_NE(long_msg.find("..."), std::string::npos) << long_msg;
  EXPECT_EQ(error_of("title\n\n3 atoms\n1 atom types\n\n0 5 xlo xhi\n0 5 ylo yhi\n-0.5 0.5 zlo "
                     "zhi\n\x07"
                     "bell " +
                     huge + "\n"),
            "p.data:9: header: unrecognised line '\\x07bell " + huge.substr(0, 54) + "...'");
}

TEST(BadInput, MissingFile) {
  try {
    read_packing_file("/nonexistent/dir/p.data");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "/nonexistent/dir/p.data: cannot open (No such file or directory)");
  }
}

}  // namespace
}  // namespace granmod::io
