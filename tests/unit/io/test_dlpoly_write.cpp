#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "mesopart/core/error.hpp"
#include "mesopart/io/dlpoly_config.hpp"
#include "mesopart/io/dlpoly_write.hpp"
#include "scratch_dir.hpp"

using namespace mesopart;
using mesopart::testing_io::ScratchDir;

namespace {

/// Two species, three particles stored out of tag order, a box not centred on the origin.
System slab_system() {
  System s;
  s.box = Box({0, 0, 0}, {4, 2, 10}, {true, true, false});
  s.species.add({"grain", 2, 0.5});
  s.species.add({"Fe", 1, 0.25});
  s.step = 30;
  s.time = 0.3;
  s.dt = 0.01;
  s.particles.add({1, 1.5, 9}, {0.5, -1, 0}, 2, 0.5, 0, 7);
  s.particles.add({3.5, 0.25, 0.5}, {0, 0, 2}, 1, 0.25, 1, 2);
  s.particles.add({0.5, 0.5, 5}, {1e-5, 0, 0}, 2, 0.5, 0, 4);
  s.particles.f[0] = {1, 2, 3};
  return s;
}

}  // namespace

TEST(DlpolyWrite, ConfigText) {
  const System s = slab_system();
  std::ostringstream out;
  write_dlpoly_config(out, s, dlpoly_names(s, false), 2, "title");
  // Tag order (2, 4, 7), positions minus the centre (2, 1, 5), imcon 6 for the slab; "grain"
  // is not an element, so it gets the first free one (H; Fe is taken).
  EXPECT_EQ(out.str(),
            "title\n"
            "         2         6         3\n"
            "                   4                   0                   0\n"
            "                   0                   2                   0\n"
            "                   0                   0                  10\n"
            "Fe               3\n"
            "                 1.5               -0.75                -4.5\n"
            "                   0                   0                   2\n"
            "                   0                   0                   0\n"
            "H                5\n"
            "                -1.5                -0.5                   0\n"
            "               1e-05                   0                   0\n"
            "                   0                   0                   0\n"
            "H                8\n"
            "                  -1                 0.5                   4\n"
            "                 0.5                  -1                   0\n"
            "                   1                   2                   3\n");
}

TEST(DlpolyWrite, ConfigReadsBackShiftedByTheCentre) {
  ScratchDir dir;
  System s = slab_system();
  s.box = Box({-1, 2, 3}, {3, 4, 13}, {true, true, true});
  s.particles.x[0] = {0.1234567890123456789, 3.999999999999, 12.5};
  s.particles.x[1] = {-1, 2, 3};
  s.particles.x[2] = {2.9999999999999996, 2.5, 7};
  std::ofstream(dir.file("REVCON")) << [&] {
    std::ostringstream o;
    write_dlpoly_config(o, s, dlpoly_names(s, true), 1, "t");
    return o.str();
  }();
  bool has_cell = false;
  const Frame f = read_dlpoly_config(dir.file("REVCON"), has_cell);
  ASSERT_TRUE(has_cell);
  ASSERT_EQ(f.x.size(), 3u);
  EXPECT_EQ(f.box.lengths(), s.box.lengths());
  EXPECT_TRUE(f.box.periodic(2));
  const Vec3 centre{1, 3, 8};
  // Records in tag order: tags 2, 4, 7 are particles 1, 2, 0.
  const std::size_t stored[3] = {1, 2, 0};
  for (std::size_t k = 0; k < 3; ++k) {
    const std::size_t i = stored[k];
    EXPECT_EQ(f.id[k], s.particles.tag[i]);
    EXPECT_EQ(f.species[k], s.species[s.particles.species[i]].name);
    EXPECT_EQ(f.x[k], s.particles.x[i] - centre) << k;
    EXPECT_EQ(f.v[k], s.particles.v[i]);
  }
}

TEST(DlpolyWrite, SlabReadsBackPeriodicOnXAndYOnly) {
  ScratchDir dir;
  const System s = slab_system();
  std::ostringstream o;
  write_dlpoly_config(o, s, dlpoly_names(s, false), 0, "slab");
  std::ofstream(dir.file("CONFIG")) << o.str();
  bool has_cell = false;
  const Frame f = read_dlpoly_config(dir.file("CONFIG"), has_cell);
  EXPECT_TRUE(f.box.periodic(0) && f.box.periodic(1));
  EXPECT_FALSE(f.box.periodic(2));
  EXPECT_FALSE(f.has_velocity);
}

TEST(DlpolyWrite, HistoryFramesAppendToTheClassicHeader) {
  System s = slab_system();
  s.box = Box({0, 0, 0}, {4, 2, 10}, {false, false, false});
  const DlpolyNames names = dlpoly_names(s, true);
  std::ostringstream out;
  write_dlpoly_history_header(out, s, 0, "h");
  write_dlpoly_history_frame(out, s, names, 0);
  s.step = 40;
  write_dlpoly_history_frame(out, s, names, 0);
  // imcon 0: no cell records; one "name index mass charge" and one position record per atom.
  const std::string head =
      "h\n"
      "         0         0         3\n"
      "timestep        30         3         0         0 0.01 0.3\n"
      "Fe               3 1 0\n"
      "                 1.5               -0.75                -4.5\n"
      "grain            5 2 0\n";
  EXPECT_EQ(out.str().substr(0, head.size()), head);
  EXPECT_NE(out.str().find("timestep        40         3"), std::string::npos);
  EXPECT_NE(out.str().find("grain            8 2 0\n"), std::string::npos);
}

TEST(DlpolyWrite, BoxesWithoutADlpolyCellAndLongNamesAreRefused) {
  System s = slab_system();
  s.box = Box({0, 0, 0}, {4, 2, 10}, {false, false, true});
  EXPECT_THROW(dlpoly_imcon(s.box), Error);
  s.species[0].name = "grain_bed";  // 9 characters
  EXPECT_THROW(dlpoly_names(s, true), Error);
  EXPECT_NO_THROW(dlpoly_names(s, false));
}
