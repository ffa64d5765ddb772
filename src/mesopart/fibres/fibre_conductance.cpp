#include "mesopart/fibres/fibre_conductance.hpp"

// Eigen's own OpenMP loops would make the sums depend on the thread count; the solve stays
// serial so that the same input gives the same digits everywhere.
#define EIGEN_DONT_PARALLELIZE
#include <fmt/format.h>

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/OrderingMethods>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "mesopart/core/error.hpp"

namespace mesopart {

double ResistorModel::resistance(double gap) const {
  return law == Law::constant ? r0 : r0 * std::exp(std::max(gap, 0.0) / xi);
}

double ResistorModel::conductance(double gap) const {
  return law == Law::constant ? 1.0 / r0 : std::exp(-std::max(gap, 0.0) / xi) / r0;
}

const char* to_string(ConductanceSolver solver) {
  switch (solver) {
    case ConductanceSolver::automatic:
      return "automatic";
    case ConductanceSolver::cholesky:
      return "cholesky";
    case ConductanceSolver::conjugate_gradient:
      return "conjugate_gradient";
  }
  return "?";
}

const char* to_string(CgPreconditioner preconditioner) {
  switch (preconditioner) {
    case CgPreconditioner::incomplete_cholesky:
      return "incomplete_cholesky";
    case CgPreconditioner::jacobi:
      return "jacobi";
  }
  return "?";
}

namespace {

constexpr const char* kWhere = "fibre_conductance";
constexpr double kDrive = 1.0;  // V: electrode potential difference, or drop per period
constexpr std::int32_t kNone = -1;

using SpMat = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
using Vec = Eigen::VectorXd;

// One resistor: a contact (index = its position in the input), or an electrode contact, whose
// far end j is the virtual node n (lo electrode) or n + 1 (hi electrode).
struct Bond {
  std::uint32_t i = 0, j = 0;
  double g = 0.0;  // conductance
  int shift = 0;   // periodic image of j along the axis (periodic drive only)
};

// The Cholesky factor's size is known after the symbolic analysis (which allocates it, but
// touches none of it): the memory bound is checked before the numeric factorisation.
class Ldlt : public Eigen::SimplicialLDLT<SpMat, Eigen::Lower, Eigen::AMDOrdering<int>> {
 public:
  double factor_nonzeros() const { return static_cast<double>(this->m_matrix.nonZeros()); }
};

std::string gib(double bytes) {
  return fmt::format("{:.3g} GiB", bytes / (1024.0 * 1024 * 1024));
}

void validate(const FibreSet& fibres, const std::vector<FibreContact>& contacts, int axis,
              const ResistorModel& model, const ConductanceOptions& opt) {
  if (axis < 0 || axis > 2)
    throw Error(fmt::format("axis {} does not exist", axis), kWhere,
                "the conductance axis is 0, 1 or 2 (x, y or z)");
  if (!(model.r0 > 0.0) || !std::isfinite(model.r0))
    throw Error(fmt::format("contact resistance R0 = {} is not positive", model.r0), kWhere,
                "R0 is the resistance of a touching contact: give R0 > 0");
  if (model.law == ResistorModel::Law::tunnelling &&
      (!(model.xi > 0.0) || !std::isfinite(model.xi)))
    throw Error(fmt::format("tunnelling length xi = {} is not positive", model.xi), kWhere,
                "the tunnelling law R0 exp(gap / xi) needs xi > 0");
  if (fibres.empty())
    throw Error("there are no fibres", kWhere, "the network needs at least one fibre");
  if (fibres.size() >= static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()) - 2)
    throw Error(fmt::format("{} fibres: too many for the sparse solve", fibres.size()), kWhere);
  check_fibres(fibres, 0.0, kWhere);
  if (!(opt.electrode_delta >= 0.0) || !std::isfinite(opt.electrode_delta))
    throw Error(fmt::format("electrode_delta = {} is negative", opt.electrode_delta), kWhere,
                "a fibre joins an electrode when its surface is within electrode_delta >= 0 "
                "of the face");
  if (!(opt.cg_tolerance > 0.0) || !(opt.backbone_threshold >= 0.0) ||
      !std::isfinite(opt.backbone_threshold) || !(opt.max_memory_bytes > 0.0))
    throw Error("cg_tolerance and max_memory_bytes must be > 0, backbone_threshold >= 0", kWhere);
  const std::size_t n = fibres.size();
  for (std::size_t c = 0; c < contacts.size(); ++c) {
    const FibreContact& k = contacts[c];
    if (k.i >= n || k.j >= n)
      throw Error(
          fmt::format("contact {} joins fibres {} and {}, but there are {} fibres", c, k.i, k.j, n),
          kWhere, "the contacts must be those of this fibre set");
    if (!std::isfinite(k.gap))
      throw Error(fmt::format("contact {} has a gap that is not finite", c), kWhere);
    for (int d = 0; d < 3; ++d)
      if (k.shift[d] != 0 && !fibres.box.periodic(d))
        throw Error(fmt::format("contact {} has image shift {} along {}, a bounded axis", c,
                                k.shift[d], "xyz"[d]),
                    kWhere, "the contacts must be those of this box");
  }
}

}  // namespace

ConductanceResult fibre_conductance(const FibreSet& fibres,
                                    const std::vector<FibreContact>& contacts, int axis,
                                    const ResistorModel& model, const ConductanceOptions& opt) {
  validate(fibres, contacts, axis, model, opt);
  const Box& box = fibres.box;
  const std::size_t n = fibres.size();
  const std::size_t n_contacts = contacts.size();
  const bool periodic = opt.drive == ConductanceDrive::periodic ||
                        (opt.drive == ConductanceDrive::automatic && box.periodic(axis));
  if (periodic && !box.periodic(axis))
    throw Error(fmt::format("a periodic drive along {}, but the box is bounded along {}",
                            "xyz"[axis], "xyz"[axis]),
                kWhere, "use drive = electrodes (or automatic) on a bounded axis");
  const double lo = box.lo()[axis], hi = box.hi()[axis], length = box.length(axis);
  const auto lo_node = static_cast<std::uint32_t>(n), hi_node = static_cast<std::uint32_t>(n + 1);

  ConductanceResult res;
  res.periodic_drive = periodic;

  // Centres folded as the contact finder folds them: the shifts refer to these.
  std::vector<double> x(n);
  for (std::size_t f = 0; f < n; ++f) {
    Vec3 c = fibres.centre[f];
    Image ignored{0, 0, 0};
    box.wrap(c, ignored);
    x[f] = c[axis];
  }

  // The resistors. A bond is live when it can carry current: a non-zero conductance (a wide
  // tunnelling gap underflows to none), not cut by an electrode face, and not a self-bond
  // that closes no loop along the axis.
  std::vector<Bond> bonds;
  bonds.reserve(n_contacts + 16);
  std::vector<std::uint8_t> on;
  on.reserve(n_contacts + 16);
  for (const FibreContact& k : contacts) {
    const int s = k.shift[axis];
    Bond b{k.i, k.j, model.conductance(k.gap), periodic ? s : 0};
    bool live = b.g > 0.0;
    if (!periodic && s != 0) live = false;  // crosses the face where an electrode sits
    if (b.i == b.j && b.shift == 0) live = false;
    bonds.push_back(b);
    on.push_back(live ? 1 : 0);
  }
  if (!periodic)
    for (std::size_t f = 0; f < n; ++f) {
      const double u = norm(fibres.axis[f]);
      const double reach =
          fibres.half_segment(f) * std::abs(fibres.axis[f][axis]) / u + 0.5 * fibres.diameter[f];
      const double gap[2] = {x[f] - reach - lo, hi - (x[f] + reach)};
      for (int side = 0; side < 2; ++side) {
        if (!(gap[side] <= opt.electrode_delta)) continue;
        const Bond b{static_cast<std::uint32_t>(f), side == 0 ? lo_node : hi_node,
                     model.conductance(gap[side]), 0};
        res.electrode_contacts.push_back({static_cast<std::uint32_t>(f), side, gap[side], 0.0});
        bonds.push_back(b);
        on.push_back(b.g > 0.0 ? 1 : 0);
      }
    }
  const std::size_t n_bonds = bonds.size();

  // Adjacency of the live bonds (fibres only; the electrodes are never walked through).
  std::vector<std::uint32_t> start(n + 1, 0), adj;
  for (std::size_t b = 0; b < n_bonds; ++b) {
    if (!on[b]) continue;
    ++start[bonds[b].i + 1];
    if (bonds[b].j < n) ++start[bonds[b].j + 1];
  }
  for (std::size_t f = 0; f < n; ++f) start[f + 1] += start[f];
  adj.resize(start[n]);
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t b = 0; b < n_bonds; ++b) {
      if (!on[b]) continue;
      adj[fill[bonds[b].i]++] = static_cast<std::uint32_t>(b);
      if (bonds[b].j < n) adj[fill[bonds[b].j]++] = static_cast<std::uint32_t>(b);
    }
  }

  // Clusters by breadth-first search. Each fibre gets the image offset (along the axis) of
  // the copy reached; reaching a fibre again at another offset means the cluster wraps.
  std::vector<std::int32_t> cluster(n, kNone);
  std::vector<std::uint8_t> carries;  // per cluster
  {
    std::vector<std::int64_t> offset(n, 0);
    std::vector<std::uint32_t> queue;
    queue.reserve(n);
    for (std::size_t seed = 0; seed < n; ++seed) {
      if (cluster[seed] != kNone) continue;
      const auto id = static_cast<std::int32_t>(carries.size());
      bool touches_lo = false, touches_hi = false, wraps = false;
      queue.clear();
      queue.push_back(static_cast<std::uint32_t>(seed));
      cluster[seed] = id;
      for (std::size_t q = 0; q < queue.size(); ++q) {
        const std::uint32_t f = queue[q];
        for (std::uint32_t e = start[f]; e < start[f + 1]; ++e) {
          const Bond& b = bonds[adj[e]];
          if (b.j == lo_node) {
            touches_lo = true;
            continue;
          }
          if (b.j == hi_node) {
            touches_hi = true;
            continue;
          }
          if (b.i == b.j) {
            wraps = true;
            continue;
          }  // live self-bond: shift != 0
          const std::uint32_t other = b.i == f ? b.j : b.i;
          const std::int64_t expect = b.i == f ? offset[f] + b.shift : offset[f] - b.shift;
          if (cluster[other] == kNone) {
            cluster[other] = id;
            offset[other] = expect;
            queue.push_back(other);
          } else if (offset[other] != expect) {
            wraps = true;
          }
        }
      }
      carries.push_back(periodic ? wraps : (touches_lo && touches_hi));
    }
  }
  std::vector<std::uint8_t> active(n, 0);
  for (std::size_t f = 0; f < n; ++f) {
    active[f] = carries[static_cast<std::size_t>(cluster[f])];
    res.conducting_fibres += active[f];
  }
  for (std::size_t b = 0; b < n_bonds; ++b)
    if (on[b] && !active[bonds[b].i]) on[b] = 0;

  // Dead ends: a fibre with one live bond carries no current. Strip them (and what becomes
  // a dead end after) so that they are neither solved nor left to round-off.
  std::vector<std::uint32_t> degree(n, 0);
  std::vector<std::uint8_t> pruned(n, 0);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> prune_order;  // fibre, its last bond
  {
    for (std::size_t f = 0; f < n; ++f)
      for (std::uint32_t e = start[f]; e < start[f + 1]; ++e) degree[f] += on[adj[e]];
    std::vector<std::uint32_t> stack;
    for (std::size_t f = 0; f < n; ++f)
      if (active[f] && degree[f] == 1) stack.push_back(static_cast<std::uint32_t>(f));
    while (!stack.empty()) {
      const std::uint32_t f = stack.back();
      stack.pop_back();
      if (pruned[f] || degree[f] != 1) continue;
      std::uint32_t last = 0;
      for (std::uint32_t e = start[f]; e < start[f + 1]; ++e)
        if (on[adj[e]]) last = adj[e];
      on[last] = 0;
      pruned[f] = 1;
      degree[f] = 0;
      prune_order.emplace_back(f, last);
      const Bond& b = bonds[last];
      const std::uint32_t other = b.i == f ? b.j : b.i;
      if (other < n && --degree[other] == 1) stack.push_back(other);
    }
    res.pruned_fibres = prune_order.size();
  }

  // Unknowns: the remaining fibres of the current-carrying clusters, less one grounded fibre
  // per cluster in the periodic drive (there phi is fixed only up to a constant).
  std::vector<std::int32_t> index(n, kNone);
  std::vector<std::uint8_t> grounded(n, 0);
  std::size_t m = 0;
  {
    std::vector<std::uint8_t> has_ground(carries.size(), 0);
    for (std::size_t f = 0; f < n; ++f) {
      if (!active[f] || pruned[f]) continue;
      const auto c = static_cast<std::size_t>(cluster[f]);
      if (periodic && !has_ground[c]) {
        has_ground[c] = 1;
        grounded[f] = 1;
        continue;
      }
      index[f] = static_cast<std::int32_t>(m++);
    }
  }
  res.unknowns = m;
  std::size_t off_diagonal = 0;
  for (std::size_t b = 0; b < n_bonds; ++b)
    if (on[b] && bonds[b].j < n && bonds[b].i != bonds[b].j && index[bonds[b].i] != kNone &&
        index[bonds[b].j] != kNone)
      ++off_diagonal;

  // Memory: what is held already (bonds, adjacency, per-fibre arrays), the triplets and the
  // matrix (lower triangle, twice during assembly), the solver's vectors and, for CG with
  // incomplete Cholesky, a factor about the size of a permuted matrix copy (times two, for
  // its fill). The Cholesky factor is added once its symbolic analysis has sized it.
  const double nnz = static_cast<double>(m + off_diagonal);
  const double held =
      static_cast<double>(n_bonds) * (sizeof(Bond) + 9.0) + static_cast<double>(n) * 40.0;
  const double matrix = 16.0 * nnz + 2.0 * (12.0 * nnz + 4.0 * static_cast<double>(m));
  const double vectors = 10.0 * 8.0 * static_cast<double>(m);
  ConductanceSolver solver = opt.solver;
  if (solver == ConductanceSolver::automatic)
    solver = m <= opt.direct_max_unknowns ? ConductanceSolver::cholesky
                                          : ConductanceSolver::conjugate_gradient;
  const double preconditioner =
      opt.preconditioner == CgPreconditioner::incomplete_cholesky ? 2.0 * 2.0 * 12.0 * nnz : 0.0;
  double estimate = held + matrix + vectors +
                    (solver == ConductanceSolver::conjugate_gradient ? preconditioner : 0.0);
  auto refuse = [&](const std::string& what, const std::string& hint) {
    throw Error(fmt::format("{}: about {} for {} unknowns, over the bound max_memory_bytes = {}",
                            what, gib(estimate), m, gib(opt.max_memory_bytes)),
                kWhere, hint);
  };
  if (estimate > opt.max_memory_bytes)
    refuse("the conductance solve is too large",
           "raise max_memory_bytes if the machine has the memory, or analyse a smaller network");

  // The reduced Laplacian (lower triangle) and right-hand side. Kirchhoff at fibre i: the
  // currents out of it, g (phi_i - phi_j + s V) for a bond to the image s of j, sum to zero.
  Vec rhs = Vec::Zero(static_cast<Eigen::Index>(m));
  SpMat a(static_cast<Eigen::Index>(m), static_cast<Eigen::Index>(m));
  {
    std::vector<double> diag(m, 0.0);
    std::vector<Eigen::Triplet<double, int>> triplets;
    triplets.reserve(m + off_diagonal);
    for (std::size_t b = 0; b < n_bonds; ++b) {
      if (!on[b]) continue;
      const Bond& k = bonds[b];
      const std::int32_t ui = index[k.i];
      if (k.j >= n) {  // an electrode: a known potential (1 at lo, 0 at hi)
        if (ui == kNone) continue;
        diag[static_cast<std::size_t>(ui)] += k.g;
        if (k.j == lo_node) rhs[ui] += k.g * kDrive;
        continue;
      }
      if (k.i == k.j) continue;  // a loop onto itself: no term in phi, and its s V terms cancel
      const std::int32_t uj = index[k.j];
      const double drive = k.g * k.shift * kDrive;
      if (ui != kNone) {
        diag[static_cast<std::size_t>(ui)] += k.g;
        rhs[ui] -= drive;
      }
      if (uj != kNone) {
        diag[static_cast<std::size_t>(uj)] += k.g;
        rhs[uj] += drive;
      }
      if (ui != kNone && uj != kNone)
        triplets.emplace_back(std::max(ui, uj), std::min(ui, uj), -k.g);
    }
    for (std::size_t u = 0; u < m; ++u)
      triplets.emplace_back(static_cast<int>(u), static_cast<int>(u), diag[u]);
    a.setFromTriplets(triplets.begin(), triplets.end());
  }

  // Solve.
  Vec phi = Vec::Zero(static_cast<Eigen::Index>(m));
  if (m > 0 && solver == ConductanceSolver::cholesky) {
    Ldlt ldlt;
    ldlt.analyzePattern(a);
    const double with_factor = estimate + 12.0 * ldlt.factor_nonzeros() + 12.0 * nnz;
    if (with_factor > opt.max_memory_bytes) {
      if (opt.solver == ConductanceSolver::cholesky) {
        estimate = with_factor;
        refuse(
            fmt::format("the Cholesky factor would have {:.4g} non-zeros", ldlt.factor_nonzeros()),
            "use solver = conjugate_gradient, or raise max_memory_bytes");
      }
      solver = ConductanceSolver::conjugate_gradient;  // automatic: fall back
      estimate += preconditioner;
    } else {
      estimate = with_factor;
      ldlt.factorize(a);
      if (ldlt.info() != Eigen::Success)
        throw Error("the Cholesky factorisation of the network Laplacian failed", kWhere,
                    "use solver = conjugate_gradient");
      phi = ldlt.solve(rhs);
    }
  }
  if (m > 0 && solver == ConductanceSolver::conjugate_gradient) {
    if (estimate > opt.max_memory_bytes)
      refuse("the conjugate-gradient solve is too large", "raise max_memory_bytes");
    const auto max_iterations =
        static_cast<Eigen::Index>(opt.cg_max_iterations > 0 ? opt.cg_max_iterations : 10 * m);
    auto run = [&](auto& cg) {
      cg.setTolerance(opt.cg_tolerance);
      cg.setMaxIterations(max_iterations);
      cg.compute(a);
      if (cg.info() != Eigen::Success)
        throw Error("the preconditioner of the network Laplacian failed", kWhere,
                    "use preconditioner = jacobi or solver = cholesky");
      phi = cg.solve(rhs);
      res.iterations = static_cast<std::size_t>(cg.iterations());
      if (cg.info() != Eigen::Success)
        throw Error(fmt::format("conjugate gradients did not converge: relative residual {:.3g} "
                                "after {} iterations (tolerance {:.3g})",
                                cg.error(), cg.iterations(), opt.cg_tolerance),
                    kWhere, "raise cg_max_iterations or cg_tolerance, or use solver = cholesky");
    };
    if (opt.preconditioner == CgPreconditioner::incomplete_cholesky) {
      Eigen::ConjugateGradient<
          SpMat, Eigen::Lower,
          Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::AMDOrdering<int>>>
          cg;
      run(cg);
    } else {
      Eigen::ConjugateGradient<SpMat, Eigen::Lower, Eigen::DiagonalPreconditioner<double>> cg;
      run(cg);
    }
    res.preconditioner = opt.preconditioner;
  }
  res.solver = solver;
  res.memory_estimate_bytes = estimate;
  if (m > 0) {
    const Vec r = rhs - a.selfadjointView<Eigen::Lower>() * phi;
    const double b_norm = rhs.norm();
    res.relative_residual = b_norm > 0.0 ? r.norm() / b_norm : r.norm();
  }

  // Potentials: solved, grounded, then the dead ends outwards from where they hang (their
  // one bond carries nothing, so across it g (phi_i - phi_j + s V) = 0).
  res.potential.assign(n, std::numeric_limits<double>::quiet_NaN());
  for (std::size_t f = 0; f < n; ++f) {
    if (index[f] != kNone) res.potential[f] = phi[index[f]];
    if (grounded[f]) res.potential[f] = 0.0;
  }
  for (auto it = prune_order.rbegin(); it != prune_order.rend(); ++it) {
    const auto [f, bond] = *it;
    const Bond& b = bonds[bond];
    if (b.j == lo_node)
      res.potential[f] = kDrive;
    else if (b.j == hi_node)
      res.potential[f] = 0.0;
    else if (b.j == f)
      res.potential[f] = res.potential[b.i] + b.shift * kDrive;
    else
      res.potential[f] = res.potential[b.j] - b.shift * kDrive;
  }

  // Currents of the bonds still live (all others carry none), and what they add up to.
  res.contact_current.assign(n_contacts, 0.0);
  res.throughput.assign(n, 0.0);
  std::vector<double> net(n, 0.0);  // current out of each fibre
  double section = 0.0, moment = 0.0;
  std::size_t electrode = 0;
  for (std::size_t b = 0; b < n_bonds; ++b) {
    const Bond& k = bonds[b];
    double current = 0.0;
    if (on[b]) {
      if (k.j == lo_node)
        current = k.g * (kDrive - res.potential[k.i]);
      else if (k.j == hi_node)
        current = k.g * res.potential[k.i];
      else
        current = k.g * (res.potential[k.i] - res.potential[k.j] + k.shift * kDrive);
      res.dissipation += current * current / k.g;
    }
    res.throughput[k.i] += 0.5 * std::abs(current);
    if (b < n_contacts) {
      res.contact_current[b] = current;
      res.throughput[k.j] += 0.5 * std::abs(current);
      net[k.i] += current;
      net[k.j] -= current;
      section += current * k.shift;
      moment += current * (x[k.j] + k.shift * length - x[k.i]);
    } else {
      res.electrode_contacts[electrode++].current = current;
      if (k.j == lo_node) {
        net[k.i] -= current;
        section += current;
        moment += current * (x[k.i] - lo);
      } else {
        net[k.i] += current;
        moment += current * (hi - x[k.i]);
      }
    }
  }
  res.current = section;
  res.current_volume_average = moment / length;
  res.conductance = res.current / kDrive;

  const double total = std::abs(res.current);
  res.backbone.assign(n, 0);
  for (std::size_t f = 0; f < n; ++f) {
    if (total > 0.0)
      res.kirchhoff_residual = std::max(res.kirchhoff_residual, std::abs(net[f]) / total);
    if (total > 0.0 && res.throughput[f] > opt.backbone_threshold * total) {
      res.backbone[f] = 1;
      ++res.backbone_size;
    }
  }
  res.backbone_fraction = static_cast<double>(res.backbone_size) / static_cast<double>(n);
  return res;
}

}  // namespace mesopart
