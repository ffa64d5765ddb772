#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "mesopart/core/error.hpp"
#include "mesopart/io/lammps_data.hpp"
#include "mesopart/io/lammps_data_write.hpp"
#include "scratch_dir.hpp"

using namespace mesopart;
using mesopart::testing_io::ScratchDir;

namespace {

System two_species() {
  System s;
  s.box = Box({-1, 0, 0.5}, {4, 2.5, 8}, {true, true, false});
  s.species.add({"small", 1, 0.25});
  s.species.add({"large", 8, 0.5});
  s.particles.add({-0.75, 2, 7.125}, {1e-5, 3, 0}, 8, 0.5, 1, 41);
  s.particles.add({0.5, 1.25, 3}, {0.1, 0, -2.5}, 1, 0.25, 0, 0);
  s.particles.image[0] = {-1, 2, 0};
  s.particles.omega[0] = {0, 0, 4};
  return s;
}

}  // namespace

TEST(LammpsDataWrite, AtomicText) {
  const System s = two_species();
  std::ostringstream out;
  write_lammps_data(out, s, "atomic", "title");
  EXPECT_EQ(out.str(),
            "title\n\n2 atoms\n2 atom types\n\n"
            "-1 4 xlo xhi\n0 2.5 ylo yhi\n0.5 8 zlo zhi\n\n"
            "Masses\n\n1 1 # small\n2 8 # large\n\n"
            "Atoms # atomic\n\n"
            "1 1 0.5 1.25 3 0 0 0\n"
            "42 2 -0.75 2 7.125 -1 2 0\n\n"
            "Velocities\n\n"
            "1 0.1 0 -2.5\n"
            "42 1e-05 3 0\n");
}

TEST(LammpsDataWrite, SphereReadsBack) {
  ScratchDir dir;
  const System s = two_species();
  std::ofstream(dir.file("out.data")) << [&] {
    std::ostringstream o;
    write_lammps_data(o, s, "sphere", "t");
    return o.str();
  }();
  const Frame f = read_lammps_data(dir.file("out.data"), s.species);
  ASSERT_EQ(f.x.size(), 2u);
  // Tag order: tag 0 (stored second) first.
  for (std::size_t k = 0; k < 2; ++k) {
    const std::size_t i = 1 - k;
    EXPECT_EQ(f.id[k], s.particles.tag[i]);
    EXPECT_EQ(f.species[k], s.species[s.particles.species[i]].name);
    EXPECT_EQ(f.x[k], s.particles.x[i]);
    EXPECT_EQ(f.image[k], s.particles.image[i]);
    EXPECT_EQ(f.v[k], s.particles.v[i]);
    EXPECT_EQ(f.omega[k], s.particles.omega[i]);
    EXPECT_EQ(f.radius[k], s.particles.radius[i]);
    EXPECT_NEAR(f.mass[k], s.particles.mass[i], 1e-15 * s.particles.mass[i]);
  }
}

TEST(LammpsDataWrite, AtomicRefusesTwoMassesInASpecies) {
  System s = two_species();
  s.particles.add({1, 1, 1}, {}, 2, 0.25, 0, 5);  // a "small" particle of mass 2, not 1
  std::ostringstream out;
  EXPECT_THROW(write_lammps_data(out, s, "atomic", ""), Error);
  EXPECT_NO_THROW(write_lammps_data(out, s, "sphere", ""));
}

TEST(LammpsData, MolecularAndFullStylesAsMdanalysisWritesThem) {
  ScratchDir dir;
  SpeciesTable species;
  species.add({"a", 1, 0.5});
  species.add({"b", 2, 0.5});
  const std::string head = "t\n\n2 atoms\n2 atom types\n\n0 5 xlo xhi\n0 5 ylo yhi\n0 5 zlo zhi\n\n"
                           "Masses\n\n1 1.000000\n2 2.000000\n\nAtoms\n\n";
  dir.write("mol.data", head + "1 0 2 1.000000 2.000000 3.000000\n2 0 1 4.5 0.5 0.25\n");
  const Frame m = read_lammps_data(dir.file("mol.data"), species, "molecular");
  EXPECT_EQ(m.species[0], "b");
  EXPECT_EQ(m.x[1], (Vec3{4.5, 0.5, 0.25}));
  EXPECT_EQ(m.mass[0], 2.0);
  // Without the style, 6 columns are charge or molecular: refused, naming the line.
  try {
    read_lammps_data(dir.file("mol.data"), species);
    FAIL() << "accepted";
  } catch (const Error& e) {
    EXPECT_NE(e.where().find("mol.data:17"), std::string::npos) << e.where();
    EXPECT_NE(e.hint().find("atom_style"), std::string::npos);
  }
  dir.write("full.data", head + "1 0 2 0.000000 1 2 3\n2 0 1 0.5 4.5 0.5 0.25\n");
  try {
    read_lammps_data(dir.file("full.data"), species, "full");
    FAIL() << "a charge was accepted";
  } catch (const Error& e) {
    EXPECT_NE(e.message().find("charge 0.5"), std::string::npos) << e.message();
  }
}
