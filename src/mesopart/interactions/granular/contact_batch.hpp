// The contact law of contact_model.hpp evaluated for a batch of touching sphere pairs at once,
// in structure-of-arrays form, so that 4 contacts share every arithmetic instruction (and every
// square root and division: the scalar law is a serial chain of them). The pair loop gathers
// the kinematic inputs of up to kContactBatchSize contacts (separation, relative velocity,
// spins, radii, masses, history), calls evaluate_contact_batch() and scatters the results.
//
// The same source is compiled twice: for AVX2 (4 lanes per instruction) and for the portable
// x86-64 baseline (SSE2, GCC splits each 4-lane operation into two); the AVX2 one is chosen at
// run time where the CPU has it. Neither uses FMA and every operation is IEEE-exact per lane,
// so both give the same bits, on any machine. contact_force() is the reference twin: it and the
// kernel instantiate the one law of contact_law.hpp, with the same LawConstants, so they agree
// to the bit (tests/unit/interactions/test_granular_batch.cpp).
#pragma once
#include <cstdint>
#include <vector>

#include "mesopart/interactions/granular/contact_model.hpp"

namespace mesopart {

/// Contacts per batch: a multiple of 4 (the kernel's step); 32 keeps a batch (~13 KB) in the L1
/// cache.
inline constexpr int kContactBatchSize = 32;

/// Inputs and outputs of up to kContactBatchSize contacts, one array per component. The
/// bookkeeping (row, neighbour, list entry) is the caller's: the kernel reads and writes only
/// the physics arrays.
struct ContactBatch {
  static constexpr int kSize = kContactBatchSize;
  int count = 0;
  // Inputs.
  alignas(32) double dx[kSize], dy[kSize], dz[kSize];     ///< x_i - x_j
  alignas(32) double dvx[kSize], dvy[kSize], dvz[kSize];  ///< v_i - v_j
  alignas(32) double wix[kSize], wiy[kSize], wiz[kSize];  ///< omega_i
  alignas(32) double wjx[kSize], wjy[kSize], wjz[kSize];  ///< omega_j
  alignas(32) double ri[kSize], rj[kSize];                ///< radii
  alignas(32) double mi[kSize], mj[kSize];  ///< masses; 0 for a frozen (infinitely heavy) sphere
  /// Tangential history: on entry the value after the last step, on exit the updated one.
  alignas(32) double xix[kSize], xiy[kSize], xiz[kSize];
  alignas(32) std::int32_t law[kSize];  ///< index into the law table (when it is not uniform)
  // Outputs.
  alignas(32) double fx[kSize], fy[kSize], fz[kSize];     ///< force on i (on j: minus it)
  alignas(32) double fn[kSize];                           ///< normal force f_n
  alignas(32) double sliding[kSize];                      ///< 1 where the contact slid, else 0
  alignas(32) double ftx[kSize], fty[kSize], ftz[kSize];  ///< tangential force f_t
  /// Torque on i and on j: -(c - x) x F, i.e. -lever (n x f_t) with lever |c - x|.
  alignas(32) double tix[kSize], tiy[kSize], tiz[kSize];
  alignas(32) double tjx[kSize], tjy[kSize], tjz[kSize];
  alignas(32) double energy[kSize];  ///< elastic energy (only when asked for)
  /// The tangential relative velocity at the contact point (of i against j) that the law used.
  alignas(32) double vtx[kSize], vty[kSize], vtz[kSize];
  // The kernel's own: what its first pass (kinematics, normal force) leaves to the second.
  alignas(32) double nx[kSize], ny[kSize], nz[kSize];
  alignas(32) double lever_i[kSize], lever_j[kSize], delta[kSize], root[kSize];
  alignas(32) double sqrt_k_m[kSize], r_star[kSize], m_star[kSize];
  // Caller's bookkeeping.
  std::uint32_t row[kSize], nbr[kSize], entry[kSize];
};

/// What every contact of a batch shares.
struct ContactBatchParams {
  ContactSettings settings;
  const LawConstants* laws = nullptr;  ///< table indexed by ContactBatch::law (law_constants())
  bool uniform_law = false;  ///< every contact uses laws[0] (ignore ContactBatch::law)
  double dt = 0.0;
  bool energy = false;  ///< fill ContactBatch::energy
};

/// Which variant evaluates a batch: `reference` is contact_force() one contact at a time (the
/// slow twin), the others the kernel.
enum class BatchIsa { reference, portable, avx2 };
/// Whether this build and this CPU can run `isa`.
bool batch_isa_available(BatchIsa isa);
/// The fastest variant this CPU runs.
BatchIsa best_batch_isa();

/// Evaluates contacts [0, batch.count) with the kinematics of GranularPair (n from j to i,
/// overlap r_i + r_j - |d|, R* and m* by effective(), contact point midway through the
/// overlap) and the law of contact_force(). Each contact must overlap (|d| < r_i + r_j, d != 0).
/// Lanes past count up to the next multiple of 4 are overwritten with copies of lane 0.
void evaluate_contact_batch(const ContactBatchParams& params, ContactBatch& batch, BatchIsa isa);

}  // namespace mesopart
