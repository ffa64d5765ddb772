// Cross-check against LAMMPS (29 Sep 2021): one force evaluation of a stored 1000-particle
// soft-sphere configuration for three pair laws, compared with LAMMPS `run 0` numbers kept in
// this folder (LAMMPS is not needed to run the test; make_lammps_reference.sh regenerates them,
// README.md lists the commands). Checked: total pair energy, the virial tensor W = sum over
// pairs r_ij (x) f_ij (LAMMPS gives p_ab = W_ab / V), thermo()'s pressure, and every force, each
// with the full and with the half neighbour list.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "mesopart/integrators/velocity_verlet.hpp"
#include "mesopart/interactions/kernels/inverse_power.hpp"
#include "mesopart/interactions/kernels/lennard_jones.hpp"
#include "mesopart/interactions/pair_interaction.hpp"
#include "mesopart/simulation/simulation.hpp"

using namespace mesopart;

namespace {

const std::string kDir = std::string(MESOPART_SOURCE_DIR) + "/tests/regression/";

// Tolerances. LAMMPS and an independent numpy evaluation agree to 1e-14 relative (energy,
// virial) and 8e-13 absolute (forces up to |f| = 88); ours are looser only by a safety factor.
constexpr double kEnergyRelTol = 1e-12;
constexpr double kVirialRelTol = 1e-12;  ///< relative to max(|W_ab|, |tr W| / 3)
constexpr double kForceAbsTol = 1e-11;

struct Configuration {
  Vec3 lengths;
  std::vector<std::int64_t> id;
  std::vector<Vec3> x;
};

// soft_spheres_1000.xyz: N, a Lattice="Lx 0 0 0 Ly 0 0 0 Lz" line, then "id species x y z".
Configuration read_configuration(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  Configuration c;
  std::size_t n = 0;
  std::string line;
  std::getline(in, line);
  n = std::stoul(line);
  std::getline(in, line);
  const auto lat = line.find("Lattice=\"");
  if (lat == std::string::npos) throw std::runtime_error("no Lattice in " + path);
  std::istringstream lattice(line.substr(lat + 9));
  double m[9];
  for (double& v : m) lattice >> v;
  c.lengths = {m[0], m[4], m[8]};
  for (std::size_t k = 0; k < n; ++k) {
    std::int64_t id;
    std::string species;
    Vec3 x;
    if (!(in >> id >> species >> x.x >> x.y >> x.z)) throw std::runtime_error("short " + path);
    c.id.push_back(id);
    c.x.push_back(x);
  }
  return c;
}

// lammps_<case>_summary.txt: "# comment" lines, then "key value" lines.
std::map<std::string, double> read_summary(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::map<std::string, double> values;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::string key, value;
    fields >> key >> value;
    if (key != "case") values[key] = std::stod(value);
  }
  return values;
}

struct DumpRow {
  Vec3 x, f;
};

// lammps_<case>_forces.txt: a LAMMPS dump (9 header lines), rows "id x y z fx fy fz" by id.
std::map<std::int64_t, DumpRow> read_forces(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::string line;
  for (int k = 0; k < 9; ++k) std::getline(in, line);
  std::map<std::int64_t, DumpRow> rows;
  std::int64_t id;
  DumpRow r;
  while (in >> id >> r.x.x >> r.x.y >> r.x.z >> r.f.x >> r.f.y >> r.f.z) rows[id] = r;
  return rows;
}

struct CrossCheckCase {
  std::string name;  ///< ipl50, ipl12, lj: file names lammps_<name>_*.txt
  std::function<std::unique_ptr<Interaction>()> make;
  NeighborStorage storage;
};

std::string label(const CrossCheckCase& c) {
  return c.name + (c.storage == NeighborStorage::full ? "_full" : "_half");
}
std::string case_label(const testing::TestParamInfo<CrossCheckCase>& info) {
  return label(info.param);
}
// gtest prints a failing case's parameter with this (instead of its bytes).
void PrintTo(const CrossCheckCase& c, std::ostream* os) {
  *os << label(c);
}

std::unique_ptr<Interaction> inverse_power(double n) {
  // The LAMMPS side: pair_style mie/cut, gamma_R = n, gamma_A = 0, pair_modify shift yes.
  return std::make_unique<PairInteraction<InversePower>>(
      PairTable<InversePower::Params>(1, InversePower::make(1.0, 1.0, n, 1.5, true)));
}

std::unique_ptr<Interaction> lennard_jones() {
  // The LAMMPS side: pair_style lj/cut 2.5, pair_modify shift yes.
  return std::make_unique<PairInteraction<LennardJones>>(
      PairTable<LennardJones::Params>(1, LennardJones::make(1.0, 1.0, 2.5, true)));
}

class LammpsCrossCheck : public testing::TestWithParam<CrossCheckCase> {};

TEST_P(LammpsCrossCheck, EnergyVirialAndForcesMatchLammpsRun0) {
  const CrossCheckCase& c = GetParam();
  const Configuration config = read_configuration(kDir + "soft_spheres_1000.xyz");
  const auto ref = read_summary(kDir + "lammps_" + c.name + "_summary.txt");
  const auto ref_forces = read_forces(kDir + "lammps_" + c.name + "_forces.txt");
  ASSERT_EQ(config.x.size(), 1000u);
  ASSERT_EQ(ref_forces.size(), config.x.size());
  ASSERT_EQ(ref.at("natoms"), 1000.0);

  System system;
  system.box = Box({0, 0, 0}, config.lengths);
  system.species.add({"A", 1.0, 0.5});
  for (std::size_t k = 0; k < config.x.size(); ++k) {
    // Both sides read the same decimal strings, so the doubles are identical.
    ASSERT_EQ(ref_forces.at(config.id[k]).x, config.x[k]) << "id " << config.id[k];
    system.particles.add(config.x[k], {0, 0, 0}, 1.0, 0.5, 0, config.id[k]);
  }
  const double volume = system.box.volume();
  ASSERT_NEAR(volume, ref.at("volume"), 1e-12 * volume);

  Simulation sim(std::move(system));
  sim.neighbor_list().set_storage(c.storage);
  sim.add_interaction(c.make());
  sim.set_integrator(std::make_unique<VelocityVerlet>());
  sim.setup();
  sim.compute_forces({true, true});
  const ForceTally& tally = sim.last_tally();

  const double ref_energy = ref.at("energy");
  EXPECT_NEAR(tally.energy, ref_energy, kEnergyRelTol * std::abs(ref_energy));

  // LAMMPS: p_ab = W_ab / V (lj units, nktv2p = 1), vector order xx yy zz xy xz yz.
  const char* names[3][3] = {{"pxx", "pxy", "pxz"}, {"pxy", "pyy", "pyz"}, {"pxz", "pyz", "pzz"}};
  const double trace_scale = std::abs(ref.at("pressure")) * volume;  // |tr W| / 3
  double worst_virial = 0.0;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) {
      const double want = ref.at(names[a][b]) * volume;
      const double scale = std::max(std::abs(want), trace_scale);
      EXPECT_NEAR(tally.virial(a, b), want, kVirialRelTol * scale) << names[a][b];
      worst_virial = std::max(worst_virial, std::abs(tally.virial(a, b) - want) / scale);
    }
  // thermo(): with all velocities zero the pressure is the virial part alone.
  const ThermoSample thermo = sim.thermo();
  EXPECT_NEAR(thermo.pressure, ref.at("pressure"), kVirialRelTol * std::abs(ref.at("pressure")));
  EXPECT_NEAR(thermo.potential_energy, ref_energy, kEnergyRelTol * std::abs(ref_energy));

  // Forces by tag: setup() sorts the particles spatially, so array order is not file order.
  const ParticleData& p = sim.system().particles;
  ASSERT_EQ(p.n_local(), config.x.size());
  double worst_force = 0.0, largest_force = 0.0;
  int bad = 0;
  for (std::size_t i = 0; i < p.n_local(); ++i) {
    const Vec3 want = ref_forces.at(p.tag[i]).f;
    for (int d = 0; d < 3; ++d) {
      const double err = std::abs(p.f[i][d] - want[d]);
      worst_force = std::max(worst_force, err);
      largest_force = std::max(largest_force, std::abs(want[d]));
      if (err > kForceAbsTol && bad++ < 5)
        ADD_FAILURE() << "tag " << p.tag[i] << " f"
                      << "xyz"[d] << " = " << p.f[i][d] << ", LAMMPS " << want[d];
    }
  }
  EXPECT_EQ(bad, 0) << "force components off by more than " << kForceAbsTol;
  RecordProperty("energy_rel_diff", std::to_string(std::abs(tally.energy / ref_energy - 1)));
  RecordProperty("virial_rel_diff", std::to_string(worst_virial));
  RecordProperty("force_abs_diff", std::to_string(worst_force));
  std::printf(
      "  %s: energy %.17g (rel diff %.2e), virial rel diff %.2e, force abs diff %.2e "
      "(largest |f| %.3g)\n",
      label(c).c_str(), tally.energy, std::abs(tally.energy / ref_energy - 1), worst_virial,
      worst_force, largest_force);
}

INSTANTIATE_TEST_SUITE_P(
    SoftSpheres1000, LammpsCrossCheck,
    testing::Values(
        CrossCheckCase{"ipl50", [] { return inverse_power(50); }, NeighborStorage::full},
        CrossCheckCase{"ipl50", [] { return inverse_power(50); }, NeighborStorage::half},
        CrossCheckCase{"ipl12", [] { return inverse_power(12); }, NeighborStorage::full},
        CrossCheckCase{"ipl12", [] { return inverse_power(12); }, NeighborStorage::half},
        CrossCheckCase{"lj", lennard_jones, NeighborStorage::full},
        CrossCheckCase{"lj", lennard_jones, NeighborStorage::half}),
    case_label);

}  // namespace
