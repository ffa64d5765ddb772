#include <gtest/gtest.h>

#include <sstream>

#include "mesopart/io/lammps_dump.hpp"

using namespace mesopart;

TEST(LammpsDump, TwoParticleFrameText) {
  System s;
  s.box = Box({-1, 0, 0.5}, {4, 2.5, 8}, {true, true, false});
  s.species.add({"small", 1, 0.25});
  s.species.add({"large", 8, 0.5});
  s.step = 1500;
  s.particles.add({0.5, 1.25, 3}, {0.1, 0, -2.5}, 1, 0.25, 0, 0);
  s.particles.add({-0.75, 2, 7.125}, {1e-5, 3, 0}, 8, 0.5, 1, 41);
  s.particles.image[1] = {-1, 2, 0};
  s.particles.add_ghost(0, {1, 0, 0}, s.box);  // ghosts are not written
  std::ostringstream out;
  write_lammps_dump_frame(out, s);
  EXPECT_EQ(out.str(),
            "ITEM: TIMESTEP\n"
            "1500\n"
            "ITEM: NUMBER OF ATOMS\n"
            "2\n"
            "ITEM: BOX BOUNDS pp pp ff\n"
            "-1 4\n"
            "0 2.5\n"
            "0.5 8\n"
            "ITEM: ATOMS id type x y z vx vy vz ix iy iz radius mass\n"
            "1 1 0.5 1.25 3 0.1 0 -2.5 0 0 0 0.25 1\n"
            "42 2 -0.75 2 7.125 1e-05 3 0 -1 2 0 0.5 8\n");
}

TEST(LammpsDump, FramesAppend) {
  System s;
  s.species.add({"a", 1, 0.5});
  s.particles.add({0.5, 0.5, 0.5}, {}, 1, 0.5, 0, 0);
  std::ostringstream out;
  write_lammps_dump_frame(out, s);
  s.step = 10;
  write_lammps_dump_frame(out, s);
  const std::string text = out.str();
  EXPECT_EQ(text.find("ITEM: TIMESTEP\n10\n"), text.size() / 2);
}

TEST(LammpsDump, OmegaAndBodyQuaternionUseLammpsColumnNames) {
  System s;
  s.box = Box({0, 0, 0}, {4, 4, 4}, {true, true, true});
  s.species.add({"grain", 1, 0.5});
  s.particles.add({1, 1, 1}, {}, 1, 0.5, 0, 0);
  s.particles.omega[0] = {0.5, -1, 2};
  std::ostringstream spin;
  write_lammps_dump_frame(spin, s, true);
  EXPECT_NE(spin.str().find("ITEM: ATOMS id type x y z vx vy vz ix iy iz radius mass omegax "
                            "omegay omegaz\n1 1 1 1 1 0 0 0 0 0 0 0.5 1 0.5 -1 2\n"),
            std::string::npos)
      << spin.str();
  std::ostringstream plain;
  write_lammps_dump_frame(plain, s);  // no bodies, not asked: unchanged layout
  EXPECT_NE(plain.str().find("radius mass\n1 1 1 1 1 0 0 0 0 0 0 0.5 1\n"), std::string::npos);

  // A rigid body member: its body's quaternion, scalar first as LAMMPS writes quatw first.
  s.particles.add({2, 2, 2}, {}, 1, 0.5, 0, 1);
  s.particles.body = {0, -1};
  s.bodies.com = {{1, 1, 1}};
  s.bodies.orientation = {Quat{0.5, 0.5, -0.5, 0.5}};
  std::ostringstream body;
  write_lammps_dump_frame(body, s);
  EXPECT_NE(body.str().find("omegax omegay omegaz quatw quati quatj quatk\n"
                            "1 1 1 1 1 0 0 0 0 0 0 0.5 1 0.5 -1 2 0.5 0.5 -0.5 0.5\n"
                            "2 1 2 2 2 0 0 0 0 0 0 0.5 1 0 0 0 1 0 0 0\n"),
            std::string::npos)
      << body.str();
}
