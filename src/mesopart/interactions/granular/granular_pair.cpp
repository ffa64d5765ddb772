#include "mesopart/interactions/granular/granular_pair.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <tuple>

#include "mesopart/core/deterministic_sum.hpp"
#include "mesopart/core/error.hpp"
#include "mesopart/interactions/row_sums.hpp"

namespace mesopart {

GranularPair::GranularPair(ContactSettings settings, std::vector<GranularMaterial> materials,
                           std::vector<bool> frozen)
    : settings_(settings), materials_(std::move(materials)), frozen_(std::move(frozen)) {
  const std::string where = "pair.granular";
  if (materials_.empty())
    throw Error("granular contacts need a material for at least one species", where);
  if (frozen_.size() != materials_.size())
    throw Error(fmt::format("granular contacts got {} materials but {} frozen flags (one each "
                            "per species)",
                            materials_.size(), frozen_.size()),
                where);
  for (std::size_t k = 0; k < materials_.size(); ++k)
    materials_[k].validate(fmt::format("pair.granular.species {}", k));
  if (settings_.normal == NormalModel::hooke &&
      (!(settings_.kn > 0) || !std::isfinite(settings_.kn)))
    throw Error(fmt::format("kn = {} must be > 0 and finite for hooke contacts", settings_.kn),
                where + ".kn", "the normal spring stiffness in force per length");
  if (settings_.tangential == TangentialModel::linear &&
      (!(settings_.kt_over_kn >= 0) || !std::isfinite(settings_.kt_over_kn)))
    throw Error(fmt::format("kt_over_kn = {} must be >= 0 and finite", settings_.kt_over_kn),
                where + ".kt_over_kn", "2/7 is the usual choice for the linear tangential spring");
  const int ns = static_cast<int>(materials_.size());
  constants_ = PairTable<ContactPairConstants>(ns);
  for (int a = 0; a < ns; ++a)
    for (int b = a; b < ns; ++b)
      constants_.set(a, b,
                     combine_materials(materials_[static_cast<std::size_t>(a)],
                                       materials_[static_cast<std::size_t>(b)]));
  frozen_flag_.assign(frozen_.begin(), frozen_.end());
}

void GranularPair::compute(System& system, const NeighborList& list, const ForceFlags& flags,
                           ForceTally& tally) {
  if (system.species.size() > static_cast<int>(materials_.size()))
    throw Error(fmt::format("the system has {} species but granular contacts have materials "
                            "for {}",
                            system.species.size(), materials_.size()),
                "pair.granular", "give every species a granular material");
  if (settings_.tangential != TangentialModel::none && !(system.dt > 0))
    throw Error(
        fmt::format("granular tangential contacts need a time step dt > 0 (got {})", system.dt),
        "run.dt");
  history_.sync(system.particles, list);
  last_fn_.resize(list.n_pairs());
  last_ft_.resize(list.n_pairs());

  // One loop for every law: the switches inside contact_force() are on loop-invariant settings
  // and predict perfectly. Instantiating the loop per (normal, tangential) law, with the law a
  // compile-time constant, measured no faster (bench_granular BM_GranularCompute, hertz +
  // mindlin, 11k spheres: 2.65 vs 2.65 ms), so the code stays one loop.
  compute_impl(system, list, flags, tally);
  computed_ = true;
  computed_builds_ = list.builds();
}

namespace {

// What one touching pair gives: the separation x_i - x_j, the force on i, n x f_t (the torque
// on either sphere is minus its lever arm times this), the lever arms |c - x_i| and |c - x_j|
// and the elastic energy.
struct PairContact {
  Vec3 d;
  Vec3 force;
  Vec3 n_cross_ft;
  double lever_i = 0.0, lever_j = 0.0;
  double energy = 0.0;
};

}  // namespace

void GranularPair::compute_impl(System& system, const NeighborList& list, const ForceFlags& flags,
                                ForceTally& tally) {
  ParticleData& p = system.particles;
  const ContactSettings s = settings_;
  const int ns = constants_.n_species();
  const ContactPairConstants* table = &constants_(0, 0);
  const unsigned char* frozen = frozen_flag_.data();
  const Vec3* x = p.x.data();
  const Vec3* v = p.v.data();
  const Vec3* omega = p.omega.data();
  const double* radius = p.radius.data();
  const double* mass = p.mass.data();
  const int* species = p.species.data();
  Vec3* f = p.f.data();
  Vec3* torque = p.torque.data();
  Vec3* history = history_.data();
  double* fn_out = last_fn_.data();
  Vec3* ft_out = last_ft_.data();
  const auto& offsets = list.offsets();
  const std::uint32_t* nbr = list.flat().data();
  const double dt = system.dt;
  const bool want_energy = flags.energy;
  const bool advance = flags.advance_history;

  // The contact of row particle i (its values passed in) with j, entry k. False, with the
  // history reset, when the spheres do not touch (or both are frozen).
  auto evaluate = [&](const Vec3& pos_i, const Vec3& vel_i, const Vec3& spin_i, double ri,
                      double mi_eff, bool frozen_i, const ContactPairConstants* row,
                      std::uint32_t j, std::uint32_t k, PairContact& out) {
    out.d = pos_i - x[j];
    const double r2 = norm2(out.d);
    const double rj = radius[j];
    const double rsum = ri + rj;
    const int sj = species[j];
    const bool frozen_j = frozen[sj] != 0;
    if (!(r2 < rsum * rsum) || r2 == 0.0 || (frozen_i && frozen_j)) {
      // Most listed pairs do not touch: write only a history that is not zero already (a
      // store to every entry would dirty every cache line of the history each step).
      // last_fn_/last_ft_ are read only where contacts() finds an overlap again.
      if (advance && !(history[k] == Vec3{})) history[k] = Vec3{};
      return false;
    }
    const double r = std::sqrt(r2);
    const Vec3 n = out.d * (1.0 / r);
    ContactState state;
    state.overlap = rsum - r;
    state.r_star = effective(ri, rj);
    state.m_star = effective(mi_eff, frozen_j ? 0.0 : mass[j]);
    out.lever_i = ri - 0.5 * state.overlap;
    out.lever_j = rj - 0.5 * state.overlap;
    // Relative velocity at the contact point: c - x_i = -lever_i n, c - x_j = lever_j n.
    const Vec3 v_rel = vel_i - v[j] - cross(spin_i * out.lever_i + omega[j] * out.lever_j, n);
    state.v_n = dot(v_rel, n);
    state.v_t = v_rel - n * state.v_n;
    Vec3 xi = history[k];
    const ContactPairConstants& c = row[sj];
    const ContactForce cf = contact_force(s, c, state, n, xi, dt);
    if (advance) history[k] = xi;
    out.force = n * cf.f_n + cf.f_t;
    out.n_cross_ft = cross(n, cf.f_t);
    fn_out[k] = cf.f_n;
    ft_out[k] = cf.f_t;
    if (want_energy) {
      const double delta = state.overlap;
      double kn_elastic;
      if (s.normal == NormalModel::hooke) {
        out.energy = 0.5 * s.kn * delta * delta;
        kn_elastic = s.kn;
      } else {
        const double root = std::sqrt(state.r_star * delta);
        out.energy = (8.0 / 15.0) * c.e_star * root * delta * delta;
        kn_elastic = 2.0 * c.e_star * root;
      }
      if (s.tangential != TangentialModel::none) {
        const double kt = s.tangential == TangentialModel::mindlin
                              ? 8.0 * c.g_star * std::sqrt(state.r_star * delta)
                              : s.kt_over_kn * kn_elastic;
        out.energy += 0.5 * kt * norm2(xi);
      }
    }
    return true;
  };

  if (list.storage() == NeighborStorage::half) {
    // Newton's third law: each pair once, added to i and subtracted from j; the phased layer
    // schedule keeps the writes to j race-free and their order fixed for any thread count.
    sum_half_list_rows(list, flags, tally, [&](std::size_t i, auto, ForceTally* t) {
      const Vec3 pos_i = x[i], vel_i = v[i], spin_i = omega[i];
      const double ri = radius[i];
      const int si = species[i];
      const bool frozen_i = frozen[si] != 0;
      const double mi_eff = frozen_i ? 0.0 : mass[i];
      const ContactPairConstants* row_constants = table + si * ns;
      Vec3 fi{}, ti{};
      PairContact pc;
      for (std::uint32_t k = offsets[i]; k < offsets[i + 1]; ++k) {
        const std::uint32_t j = nbr[k];
        if (!evaluate(pos_i, vel_i, spin_i, ri, mi_eff, frozen_i, row_constants, j, k, pc))
          continue;
        fi += pc.force;
        f[j] -= pc.force;
        ti -= pc.n_cross_ft * pc.lever_i;
        torque[j] -= pc.n_cross_ft * pc.lever_j;
        if (t) {
          t->energy += pc.energy;
          t->virial.add_outer(pc.d, pc.force);
        }
      }
      f[i] += fi;
      torque[i] += ti;
    });
    return;
  }

  // Full list: every pair appears in both rows, each with its own history; each row sums
  // only its own force and torque, in list order. Energy and virial are halved per row.
  sum_full_list_rows(p.n_local(), flags, tally, [&](std::size_t i, ForceTally* t) {
    const Vec3 pos_i = x[i], vel_i = v[i], spin_i = omega[i];
    const double ri = radius[i];
    const int si = species[i];
    const bool frozen_i = frozen[si] != 0;
    const double mi_eff = frozen_i ? 0.0 : mass[i];
    const ContactPairConstants* row_constants = table + si * ns;
    Vec3 fi{}, ti{};
    PairContact pc;
    for (std::uint32_t k = offsets[i]; k < offsets[i + 1]; ++k) {
      if (!evaluate(pos_i, vel_i, spin_i, ri, mi_eff, frozen_i, row_constants, nbr[k], k, pc))
        continue;
      fi += pc.force;
      ti -= pc.n_cross_ft * pc.lever_i;
      if (t) {
        t->energy += 0.5 * pc.energy;
        t->virial.add_outer(pc.d, pc.force * 0.5);
      }
    }
    f[i] += fi;
    torque[i] += ti;
  });
}

std::vector<ContactRecord> GranularPair::contacts(const System& system,
                                                  const NeighborList& list) const {
  if (!computed_ || list.builds() != computed_builds_ || list.n_pairs() != last_fn_.size())
    throw Error(
        "granular contacts were asked for a neighbour list that the last force "
        "computation did not use",
        "pair.granular", "call compute() with this list first");
  const ParticleData& p = system.particles;
  const bool full = list.storage() == NeighborStorage::full;
  std::vector<ContactRecord> out;
  const auto& offsets = list.offsets();
  const auto& nbr = list.flat();
  for (std::size_t i = 0; i < list.rows(); ++i)
    for (std::uint32_t k = offsets[i]; k < offsets[i + 1]; ++k) {
      const std::uint32_t j = nbr[k];
      if (full && !(p.tag[i] < p.tag[j])) continue;  // the pair once, from its lower tag's row
      const Vec3 d = p.x[i] - p.x[j];
      const double r2 = norm2(d);
      const double rsum = p.radius[i] + p.radius[j];
      if (!(r2 < rsum * rsum) || r2 == 0.0 ||
          (frozen_flag_[static_cast<std::size_t>(p.species[i])] &&
           frozen_flag_[static_cast<std::size_t>(p.species[j])]))
        continue;
      const double r = std::sqrt(r2);
      const Vec3 n = d * (1.0 / r);
      ContactRecord rec;
      rec.overlap = rsum - r;
      rec.point = p.x[i] - n * (p.radius[i] - 0.5 * rec.overlap);
      rec.f_n = last_fn_[k];
      const bool flip = p.tag[i] > p.tag[j];
      rec.tag_i = flip ? p.tag[j] : p.tag[i];
      rec.partner = flip ? p.tag[i] : p.tag[j];
      rec.normal = flip ? -n : n;
      rec.f_t = flip ? -last_ft_[k] : last_ft_[k];
      out.push_back(rec);
    }
  std::stable_sort(out.begin(), out.end(), [](const ContactRecord& a, const ContactRecord& b) {
    return std::tie(a.tag_i, a.partner) < std::tie(b.tag_i, b.partner);
  });
  return out;
}

ContactTimeEstimate GranularPair::shortest_contact_time(const System& system) const {
  const ParticleData& p = system.particles;
  const std::size_t ns = materials_.size();
  auto species_name = [&](std::size_t k) {
    return static_cast<int>(k) < system.species.size() ? system.species[static_cast<int>(k)].name
                                                       : fmt::format("{}", k);
  };
  ContactTimeEstimate best{std::numeric_limits<double>::infinity(),
                           "no movable particles: no contact time limits the time step"};

  if (settings_.normal == NormalModel::hooke) {
    // The lightest particle of each species present.
    std::vector<double> lightest(ns, std::numeric_limits<double>::infinity());
    for (std::size_t i = 0; i < p.n_local(); ++i) {
      const auto s = static_cast<std::size_t>(p.species[i]);
      lightest[s] = std::min(lightest[s], p.mass[i]);
    }
    for (std::size_t a = 0; a < ns; ++a)
      for (std::size_t b = a; b < ns; ++b) {
        if (!std::isfinite(lightest[a]) || !std::isfinite(lightest[b])) continue;
        if (frozen_[a] && frozen_[b]) continue;
        const double m_star =
            effective(frozen_[a] ? 0.0 : lightest[a], frozen_[b] ? 0.0 : lightest[b]);
        const double zeta = constants_(static_cast<int>(a), static_cast<int>(b)).zeta;
        const double t = hooke_contact_time(settings_.kn, m_star, zeta);
        if (t < best.time)
          best = {t, fmt::format("hooke contact time pi / sqrt(k_n / m* (1 - zeta^2)) of species "
                                 "'{}' and '{}' (k_n = {:.4g}, m* = {:.4g}, zeta = {:.4g}): {:.3g}",
                                 species_name(a), species_name(b), settings_.kn, m_star, zeta, t)};
      }
    return best;
  }

  // hertz / hkk: the Rayleigh time of the particle with the smallest one (ties: lowest tag).
  std::int64_t best_tag = 0;
  for (std::size_t i = 0; i < p.n_local(); ++i) {
    const auto s = static_cast<std::size_t>(p.species[i]);
    if (frozen_[s]) continue;
    const double r = p.radius[i];
    const double rho = p.mass[i] / (4.0 / 3.0 * std::numbers::pi * r * r * r);
    const double t = rayleigh_time(r, rho, materials_[s]);
    if (t < best.time || (t == best.time && p.tag[i] < best_tag)) {
      best_tag = p.tag[i];
      best = {t, fmt::format("Rayleigh time pi r sqrt(rho / G) / (0.1631 nu + 0.8766) of species "
                             "'{}' (r = {:.4g}, rho = {:.4g}): {:.3g}",
                             species_name(s), r, rho, t)};
    }
  }
  return best;
}

void GranularPair::check_setup(const System& system, std::vector<std::string>& notes) const {
  const ContactTimeEstimate t = shortest_contact_time(system);
  if (!std::isfinite(t.time)) return;
  const double limit = max_dt_fraction() * t.time;
  if (system.dt > limit)
    throw Error(fmt::format("time step dt = {:.4g} is {:.3g} x the shortest contact time: above "
                            "the safe {} ({})",
                            system.dt, system.dt / t.time, max_dt_fraction(), t.description),
                "integrator.dt",
                fmt::format("use dt <= {:.3g}, e.g. dt = {:.3g}; or make the contacts softer "
                            "(smaller young or kn) if the physics allows",
                            limit, 0.5 * limit));
  notes.push_back(fmt::format("granular: {}; dt = {:.4g} is {:.3g} of it (limit {})",
                              t.description, system.dt, system.dt / t.time, max_dt_fraction()));
}

}  // namespace mesopart
