// Poured packings, a small and fast version of validation/dem_pour: spheres inserted at random
// (packing fraction 0.25) settle under gravity onto a frozen hexagonal sheet, once without
// friction and once with mu = 0.5 (Hertz-Mindlin, e = 0.3). Frictionless spheres settle into
// random close packing, phi ~ 0.636-0.640 with <Z> -> 6 on the force-bearing grains (isostatic);
// friction holds the bed looser and less coordinated (Silbert et al., PRE 65, 031304 (2002):
// about 0.59 and 4.6 at mu = 0.5, for their protocol). The bulk is measured in a slab away from
// the substrate and the free surface; rattlers are grains with fewer than 3 (frictionless:
// under gravity three supports hold a grain, so d + 1 = 4 would peel the stable surface layer
// and cascade into the bulk) or 2 (frictional) contacts, removed iteratively, the substrate
// counting as support (and never a rattler itself). Measured: frictionless phi = 0.6406,
// <Z> = 6.09, no rattlers; mu = 0.5: 0.5876, 4.70.
//
// Reduced units: r = 0.5, m = 1, g = 1; E = 2.4e6 keeps the largest overlap under the bed's
// weight below 1e-3 r. 320 grains in a 6 x 6 periodic base make a bed ~8 diameters tall.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "mesopart/analysis/coordination.hpp"
#include "mesopart/analysis/packing.hpp"
#include "mesopart/integrators/nve_sphere.hpp"
#include "mesopart/interactions/granular/granular_pair.hpp"
#include "mesopart/interactions/gravity.hpp"
#include "mesopart/particles/insertion.hpp"
#include "mesopart/particles/substrate.hpp"
#include "mesopart/simulation/simulation.hpp"

using namespace mesopart;

namespace {

struct Bed {
  double phi = 0, z_all = 0, z_force_bearing = 0, kinetic = 0;
  std::size_t counted = 0;
};

Bed pour(double mu) {
  const double radius = 0.5, mass = 1.0, length = 6.0, height = 20.0;
  System s;
  s.box = Box({0, 0, -radius}, {length, length, height}, {true, true, false});
  s.species.add({"grain", mass, radius});
  Species base{"base", mass, radius};
  base.frozen = true;
  s.species.add(base);
  s.seed = 17;
  SheetOptions sheet;
  sheet.radius = radius;
  sheet.mass = mass;
  sheet.species = 1;
  sheet.z = 0.0;
  add_substrate_sheet(s, sheet);
  InsertionOptions where;
  where.region = InsertionRegion{{0, 0, 1.5}, {length, length, height - 0.5}};
  insert_random(s, 320, RadiusDistribution::mono(radius), 0, ParticleMass::fixed(mass), s.seed,
                where);

  GranularMaterial m;
  m.young = 2.4e6;
  m.poisson = 0.3;
  m.restitution = 0.3;
  m.mu_s = mu;
  m.mu_k = mu;
  ContactSettings cs;
  cs.normal = NormalModel::hertz;
  cs.tangential = TangentialModel::mindlin;
  s.dt = 2.0e-4;  // 0.08 of the Rayleigh time (2.4e-3)
  Simulation sim(std::move(s));
  sim.add_interaction(std::make_unique<GranularPair>(cs, std::vector<GranularMaterial>{m, m},
                                                     std::vector<bool>{false, true}));
  sim.add_interaction(std::make_unique<Gravity>(Vec3{0, 0, -1.0}));
  sim.set_integrator(std::make_unique<NveSphere>());
  sim.neighbor_list().set_skin(0.2);
  sim.run(150'000);  // t = 30: the fall takes ~6, the last bounces die out by ~25

  const System& sys = sim.system();
  Bed bed;
  for (std::size_t i = 0; i < sys.particles.n_local(); ++i)
    if (sys.particles.species[i] == 0)
      bed.kinetic += 0.5 * sys.particles.mass[i] * norm2(sys.particles.v[i]);
  const std::pair<Vec3, Vec3> slab{{0, 0, 1.5}, {length, length, 5.5}};
  PackingOptions po;
  po.region = slab;
  po.count_species = {true, false};
  bed.phi = packing_fraction(sys.particles, sys.box, po);
  CoordinationOptions co;
  co.region = slab;
  co.count_species = {true, false};
  co.exclude_partner_species = {false, true};
  const CoordinationResult all = coordination(sys.particles, sys.box, co);
  co.exclude_partner_species = {false, false};
  co.never_rattler_species = {false, true};
  co.remove_rattlers = true;
  co.rattler_threshold = mu > 0 ? 2 : 3;
  const CoordinationResult held = coordination(sys.particles, sys.box, co);
  bed.z_all = all.mean;
  bed.z_force_bearing = held.mean;
  bed.counted = all.counted;
  fmt::print("pour mu = {}: phi = {:.4f}, <Z> = {:.3f}, without {} rattlers {:.3f} ({} grains in "
             "the slab), kinetic energy {:.3g}\n",
             mu, bed.phi, bed.z_all, held.rattlers, bed.z_force_bearing, bed.counted,
             bed.kinetic);
  return bed;
}

}  // namespace

// ~2 x 10 s.
TEST(DemPacking, FrictionlessIsRandomCloseFrictionalIsLooser) {
  const Bed smooth = pour(0.0);
  const Bed rough = pour(0.5);
  ASSERT_GT(smooth.counted, 100u);
  // Settled: the kinetic energy is far below one grain falling one diameter (m g d = 1).
  EXPECT_LT(smooth.kinetic, 1e-3);
  EXPECT_LT(rough.kinetic, 1e-3);
  // Random close packing, with the scatter of a ~150-grain slab (+-0.01).
  EXPECT_NEAR(smooth.phi, 0.638, 0.015);
  EXPECT_NEAR(smooth.z_force_bearing, 6.0, 0.3);
  // Friction: looser and less coordinated, by more than the scatter.
  EXPECT_LT(rough.phi, smooth.phi - 0.01);
  EXPECT_LT(rough.z_all, smooth.z_all - 0.5);
  EXPECT_GT(rough.phi, 0.55);
  EXPECT_GT(rough.z_force_bearing, 4.0);
}
