#include "mesopart/fibres/fibre_network_table.hpp"

#include <fmt/format.h>

#include "mesopart/analysis/csv.hpp"
#include "mesopart/analysis/orientational_order.hpp"
#include "mesopart/core/error.hpp"
#include "mesopart/fibres/fibre_clusters.hpp"
#include "mesopart/fibres/fibre_contacts.hpp"

namespace mesopart {

ResistorModel resistor_model_from_names(const std::string& law, double r0, double xi,
                                        const std::string& where) {
  ResistorModel m;
  if (law == "constant") {
    m.law = ResistorModel::Law::constant;
  } else if (law == "tunnelling") {
    m.law = ResistorModel::Law::tunnelling;
  } else {
    throw Error(fmt::format("resistance law '{}' is not constant or tunnelling", law), where,
                "constant: R = R0 per contact; tunnelling: R = R0 exp(gap / xi)");
  }
  if (!(r0 > 0) || !std::isfinite(r0))
    throw Error(fmt::format("R0 = {} must be > 0", r0), where);
  if (m.law == ResistorModel::Law::tunnelling && (!(xi > 0) || !std::isfinite(xi)))
    throw Error(fmt::format("the tunnelling length xi = {} must be > 0", xi), where);
  m.r0 = r0;
  m.xi = xi;
  return m;
}

std::string fibre_network_header() {
  return "step,time,fibres,contacts,contacts_per_fibre,clusters,largest_fraction,"
         "mean_cluster_size,wraps_x,wraps_y,wraps_z,spans_x,spans_y,spans_z,percolates,s2,"
         "conductance,backbone_fraction,kirchhoff_residual";
}

std::string fibre_network_row(std::uint64_t step, double time, const FibreSet& fibres,
                              const FibreNetworkTableSettings& settings) {
  const FibreNetwork network = analyse_fibre_network(fibres, settings.delta);
  const FibreNetworkSummary& s = network.summary;
  const int k = settings.axis;
  bool percolates = false;
  for (std::size_t c = 0; c < network.clusters.n_clusters(); ++c)
    percolates = percolates || network.clusters.percolates(c, k);
  std::string row = fmt::format("{},{},{},{},{},{},{},{}", step, format_csv_number(time),
                                s.fibres, s.contacts, format_csv_number(s.contacts_per_fibre),
                                s.clusters, format_csv_number(s.largest_fraction),
                                format_csv_number(s.mean_cluster_size));
  for (int a = 0; a < 3; ++a) row += s.wraps[a] ? ",1" : ",0";
  for (int a = 0; a < 3; ++a) row += s.spans[a] ? ",1" : ",0";
  row += percolates ? ",1" : ",0";
  row += ',' + format_csv_number(nematic_order(fibres.axis).s2);
  if (settings.conductance) {
    ConductanceOptions options;
    options.electrode_delta = settings.delta;
    const ConductanceResult g =
        fibre_conductance(fibres, network.contacts, k, settings.resistor, options);
    row += fmt::format(",{},{},{}", format_csv_number(g.conductance),
                       format_csv_number(g.backbone_fraction),
                       format_csv_number(g.kirchhoff_residual));
  } else {
    row += ",,,";
  }
  return row;
}

std::string fibre_table_header() {
  return "step,fibre,x,y,z,ux,uy,uz,length,diameter,cluster,cluster_size,percolating,throughput";
}

std::string fibre_table_rows(std::uint64_t step, const FibreSet& fibres,
                             const FibreNetworkTableSettings& settings) {
  const FibreNetwork network = analyse_fibre_network(fibres, settings.delta);
  std::vector<double> throughput(fibres.size(), 0.0);
  if (settings.conductance) {
    ConductanceOptions options;
    options.electrode_delta = settings.delta;
    throughput = fibre_conductance(fibres, network.contacts, settings.axis, settings.resistor,
                                   options)
                     .throughput;
  }
  const std::vector<Vec3> folded = fold_fibre_centres(fibres);
  const std::vector<char> percolating = percolating_fibres(network.clusters, settings.axis);
  std::string rows;
  for (std::size_t i = 0; i < fibres.size(); ++i) {
    const std::uint32_t c = network.clusters.cluster_of[i];
    rows += fmt::format("{},{}", step, i);
    for (const double v : {folded[i].x, folded[i].y, folded[i].z, fibres.axis[i].x,
                           fibres.axis[i].y, fibres.axis[i].z, fibres.length[i],
                           fibres.diameter[i]})
      rows += ',' + format_csv_number(v);
    rows += fmt::format(",{},{},{},{}\n", c, network.clusters.size[c], percolating[i] ? 1 : 0,
                        format_csv_number(throughput[i]));
  }
  return rows;
}

}  // namespace mesopart
