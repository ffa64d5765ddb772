// [analysis.fibre_network]: the electrical network of the rods of a run, as it evolves — contacts
// within the connectivity distance, clusters, wrapping (periodic axes) or spanning (bounded
// axes), nematic S2 and the Kirchhoff conductance along one axis — one CSV row per observed step
// (fibres/fibre_network_table.hpp gives the columns; `mesopart analyze fibres TRAJ` writes the
// same from a trajectory).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "mesopart/fibres/fibre_network_table.hpp"
#include "mesopart/io/output_file.hpp"
#include "mesopart/particles/body_data.hpp"
#include "mesopart/simulation/observer.hpp"

namespace mesopart {

struct FibreNetworkSettings {
  std::uint64_t every = 100;
  std::uint64_t start = 0;
  std::vector<std::string> types;  ///< rod body types; empty = every type with bodies
  FibreNetworkTableSettings table;
};

class FibreNetworkObserver final : public Observer {
 public:
  FibreNetworkObserver(std::string path, bool append, const BodyData& bodies,
                       FibreNetworkSettings settings);
  std::string name() const override { return "fibre_network"; }
  void observe(const Simulation& sim) override;
  void finish(const Simulation&) override { out_.flush(); }
  std::vector<OutputFile*> appended_files() override { return {&out_}; }
  void save_state(ByteWriter& w) const override;
  void load_state(ByteReader& r) override;

 private:
  FibreNetworkSettings settings_;
  std::vector<int> types_;
  OutputFile out_;
  std::int64_t last_step_ = -1;
};

}  // namespace mesopart
