// The batch contact kernel (contact_batch.hpp) against its slow, obvious twin: contact_force()
// with GranularPair's kinematics, one contact at a time, on randomised contacts of every law
// (hooke / hertz / hkk, none / linear / mindlin, with and without tangential damping and
// limit_damping), sticking and sliding, frozen partners, one uniform and one per-species-pair
// law table, batches of every fill (tail lanes padded). Every compiled variant this CPU runs,
// and the variants give the same bits; through GranularPair too, where they also give the
// bits of the reference variant.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "mesopart/interactions/granular/contact_batch.hpp"
#include "mesopart/interactions/granular/contact_model.hpp"
#include "mesopart/interactions/granular/granular_pair.hpp"
#include "mesopart/neighbor/neighbor_list.hpp"
#include "mesopart/particles/system.hpp"
#include "mesopart/simulation/force_evaluator.hpp"

using namespace mesopart;

namespace {

GranularMaterial material(double young, double poisson, double restitution, double mu_s,
                          double mu_k, double hkk_a) {
  GranularMaterial m;
  m.young = young;
  m.poisson = poisson;
  m.restitution = restitution;
  m.mu_s = mu_s;
  m.mu_k = mu_k;
  m.hkk_a = hkk_a;
  return m;
}

// One contact's inputs, as GranularPair gathers them.
struct ContactInput {
  Vec3 d, dv, wi, wj, xi;
  double ri = 0, rj = 0, mi = 0, mj = 0;
  int law = 0;
};

// What the reference gives for one contact.
struct ContactOutput {
  Vec3 force, ft, torque_i, torque_j, xi;
  Vec3 v_t;
  double fn = 0, energy = 0;
  bool sliding = false;
};

// The reference: GranularPair's kinematics and contact_force(), scalar.
ContactOutput reference(const ContactSettings& s, const ContactPairConstants& c,
                        const ContactInput& in, double dt) {
  const double r = std::sqrt(norm2(in.d));
  const Vec3 n = in.d * (1.0 / r);
  ContactState state;
  state.overlap = in.ri + in.rj - r;
  state.r_star = effective(in.ri, in.rj);
  state.m_star = effective(in.mi, in.mj);
  const double lever_i = in.ri - 0.5 * state.overlap, lever_j = in.rj - 0.5 * state.overlap;
  const Vec3 v_rel = in.dv - cross(in.wi * lever_i + in.wj * lever_j, n);
  state.v_n = dot(v_rel, n);
  state.v_t = v_rel - n * state.v_n;
  ContactOutput out;
  out.xi = in.xi;
  const ContactForce cf = contact_force(s, c, state, n, out.xi, dt);
  out.fn = cf.f_n;
  out.ft = cf.f_t;
  out.sliding = cf.sliding;
  out.v_t = state.v_t;
  out.force = n * cf.f_n + cf.f_t;
  out.torque_i = -(cross(n, cf.f_t) * lever_i);
  out.torque_j = -(cross(n, cf.f_t) * lever_j);
  // The elastic energy as GranularPair::compute documents it.
  const double delta = state.overlap;
  const double root = std::sqrt(state.r_star * delta);
  const double kn = s.normal == NormalModel::hooke ? s.kn : 2.0 * c.e_star * root;
  out.energy = s.normal == NormalModel::hooke ? 0.5 * s.kn * delta * delta
                                              : (8.0 / 15.0) * c.e_star * root * delta * delta;
  if (s.tangential != TangentialModel::none) {
    const double kt =
        s.tangential == TangentialModel::mindlin ? 8.0 * c.g_star * root : s.kt_over_kn * kn;
    out.energy += 0.5 * kt * norm2(out.xi);
  }
  return out;
}

// Random contacts: radii 0.2-0.6, overlaps from 1e-5 to 3e-2 of the smaller radius, any
// direction, velocities up to ~1 (some separating fast enough for f_n < 0), spins, a frozen
// partner in one contact of 8, and a history from none through tangent to oblique, of any
// length from far below to far above what friction holds (sticking and sliding).
std::vector<ContactInput> random_contacts(std::mt19937_64& rng, int count, int n_species) {
  std::uniform_real_distribution<double> u(0.0, 1.0), sym(-1.0, 1.0);
  auto vec = [&](double scale) { return Vec3{sym(rng), sym(rng), sym(rng)} * scale; };
  std::vector<ContactInput> out;
  for (int c = 0; c < count; ++c) {
    ContactInput in;
    in.ri = 0.2 + 0.4 * u(rng);
    in.rj = 0.2 + 0.4 * u(rng);
    const double overlap = std::min(in.ri, in.rj) * std::pow(10.0, -5.0 + 3.5 * u(rng));
    Vec3 dir = vec(1.0);
    while (norm2(dir) < 1e-2) dir = vec(1.0);
    dir = dir / norm(dir);
    in.d = dir * (in.ri + in.rj - overlap);
    in.dv = vec(std::pow(10.0, -2.0 + 2.0 * u(rng)));
    in.wi = vec(2.0);
    in.wj = vec(2.0);
    const double vol = 4.0 / 3.0 * 3.14159;
    in.mi = 2.5 * vol * in.ri * in.ri * in.ri;
    in.mj = 2.5 * vol * in.rj * in.rj * in.rj;
    if (c % 8 == 3) in.mj = 0.0;  // a frozen partner
    if (c % 8 == 6) in.mi = 0.0;
    const int kind = c % 4;
    const double length = overlap * std::pow(10.0, -3.0 + 3.5 * u(rng));
    if (kind == 1) {  // oblique: the rotation into the tangent plane matters
      in.xi = vec(length);
    } else if (kind >= 2) {  // tangent (or nearly)
      const Vec3 t = vec(1.0);
      const Vec3 tangent = t - dir * dot(t, dir);
      in.xi = tangent * (length / std::max(norm(tangent), 1e-3));
    }
    in.law = (n_species == 1) ? 0 : static_cast<int>(rng() % 4);  // (si, sj) row-major, 2 species
    out.push_back(in);
  }
  return out;
}

struct LawCase {
  NormalModel normal;
  TangentialModel tangential;
  bool tangential_damping;
  bool limit_damping;
};

std::string label(const LawCase& c) {
  const char* normal[] = {"hooke", "hertz", "hkk"};
  const char* tangential[] = {"none", "linear", "mindlin"};
  return std::string(normal[static_cast<int>(c.normal)]) + " " +
         tangential[static_cast<int>(c.tangential)] +
         (c.tangential_damping ? "" : " no-tangential-damping") +
         (c.limit_damping ? " limit_damping" : "");
}

std::vector<LawCase> all_law_cases() {
  std::vector<LawCase> out;
  for (const NormalModel nm : {NormalModel::hooke, NormalModel::hertz, NormalModel::hkk})
    for (const TangentialModel tm :
         {TangentialModel::none, TangentialModel::linear, TangentialModel::mindlin})
      for (const bool td : {true, false})
        for (const bool ld : {false, true}) out.push_back({nm, tm, td, ld});
  return out;
}

std::vector<BatchIsa> isas() {
  std::vector<BatchIsa> out{BatchIsa::portable};
  if (batch_isa_available(BatchIsa::avx2)) out.push_back(BatchIsa::avx2);
  return out;
}

void expect_close(double got, double want, double scale, const std::string& what) {
  EXPECT_NEAR(got, want, 1e-12 * scale) << what;
}
void expect_close(const Vec3& got, const Vec3& want, double scale, const std::string& what) {
  for (int d = 0; d < 3; ++d)
    expect_close(got[d], want[d], scale, what + " component " + std::to_string(d));
}

// Every output array of lanes [0, count) of a batch, for bit comparisons.
std::vector<double> outputs(const ContactBatch& b) {
  std::vector<double> out;
  for (int l = 0; l < b.count; ++l)
    for (const double v :
         {b.fx[l], b.fy[l], b.fz[l], b.fn[l], b.ftx[l], b.fty[l], b.ftz[l], b.tix[l], b.tiy[l],
          b.tiz[l], b.tjx[l], b.tjy[l], b.tjz[l], b.xix[l], b.xiy[l], b.xiz[l], b.energy[l],
          b.sliding[l], b.vtx[l], b.vty[l], b.vtz[l]})
      out.push_back(v);
  return out;
}

}  // namespace

TEST(GranularBatch, MatchesContactForceForEveryLaw) {
  const std::vector<GranularMaterial> materials{material(1e6, 0.3, 0.7, 0.5, 0.4, 2e-4),
                                                material(3e6, 0.25, 0.5, 0.3, 0.2, 1e-4)};
  const double dt = 1e-4;
  std::mt19937_64 rng(20261212);
  for (const LawCase& law : all_law_cases()) {
    ContactSettings s;
    s.normal = law.normal;
    s.tangential = law.tangential;
    s.kn = 2e4;
    s.tangential_damping = law.tangential_damping;
    s.limit_damping = law.limit_damping;
    for (const int n_species : {1, 2}) {
      std::vector<ContactPairConstants> pair_constants;
      std::vector<LawConstants> laws;
      for (int a = 0; a < n_species; ++a)
        for (int b = 0; b < n_species; ++b) {
          pair_constants.push_back(combine_materials(materials[static_cast<std::size_t>(a)],
                                                     materials[static_cast<std::size_t>(b)]));
          laws.push_back(law_constants(s, pair_constants.back()));
        }
      ContactBatchParams params;
      params.settings = s;
      params.laws = laws.data();
      params.uniform_law = n_species == 1;
      params.dt = dt;
      params.energy = true;
      // Over all fills: how many contacts slid, stuck, pulled (f_n < 0), had a frozen partner.
      int sliding = 0, sticking = 0, negative_fn = 0, frozen = 0;
      // Fills of 1, 2, 3 (a lone padded group), one short of full (a padded tail), full, and
      // four more full batches.
      for (const int count :
           {1, 2, 3, ContactBatch::kSize - 3, ContactBatch::kSize, ContactBatch::kSize,
            ContactBatch::kSize, ContactBatch::kSize, ContactBatch::kSize}) {
        SCOPED_TRACE(label(law) + ", " + std::to_string(n_species) + " species, " +
                     std::to_string(count) + " contacts");
        const std::vector<ContactInput> inputs = random_contacts(rng, count, n_species);
        std::vector<std::vector<double>> results;
        std::vector<BatchIsa> variants = isas();
        variants.push_back(BatchIsa::reference);
        for (const BatchIsa isa : variants) {
          ContactBatch b;
          b.count = count;
          for (int l = 0; l < count; ++l) {
            const ContactInput& in = inputs[static_cast<std::size_t>(l)];
            b.dx[l] = in.d.x, b.dy[l] = in.d.y, b.dz[l] = in.d.z;
            b.dvx[l] = in.dv.x, b.dvy[l] = in.dv.y, b.dvz[l] = in.dv.z;
            b.wix[l] = in.wi.x, b.wiy[l] = in.wi.y, b.wiz[l] = in.wi.z;
            b.wjx[l] = in.wj.x, b.wjy[l] = in.wj.y, b.wjz[l] = in.wj.z;
            b.ri[l] = in.ri, b.rj[l] = in.rj, b.mi[l] = in.mi, b.mj[l] = in.mj;
            b.xix[l] = in.xi.x, b.xiy[l] = in.xi.y, b.xiz[l] = in.xi.z;
            b.law[l] = in.law;
          }
          evaluate_contact_batch(params, b, isa);
          ASSERT_EQ(b.count, count);
          for (int l = 0; l < count; ++l) {
            const ContactInput& in = inputs[static_cast<std::size_t>(l)];
            const ContactOutput want =
                reference(s, pair_constants[static_cast<std::size_t>(in.law)], in, dt);
            if (isa == BatchIsa::portable) {
              sliding += want.sliding;
              sticking += !want.sliding;
              negative_fn += want.fn < 0.0;
              frozen += in.mi == 0.0 || in.mj == 0.0;
            }
            const double scale = std::abs(want.fn) + norm(want.ft);
            const std::string where =
                "contact " + std::to_string(l) +
                (isa == BatchIsa::avx2
                     ? " (avx2)"
                     : (isa == BatchIsa::portable ? " (portable)" : " (reference)"));
            expect_close(b.fn[l], want.fn, scale, where + " f_n");
            expect_close(Vec3{b.fx[l], b.fy[l], b.fz[l]}, want.force, scale, where + " force");
            expect_close(Vec3{b.ftx[l], b.fty[l], b.ftz[l]}, want.ft, scale, where + " f_t");
            const double lever = in.ri + in.rj;
            expect_close(Vec3{b.tix[l], b.tiy[l], b.tiz[l]}, want.torque_i, scale * lever,
                         where + " torque i");
            expect_close(Vec3{b.tjx[l], b.tjy[l], b.tjz[l]}, want.torque_j, scale * lever,
                         where + " torque j");
            expect_close(Vec3{b.xix[l], b.xiy[l], b.xiz[l]}, want.xi, norm(want.xi) + 1e-300,
                         where + " history");
            expect_close(b.energy[l], want.energy, want.energy, where + " energy");
            EXPECT_EQ(b.sliding[l] != 0.0, want.sliding) << where;
            expect_close(Vec3{b.vtx[l], b.vty[l], b.vtz[l]}, want.v_t, norm(want.v_t) + 1e-300,
                         where + " v_t");
          }
          results.push_back(outputs(b));
        }
        // Every variant, the reference one included: the same bits (the kernel does the
        // reference's operations in its order).
        for (std::size_t v = 1; v < results.size(); ++v) {
          ASSERT_EQ(results[v].size(), results[0].size());
          EXPECT_EQ(
              std::memcmp(results[v].data(), results[0].data(), results[0].size() * sizeof(double)),
              0)
              << "variant " << v << " differs from the portable one";
        }
      }
      // The random contacts reached both regimes of Coulomb friction, frozen partners and,
      // where the law lets the damping pull, attraction.
      SCOPED_TRACE(label(law) + ", " + std::to_string(n_species) + " species");
      EXPECT_GT(frozen, 20);
      if (s.tangential != TangentialModel::none) {
        EXPECT_GT(sliding, 10);
        EXPECT_GT(sticking, 10);
      }
      if (s.normal != NormalModel::hkk && !s.limit_damping) {
        EXPECT_GT(negative_fn, 0);
      }
    }
  }
}

TEST(GranularBatch, HasAnAvx2VariantWhereTheCpuHasAvx2) {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
  EXPECT_EQ(batch_isa_available(BatchIsa::avx2), static_cast<bool>(__builtin_cpu_supports("avx2")));
  EXPECT_EQ(best_batch_isa(), __builtin_cpu_supports("avx2") ? BatchIsa::avx2 : BatchIsa::portable);
#endif
  EXPECT_TRUE(batch_isa_available(BatchIsa::portable));
  GranularPair pair(ContactSettings{}, {material(1e6, 0.3, 0.7, 0.5, 0.4, 0.0)}, {false});
  EXPECT_EQ(pair.batch_isa(), best_batch_isa());
}

// A jittered dense bed of two species (one frozen) through GranularPair, a few steps with
// energy and virial: the kernel's variants give the same forces, torques, histories and
// tallies as the reference variant (contact_force() per contact), bit for bit: the kernel does
// the reference's operations in the reference's order. (Were that order ever changed, the
// kernel would still be right to round-off, which the test above checks; this one would then
// say that trajectories are no longer those of the reference.) The loop's software prefetch
// (forced on here: it is automatic only for large systems) must change no bit either.
TEST(GranularBatch, GranularPairGivesTheReferenceBitsWithEveryVariant) {
  auto run = [](BatchIsa isa, GranularPair::Prefetch prefetch = GranularPair::Prefetch::never) {
    System system;
    system.box = Box::cube(6.0);
    system.species.add({"A", 1.0, 0.5});
    system.species.add({"B", 1.0, 0.5});
    system.dt = 1e-4;
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> sym(-1.0, 1.0);
    std::int64_t tag = 0;
    for (int a = 0; a < 6; ++a)
      for (int b = 0; b < 6; ++b)
        for (int c = 0; c < 6; ++c) {
          const Vec3 site{a * 0.99 + 0.5, b * 0.99 + 0.5, c * 0.99 + 0.5};
          const std::size_t k = system.particles.add(
              site + Vec3{sym(rng), sym(rng), sym(rng)} * 0.004,
              Vec3{sym(rng), sym(rng), sym(rng)} * 0.05, 0.5, 0.5, (a + b + c) % 2, tag++);
          system.particles.omega[k] = Vec3{sym(rng), sym(rng), sym(rng)};
        }
    ForceEvaluator evaluator(NeighborList(0.1, NeighborStorage::half));
    evaluator.list().set_species_cutoffs(PairTable<double>(2, 0.0));
    evaluator.list().set_radius_factor(1.0);
    evaluator.rebuild(system);
    GranularPair pair(
        ContactSettings{},
        {material(1e6, 0.3, 0.7, 0.5, 0.4, 0.0), material(3e6, 0.25, 0.5, 0.3, 0.2, 0.0)},
        {false, true});
    pair.set_batch_isa(isa);
    pair.set_prefetch(prefetch);
    std::vector<Vec3> out;
    for (int step = 0; step < 3; ++step) {
      const ForceTally tally = evaluator.compute(system, {true, true}, pair);
      const ParticleData& p = system.particles;
      out.insert(out.end(), p.f.begin(), p.f.begin() + static_cast<long>(p.n_local()));
      out.insert(out.end(), p.torque.begin(), p.torque.begin() + static_cast<long>(p.n_local()));
      out.insert(out.end(), pair.history().values().begin(), pair.history().values().end());
      out.push_back({tally.energy, tally.virial(0, 0), tally.virial(1, 2)});
    }
    return out;
  };
  const std::vector<Vec3> want = run(BatchIsa::reference);
  ASSERT_GT(want.size(), 0u);
  for (const auto prefetch : {GranularPair::Prefetch::never, GranularPair::Prefetch::always})
    for (const BatchIsa isa : isas()) {
      SCOPED_TRACE(isa == BatchIsa::avx2 ? "avx2" : "portable");
      SCOPED_TRACE(prefetch == GranularPair::Prefetch::always ? "prefetching" : "no prefetch");
      const std::vector<Vec3> got = run(isa, prefetch);
      ASSERT_EQ(got.size(), want.size());
      double largest = 0.0;
      for (std::size_t k = 0; k < got.size(); ++k) largest = std::max(largest, norm(want[k]));
      for (std::size_t k = 0; k < got.size(); ++k)
        ASSERT_LE(norm(got[k] - want[k]), 1e-12 * largest) << "entry " << k;
      EXPECT_EQ(std::memcmp(got.data(), want.data(), got.size() * sizeof(Vec3)), 0);
    }
}
