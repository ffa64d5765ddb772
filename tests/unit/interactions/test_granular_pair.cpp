// GranularPair: sphere-sphere contact forces and torques against contact_force() for the
// hand-computed contact state (hooke, hertz, hkk; with and without friction; with spins),
// Newton III and angular momentum balance, the same across a periodic face, half vs full
// list, energy and virial, elastic and damped head-on collisions integrated with velocity
// Verlet, tangential history across reordering, checkpoints and contact opening, sliding,
// frozen species, contact records, contact-time estimates, bad input, and bit-identical
// results for 1 and 2 threads and after a resume.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <numbers>
#include <numeric>
#include <vector>

#include "mesopart/core/error.hpp"
#include "mesopart/core/random.hpp"
#include "mesopart/interactions/granular/granular_pair.hpp"
#include "mesopart/neighbor/neighbor_list.hpp"
#include "mesopart/particles/system.hpp"
#include "mesopart/simulation/force_evaluator.hpp"

#ifdef MESOPART_HAVE_OPENMP
#include <omp.h>
#endif

using namespace mesopart;

namespace {

GranularMaterial material(double young, double restitution, double mu_s, double mu_k,
                          double poisson = 0.3, double hkk_a = 0.0) {
  GranularMaterial m;
  m.young = young;
  m.poisson = poisson;
  m.restitution = restitution;
  m.mu_s = mu_s;
  m.mu_k = mu_k;
  m.hkk_a = hkk_a;
  return m;
}

// Spheres in a periodic box with ghosts and a contact list (radius factor 1, no species
// cut-off), set up and updated as Simulation does (through a ForceEvaluator).
struct Rig {
  System system;
  ForceEvaluator evaluator;

  explicit Rig(double side, NeighborStorage storage = NeighborStorage::half, double skin = 0.1,
               int n_species = 1) {
    system.box = Box::cube(side);
    for (int s = 0; s < n_species; ++s) system.species.add({s == 0 ? "A" : "B", 1.0, 0.5});
    system.dt = 1e-4;
    evaluator = ForceEvaluator(NeighborList(skin, storage));
    evaluator.list().set_species_cutoffs(PairTable<double>(n_species, 0.0));
    evaluator.list().set_radius_factor(1.0);
  }
  // A twin of a run: the same particles, ghosts and list (the evaluator holds no interactions
  // here, and a SerialComm has no state).
  Rig(const Rig& other) : system(other.system), evaluator(other.evaluator.list()) {}
  ParticleData& p() { return system.particles; }
  NeighborList& list() { return evaluator.list(); }
  const NeighborList& list() const { return evaluator.list(); }
  void build() { evaluator.rebuild(system); }
  ForceTally forces(Interaction& pair, ForceFlags flags = {}) {
    flags.contact_forces = true;  // the tests read contacts() and last_normal_forces()
    evaluator.refresh(system);
    return evaluator.compute(system, flags, pair);
  }
  /// Index of the local with this tag.
  std::size_t index(std::int64_t tag) const {
    const auto& t = system.particles.tag;
    return static_cast<std::size_t>(std::find(t.begin(), t.end(), tag) - t.begin());
  }
};

// The contact of sphere i with sphere j computed by hand from the conventions of
// contact_model.hpp, and what contact_force() gives for it.
struct Expected {
  Vec3 force_i, torque_i, torque_j, xi;
  ContactForce cf;
  ContactState state;
  Vec3 n, point;
};

Expected expected_contact(const ContactSettings& s, const ContactPairConstants& c, Vec3 xi_i,
                          Vec3 xi_j, Vec3 v_i, Vec3 v_j, Vec3 w_i, Vec3 w_j, double r_i, double r_j,
                          double m_i, double m_j, Vec3 history, double dt) {
  Expected e;
  const Vec3 d = xi_i - xi_j;
  const double dist = norm(d);
  e.n = d / dist;
  e.state.overlap = r_i + r_j - dist;
  e.point = xi_i - e.n * (r_i - 0.5 * e.state.overlap);
  const Vec3 v_rel = (v_i + cross(w_i, e.point - xi_i)) - (v_j + cross(w_j, e.point - xi_j));
  e.state.v_n = dot(v_rel, e.n);
  e.state.v_t = v_rel - e.n * e.state.v_n;
  e.state.r_star = r_i * r_j / (r_i + r_j);
  e.state.m_star = (m_i > 0 && m_j > 0) ? m_i * m_j / (m_i + m_j) : std::max(m_i, m_j);
  e.xi = history;
  e.cf = contact_force(s, c, e.state, e.n, e.xi, dt);
  e.force_i = e.n * e.cf.f_n + e.cf.f_t;
  e.torque_i = cross(e.point - xi_i, e.force_i);
  e.torque_j = cross(e.point - xi_j, -e.force_i);
  return e;
}

void expect_near_vec(const Vec3& got, const Vec3& want, double tol, const char* what) {
  for (int d = 0; d < 3; ++d) EXPECT_NEAR(got[d], want[d], tol) << what << " component " << d;
}

struct LawCase {
  const char* label;
  NormalModel normal;
  TangentialModel tangential;
  double mu;
};

const LawCase kLawCases[] = {
    {"hooke linear mu 0.5", NormalModel::hooke, TangentialModel::linear, 0.5},
    {"hooke mindlin mu 0.5", NormalModel::hooke, TangentialModel::mindlin, 0.5},
    {"hooke frictionless", NormalModel::hooke, TangentialModel::none, 0.0},
    {"hertz mindlin mu 0.5", NormalModel::hertz, TangentialModel::mindlin, 0.5},
    {"hertz mindlin mu 0", NormalModel::hertz, TangentialModel::mindlin, 0.0},
    {"hertz linear mu 0.3", NormalModel::hertz, TangentialModel::linear, 0.3},
    {"hkk mindlin mu 0.5", NormalModel::hkk, TangentialModel::mindlin, 0.5},
    {"hkk frictionless", NormalModel::hkk, TangentialModel::none, 0.0},
};

ContactSettings settings_for(const LawCase& c) {
  ContactSettings s;
  s.normal = c.normal;
  s.tangential = c.tangential;
  s.kn = 2e4;
  return s;
}

// Two species of different materials, radii and masses.
std::vector<GranularMaterial> two_materials(double mu) {
  return {material(1e6, 0.7, mu, 0.8 * mu, 0.3, 2e-4),
          material(3e6, 0.5, mu, 0.6 * mu, 0.25, 1e-4)};
}

// The pair of the first test: sphere 0 (species A, r 0.5, m 1.2, tag 11) and sphere 1 (species
// B, r 0.3, m 0.4, tag 4) overlapping by 0.01 along an oblique direction, with velocities and
// spins.
struct TwoSpheres {
  Vec3 x0, x1;
  Vec3 v0{0.3, -0.2, 0.1}, v1{-0.1, 0.25, -0.3};
  Vec3 w0{2.0, -1.0, 0.5}, w1{-3.0, 0.7, 1.5};
  static constexpr double r0 = 0.5, r1 = 0.3, m0 = 1.2, m1 = 0.4;

  explicit TwoSpheres(Vec3 origin) {
    const Vec3 dir = Vec3{0.6, -0.48, 0.64} / norm(Vec3{0.6, -0.48, 0.64});
    x0 = origin;
    x1 = origin - dir * (r0 + r1 - 0.01);
  }
  void add_to(Rig& rig, bool spins = true) const {
    rig.p().add(x0, v0, m0, r0, 0, 11);
    rig.p().add(x1, v1, m1, r1, 1, 4);
    if (spins) {
      rig.p().omega[0] = w0;
      rig.p().omega[1] = w1;
    }
    rig.build();
  }
};

}  // namespace

TEST(GranularPair, NameRangeAndValidation) {
  const GranularPair pair(ContactSettings{}, {material(1e6, 0.8, 0.5, 0.4)}, {false});
  EXPECT_EQ(pair.name(), "granular");
  EXPECT_EQ(pair.cutoff(0, 0), 0.0);
  EXPECT_EQ(pair.radius_factor(), 1.0);

  // Each material is validated, naming its species.
  try {
    GranularPair bad(ContactSettings{}, {material(1e6, 0.8, 0.5, 0.4), material(-1, 0.8, 0, 0)},
                     {false, false});
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("young"), std::string::npos) << e.what();
    EXPECT_NE(e.where().find("pair.granular.species 1"), std::string::npos) << e.where();
  }
  ContactSettings hooke;
  hooke.normal = NormalModel::hooke;
  hooke.kn = 0.0;
  EXPECT_THROW(GranularPair(hooke, {material(1e6, 0.8, 0.5, 0.4)}, {false}), Error);
  hooke.kn = 1e3;
  EXPECT_NO_THROW(GranularPair(hooke, {material(1e6, 0.8, 0.5, 0.4)}, {false}));
  EXPECT_THROW(GranularPair(ContactSettings{}, {material(1e6, 0.8, 0.5, 0.4)}, {false, true}),
               Error);
  EXPECT_THROW(GranularPair(ContactSettings{}, {}, {}), Error);
  EXPECT_THROW(GranularPair(ContactSettings{}, {material(1e6, 0.8, 0.3, 0.4)}, {false}), Error);

  // Pair constants by combine_materials, symmetric.
  const GranularPair two(ContactSettings{}, two_materials(0.5), {false, false});
  const ContactPairConstants want = combine_materials(two_materials(0.5)[0], two_materials(0.5)[1]);
  EXPECT_EQ(two.pair_constants()(0, 1).e_star, want.e_star);
  EXPECT_EQ(two.pair_constants()(1, 0).g_star, want.g_star);
  EXPECT_EQ(two.pair_constants()(1, 0).zeta, want.zeta);
}

TEST(GranularPair, ComputeRefusesMissingMaterialsAndZeroTimeStep) {
  Rig rig(6.0, NeighborStorage::half, 0.1, 2);
  TwoSpheres(Vec3{3, 3, 3}).add_to(rig);
  GranularPair one_species(ContactSettings{}, {material(1e6, 0.8, 0.5, 0.4)}, {false});
  EXPECT_THROW(rig.forces(one_species), Error);
  GranularPair pair(ContactSettings{}, two_materials(0.5), {false, false});
  rig.system.dt = 0.0;
  EXPECT_THROW(rig.forces(pair), Error);
  // contacts() needs the list of the last compute.
  EXPECT_THROW(pair.contacts(rig.system, rig.list()), Error);
}

TEST(GranularPair, TwoSpheresMatchContactForceWithNewtonAndAngularMomentum) {
  for (const LawCase& law : kLawCases) {
    for (const bool spins : {false, true}) {
      SCOPED_TRACE(std::string(law.label) + (spins ? " with spins" : " without spins"));
      const ContactSettings s = settings_for(law);
      const auto mats = two_materials(law.mu);
      GranularPair pair(s, mats, {false, false});
      Rig rig(6.0, NeighborStorage::half, 0.1, 2);
      const TwoSpheres two(Vec3{3.0, 2.9, 3.1});
      two.add_to(rig, spins);
      const Vec3 w0 = spins ? two.w0 : Vec3{}, w1 = spins ? two.w1 : Vec3{};
      const ContactPairConstants c = combine_materials(mats[0], mats[1]);

      // Two steps at the same positions: the second uses the history the first left.
      Vec3 history{};
      for (int step = 0; step < 2; ++step) {
        SCOPED_TRACE(step);
        rig.forces(pair);
        const Expected e = expected_contact(s, c, two.x0, two.x1, two.v0, two.v1, w0, w1, two.r0,
                                            two.r1, two.m0, two.m1, history, rig.system.dt);
        history = e.xi;
        const ParticleData& p = rig.p();
        const double fscale = norm(e.force_i);
        ASSERT_GT(fscale, 1.0);
        expect_near_vec(p.f[0], e.force_i, 1e-12 * fscale, "force on 0");
        EXPECT_EQ(p.f[1], -p.f[0]);  // Newton III, exactly
        expect_near_vec(p.torque[0], e.torque_i, 1e-12 * fscale, "torque on 0");
        expect_near_vec(p.torque[1], e.torque_j, 1e-12 * fscale, "torque on 1");
        if (law.tangential != TangentialModel::none && law.mu > 0) {
          EXPECT_GT(norm(e.cf.f_t), 1e-3 * fscale);
          EXPECT_GT(norm(p.torque[0]), 1e-4 * fscale);
        } else {
          EXPECT_EQ(norm(p.torque[0]), 0.0);
        }
        // Angular momentum balance about the origin: sum of x x f + torque vanishes.
        const Vec3 l = cross(p.x[0], p.f[0]) + cross(p.x[1], p.f[1]) + p.torque[0] + p.torque[1];
        EXPECT_LT(norm(l), 1e-13 * fscale * norm(two.x0));
        // The history the pair keeps is the one contact_force() produced.
        const Vec3 kept = pair.history().find(11, 4);
        expect_near_vec(kept, e.xi, 1e-12 * (norm(e.xi) + 1e-30), "history");
        EXPECT_NEAR(pair.last_normal_forces()[0], e.cf.f_n, 1e-12 * fscale);
      }
    }
  }
}

TEST(GranularPair, SameAcrossPeriodicBoundaryAsInInterior) {
  for (const LawCase& law : kLawCases) {
    SCOPED_TRACE(law.label);
    const ContactSettings s = settings_for(law);
    GranularPair inner_pair(s, two_materials(law.mu), {false, false});
    GranularPair edge_pair(s, two_materials(law.mu), {false, false});
    Rig inner(6.0, NeighborStorage::half, 0.1, 2);
    Rig edge(6.0, NeighborStorage::half, 0.1, 2);
    TwoSpheres(Vec3{3.0, 3.0, 3.0}).add_to(inner);
    // Sphere 0 just inside the lower x, y and z faces, sphere 1 beyond them (wrapped to the
    // far side): the pair is a local-ghost pair across a corner.
    TwoSpheres(Vec3{0.05, 0.1, 0.02}).add_to(edge);
    ASSERT_GT(edge.p().x[1].x, 5.0);
    ASSERT_GT(edge.p().n_ghost(), 0u);
    for (int step = 0; step < 3; ++step) {
      inner.forces(inner_pair);
      edge.forces(edge_pair);
      const double fscale = norm(inner.p().f[0]);
      for (std::size_t i = 0; i < 2; ++i) {
        expect_near_vec(edge.p().f[i], inner.p().f[i], 1e-10 * fscale, "force");
        expect_near_vec(edge.p().torque[i], inner.p().torque[i], 1e-10 * fscale, "torque");
      }
      EXPECT_EQ(edge.p().f[1], -edge.p().f[0]);
    }
  }
}

TEST(GranularPair, EnergyAndVirialOfOneContact) {
  for (const LawCase& law : kLawCases) {
    SCOPED_TRACE(law.label);
    const ContactSettings s = settings_for(law);
    const auto mats = two_materials(law.mu);
    GranularPair pair(s, mats, {false, false});
    Rig rig(6.0, NeighborStorage::half, 0.1, 2);
    const TwoSpheres two(Vec3{3.0, 3.0, 3.0});
    two.add_to(rig);
    const ForceTally t = rig.forces(pair, {true, true});
    const ContactPairConstants c = combine_materials(mats[0], mats[1]);
    const Expected e = expected_contact(s, c, two.x0, two.x1, two.v0, two.v1, two.w0, two.w1,
                                        two.r0, two.r1, two.m0, two.m1, {}, rig.system.dt);
    const double delta = e.state.overlap, rs = e.state.r_star;
    double energy = law.normal == NormalModel::hooke
                        ? 0.5 * s.kn * delta * delta
                        : (8.0 / 15.0) * c.e_star * std::sqrt(rs) * std::pow(delta, 2.5);
    const double kn_el =
        law.normal == NormalModel::hooke ? s.kn : 2.0 * c.e_star * std::sqrt(rs * delta);
    if (law.tangential == TangentialModel::mindlin)
      energy += 0.5 * 8.0 * c.g_star * std::sqrt(rs * delta) * norm2(e.xi);
    if (law.tangential == TangentialModel::linear)
      energy += 0.5 * s.kt_over_kn * kn_el * norm2(e.xi);
    EXPECT_NEAR(t.energy, energy, 1e-12 * energy);
    Mat3 w;
    w.add_outer(two.x0 - two.x1, e.force_i);
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        EXPECT_NEAR(t.virial(a, b), w(a, b), 1e-12 * norm(e.force_i)) << a << b;
    // Without the flags nothing is tallied.
    const ForceTally none = rig.forces(pair);
    EXPECT_EQ(none.energy, 0.0);
  }
}

namespace {

// A dense random packing: a simple cubic lattice of spacing 0.98 with jitter, radii 0.5 +- 0.02
// (most neighbours overlap slightly), random velocities and spins; tags shuffled.
void add_packing(Rig& rig, int cells, std::uint64_t seed) {
  CounterRng rng(seed, StreamId::lattice_jitter, 0);
  const double a = rig.system.box.length(0) / cells;
  std::int64_t tag = 0;
  for (int z = 0; z < cells; ++z)
    for (int y = 0; y < cells; ++y)
      for (int x = 0; x < cells; ++x) {
        const Vec3 jitter{rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5};
        const Vec3 pos = Vec3{x + 0.5, y + 0.5, z + 0.5} * a + jitter * 0.04;
        const Vec3 v{rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5};
        const double r = 0.48 + 0.04 * rng.uniform();
        const int species = rng.uniform() < 0.3 ? 1 : 0;
        const std::size_t k =
            rig.p().add(pos, v * 0.1, 1.0 + species, r, species, (tag * 7919) % 1000003);
        rig.p().omega[k] = Vec3{rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5};
        ++tag;
      }
  rig.build();
}

ContactSettings hertz_mindlin() {
  ContactSettings s;
  s.normal = NormalModel::hertz;
  s.tangential = TangentialModel::mindlin;
  return s;
}

// Moves the particles by one step of the given velocities (a prescribed motion, so that the
// contact geometry and history change between force evaluations).
void drift(Rig& rig) {
  ParticleData& p = rig.p();
  for (std::size_t i = 0; i < p.n_local(); ++i) p.x[i] += p.v[i] * rig.system.dt;
}

std::size_t touching_pairs(const Rig& rig) {
  const ParticleData& p = rig.system.particles;
  std::size_t n = 0;
  for (std::size_t i = 0; i < rig.list().rows(); ++i)
    for (const std::uint32_t j : rig.list().neighbors(i))
      n += norm(p.x[i] - p.x[j]) < p.radius[i] + p.radius[j];
  return n;
}

}  // namespace

TEST(GranularPair, HalfAndFullListAgree) {
  for (const ContactSettings s : {hertz_mindlin(), settings_for(kLawCases[0])}) {
    Rig half(8 * 0.98, NeighborStorage::half, 0.05, 2);
    Rig full(8 * 0.98, NeighborStorage::full, 0.05, 2);
    add_packing(half, 8, 5);
    add_packing(full, 8, 5);
    half.system.dt = full.system.dt = 1e-3;
    ASSERT_GT(touching_pairs(half), 800u);
    GranularPair hp(s, two_materials(0.5), {false, false});
    GranularPair fp(s, two_materials(0.5), {false, false});
    for (int step = 0; step < 4; ++step) {
      SCOPED_TRACE(step);
      const ForceTally th = half.forces(hp, {true, true});
      const ForceTally tf = full.forces(fp, {true, true});
      double fmax = 0.0;
      for (const Vec3& f : half.p().f) fmax = std::max(fmax, norm(f));
      ASSERT_GT(fmax, 1.0);
      for (std::size_t i = 0; i < half.p().n_local(); ++i) {
        for (int d = 0; d < 3; ++d) {
          ASSERT_NEAR(half.p().f[i][d], full.p().f[i][d], 1e-12 * fmax) << i;
          ASSERT_NEAR(half.p().torque[i][d], full.p().torque[i][d], 1e-12 * fmax) << i;
        }
      }
      EXPECT_NEAR(th.energy, tf.energy, 1e-12 * std::abs(th.energy));
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b)
          EXPECT_NEAR(th.virial(a, b), tf.virial(a, b), 1e-12 * std::abs(th.virial.trace()));
      // Records: the same contacts from either list.
      const auto ch = hp.contacts(half.system, half.list());
      const auto cf = fp.contacts(full.system, full.list());
      ASSERT_EQ(ch.size(), cf.size());
      ASSERT_EQ(ch.size(), touching_pairs(half));
      for (std::size_t k = 0; k < ch.size(); ++k) {
        EXPECT_EQ(ch[k].tag_i, cf[k].tag_i);
        EXPECT_EQ(ch[k].partner, cf[k].partner);
        EXPECT_NEAR(ch[k].f_n, cf[k].f_n, 1e-12 * fmax);
      }
      drift(half);
      drift(full);
    }
  }
}

TEST(GranularPair, ContactRecordsOfTwoSpheres) {
  const ContactSettings s = hertz_mindlin();
  const auto mats = two_materials(0.5);
  GranularPair pair(s, mats, {false, false});
  Rig rig(6.0, NeighborStorage::half, 0.1, 2);
  const TwoSpheres two(Vec3{3.0, 3.0, 3.0});
  two.add_to(rig);
  rig.forces(pair);
  const auto rec = pair.contacts(rig.system, rig.list());
  ASSERT_EQ(rec.size(), 1u);
  // Oriented from the lower tag (4, sphere 1) to the higher (11, sphere 0).
  const Expected e =
      expected_contact(s, combine_materials(mats[1], mats[0]), two.x1, two.x0, two.v1, two.v0,
                       two.w1, two.w0, two.r1, two.r0, two.m1, two.m0, {}, rig.system.dt);
  EXPECT_EQ(rec[0].tag_i, 4);
  EXPECT_EQ(rec[0].partner, 11);
  expect_near_vec(rec[0].normal, e.n, 1e-14, "normal");
  expect_near_vec(rec[0].point, e.point, 1e-14, "point");
  EXPECT_NEAR(rec[0].overlap, 0.01, 1e-14);
  EXPECT_NEAR(rec[0].f_n, e.cf.f_n, 1e-12 * e.cf.f_n);
  expect_near_vec(rec[0].f_t, e.cf.f_t, 1e-12 * e.cf.f_n, "f_t");
  expect_near_vec(rig.p().f[1], rec[0].normal * rec[0].f_n + rec[0].f_t, 1e-12 * e.cf.f_n,
                  "force from record");
}

namespace {

// Velocity Verlet for translation (and rotation of spheres, I = 2/5 m r^2) as NveSphere will do
// it: half kick, drift, forces at the new positions with the half-step velocities, half kick.
void verlet_step(Rig& rig, GranularPair& pair) {
  ParticleData& p = rig.p();
  const double dt = rig.system.dt;
  auto kick = [&] {
    for (std::size_t i = 0; i < p.n_local(); ++i) {
      p.v[i] += p.f[i] * (0.5 * dt / p.mass[i]);
      p.omega[i] += p.torque[i] * (0.5 * dt / (0.4 * p.mass[i] * p.radius[i] * p.radius[i]));
    }
  };
  kick();
  for (std::size_t i = 0; i < p.n_local(); ++i) p.x[i] += p.v[i] * dt;
  rig.forces(pair);
  kick();
  ++rig.system.step;
}

// Head-on collision of two equal spheres (r 0.5, m 1) approaching at relative speed 2 from a
// gap of 0.02; returns the relative speed after they part.
double head_on_collision(const ContactSettings& s, const GranularMaterial& m, double dt,
                         double* ke_before = nullptr, double* ke_after = nullptr) {
  Rig rig(8.0, NeighborStorage::half, 0.05);
  rig.system.dt = dt;
  rig.p().add({3.0, 4.0, 4.0}, {1.0, 0.0, 0.0}, 1.0, 0.5, 0, 1);
  rig.p().add({4.02, 4.0, 4.0}, {-1.0, 0.0, 0.0}, 1.0, 0.5, 0, 2);
  rig.build();
  GranularPair pair(s, {m}, {false});
  rig.forces(pair);
  auto ke = [&] {
    const ParticleData& p = rig.p();
    return 0.5 * (norm2(p.v[0]) + norm2(p.v[1]));
  };
  if (ke_before) *ke_before = ke();
  bool touched = false;
  for (int step = 0; step < 10'000'000; ++step) {
    verlet_step(rig, pair);
    const double gap = norm(rig.p().x[0] - rig.p().x[1]) - 1.0;
    if (gap < 0) touched = true;
    if (touched && gap > 0.005) break;
  }
  EXPECT_TRUE(touched);
  if (ke_after) *ke_after = ke();
  return norm(rig.p().v[0] - rig.p().v[1]);
}

}  // namespace

TEST(GranularPair, ElasticHertzCollisionConservesKineticEnergy) {
  ContactSettings s;
  s.normal = NormalModel::hertz;
  s.tangential = TangentialModel::none;
  const GranularMaterial m = material(1e5, 1.0, 0.0, 0.0);
  const double t_c = hertz_contact_time(0.5, 0.25, combine_materials(m, m).e_star, 2.0);
  double before = 0, after = 0;
  const double v_after = head_on_collision(s, m, t_c / 2000, &before, &after);
  EXPECT_NEAR(after, before, 1e-6 * before);
  EXPECT_NEAR(v_after, 2.0, 1e-6);
  // A dissipative hertz contact (e = 0.8) loses energy: the test can tell them apart.
  const double v_damped = head_on_collision(s, material(1e5, 0.8, 0.0, 0.0), t_c / 2000);
  EXPECT_LT(v_damped, 1.9);
}

TEST(GranularPair, HookeCollisionHasTheRestitutionOfItsDampingRatio) {
  ContactSettings s;
  s.normal = NormalModel::hooke;
  s.tangential = TangentialModel::none;
  s.kn = 1e4;
  const GranularMaterial m = material(1e5, 0.5, 0.0, 0.0);
  const double zeta = combine_materials(m, m).zeta;
  const double e_formula = std::exp(-std::numbers::pi * zeta / std::sqrt(1 - zeta * zeta));
  EXPECT_NEAR(e_formula, 0.5, 1e-12);
  const double t_c = hooke_contact_time(s.kn, 0.5, zeta);
  const double v_after = head_on_collision(s, m, t_c / 2000);
  EXPECT_NEAR(v_after / 2.0, 0.5, 1e-3);
}

namespace {

// Sphere 1 (tag 1) resting, sphere 2 (tag 2) on top with an overlap of 0.01, sheared along x
// at `speed` (prescribed motion: the positions are moved by hand).
struct ShearedContact {
  Rig rig{6.0, NeighborStorage::half, 0.1};
  double speed;
  explicit ShearedContact(double shear_speed) : speed(shear_speed) {
    rig.system.dt = 1e-4;
    rig.p().add({3.0, 3.0, 2.5}, {}, 1.0, 0.5, 0, 1);
    rig.p().add({3.0, 3.0, 3.49}, {shear_speed, 0.0, 0.0}, 1.0, 0.5, 0, 2);
    rig.build();
  }
  void step(GranularPair& pair) {
    drift(rig);
    rig.forces(pair);
  }
};

bool same_bits(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
}

}  // namespace

TEST(GranularPair, StickingContactKeepsHistoryAcrossReorderAndCheckpoint) {
  const auto mats = std::vector<GranularMaterial>{material(1e6, 0.8, 1.0, 1.0)};
  GranularPair pair(hertz_mindlin(), mats, {false});
  ShearedContact sheared(0.01);
  for (int k = 0; k < 50; ++k) sheared.step(pair);
  const Vec3 xi = pair.history().find(2, 1);
  // Sticking: the spring holds the whole shear so far, 50 steps of v dt (about: the contact
  // rotates slightly as the top sphere moves).
  EXPECT_NEAR(xi.x, 50 * 0.01 * 1e-4, 1e-3 * 50 * 0.01 * 1e-4);
  const ContactRecord rec = pair.contacts(sheared.rig.system, sheared.rig.list()).at(0);
  ASSERT_GT(norm(rec.f_t), 0.0);
  EXPECT_LT(norm(rec.f_t), 1.0 * rec.f_n);

  // Checkpoint now, into a fresh GranularPair.
  ByteWriter w;
  pair.save_state(w);
  GranularPair resumed(hertz_mindlin(), mats, {false});
  ByteReader r(w.bytes());
  resumed.load_state(r);

  // Twin A goes on as it is; twin B swaps the two particles' indices (a spatial sort) and
  // rebuilds its list; twin C is B with the checkpointed history; twin D has no history.
  ShearedContact twin_b = sheared;
  twin_b.rig.p().clear_ghosts();
  twin_b.rig.p().permute_local({1, 0});
  twin_b.rig.build();
  ShearedContact twin_c = twin_b;
  ShearedContact twin_d = twin_b;
  GranularPair pair_b = pair;
  GranularPair no_history(hertz_mindlin(), mats, {false});
  for (int k = 0; k < 20; ++k) {
    sheared.step(pair);
    twin_b.step(pair_b);
    twin_c.step(resumed);
    twin_d.step(no_history);
    for (const std::int64_t tag : {1, 2}) {
      const std::size_t a = sheared.rig.index(tag);
      for (const ShearedContact* t : {&twin_b, &twin_c}) {
        const std::size_t b = t->rig.index(tag);
        ASSERT_EQ(t->rig.system.particles.f[b], sheared.rig.p().f[a]) << "step " << k;
        ASSERT_EQ(t->rig.system.particles.torque[b], sheared.rig.p().torque[a]) << "step " << k;
      }
    }
  }
  // Without the history the tangential force differs clearly: the checks above can fail.
  const std::size_t a = sheared.rig.index(2), d = twin_d.rig.index(2);
  EXPECT_GT(std::abs(sheared.rig.p().f[a].x - twin_d.rig.p().f[d].x), 0.1);
}

TEST(GranularPair, HistoryResetsWhenTheContactOpens) {
  const auto mats = std::vector<GranularMaterial>{material(1e6, 0.8, 1.0, 1.0)};
  GranularPair pair(hertz_mindlin(), mats, {false});
  ShearedContact sheared(0.01);
  for (int k = 0; k < 20; ++k) sheared.step(pair);
  ASSERT_NE(pair.history().find(2, 1), Vec3{});
  const Vec3 top = sheared.rig.p().x[1];

  // Lift the top sphere off (still within the skin: the pair stays listed).
  sheared.rig.p().x[1].z += 0.02;
  sheared.rig.forces(pair);
  EXPECT_EQ(pair.history().n_active(), 0u);
  EXPECT_EQ(sheared.rig.p().f[1], Vec3{});
  EXPECT_TRUE(pair.contacts(sheared.rig.system, sheared.rig.list()).empty());

  // Put it back: the spring starts again from one step of shear.
  sheared.rig.p().x[1] = top;
  sheared.rig.forces(pair);
  const Vec3 xi = pair.history().find(2, 1);
  EXPECT_NEAR(xi.x, 0.01 * 1e-4, 1e-9);
}

TEST(GranularPair, SlidingContactIsTruncatedToKineticFriction) {
  // mu_s = mu_k: the fast shear slides at every step. mu_s > mu_k: it slides at the first step;
  // the truncated spring then holds mu_k f_n < mu_s f_n, so the next step may stick again
  // (stick-slip), as the Coulomb rule says.
  for (const double mu_s : {0.2, 0.3}) {
    SCOPED_TRACE(mu_s);
    GranularPair pair(hertz_mindlin(), {material(1e6, 0.8, mu_s, 0.2)}, {false});
    ShearedContact sheared(50.0);
    sheared.rig.system.dt = 1e-5;
    const ContactPairConstants c = pair.pair_constants()(0, 0);
    for (int k = 0; k < 5; ++k) {
      sheared.step(pair);
      const ContactRecord rec = pair.contacts(sheared.rig.system, sheared.rig.list()).at(0);
      ASSERT_GT(rec.f_n, 0.0);
      if (k == 0 || mu_s == 0.2) {
        EXPECT_NEAR(norm(rec.f_t), 0.2 * rec.f_n, 1e-12 * rec.f_n) << "step " << k;
      }
      EXPECT_LE(norm(rec.f_t), mu_s * rec.f_n * (1 + 1e-12));
      // The spring is what the tangential force implies (for sphere 2 against sphere 1; the
      // record is oriented from tag 1): sliding, the spring alone carries it, -k_t xi = f_t;
      // sticking, spring and dashpot, -k_t xi - gamma_t v_t = f_t.
      const ParticleData& p = sheared.rig.p();
      const Vec3 n = (p.x[1] - p.x[0]) / norm(p.x[1] - p.x[0]);
      const Vec3 v_rel = p.v[1] - p.v[0];
      const Vec3 v_t = v_rel - n * dot(v_rel, n);
      const double kt = 8.0 * c.g_star * std::sqrt(0.25 * rec.overlap);
      const double damping = law_constants(hertz_mindlin(), c).tangential_damping;
      const double gamma_t = damping * std::sqrt(kt * 0.5);
      if (k == 0 || mu_s == 0.2) {
        EXPECT_TRUE(rec.sliding) << "step " << k;
      }
      const Vec3 spring =
          pair.history().find(2, 1) * (-kt) - (rec.sliding ? Vec3{} : v_t * gamma_t);
      expect_near_vec(spring, -rec.f_t, 1e-9 * rec.f_n, "truncated spring");
      // Friction on tag 1 opposes its slip against tag 2 (the record's v_t).
      if (rec.sliding) {
        EXPECT_LT(dot(rec.f_t, rec.v_t), 0.0);
      }
    }
  }
  // With a large mu the same contact sticks and pushes much harder.
  GranularPair sticky(hertz_mindlin(), {material(1e6, 0.8, 5.0, 5.0)}, {false});
  ShearedContact again(50.0);
  again.rig.system.dt = 1e-5;
  for (int k = 0; k < 5; ++k) again.step(sticky);
  const ContactRecord rec = sticky.contacts(again.rig.system, again.rig.list()).at(0);
  EXPECT_GT(norm(rec.f_t), 0.5 * rec.f_n);
}

TEST(GranularPair, FrozenSpeciesHasInfiniteMassAndFrozenPairsDoNotInteract) {
  ContactSettings s;
  s.normal = NormalModel::hooke;
  s.tangential = TangentialModel::none;
  s.kn = 1e4;
  const GranularMaterial m = material(1e6, 0.5, 0.0, 0.0);
  GranularPair pair(s, {m, m}, {false, true});
  Rig rig(6.0, NeighborStorage::half, 0.1, 2);
  rig.p().add({3.0, 3.0, 3.0}, {0, 0, -1.0}, 2.0, 0.5, 0, 1);   // moving, mass 2
  rig.p().add({3.0, 3.0, 2.01}, {0, 0, 0.0}, 7.0, 0.5, 1, 2);   // frozen substrate
  rig.p().add({3.99, 3.0, 2.01}, {0, 0, 0.0}, 7.0, 0.5, 1, 3);  // frozen, touching 2
  rig.build();
  rig.forces(pair);
  const double damping = law_constants(s, combine_materials(m, m)).normal_damping;
  // m* = the moving sphere's mass; v_n = -1.
  const double f_n = 1e4 * 0.01 + damping * std::sqrt(1e4 * 2.0);
  EXPECT_NEAR(rig.p().f[0].z, f_n, 1e-12 * f_n);
  EXPECT_NEAR(rig.p().f[1].z, -f_n, 1e-12 * f_n);
  EXPECT_EQ(rig.p().f[2], Vec3{});  // frozen-frozen: no contact
  EXPECT_NEAR(rig.p().f[1].x, 0.0, 1e-12);
  EXPECT_EQ(pair.contacts(rig.system, rig.list()).size(), 1u);
}

TEST(GranularPair, ShortestContactTime) {
  // hooke: the lightest particles of each species; the lightest pair is B-B.
  ContactSettings hooke;
  hooke.normal = NormalModel::hooke;
  hooke.kn = 1e4;
  const auto mats = two_materials(0.5);
  GranularPair pair(hooke, mats, {false, false});
  Rig rig(10.0, NeighborStorage::half, 0.1, 2);
  rig.p().add({1, 1, 1}, {}, 1.0, 0.5, 0, 1);
  rig.p().add({3, 1, 1}, {}, 0.3, 0.5, 1, 2);
  rig.p().add({5, 1, 1}, {}, 0.2, 0.5, 1, 3);
  const ContactTimeEstimate t = pair.shortest_contact_time(rig.system);
  const double zeta_bb = combine_materials(mats[1], mats[1]).zeta;
  EXPECT_NEAR(t.time, hooke_contact_time(1e4, 0.1, zeta_bb), 1e-15);
  EXPECT_NE(t.description.find("'B' and 'B'"), std::string::npos) << t.description;
  EXPECT_NE(t.description.find("hooke"), std::string::npos) << t.description;
  // With B frozen: A against frozen B has m* = m_A; B-B does not interact; A-A (a species
  // pair present, even with one A particle) has m* = m_A / 2.
  GranularPair frozen_b(hooke, mats, {false, true});
  const ContactTimeEstimate tf = frozen_b.shortest_contact_time(rig.system);
  EXPECT_NEAR(tf.time,
              std::min(hooke_contact_time(1e4, 0.5, combine_materials(mats[0], mats[0]).zeta),
                       hooke_contact_time(1e4, 1.0, combine_materials(mats[0], mats[1]).zeta)),
              1e-15);

  // hertz: the smallest Rayleigh time of a particle present.
  System grains;
  grains.box = Box::cube(1e-2);
  grains.species.add({"glass", 1.0, 5e-5});
  grains.species.add({"steel", 1.0, 1e-4});
  GranularMaterial glass = material(6.3e10, 0.9, 0.3, 0.3, 0.25);
  GranularMaterial steel = material(2e11, 0.9, 0.3, 0.3, 0.3);
  const double v_small = 4.0 / 3.0 * std::numbers::pi * std::pow(5e-5, 3);
  const double v_large = 4.0 / 3.0 * std::numbers::pi * std::pow(1e-4, 3);
  grains.particles.add({1e-3, 1e-3, 1e-3}, {}, 2500 * v_small, 5e-5, 0, 1);
  grains.particles.add({3e-3, 1e-3, 1e-3}, {}, 2500 * v_large, 1e-4, 0, 2);
  grains.particles.add({5e-3, 1e-3, 1e-3}, {}, 7800 * v_large, 1e-4, 1, 3);
  GranularPair hertz(hertz_mindlin(), {glass, steel}, {false, false});
  const ContactTimeEstimate th = hertz.shortest_contact_time(grains);
  EXPECT_NEAR(th.time, rayleigh_time(5e-5, 2500, glass), 1e-6 * th.time);
  EXPECT_NE(th.description.find("Rayleigh"), std::string::npos) << th.description;
  EXPECT_NE(th.description.find("species 'glass'"), std::string::npos) << th.description;
  EXPECT_NE(th.description.find("r = 5e-05"), std::string::npos) << th.description;
  EXPECT_NE(th.description.find("rho = 2500"), std::string::npos) << th.description;
  // All frozen: nothing limits the step.
  GranularPair all_frozen(hertz_mindlin(), {glass, steel}, {true, true});
  EXPECT_TRUE(std::isinf(all_frozen.shortest_contact_time(grains).time));
}

TEST(GranularPair, OneAndTwoThreadsGiveIdenticalBits) {
#ifdef MESOPART_HAVE_OPENMP
  for (const NeighborStorage storage : {NeighborStorage::half, NeighborStorage::full}) {
    auto run = [&](int threads) {
      omp_set_num_threads(threads);
      Rig rig(17 * 0.98, storage, 0.05, 2);
      add_packing(rig, 17, 9);  // 4913 spheres
      rig.system.dt = 1e-3;
      GranularPair pair(hertz_mindlin(), two_materials(0.5), {false, false});
      ForceTally t;
      for (int step = 0; step < 3; ++step) {
        t = rig.forces(pair, {true, true});
        drift(rig);
      }
      return std::make_tuple(rig.p().f, rig.p().torque, t, pair.history().values(),
                             touching_pairs(rig));
    };
    const int saved = omp_get_max_threads();
    const auto one = run(1);
    const auto two = run(2);
    omp_set_num_threads(saved);
    EXPECT_GT(std::get<4>(one), 8000u);
    EXPECT_TRUE(same_bits(std::get<0>(one), std::get<0>(two)));
    EXPECT_TRUE(same_bits(std::get<1>(one), std::get<1>(two)));
    EXPECT_TRUE(same_bits(std::get<3>(one), std::get<3>(two)));
    EXPECT_EQ(std::get<2>(one).energy, std::get<2>(two).energy);
    EXPECT_EQ(std::get<2>(one).virial, std::get<2>(two).virial);
  }
#else
  GTEST_SKIP() << "built without OpenMP";
#endif
}

TEST(GranularPair, ResumeIsBitIdenticalWithSortingAndRebuilds) {
  // A packing integrated with velocity Verlet, its particles reordered at every list build (as
  // a spatial sort does). A checkpoint at step 20 is resumed as Simulation does: the list is
  // rebuilt at the positions of its last build, the history loaded into a fresh GranularPair.
  auto make = [] {
    auto rig = std::make_unique<Rig>(8 * 0.98, NeighborStorage::half, 0.01, 2);
    add_packing(*rig, 8, 13);
    rig->system.dt = 2e-4;
    for (Vec3& v : rig->p().v) v *= 10.0;
    return rig;
  };
  const auto mats = two_materials(0.5);
  auto whole = make();
  GranularPair whole_pair(hertz_mindlin(), mats, {false, false});
  whole->forces(whole_pair);
  auto step_with_sort = [](Rig& rig, GranularPair& pair) {
    if (rig.list().needs_rebuild(rig.p(), rig.system.box)) {
      rig.p().clear_ghosts();
      std::vector<std::uint32_t> order(rig.p().n_local());
      std::iota(order.rbegin(), order.rend(), 0u);
      rig.p().permute_local(order);
      rig.build();
    }
    verlet_step(rig, pair);
  };
  for (int k = 0; k < 20; ++k) step_with_sort(*whole, whole_pair);
  const std::uint64_t builds_at_checkpoint = whole->list().builds();

  // Checkpoint: particles (locals), list state, contact history.
  ByteWriter w;
  whole->list().save_state(w);
  whole_pair.save_state(w);
  Rig resumed(8 * 0.98, NeighborStorage::half, 0.01, 2);
  resumed.system = whole->system;
  resumed.p().clear_ghosts();
  ByteReader r(w.bytes());
  resumed.list().load_state(r);
  GranularPair resumed_pair(hertz_mindlin(), mats, {false, false});
  resumed_pair.load_state(r);
  // As Simulation::setup does on a resume: ghosts and list from the saved reference.
  resumed.evaluator.rebuild_at_reference(resumed.system);
  EXPECT_EQ(resumed.list().builds(), builds_at_checkpoint);
  for (int k = 0; k < 40; ++k) {
    step_with_sort(*whole, whole_pair);
    step_with_sort(resumed, resumed_pair);
    ASSERT_TRUE(same_bits(whole->p().x, resumed.p().x)) << "step " << k;
    ASSERT_TRUE(same_bits(whole->p().v, resumed.p().v)) << "step " << k;
    ASSERT_TRUE(same_bits(whole->p().omega, resumed.p().omega)) << "step " << k;
  }
  EXPECT_GT(whole->list().builds(), builds_at_checkpoint);  // rebuilds happened after the resume
  EXPECT_GT(whole_pair.history().n_active(), 100u);
}
