// One CSV row per configuration of a fibre network: the columns [analysis.fibre_network] writes
// during a run and `mesopart analyze fibres TRAJ` writes afterwards, computed in one place so the
// two agree to the digit (docs/outputs.md lists the columns).
#pragma once
#include <cstdint>
#include <string>

#include "mesopart/fibres/fibre_conductance.hpp"
#include "mesopart/fibres/fibre_set.hpp"

namespace mesopart {

struct FibreNetworkTableSettings {
  double delta = 0.0;  ///< connectivity distance (surface to surface)
  int axis = 2;        ///< conductance axis (electrodes if bounded, a periodic drop if periodic)
  bool conductance = true;
  ResistorModel resistor;
};

/// "constant" or "tunnelling" with R0 and xi; Error naming `where` otherwise.
ResistorModel resistor_model_from_names(const std::string& law, double r0, double xi,
                                        const std::string& where);

/// step,time,fibres,contacts,contacts_per_fibre,clusters,largest_fraction,mean_cluster_size,
/// wraps_x,wraps_y,wraps_z,spans_x,spans_y,spans_z,percolates,s2,conductance,
/// backbone_fraction,kirchhoff_residual
std::string fibre_network_header();

/// The row of `fibres` at (step, time). `percolates` is 1 when a cluster wraps (periodic) or
/// spans (bounded) the conductance axis. Without conductance its three columns are empty.
std::string fibre_network_row(std::uint64_t step, double time, const FibreSet& fibres,
                              const FibreNetworkTableSettings& settings);

/// step,fibre,x,y,z,ux,uy,uz,length,diameter,cluster,cluster_size,percolating,throughput
std::string fibre_table_header();

/// One row per fibre of `fibres` at `step` (each ending in a newline): folded centre, axis, L,
/// D, its cluster (numbered as fibre_clusters.hpp does) and that cluster's size, whether the
/// cluster percolates along the conductance axis, and the current through the fibre (sum of
/// |I| / 2 over its contacts; 0 without conductance): what a picture of the network colours by.
std::string fibre_table_rows(std::uint64_t step, const FibreSet& fibres,
                             const FibreNetworkTableSettings& settings);

}  // namespace mesopart
