#include <gtest/gtest.h>

#include <cstring>

#include "mesopart/core/error.hpp"
#include "mesopart/io/vtk_polydata.hpp"
#include "scratch_dir.hpp"

using namespace mesopart;
using mesopart::testing_io::ScratchDir;

namespace {

/// The bytes of the appended block at `offset` (after the '_' marker): a UInt64 length, then
/// the data, as VTK's reader takes them.
std::vector<unsigned char> block_at(const std::string& doc, std::size_t offset) {
  const std::size_t start = doc.find("encoding=\"raw\">") ;
  const std::size_t data = doc.find('_', start) + 1 + offset;
  std::uint64_t n = 0;
  std::memcpy(&n, doc.data() + data, sizeof n);
  return {doc.begin() + static_cast<std::ptrdiff_t>(data + sizeof n),
          doc.begin() + static_cast<std::ptrdiff_t>(data + sizeof n + n)};
}

std::size_t offset_of(const std::string& doc, const std::string& name) {
  const std::size_t at = doc.find("Name=\"" + name + "\"");
  const std::size_t off = doc.find("offset=\"", at) + 8;
  return std::stoul(doc.substr(off));
}

}  // namespace

TEST(VtkPolyData, ArraysGoIntoTheAppendedBlockAtTheirOffsets) {
  VtkPolyData d;
  d.vertices = true;
  d.points = {{1, 2, 3}, {-4, 5.5, 6}};
  d.point_data.push_back(VtkArray::of("radius", std::vector<double>{0.5, 0.25}));
  d.point_data.push_back(VtkArray::of("id", std::vector<std::int64_t>{7, 9}));
  const std::string doc = vtp_document(d);
  EXPECT_NE(doc.find("NumberOfPoints=\"2\" NumberOfVerts=\"2\" NumberOfLines=\"0\""),
            std::string::npos);
  const auto r = block_at(doc, offset_of(doc, "radius"));
  ASSERT_EQ(r.size(), 16u);
  double radius[2];
  std::memcpy(radius, r.data(), 16);
  EXPECT_EQ(radius[0], 0.5);
  EXPECT_EQ(radius[1], 0.25);
  const auto p = block_at(doc, offset_of(doc, "Points"));
  ASSERT_EQ(p.size(), 48u);
  double xyz[6];
  std::memcpy(xyz, p.data(), 48);
  EXPECT_EQ(xyz[3], -4.0);
  EXPECT_EQ(xyz[4], 5.5);
  // One vertex per point: connectivity 0 1, offsets 1 2 (the Verts' arrays, found after
  // "<Verts>").
  const std::size_t verts = doc.find("<Verts>");
  const std::size_t conn = doc.find("offset=\"", doc.find("connectivity", verts)) + 8;
  const auto c = block_at(doc, std::stoul(doc.substr(conn)));
  std::int64_t ids[2];
  ASSERT_EQ(c.size(), 16u);
  std::memcpy(ids, c.data(), 16);
  EXPECT_EQ(ids[0], 0);
  EXPECT_EQ(ids[1], 1);
}

TEST(VtkPolyData, AnArrayOfTheWrongLengthIsABug) {
  VtkPolyData d;
  d.points = {{0, 0, 0}};
  d.point_data.push_back(VtkArray::of("radius", std::vector<double>{1, 2}));
  EXPECT_THROW(vtp_document(d), Error);
}

TEST(VtkPolyData, PvdRoundTripAndForeignFiles) {
  ScratchDir dir;
  const std::vector<PvdEntry> entries = {{0.0, 0, "run/run_0.vtp"},
                                         {0.125, 500, "run/run_500.vtp"}};
  const std::string path = dir.write("run.pvd", pvd_document(entries));
  const std::vector<PvdEntry> back = read_pvd(path);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[1].time, 0.125);
  EXPECT_EQ(back[1].step, 500u);
  EXPECT_EQ(back[1].file, "run/run_500.vtp");
  EXPECT_TRUE(read_pvd(dir.file("absent.pvd")).empty());
  EXPECT_THROW(read_pvd(dir.write("other.pvd", "step,time\n0,0\n")), Error);
}
