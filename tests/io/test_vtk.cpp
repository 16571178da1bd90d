// VTK PolyData output parsed back: array lengths, wrapped points, ghost points for contacts
// across the periodic boundary (every line as long as its contact), cell outline; .pvd/.series.
#include <cmath>
#include <map>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "granmod/core/error.hpp"
#include "granmod/io/text_reader.hpp"
#include "granmod/io/time_series.hpp"
#include "granmod/io/vtk.hpp"
#include "io_test_helpers.hpp"

namespace granmod::io {
namespace {

using test_support::ScratchDir;
using test_support::slurp;

// The numbers of the DataArray with the given Name (first occurrence).
std::vector<double> data_array(const std::string& xml, const std::string& name) {
  const std::size_t at = xml.find("Name=\"" + name + "\"");
  if (at == std::string::npos) return {};
  const std::size_t start = xml.find('>', at) + 1;
  const std::size_t end = xml.find("</DataArray>", start);
  std::vector<double> out;
  for (std::string_view f : split_fields(std::string_view(xml).substr(start, end - start))) {
    out.push_back(*parse_double(f));
  }
  return out;
}

std::size_t attribute(const std::string& xml, const std::string& name) {
  const std::size_t at = xml.find(name + "=\"");
  return static_cast<std::size_t>(*parse_int(std::string_view(xml).substr(
      at + name.size() + 2, xml.find('"', at + name.size() + 2) - at - name.size() - 2)));
}

// Two disks touching across the x boundary, one pair inside, and a particle outside the box.
packing::Packing boundary_packing() {
  packing::Packing p;
  p.cell = core::Cell(core::Mat2{10.0, 2.0, 0.0, 8.0});
  p.particles.push_back(1, 0.4, 0.3, 0.5);  // touches 2 through the left boundary
  p.particles.push_back(2, 0.45, 9.9, 0.5);
  p.particles.push_back(3, 0.5, 15.0, 4.0);  // outside: wraps to x = 5
  p.particles.push_back(4, 0.5, 5.9, 4.0);   // touches 3 inside the cell
  return p;
}

TEST(Vtk, ParticlesAreWrappedVerticesWithFields) {
  ScratchDir dir;
  const packing::Packing p = boundary_packing();
  write_particles_vtp(dir / "p.vtp", p,
                      {Column::real("speed", {1, 2, 3, 4}),
                       Column::real("velocity", std::vector<double>(12, 0.5), 3),
                       Column::integer("flag", {0, 1, 0, 1})});
  const std::string xml = slurp(dir / "p.vtp");
  EXPECT_EQ(attribute(xml, "NumberOfPoints"), 4u);
  EXPECT_EQ(attribute(xml, "NumberOfVerts"), 4u);
  EXPECT_EQ(data_array(xml, "radius"), (std::vector<double>{0.4, 0.45, 0.5, 0.5}));
  EXPECT_EQ(data_array(xml, "id"), (std::vector<double>{1, 2, 3, 4}));
  EXPECT_EQ(data_array(xml, "velocity").size(), 12u);
  EXPECT_EQ(data_array(xml, "flag").size(), 4u);
  const auto pts = data_array(xml, "Points");
  ASSERT_EQ(pts.size(), 12u);
  EXPECT_DOUBLE_EQ(pts[6], 5.0);  // particle 3 wrapped into the cell
  EXPECT_EQ(data_array(xml, "offsets"), (std::vector<double>{1, 2, 3, 4}));
  EXPECT_THROW(write_particles_vtp(dir / "bad.vtp", p, {Column::real("short", {1, 2})}),
               InputError);
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.vtp"));
}

TEST(Vtk, ContactsAcrossTheBoundaryGoToGhostPoints) {
  ScratchDir dir;
  const packing::Packing p = boundary_packing();
  const packing::ContactNetwork net = packing::find_contacts(p);
  ASSERT_EQ(net.size(), 2u);
  write_contacts_vtp(dir / "c.vtp", p, net, {Column::real("length", net.length)});
  const std::string xml = slurp(dir / "c.vtp");
  EXPECT_EQ(attribute(xml, "NumberOfPoints"), 5u);  // 4 particles + 1 ghost
  EXPECT_EQ(attribute(xml, "NumberOfLines"), 2u);
  const auto pts = data_array(xml, "Points");
  const auto conn = data_array(xml, "connectivity");
  ASSERT_EQ(conn.size(), 4u);
  EXPECT_EQ(data_array(xml, "offsets"), (std::vector<double>{2, 4}));
  EXPECT_EQ(data_array(xml, "ghost"), (std::vector<double>{0, 0, 0, 0, 1}));
  EXPECT_EQ(data_array(xml, "radius").size(), 5u);
  for (std::size_t c = 0; c < 2; ++c) {
    const auto a = static_cast<std::size_t>(conn[2 * c]),
               b = static_cast<std::size_t>(conn[2 * c + 1]);
    const double len = std::hypot(pts[3 * b] - pts[3 * a], pts[3 * b + 1] - pts[3 * a + 1]);
    EXPECT_NEAR(len, net.length[c], 1e-12);  // never across the box
  }
}

TEST(Vtk, CellOutlineIsOnePolygon) {
  ScratchDir dir;
  write_cell_vtp(dir / "cell.vtp", core::Cell(core::Mat2{10.0, 2.0, 0.5, 8.0}));
  const std::string xml = slurp(dir / "cell.vtp");
  EXPECT_EQ(attribute(xml, "NumberOfPolys"), 1u);
  EXPECT_EQ(data_array(xml, "Points"),
            (std::vector<double>{0, 0, 0, 10, 0.5, 0, 12, 8.5, 0, 2, 8, 0}));
  EXPECT_EQ(data_array(xml, "connectivity"), (std::vector<double>{0, 1, 2, 3}));
}

// A note goes into an XML comment after the declaration; the "--" of a command line, which an
// XML comment cannot hold, is written "- -", so the file stays well-formed XML.
TEST(Vtk, NoteIsAWellFormedXmlComment) {
  ScratchDir dir;
  write_cell_vtp(dir / "cell.vtp", core::Cell(core::Mat2{10.0, 0.0, 0.0, 8.0}),
                 "granmod 1.0\ngranmod info p.data --vtk out ---");
  const std::string xml = slurp(dir / "cell.vtp");
  const std::size_t open = xml.find("<!-- "), close = xml.find(" -->");
  ASSERT_NE(open, std::string::npos);
  ASSERT_NE(close, std::string::npos);
  EXPECT_LT(xml.find("?>"), open);
  EXPECT_LT(close, xml.find("<VTKFile"));
  const std::string text = xml.substr(open + 5, close - open - 5);
  EXPECT_EQ(text.find("--"), std::string::npos) << text;
  EXPECT_NE(text.find("granmod info p.data - -vtk out"), std::string::npos) << text;
  EXPECT_EQ(xml_comment(""), "");
  // "-->" cannot close it early; UTF-8 stays, invalid bytes and control characters become '?'
  EXPECT_EQ(xml_comment("a-->b caf\xc3\xa9 \xe9t\xc3 \x1b[K\tx\ny"),
            "<!-- a- ->b caf\xc3\xa9 ?t? ?[K\tx\ny -->\n");
  EXPECT_EQ(data_array(xml, "connectivity"), (std::vector<double>{0, 1, 2, 3}));
}

TEST(Vtk, TimeSeriesIndexFiles) {
  ScratchDir dir;
  const std::vector<TimeSeriesEntry> entries = {{0.0, "f_0.vtp"}, {0.125, "f_1.vtp"}};
  write_series(dir / "t.vtp.series", entries);
  const auto j = nlohmann::json::parse(slurp(dir / "t.vtp.series"));
  EXPECT_EQ(j["file-series-version"], "1.0");
  ASSERT_EQ(j["files"].size(), 2u);
  EXPECT_EQ(j["files"][1]["name"], "f_1.vtp");
  EXPECT_EQ(j["files"][1]["time"].get<double>(), 0.125);
  write_pvd(dir / "t.pvd", entries);
  const std::string pvd = slurp(dir / "t.pvd");
  EXPECT_NE(pvd.find("type=\"Collection\""), std::string::npos);
  EXPECT_NE(pvd.find("<DataSet timestep=\"0.125\" group=\"\" part=\"0\" file=\"f_1.vtp\"/>"),
            std::string::npos);
  EXPECT_EQ(pvd.find("<!--"), std::string::npos);  // no note, no comment
  write_pvd(dir / "n.pvd", entries, "granmod run --every 10");
  EXPECT_EQ(slurp(dir / "n.pvd").substr(0, 60),
            "<?xml version=\"1.0\"?>\n<!-- granmod run - -every 10 -->\n<VTKF");
}

TEST(Vtk, TimeSeriesIndexFilesReadBack) {
  ScratchDir dir;
  const std::vector<TimeSeriesEntry> entries = {{0.0, "f_0.vtp"}, {0.1 + 0.2, "f_1.vtp"}};
  write_pvd(dir / "t.pvd", entries, "note");
  write_series(dir / "t.series", entries);
  for (const char* name : {"t.pvd", "t.series"}) {
    const std::vector<TimeSeriesEntry> back = read_time_series(dir / name);
    ASSERT_EQ(back.size(), 2u) << name;
    EXPECT_EQ(back[1].file, "f_1.vtp");
    EXPECT_EQ(back[1].time, 0.1 + 0.2);  // exactly: the shortest round-trip digits
  }
  test_support::spit(dir / "x.pvd", "<?xml version=\"1.0\"?>\n<PolyData/>\n");
  EXPECT_THROW(read_time_series(dir / "x.pvd"), InputError);
  test_support::spit(dir / "x.series", "{\"files\": 3}");
  EXPECT_THROW(read_time_series(dir / "x.series"), InputError);
}

}  // namespace
}  // namespace granmod::io
