#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "mesopart/core/error.hpp"
#include "mesopart/fibres/fibre_conductance.hpp"
#include "mesopart/fibres/fibre_set.hpp"
#include "mesopart/fibres/segment_distance.hpp"

using namespace mesopart;

namespace {

constexpr double kRadius = 0.25;  // lattice nodes are spheres (L = D = 0.5) at unit spacing

struct Network {
  FibreSet fibres;
  std::vector<FibreContact> contacts;
};

// A simple cubic lattice of m layers along x (axis 0) by n x n across: node (a, b, c) is a
// sphere at (a, b, c) + 0.5, in the box [0, m) x [0, n) x [0, n), joined to its nearest
// neighbours (gap 0.5). With wrap_x (wrap_t) the box is periodic along x (y and z) and the
// bonds across that boundary are there, written as the contact finder writes them: i < j,
// the image of j that touches i (here the far layer seen one period back, shift -1).
// Every layer-0 sphere is 0.25 above the lo face, every last-layer sphere 0.25 below hi.
Network cubic_lattice(int n, int m, bool wrap_x, bool wrap_t) {
  Network net;
  net.fibres.box = Box({0, 0, 0}, {double(m), double(n), double(n)}, {wrap_x, wrap_t, wrap_t});
  auto id = [&](int a, int b, int c) { return std::uint32_t(a + m * (b + n * c)); };
  for (int c = 0; c < n; ++c)
    for (int b = 0; b < n; ++b)
      for (int a = 0; a < m; ++a)
        net.fibres.add({a + 0.5, b + 0.5, c + 0.5}, {1, 0, 0}, 2 * kRadius, 2 * kRadius);
  const int dims[3] = {m, n, n};
  const bool wraps[3] = {wrap_x, wrap_t, wrap_t};
  for (int c = 0; c < n; ++c)
    for (int b = 0; b < n; ++b)
      for (int a = 0; a < m; ++a)
        for (int d = 0; d < 3; ++d) {
          int q[3] = {a, b, c};
          // The last layer joins the first through the boundary (with 2 layers that is a
          // second bond between the same pair; with 1 it would be a fibre meeting itself).
          if (q[d] == dims[d] - 1 && !(wraps[d] && dims[d] >= 2)) continue;
          ++q[d];
          Image shift{0, 0, 0};
          if (q[d] == dims[d]) {
            q[d] = 0;
            shift[d] = -1;
          }
          const std::uint32_t i = id(a, b, c), j = id(q[0], q[1], q[2]);
          FibreContact k;
          if (shift[d] == 0) {
            k.i = i;
            k.j = j;
          } else {  // the wrapped neighbour has the smaller index: it is i, seeing j one back
            k.i = j;
            k.j = i;
          }
          k.shift = shift;
          k.gap = 1.0 - 2 * kRadius;
          net.contacts.push_back(k);
        }
  return net;
}

ConductanceOptions with_solver(ConductanceSolver s,
                               CgPreconditioner p = CgPreconditioner::incomplete_cholesky) {
  ConductanceOptions o;
  o.solver = s;
  o.preconditioner = p;
  o.electrode_delta = 0.3;  // layer 0 and layer m-1 reach the faces (gap 0.25)
  return o;
}

const ConductanceOptions kCholesky = with_solver(ConductanceSolver::cholesky);
const ConductanceOptions kCgIchol = with_solver(ConductanceSolver::conjugate_gradient);
const ConductanceOptions kCgJacobi =
    with_solver(ConductanceSolver::conjugate_gradient, CgPreconditioner::jacobi);

// Cholesky is exact to round-off; conjugate gradients to their tolerance (relative to |b|).
double tol(const ConductanceOptions& o) {
  return o.solver == ConductanceSolver::cholesky ? 1e-12 : 1e-9;
}

ResistorModel constant(double r0) {
  return {ResistorModel::Law::constant, r0, 1.0};
}
ResistorModel tunnelling(double r0, double xi) {
  return {ResistorModel::Law::tunnelling, r0, xi};
}

// Net current out of every fibre, from the per-bond currents the result reports.
std::vector<double> net_currents(const FibreSet& f, const std::vector<FibreContact>& contacts,
                                 const ConductanceResult& r) {
  std::vector<double> net(f.size(), 0.0);
  for (std::size_t b = 0; b < contacts.size(); ++b) {
    net[contacts[b].i] += r.contact_current[b];
    net[contacts[b].j] -= r.contact_current[b];
  }
  for (const ElectrodeContact& e : r.electrode_contacts)
    net[e.fibre] += e.side == 0 ? -e.current : e.current;
  return net;
}

void expect_consistent(const Network& net, const ConductanceResult& r, double tol) {
  const double total = std::abs(r.current);
  ASSERT_GT(total, 0.0);
  for (double x : net_currents(net.fibres, net.contacts, r)) EXPECT_LE(std::abs(x), tol * total);
  EXPECT_LE(r.kirchhoff_residual, tol);
  EXPECT_NEAR(r.current_volume_average, r.current, tol * total);
  EXPECT_NEAR(r.dissipation, r.conductance, tol * total);  // P = G V^2, V = 1
  if (!r.periodic_drive) {
    double into = 0, out = 0;
    for (const ElectrodeContact& e : r.electrode_contacts) (e.side == 0 ? into : out) += e.current;
    EXPECT_NEAR(into, out, tol * total);
    EXPECT_NEAR(into, r.current, tol * total);
  }
}

TEST(FibreConductance, TunnellingLaw) {
  const ResistorModel t = tunnelling(2.0, 0.2);
  EXPECT_DOUBLE_EQ(t.resistance(-0.3), 2.0);  // overlapping: R0
  EXPECT_DOUBLE_EQ(t.resistance(0.0), 2.0);
  EXPECT_NEAR(t.resistance(0.4), 2.0 * std::exp(2.0), 1e-12);
  EXPECT_NEAR(t.conductance(0.4), std::exp(-2.0) / 2.0, 1e-15);
  EXPECT_EQ(t.conductance(1e4), 0.0);  // underflows to no bond rather than R = inf
  const ResistorModel c = constant(3.0);
  EXPECT_DOUBLE_EQ(c.resistance(0.7), 3.0);
  EXPECT_DOUBLE_EQ(c.conductance(-1.0), 1.0 / 3.0);
}

// Each of the n^2 chains is m - 1 lattice resistors plus one electrode resistor at each end,
// all in series; the chains are in parallel and, by symmetry, the transverse bonds carry
// nothing: G = n^2 / ((m - 1) R_bond + 2 R_electrode).
TEST(FibreConductance, CubicLatticeBetweenElectrodesIsAnalytic) {
  const int n = 4, m = 6;
  for (bool wrap_t : {false, true}) {
    const Network net = cubic_lattice(n, m, false, wrap_t);
    for (const ConductanceOptions& o : {kCholesky, kCgIchol, kCgJacobi}) {
      const ConductanceResult r = fibre_conductance(net.fibres, net.contacts, 0, constant(2.0), o);
      EXPECT_FALSE(r.periodic_drive);
      EXPECT_NEAR(r.conductance, n * n / ((m + 1) * 2.0), tol(o));
      EXPECT_EQ(r.electrode_contacts.size(), std::size_t(2 * n * n));
      EXPECT_EQ(r.backbone_size, std::size_t(n * n * m));
      EXPECT_DOUBLE_EQ(r.backbone_fraction, 1.0);
      // Every chain node passes the chain's current; layer a sits at 1 - (a + 1) / (m + 1).
      for (std::size_t f = 0; f < net.fibres.size(); ++f) {
        EXPECT_NEAR(r.throughput[f], r.current / (n * n), tol(o));
        const double a = std::floor(net.fibres.centre[f].x);
        EXPECT_NEAR(r.potential[f], 1.0 - (a + 1) / (m + 1), tol(o));
      }
      expect_consistent(net, r, tol(o));
    }
    // Tunnelling: bond gaps 0.5, electrode gaps 0.25.
    const double r0 = 1.5, xi = 0.3;
    const ConductanceResult r =
        fibre_conductance(net.fibres, net.contacts, 0, tunnelling(r0, xi), kCholesky);
    const double chain = (m - 1) * r0 * std::exp(0.5 / xi) + 2 * r0 * std::exp(0.25 / xi);
    EXPECT_NEAR(r.conductance, n * n / chain, 1e-12 * n * n / chain);
  }
}

// The periodic drive: a drop V = 1 per period of m lattice resistors along x, so each of the
// n^2 chains carries V / (m R0): G = n^2 / (m R0), with no electrodes at all.
TEST(FibreConductance, CubicLatticeWithPeriodicDropIsAnalytic) {
  const int n = 3;
  for (int m : {2, 5}) {  // m = 2: two bonds between each pair, one through the boundary
    for (bool wrap_t : {false, true}) {
      const Network net = cubic_lattice(n, m, true, wrap_t);
      for (const ConductanceOptions& o : {kCholesky, kCgIchol, kCgJacobi}) {
        const ConductanceResult r =
            fibre_conductance(net.fibres, net.contacts, 0, constant(2.0), o);
        EXPECT_TRUE(r.periodic_drive);
        EXPECT_TRUE(r.electrode_contacts.empty());
        EXPECT_NEAR(r.conductance, n * n / (m * 2.0), tol(o)) << "m " << m;
        EXPECT_EQ(r.backbone_size, std::size_t(n * n * m));
        // The current runs along +x: every x bond carries +V / (m R0) from i to j's image
        // displaced by its shift, and the drop per bond is the same.
        for (std::size_t b = 0; b < net.contacts.size(); ++b) {
          const FibreContact& k = net.contacts[b];
          const Vec3 d =
              net.fibres.centre[k.j] - net.fibres.centre[k.i] +
              Vec3{k.shift[0] * double(m), k.shift[1] * double(n), k.shift[2] * double(n)};
          const double expect = std::abs(d.x) > 0.5 ? (d.x > 0 ? 1.0 : -1.0) / (m * 2.0) : 0.0;
          EXPECT_NEAR(r.contact_current[b], expect, tol(o));
        }
        expect_consistent(net, r, tol(o));
      }
    }
  }
}

// Electrodes forced onto a periodic axis cut the bonds across the face: the lattice then
// behaves as the bounded one.
TEST(FibreConductance, ElectrodesOnAPeriodicAxisCutTheBoundary) {
  const int n = 3, m = 5;
  const Network net = cubic_lattice(n, m, true, true);
  ConductanceOptions o = kCholesky;
  o.drive = ConductanceDrive::electrodes;
  const ConductanceResult r = fibre_conductance(net.fibres, net.contacts, 0, constant(1.0), o);
  EXPECT_FALSE(r.periodic_drive);
  EXPECT_NEAR(r.conductance, n * n / (m + 1.0), 1e-12);
  expect_consistent(net, r, 1e-12);
}

// Spheres along x in a bounded box, contacts by hand (the solve reads the gaps as given).
Network spheres_along_x(const std::vector<double>& xs) {
  Network net;
  net.fibres.box = Box({0, 0, 0}, {10, 4, 4}, {false, true, true});
  for (double x : xs) net.fibres.add({x, 2, 2}, {0, 0, 1}, 2 * kRadius, 2 * kRadius);
  return net;
}

void join(Network& net, std::uint32_t i, std::uint32_t j, double gap, Image shift = {0, 0, 0}) {
  net.contacts.push_back({i, j, shift, gap});
}

TEST(FibreConductance, SeriesAndParallelByHand) {
  const ResistorModel t = tunnelling(1.5, 0.2);
  ConductanceOptions o = kCholesky;
  o.electrode_delta = 0.3;
  {  // series: lo - A - B - C - hi, the electrode gaps 0.25 (A) and -0.15 (C protrudes)
    Network net = spheres_along_x({0.5, 5, 9.9});
    join(net, 0, 1, 0.1);
    join(net, 1, 2, 0.3);
    const ConductanceResult r = fibre_conductance(net.fibres, net.contacts, 0, t, o);
    const double rs = t.resistance(0.25) + t.resistance(0.1) + t.resistance(0.3) + 1.5;
    EXPECT_NEAR(r.conductance, 1.0 / rs, 1e-14);
    ASSERT_EQ(r.electrode_contacts.size(), 2u);
    EXPECT_NEAR(r.electrode_contacts[1].gap, -0.15, 1e-12);
    EXPECT_NEAR(r.potential[0], 1.0 - t.resistance(0.25) / rs, 1e-14);
    expect_consistent(net, r, 1e-13);
  }
  {  // parallel: A - {B, C} - D, then a bridge B - C that carries nothing when balanced
    Network net = spheres_along_x({0.5, 4, 6, 9.5});
    join(net, 0, 1, 0.1);
    join(net, 1, 3, 0.2);
    join(net, 0, 2, 0.05);
    join(net, 2, 3, 0.4);
    const double rb = t.resistance(0.1) + t.resistance(0.2),
                 rc = t.resistance(0.05) + t.resistance(0.4);
    const double re = 2 * t.resistance(0.25);
    const ConductanceResult r = fibre_conductance(net.fibres, net.contacts, 0, t, o);
    EXPECT_NEAR(r.conductance, 1.0 / (re + 1.0 / (1.0 / rb + 1.0 / rc)), 1e-14);
    expect_consistent(net, r, 1e-13);

    Network balanced = spheres_along_x({0.5, 4, 6, 9.5});
    join(balanced, 0, 1, 0.1);
    join(balanced, 1, 3, 0.2);
    join(balanced, 0, 2, 0.1);
    join(balanced, 2, 3, 0.2);
    join(balanced, 1, 2, 0.0);
    const ConductanceResult rb2 = fibre_conductance(balanced.fibres, balanced.contacts, 0, t, o);
    EXPECT_NEAR(rb2.conductance, 1.0 / (re + 0.5 * rb), 1e-14);
    EXPECT_NEAR(rb2.contact_current[4], 0.0, 1e-14);
  }
}

TEST(FibreConductance, DanglingBranchesCarryNothing) {
  // Chain lo - 0 - 1 - 2 - hi; a tree 3 - 4 hangs from 1, a loop 5 - 6 - 7 - 5 from 2.
  Network net = spheres_along_x({0.5, 3, 6, 3, 3, 6, 6, 6.5});
  net.fibres.centre[3].y = 1;
  net.fibres.centre[4].y = 0.5;
  net.fibres.centre[5].y = 3;
  net.fibres.centre[6].y = 3.5;
  net.fibres.centre[7].y = 3.5;
  join(net, 0, 1, 0.0);
  join(net, 1, 2, 0.0);
  join(net, 1, 3, 0.0);
  join(net, 3, 4, 0.0);
  join(net, 2, 5, 0.0);
  join(net, 5, 6, 0.0);
  join(net, 6, 7, 0.0);
  join(net, 5, 7, 0.0);
  net.fibres.centre[2].x = 9.5;  // 2 reaches the hi face
  for (const ConductanceOptions& o : {kCholesky, kCgIchol, kCgJacobi}) {
    const ConductanceResult r = fibre_conductance(net.fibres, net.contacts, 0, constant(1.0), o);
    EXPECT_NEAR(r.conductance, 1.0 / 4.0, tol(o));
    EXPECT_EQ(r.conducting_fibres, 8u);
    EXPECT_EQ(r.pruned_fibres, 2u);  // the tree; the loop is not a dead end by degree
    EXPECT_EQ(r.backbone_size, 3u);
    for (std::uint32_t f : {0u, 1u, 2u}) EXPECT_TRUE(r.backbone[f]);
    for (std::uint32_t f : {3u, 4u, 5u, 6u, 7u}) EXPECT_FALSE(r.backbone[f]) << f;
    EXPECT_EQ(r.contact_current[2], 0.0);
    EXPECT_EQ(r.contact_current[3], 0.0);
    EXPECT_EQ(r.potential[3], r.potential[1]);
    EXPECT_EQ(r.potential[4], r.potential[1]);
    EXPECT_NEAR(r.potential[6], r.potential[2], tol(o));
    EXPECT_NEAR(r.backbone_fraction, 3.0 / 8.0, 1e-15);
    expect_consistent(net, r, tol(o));
  }
}

TEST(FibreConductance, NoConductingPathGivesZero) {
  // Cluster {0, 1} touches lo only; cluster {2, 3} touches hi only.
  Network net = spheres_along_x({0.5, 3, 7, 9.5});
  join(net, 0, 1, 0.0);
  join(net, 2, 3, 0.0);
  const ConductanceResult r =
      fibre_conductance(net.fibres, net.contacts, 0, constant(1.0), kCholesky);
  EXPECT_EQ(r.conductance, 0.0);
  EXPECT_EQ(r.current, 0.0);
  EXPECT_EQ(r.conducting_fibres, 0u);
  EXPECT_EQ(r.unknowns, 0u);
  EXPECT_EQ(r.backbone_size, 0u);
  for (double p : r.potential) EXPECT_TRUE(std::isnan(p));  // floating
  // Joined by a gap the tunnelling law turns into no bond at all: still nothing.
  join(net, 1, 2, 1e4);
  const ConductanceResult t =
      fibre_conductance(net.fibres, net.contacts, 0, tunnelling(1.0, 0.1), kCholesky);
  EXPECT_EQ(t.conductance, 0.0);
  // A cluster that does not wrap the periodic axis (it wraps y and z only) carries nothing,
  // and a conducting cluster beside a floating one is unaffected by it.
  const Network open = cubic_lattice(3, 4, false, true);
  Network wrapless = open;
  wrapless.fibres.box = Box({0, 0, 0}, {4, 3, 3}, {true, true, true});
  EXPECT_EQ(fibre_conductance(wrapless.fibres, wrapless.contacts, 0, constant(1.0)).conductance,
            0.0);
  EXPECT_GT(fibre_conductance(wrapless.fibres, wrapless.contacts, 1, constant(1.0)).conductance,
            0.0);
}

// Random spherocylinders; contacts by brute force over all pairs and all images in reach.
Network random_rods(int count, double box_length, bool bounded_x, std::uint64_t seed,
                    double delta) {
  Network net;
  net.fibres.box = Box({0, 0, 0}, {box_length, box_length, box_length}, {!bounded_x, true, true});
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1), g(-1, 1);
  for (int k = 0; k < count; ++k) {
    Vec3 a{g(rng), g(rng), g(rng)};
    while (norm(a) < 0.1 || norm(a) > 1) a = {g(rng), g(rng), g(rng)};
    const double length = 2.0 + 2.0 * u(rng);
    net.fibres.add({box_length * u(rng), box_length * u(rng), box_length * u(rng)}, a, length, 0.2);
  }
  const FibreSet& f = net.fibres;
  for (std::uint32_t i = 0; i < f.size(); ++i)
    for (std::uint32_t j = i + 1; j < f.size(); ++j)
      for (int sx = -1; sx <= 1; ++sx)
        for (int sy = -1; sy <= 1; ++sy)
          for (int sz = -1; sz <= 1; ++sz) {
            const Image s{sx, sy, sz};
            bool ok = true;
            Vec3 cj = f.centre[j];
            for (int d = 0; d < 3; ++d) {
              if (s[d] != 0 && !f.box.periodic(d)) ok = false;
              cj[d] += s[d] * box_length;
            }
            if (!ok) continue;
            const SegmentClosest c = closest_points(f.centre[i], f.axis[i], f.half_segment(i), cj,
                                                    f.axis[j], f.half_segment(j));
            const double gap = std::sqrt(c.distance2) - 0.5 * (f.diameter[i] + f.diameter[j]);
            if (gap < delta) net.contacts.push_back({i, j, s, gap});
          }
  return net;
}

TEST(FibreConductance, KirchhoffHoldsOnRandomNetworksAndSolversAgree) {
  const double delta = 0.3;
  for (bool bounded : {true, false}) {
    for (std::uint64_t seed : {1u, 2u}) {
      const Network net = random_rods(300, 8.0, bounded, seed, delta);
      ConductanceOptions o = kCholesky;
      o.electrode_delta = delta;
      const ResistorModel model = tunnelling(1.0, 0.1);
      const ConductanceResult ref = fibre_conductance(net.fibres, net.contacts, 0, model, o);
      ASSERT_GT(ref.conducting_fibres, 0u) << "seed " << seed << " does not percolate";
      EXPECT_LT(ref.backbone_size, ref.conducting_fibres);  // dead ends exist
      EXPECT_GT(ref.pruned_fibres, 0u);
      EXPECT_LT(ref.relative_residual, 1e-13);
      expect_consistent(net, ref, 1e-12);
      for (CgPreconditioner p : {CgPreconditioner::incomplete_cholesky, CgPreconditioner::jacobi}) {
        ConductanceOptions c = o;
        c.solver = ConductanceSolver::conjugate_gradient;
        c.preconditioner = p;
        c.cg_tolerance = 1e-13;
        const ConductanceResult r = fibre_conductance(net.fibres, net.contacts, 0, model, c);
        EXPECT_EQ(r.solver, ConductanceSolver::conjugate_gradient);
        EXPECT_GT(r.iterations, 0u);
        EXPECT_LT(r.relative_residual, 1e-13);
        EXPECT_NEAR(r.conductance, ref.conductance, 1e-9 * ref.conductance);
        for (std::size_t f = 0; f < net.fibres.size(); ++f) {
          if (std::isnan(ref.potential[f])) {
            EXPECT_TRUE(std::isnan(r.potential[f]));
            continue;
          }
          EXPECT_NEAR(r.potential[f], ref.potential[f], 1e-8);
        }
        expect_consistent(net, r, 1e-9);
        EXPECT_EQ(r.backbone_size, ref.backbone_size) << to_string(p);
      }
    }
  }
}

TEST(FibreConductance, SolverChoiceAndMemoryBound) {
  const Network net = cubic_lattice(6, 8, false, false);
  ConductanceOptions o;
  o.electrode_delta = 0.3;
  const ConductanceResult direct = fibre_conductance(net.fibres, net.contacts, 0, constant(1.0), o);
  EXPECT_EQ(direct.solver, ConductanceSolver::cholesky);
  EXPECT_EQ(direct.iterations, 0u);
  EXPECT_EQ(direct.unknowns, 6u * 6u * 8u);
  o.direct_max_unknowns = 100;
  const ConductanceResult cg = fibre_conductance(net.fibres, net.contacts, 0, constant(1.0), o);
  EXPECT_EQ(cg.solver, ConductanceSolver::conjugate_gradient);
  EXPECT_EQ(cg.preconditioner, CgPreconditioner::jacobi);
  EXPECT_GT(cg.iterations, 0u);
  EXPECT_NEAR(cg.conductance, direct.conductance, 1e-10);

  // A bound below the estimate is refused with the estimate in the message.
  o = kCholesky;
  o.max_memory_bytes = 1000;
  try {
    fibre_conductance(net.fibres, net.contacts, 0, constant(1.0), o);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("GiB"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("max_memory_bytes"), std::string::npos);
  }
  // Between the matrix and the Cholesky factor: forced Cholesky refuses, automatic falls
  // back to conjugate gradients.
  o = with_solver(ConductanceSolver::cholesky, CgPreconditioner::jacobi);
  o.max_memory_bytes = direct.memory_estimate_bytes - 1;
  EXPECT_THROW(fibre_conductance(net.fibres, net.contacts, 0, constant(1.0), o), Error);
  o.solver = ConductanceSolver::automatic;
  const ConductanceResult fallback =
      fibre_conductance(net.fibres, net.contacts, 0, constant(1.0), o);
  EXPECT_EQ(fallback.solver, ConductanceSolver::conjugate_gradient);
  EXPECT_LE(fallback.memory_estimate_bytes, o.max_memory_bytes);
  EXPECT_NEAR(fallback.conductance, direct.conductance, 1e-10);

  // Conjugate gradients that run out of iterations are an error, not a wrong answer.
  o = kCgJacobi;
  o.cg_max_iterations = 2;
  EXPECT_THROW(fibre_conductance(net.fibres, net.contacts, 0, constant(1.0), o), Error);
}

TEST(FibreConductance, BadInputIsAnError) {
  const Network net = cubic_lattice(2, 3, false, false);
  auto call = [&](const FibreSet& f, const std::vector<FibreContact>& c, int axis,
                  const ResistorModel& m, const ConductanceOptions& o = {}) {
    try {
      fibre_conductance(f, c, axis, m, o);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(call(net.fibres, net.contacts, 3, constant(1.0)).find("axis 3"), std::string::npos);
  EXPECT_NE(call(net.fibres, net.contacts, -1, constant(1.0)).find("axis -1"), std::string::npos);
  EXPECT_NE(call(net.fibres, net.contacts, 0, constant(0.0)).find("R0"), std::string::npos);
  EXPECT_NE(call(net.fibres, net.contacts, 0, constant(-1.0)).find("R0"), std::string::npos);
  EXPECT_NE(call(net.fibres, net.contacts, 0, tunnelling(1.0, 0.0)).find("xi"), std::string::npos);
  EXPECT_EQ(call(net.fibres, net.contacts, 0, constant(1.0)), "no error");  // xi unused
  FibreSet none;
  EXPECT_NE(call(none, {}, 0, constant(1.0)).find("no fibres"), std::string::npos);
  std::vector<FibreContact> bad = net.contacts;
  bad.push_back({0, 12, {0, 0, 0}, 0.0});
  EXPECT_NE(call(net.fibres, bad, 0, constant(1.0)).find("fibres 0 and 12"), std::string::npos);
  bad = net.contacts;
  bad[0].gap = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(call(net.fibres, bad, 0, constant(1.0)).find("not finite"), std::string::npos);
  bad = net.contacts;
  bad[0].shift = {0, 1, 0};
  EXPECT_NE(call(net.fibres, bad, 0, constant(1.0)).find("bounded axis"), std::string::npos);
  ConductanceOptions o;
  o.drive = ConductanceDrive::periodic;
  EXPECT_NE(call(net.fibres, net.contacts, 0, constant(1.0), o).find("periodic drive"),
            std::string::npos);
  o = {};
  o.electrode_delta = -0.1;
  EXPECT_NE(call(net.fibres, net.contacts, 0, constant(1.0), o).find("electrode_delta"),
            std::string::npos);
}

}  // namespace
