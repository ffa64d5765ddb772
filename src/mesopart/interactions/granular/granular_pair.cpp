#include "mesopart/interactions/granular/granular_pair.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <tuple>
#include <type_traits>

#include "mesopart/core/deterministic_sum.hpp"
#include "mesopart/core/error.hpp"
#include "mesopart/interactions/row_sums.hpp"

#ifdef MESOPART_HAVE_OPENMP
#include <omp.h>
#endif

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
  // The batch kernel's table, indexed si * ns + sj like the pair table.
  for (int a = 0; a < ns; ++a)
    for (int b = 0; b < ns; ++b) {
      batch_laws_.push_back(law_constants(settings_, constants_(a, b)));
    }
  batch_isa_ = best_batch_isa();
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
  const bool half = list.storage() == NeighborStorage::half;
  if (work_valid_ &&
      (!half || list.builds() != work_builds_ || list.n_pairs() != work_xi_.size())) {
    store_work_history();  // the list changed: history_ remaps by tag pair from current values
    work_valid_ = false;
  }
  history_.sync(system.particles, list);
  if (half && !work_valid_) load_work_history(list);
  recorded_ = flags.contact_forces;
  if (recorded_) {
    last_fn_.resize(list.n_pairs());
    last_ft_.resize(list.n_pairs());
    last_vt_.resize(list.n_pairs());
    last_slid_.resize(list.n_pairs());
  }

  // The contacts are evaluated in batches (contact_batch.hpp): the loop gathers the touching
  // pairs, the kernel computes the law 4 contacts per instruction, the loop scatters the
  // forces in list order.
  compute_impl(system, list, flags, tally);
  computed_ = true;
  computed_builds_ = list.builds();
}

namespace {

// The phased z-layer schedule of for_each_row_in_phases (neighbor_list.hpp), one call per
// layer instead of per row: the batches of the contact loop run across the rows of a layer,
// so they need to know where a layer ends. Same phases, same layers per thread, same order
// within a layer: race-free and bit-identical for any thread count.
//
// On one thread the layers go in a wavefront instead of three sweeps (0, 3, 6, ... then 1, 4,
// ... then 2, 5, ...): 0, 3, 1, 6, 4, 2, 9, 7, 5, ... A row of layer L touches only particles
// of layers L-1..L+1, so a particle's force and torque get their contributions from at most
// three layers, any two of them at most 2 apart; the wavefront keeps the phased order of every
// two layers at most 2 apart (L % 3 == 0 before 1 before 2), hence every particle gets its
// contributions in the same order, and the same bits, as under the phases. What changes is
// the memory traffic: the phases sweep all the particle data three times per evaluation (each
// phase touches every layer once), the wavefront once, through a window of 7 layers that
// stays in the cache.
template <class VisitLayer>
void for_each_layer_in_phases(const NeighborList& list, VisitLayer&& visit_layer) {
  const auto& start = list.layer_start();
  const std::size_t n_layers = list.n_layers();
  bool one_thread = list.rows() < kParallelMinimum;
#ifdef MESOPART_HAVE_OPENMP
  one_thread = one_thread || omp_get_max_threads() == 1;
#endif
  if (one_thread) {
    for (std::size_t m = 0, done = 0; done < n_layers; ++m)
      for (const std::size_t back : {0, 2, 4}) {  // phase 0, 1, 2
        if (3 * m < back || 3 * m - back >= n_layers) continue;
        const std::size_t layer = 3 * m - back;
        visit_layer(layer, start[layer], start[layer + 1]);
        ++done;
      }
    return;
  }
  for (std::size_t phase = 0; phase < 3; ++phase) {
#pragma omp parallel for schedule(dynamic, 1) if (list.rows() >= kParallelMinimum)
    for (std::size_t layer = phase; layer < n_layers; layer += 3)
      visit_layer(layer, start[layer], start[layer + 1]);
  }
}

}  // namespace

void GranularPair::load_work_history(const NeighborList& list) {
  const auto& rows = list.layer_rows();
  const auto& offsets = list.offsets();
  const std::uint32_t* nbr = list.flat().data();
  const Vec3* xi = history_.data();
  work_start_.resize(rows.size() + 1);
  work_nbr_.resize(list.n_pairs());
  work_entry_.resize(list.n_pairs());
  work_xi_.resize(list.n_pairs());
  std::uint32_t w = 0;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    work_start_[r] = w;
    const std::uint32_t i = rows[r];
    for (std::uint32_t k = offsets[i]; k < offsets[i + 1]; ++k, ++w) {
      work_nbr_[w] = nbr[k];
      work_entry_[w] = k;
      work_xi_[w] = xi[k];
    }
  }
  work_start_[rows.size()] = w;
  work_valid_ = true;
  work_builds_ = list.builds();
}

void GranularPair::store_work_history() const {
  if (!work_valid_) return;
  Vec3* xi = history_.data();
  for (std::size_t w = 0; w < work_xi_.size(); ++w) xi[work_entry_[w]] = work_xi_[w];
}

void GranularPair::set_batch_isa(BatchIsa isa) {
  if (!batch_isa_available(isa))
    throw Error("this CPU cannot run the requested contact kernel", "pair.granular",
                "use best_batch_isa()");
  batch_isa_ = isa;
}

void GranularPair::compute_impl(System& system, const NeighborList& list, const ForceFlags& flags,
                                ForceTally& tally) {
  ParticleData& p = system.particles;
  const int ns = constants_.n_species();
  const unsigned char* frozen = frozen_flag_.data();
  const Vec3* x = p.x.data();
  const Vec3* v = p.v.data();
  const Vec3* omega = p.omega.data();
  const double* radius = p.radius.data();
  const double* mass = p.mass.data();
  const int* species = p.species.data();
  Vec3* f = p.f.data();
  Vec3* torque = p.torque.data();
  // The histories and neighbour indices the gather reads: the working copy (layer order) for
  // a half list, the list's own for a full one (whose rows go in index order anyway).
  const bool half = list.storage() == NeighborStorage::half;
  Vec3* history = half ? work_xi_.data() : history_.data();
  const std::uint32_t* const entry_of = half ? work_entry_.data() : nullptr;
  double* fn_out = last_fn_.data();
  Vec3* ft_out = last_ft_.data();
  Vec3* vt_out = last_vt_.data();
  unsigned char* slid_out = last_slid_.data();
  const auto& offsets = list.offsets();
  const std::uint32_t* nbr = list.flat().data();
  const bool advance = flags.advance_history;
  const bool record = recorded_;
  const bool want_tally = flags.energy || flags.virial;
  const BatchIsa isa = batch_isa_;

  ContactBatchParams params;
  params.settings = settings_;
  params.laws = batch_laws_.data();
  params.uniform_law = ns == 1;
  params.dt = system.dt;
  params.energy = flags.energy;

  // Appends the touching pairs of row i to the batch, calling flush(batch) whenever it is
  // full. Listed pairs that do not touch (or are both frozen) get their history reset.
  // kGeneral: species tables and frozen flags matter; without them (one species, none
  // frozen: a plain bed) the per-neighbour species look-ups go. Branch-free append: every
  // listed pair is written to the next free lane, which only a touching pair keeps (~1 listed
  // pair in 8 does not touch, too many for the branch predictor). The lane count lives in a
  // local, not in the batch, so that it is not a store-to-load chain through memory.
  // Row i's entries are nbr_w[w0 ..) and history[w0 ..), as many as the list's row i.
  // Software prefetch, kPrefetchAhead list entries ahead, of the neighbour's position,
  // velocity, spin, force, torque, radius and mass (the 24-byte Vec3 can straddle two cache
  // lines: both are fetched). Worth it only when the particle data and the list do not fit
  // the cache: at 10^5 spheres (~30 MB) it takes 15-20% off a step, at 10^4 (~3 MB, cache
  // resident) it would add 2-5% (docs/performance.md, granular section).
  const std::uint32_t n_entries = static_cast<std::uint32_t>(list.n_pairs());
  const std::size_t working_set = list.rows() * kBytesPerParticle + n_entries * kBytesPerEntry;
  const bool prefetch = prefetch_ == Prefetch::always ||
                        (prefetch_ == Prefetch::automatic && working_set > kPrefetchWorkingSet);
  auto gather_row = [&](auto general, auto prefetched, std::size_t i, std::uint32_t w0,
                        const std::uint32_t* nbr_w, ContactBatch& b, auto&& flush) {
    constexpr bool kGeneral = decltype(general)::value;
    constexpr bool kPrefetch = decltype(prefetched)::value;
    const Vec3* const xs = x;
    const Vec3* const vs = v;
    const Vec3* const ws = omega;
    const double* const rs = radius;
    const double* const ms = mass;
    Vec3* const hs = history;
    const Vec3 pos_i = xs[i], vel_i = vs[i], spin_i = ws[i];
    const double ri = rs[i];
    const int si = kGeneral ? species[i] : 0;
    const bool frozen_i = kGeneral && frozen[si] != 0;
    const double mi_eff = frozen_i ? 0.0 : ms[i];
    const auto row = static_cast<std::uint32_t>(i);
    int n = b.count;
    for (std::uint32_t k = w0, k_end = w0 + (offsets[i + 1] - offsets[i]); k < k_end; ++k) {
      const std::uint32_t j = nbr_w[k];
      if constexpr (kPrefetch) {
        if (k + kPrefetchAhead < n_entries) {
          const std::uint32_t ahead = nbr_w[k + kPrefetchAhead];
          auto fetch = [ahead](const Vec3* base, auto write) {
            const char* first = reinterpret_cast<const char*>(base + ahead);
            __builtin_prefetch(first, decltype(write)::value);
            __builtin_prefetch(first + sizeof(Vec3) - 1, decltype(write)::value);
          };
          fetch(xs, std::integral_constant<int, 0>{});
          fetch(vs, std::integral_constant<int, 0>{});
          fetch(ws, std::integral_constant<int, 0>{});
          fetch(f, std::integral_constant<int, 1>{});
          fetch(torque, std::integral_constant<int, 1>{});
          __builtin_prefetch(rs + ahead);
          __builtin_prefetch(ms + ahead);
        }
      }
      const Vec3 d = pos_i - xs[j];
      const double r2 = norm2(d);
      const double rj = rs[j];
      const double rsum = ri + rj;
      int sj = 0;
      bool frozen_j = false;
      if constexpr (kGeneral) {
        sj = species[j];
        frozen_j = frozen[sj] != 0;
      }
      const bool touching = (r2 < rsum * rsum) & (r2 != 0.0) & !(frozen_i & frozen_j);
      const Vec3 dv = vel_i - vs[j];
      const Vec3 wj = ws[j];
      const Vec3 xi = hs[k];
      const double mj = ms[j];
      b.dx[n] = d.x, b.dy[n] = d.y, b.dz[n] = d.z;
      b.dvx[n] = dv.x, b.dvy[n] = dv.y, b.dvz[n] = dv.z;
      b.wix[n] = spin_i.x, b.wiy[n] = spin_i.y, b.wiz[n] = spin_i.z;
      b.wjx[n] = wj.x, b.wjy[n] = wj.y, b.wjz[n] = wj.z;
      b.ri[n] = ri, b.rj[n] = rj;
      b.mi[n] = mi_eff, b.mj[n] = frozen_j ? 0.0 : mj;
      b.xix[n] = xi.x, b.xiy[n] = xi.y, b.xiz[n] = xi.z;
      b.law[n] = si * ns + sj;
      b.row[n] = row, b.nbr[n] = j, b.entry[n] = k;
      // A pair that does not touch resets its history; only a history that is not zero
      // already is written (a store to every entry would dirty every cache line of the
      // history each step). last_fn_/last_ft_ are read only where contacts() finds an overlap.
      const bool has_history = (xi.x != 0.0) | (xi.y != 0.0) | (xi.z != 0.0);
      if (!touching & advance & has_history) hs[k] = Vec3{};
      n += touching;
      if (n == ContactBatch::kSize) {
        b.count = n;
        flush(b);
        n = 0;
      }
    }
    b.count = n;
  };
  const bool general = ns > 1 || std::any_of(frozen_flag_.begin(), frozen_flag_.end(),
                                             [](unsigned char c) { return c != 0; });
  auto gather = [&](std::size_t i, std::uint32_t w0, const std::uint32_t* nbr_w, ContactBatch& b,
                    auto&& flush) {
    if (general) {
      if (prefetch)
        gather_row(std::true_type{}, std::true_type{}, i, w0, nbr_w, b, flush);
      else
        gather_row(std::true_type{}, std::false_type{}, i, w0, nbr_w, b, flush);
    } else {
      if (prefetch)
        gather_row(std::false_type{}, std::true_type{}, i, w0, nbr_w, b, flush);
      else
        gather_row(std::false_type{}, std::false_type{}, i, w0, nbr_w, b, flush);
    }
  };
  // What every contact of an evaluated batch stores whatever the list: the history and, on
  // the steps an observer asks for them, the forces contacts() reports (storing them every
  // step was ~10% of a 10k-sphere step and ~25% at 100k: memory traffic).
  auto store_contact = [&](const ContactBatch& b, int l) {
    const std::uint32_t k = b.entry[l];
    if (advance) history[k] = {b.xix[l], b.xiy[l], b.xiz[l]};
    if (record) {
      const std::uint32_t e = entry_of ? entry_of[k] : k;  // the list entry
      fn_out[e] = b.fn[l];
      ft_out[e] = {b.ftx[l], b.fty[l], b.ftz[l]};
      vt_out[e] = {b.vtx[l], b.vty[l], b.vtz[l]};
      slid_out[e] = b.sliding[l] != 0.0;
    }
  };

  if (half) {
    // Newton's third law: each pair once, added to i and subtracted from j, in list order.
    std::vector<ForceTally> layer_tally(want_tally ? list.n_layers() : 0);
    const auto& rows = list.layer_rows();
    for_each_layer_in_phases(list, [&](std::size_t layer, std::uint32_t begin, std::uint32_t end) {
      ForceTally* t = want_tally ? &layer_tally[layer] : nullptr;
      // The row's own force and torque are summed apart and added once the row is done, as a
      // loop over one row at a time would: every particle gets its contributions in the same
      // order, and so the same bits, as before the batching.
      std::uint32_t open_row = 0;
      Vec3 fi{}, ti{};
      bool row_open = false;
      auto close_row = [&] {
        if (!row_open) return;
        f[open_row] += fi;
        torque[open_row] += ti;
        fi = ti = Vec3{};
        row_open = false;
      };
      auto flush = [&](ContactBatch& b) {
        evaluate_contact_batch(params, b, isa);
        for (int l = 0; l < b.count; ++l) {
          const std::uint32_t i = b.row[l], j = b.nbr[l];
          if (!row_open || i != open_row) {
            close_row();
            open_row = i;
            row_open = true;
          }
          const Vec3 force{b.fx[l], b.fy[l], b.fz[l]};
          fi += force;
          f[j] -= force;
          ti += Vec3{b.tix[l], b.tiy[l], b.tiz[l]};
          torque[j] += Vec3{b.tjx[l], b.tjy[l], b.tjz[l]};
          store_contact(b, l);
          if (t) {
            if (flags.energy) t->energy += b.energy[l];
            t->virial.add_outer({b.dx[l], b.dy[l], b.dz[l]}, force);
          }
        }
        b.count = 0;
      };
      ContactBatch batch;  // uninitialised: only lanes [0, count) are ever read
      batch.count = 0;
      const std::uint32_t* const work_start = work_start_.data();
      const std::uint32_t* const work_nbr = work_nbr_.data();
      for (std::uint32_t r = begin; r < end; ++r)
        gather(rows[r], work_start[r], work_nbr, batch, flush);
      if (batch.count > 0) flush(batch);
      close_row();
    });
    for (const ForceTally& part : layer_tally) add_requested(tally, part, flags);
    return;
  }

  // Full list: every pair appears in both rows, each with its own history; each row sums
  // only its own force and torque, in list order. Energy and virial are halved per row.
  sum_full_list_rows(p.n_local(), flags, tally, [&](std::size_t i, ForceTally* t) {
    Vec3 fi{}, ti{};
    auto flush = [&](ContactBatch& b) {
      evaluate_contact_batch(params, b, isa);
      for (int l = 0; l < b.count; ++l) {
        const Vec3 force{b.fx[l], b.fy[l], b.fz[l]};
        fi += force;
        ti += Vec3{b.tix[l], b.tiy[l], b.tiz[l]};
        store_contact(b, l);
        if (t) {
          if (flags.energy) t->energy += 0.5 * b.energy[l];
          t->virial.add_outer({b.dx[l], b.dy[l], b.dz[l]}, force * 0.5);
        }
      }
      b.count = 0;
    };
    ContactBatch batch;
    batch.count = 0;
    gather(i, offsets[i], nbr, batch, flush);
    if (batch.count > 0) flush(batch);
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
  if (!recorded_)
    throw Error(
        "granular contacts were asked for, but the last force computation did not "
        "keep the contact forces",
        "pair.granular",
        "evaluate with ForceFlags::contact_forces (an Observer says so with "
        "needs_contact_forces())");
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
      rec.v_t = flip ? -last_vt_[k] : last_vt_[k];
      rec.sliding = last_slid_[k] != 0;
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
  notes.push_back(fmt::format("granular: {}; dt = {:.4g} is {:.3g} of it (limit {})", t.description,
                              system.dt, system.dt / t.time, max_dt_fraction()));
}

}  // namespace mesopart
