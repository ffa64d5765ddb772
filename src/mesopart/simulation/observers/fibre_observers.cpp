#include "mesopart/simulation/observers/fibre_observers.hpp"

#include "mesopart/core/error.hpp"
#include "mesopart/fibres/fibres_from_bodies.hpp"
#include "mesopart/simulation/observers/body_observers.hpp"
#include "mesopart/simulation/simulation.hpp"

namespace mesopart {

namespace {
constexpr const char* kStateTag = "FibreNetworkObserver/1";
}

FibreNetworkObserver::FibreNetworkObserver(std::string path, bool append, const BodyData& bodies,
                                           FibreNetworkSettings settings)
    : Observer(settings.every),
      settings_(std::move(settings)),
      types_(resolve_body_types(bodies, settings_.types, "fibre_network")),
      out_(open_output(path, append, fibre_network_header() + '\n')) {}

void FibreNetworkObserver::observe(const Simulation& sim) {
  const System& s = sim.system();
  if (s.step < settings_.start || static_cast<std::int64_t>(s.step) <= last_step_) return;
  last_step_ = static_cast<std::int64_t>(s.step);
  const FibreSet fibres =
      fibres_from_bodies(s, bodies_of_types(s.bodies, types_), "[analysis.fibre_network]");
  *out_ << fibre_network_row(s.step, s.time, fibres, settings_.table) << '\n';
}

void FibreNetworkObserver::save_state(ByteWriter& w) const {
  w.put_string(kStateTag);
  w.put(last_step_);
}

void FibreNetworkObserver::load_state(ByteReader& r) {
  if (r.get_string() != kStateTag)
    throw Error("the saved state is not a fibre network observer's", "fibre_network checkpoint",
                "the checkpoint lists its observers in another order than the input");
  last_step_ = r.get<std::int64_t>();
}

}  // namespace mesopart
