// Network conductance of a fibre set: the Kirchhoff network of perfect conductors (one
// potential per fibre) joined by contact resistors, driven either by two electrodes on
// opposite faces of a bounded axis (potentials 1 and 0) or by a unit potential drop across a
// periodic axis. Only the clusters that can carry current are solved (joined to both
// electrodes, or wrapping the periodic axis), after their dead-end trees are pruned; the
// reduced Laplacian goes to Eigen's sparse Cholesky (LDLT) or to preconditioned conjugate
// gradients. docs/fibres.md "Network conductance" derives the conventions used here.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "mesopart/fibres/fibre_set.hpp"

namespace mesopart {

/// A contact's resistance as a function of its gap d (surface to surface; <= 0 overlapping).
struct ResistorModel {
  enum class Law {
    constant,    ///< R = R0 whatever the gap
    tunnelling,  ///< R = R0 exp(max(d, 0) / xi)
  };
  Law law = Law::constant;
  double r0 = 1.0;  ///< R0 > 0: the resistance of a touching or overlapping contact
  double xi = 1.0;  ///< tunnelling length xi > 0 (read by the tunnelling law only)

  double resistance(double gap) const;
  /// 1 / resistance(gap), computed as exp(-d / xi) / R0 so that a wide gap underflows to 0
  /// (no bond) instead of overflowing R.
  double conductance(double gap) const;
};

/// How the network is driven along the axis.
enum class ConductanceDrive {
  automatic,   ///< electrodes on a bounded axis, a periodic drop on a periodic one
  electrodes,  ///< electrodes on the faces; on a periodic axis the bonds across the face are cut
  periodic,    ///< unit drop across the periodic boundary (the axis must be periodic)
};

enum class ConductanceSolver {
  automatic,           ///< cholesky up to direct_max_unknowns, conjugate_gradient above
  cholesky,            ///< Eigen SimplicialLDLT, AMD ordering
  conjugate_gradient,  ///< Eigen ConjugateGradient with `preconditioner`
};

// Jacobi is the default: on the benchmark networks Eigen's incomplete Cholesky saves no
// iterations and costs 2-6 times as much (docs/fibres.md "Conductance: speed").
enum class CgPreconditioner {
  incomplete_cholesky,  ///< Eigen IncompleteCholesky (AMD ordering)
  jacobi,               ///< the diagonal
};

struct ConductanceOptions {
  ConductanceDrive drive = ConductanceDrive::automatic;
  /// A fibre is joined to an electrode when its surface comes within electrode_delta of the
  /// face (its lowest point, segment end - D/2, at most delta above the lo face; its highest at
  /// most delta below the hi face). Use the connectivity distance of the contacts.
  double electrode_delta = 0.0;
  ConductanceSolver solver = ConductanceSolver::automatic;
  CgPreconditioner preconditioner = CgPreconditioner::jacobi;
  /// automatic switches from Cholesky to conjugate gradients above this many unknowns
  /// (docs/fibres.md "Conductance: speed": the two cross near 10^4 on 3-D networks).
  std::size_t direct_max_unknowns = 20000;
  /// Conjugate gradients stop when |b - A phi| / |b| < cg_tolerance.
  double cg_tolerance = 1e-12;
  /// 0: 10 times the number of unknowns. Not converging is an Error.
  std::size_t cg_max_iterations = 0;
  /// A fibre is in the backbone when its throughput exceeds backbone_threshold * |I|.
  double backbone_threshold = 1e-9;
  /// The solve is refused (Error with the estimate) when its memory estimate exceeds this.
  double max_memory_bytes = 8.0 * 1024 * 1024 * 1024;
};

/// The current through one electrode contact (drive = electrodes).
struct ElectrodeContact {
  std::uint32_t fibre = 0;
  int side = 0;          ///< 0: the lo face (potential 1), 1: the hi face (potential 0)
  double gap = 0.0;      ///< fibre surface to face; negative when the fibre protrudes
  double current = 0.0;  ///< towards the hi side: lo electrode -> fibre, or fibre -> hi electrode
};

struct ConductanceResult {
  bool periodic_drive = false;  ///< which drive was used
  double conductance = 0.0;     ///< G = I / V (V = 1), in units of 1 / [R0]
  double current = 0.0;         ///< I along +axis: out of the lo electrode, or through a section
  /// The same current by another route: (1 / L_axis) sum_b I_b dx_b over all bonds (dx_b the
  /// bond's extent along the axis between folded fibre centres, images and electrode faces).
  /// It equals `current` only where Kirchhoff's law holds at every fibre.
  double current_volume_average = 0.0;
  double dissipation = 0.0;  ///< sum_b I_b^2 R_b (= G V^2 for a correct solution)

  /// Per fibre: its potential (NaN where the fibre is in no current-carrying cluster; in the
  /// periodic drive the periodic part phi, with one fibre per wrapping cluster grounded at 0).
  std::vector<double> potential;
  /// Per fibre: sum over its bonds (electrodes included) of |I| / 2.
  std::vector<double> throughput;
  /// Per fibre: 1 where throughput > backbone_threshold * |I|.
  std::vector<std::uint8_t> backbone;
  std::size_t backbone_size = 0;
  double backbone_fraction = 0.0;  ///< backbone_size / number of fibres
  /// Per contact (same order as the input): the current from i to (the image of) j.
  std::vector<double> contact_current;
  std::vector<ElectrodeContact> electrode_contacts;

  std::size_t conducting_fibres = 0;  ///< fibres of the current-carrying clusters
  std::size_t pruned_fibres = 0;      ///< of those, on dead-end trees (no current, not solved)
  std::size_t unknowns = 0;           ///< size of the reduced system
  ConductanceSolver solver = ConductanceSolver::automatic;     ///< the one used (not automatic)
  CgPreconditioner preconditioner = CgPreconditioner::jacobi;  ///< CG only
  std::size_t iterations = 0;                                  ///< CG iterations (0 for Cholesky)
  double relative_residual = 0.0;      ///< |b - A phi| / |b| of the reduced system, recomputed
  double memory_estimate_bytes = 0.0;  ///< what the solve was estimated to need
  /// max over fibres of |net current out of the fibre| / |I| (0 when I = 0).
  double kirchhoff_residual = 0.0;
};

/// The conductance along `axis` (0, 1, 2) of the network `contacts` (as from the contact finder:
/// i < j, shift relative to the folded centres, any order) over `fibres`. No conducting path
/// gives G = 0, not an error. Throws Error for an axis not 0-2, R0 <= 0, xi <= 0 (tunnelling),
/// no fibres, a contact naming a fibre out of range or with a non-finite gap or a shift along a
/// bounded axis, a periodic drive on a bounded axis, a solve over max_memory_bytes, and
/// conjugate gradients that do not converge.
ConductanceResult fibre_conductance(const FibreSet& fibres,
                                    const std::vector<FibreContact>& contacts, int axis,
                                    const ResistorModel& model,
                                    const ConductanceOptions& options = {});

const char* to_string(ConductanceSolver solver);
const char* to_string(CgPreconditioner preconditioner);

}  // namespace mesopart
