#include "mesopart/simulation/config_body_analysis.hpp"

#include "mesopart/simulation/config_granular.hpp"
#include "mesopart/simulation/config_util.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mesopart/core/error.hpp"
#include "mesopart/fibres/fibres_from_bodies.hpp"
#include "mesopart/simulation/observers/body_observers.hpp"
#include "mesopart/simulation/observers/fibre_observers.hpp"
#include "mesopart/simulation/simulation.hpp"

namespace mesopart {

namespace {

using config_detail::output_path;

namespace fs = std::filesystem;

/// Refuses a body table when there is nothing for it to look at.
void require_bodies(const TomlTable& t, const BodyData& bodies) {
  if (bodies.empty())
    t.fail("every",
           fmt::format("[{}] needs rigid bodies: the system has no rigid bodies", t.path()),
           "add [[body]] tables, or use [analysis.rdf] / [analysis.msd] for particles");
}

/// `types` (a name or a list of names; absent = every body type): checked against the body
/// types here, so an error points at the key and suggests the nearest name.
std::vector<std::string> read_types(const TomlTable& t, const BodyData& bodies) {
  const auto names = t.find<std::vector<std::string>>("types");
  if (!names) return {};
  if (names->empty())
    t.fail("types", fmt::format("{} is empty", t.key_path("types")),
           "leave the key out to select every body type");
  std::vector<int> seen;
  for (const std::string& name : *names) {
    const auto it = std::find(bodies.type_names.begin(), bodies.type_names.end(), name);
    if (it == bodies.type_names.end()) {
      const std::string near = nearest_word(name, bodies.type_names);
      t.fail("types", fmt::format("{}: '{}' is not a body type", t.key_path("types"), name),
             near.empty() ? fmt::format("the body types are {}", fmt::join(bodies.type_names, ", "))
                          : fmt::format("did you mean '{}'?", near));
    }
    const int type = static_cast<int>(it - bodies.type_names.begin());
    if (std::find(seen.begin(), seen.end(), type) != seen.end())
      t.fail("types", fmt::format("{} lists '{}' twice", t.key_path("types"), name));
    seen.push_back(type);
  }
  if (bodies_of_types(bodies, seen).empty())
    t.fail("types", fmt::format("{}: no body has any of these types", t.key_path("types")));
  return *names;
}

/// The index of the first type the table selects (the default unit of length of body_rdf).
int first_selected_type(const BodyData& bodies, const std::vector<std::string>& types) {
  if (types.empty()) {
    // Every type that has bodies, as resolve_body_types selects them: the lowest comes first.
    return *std::min_element(bodies.type.begin(), bodies.type.end());
  }
  const auto it = std::find(bodies.type_names.begin(), bodies.type_names.end(), types.front());
  return static_cast<int>(it - bodies.type_names.begin());
}

}  // namespace

void read_body_rdf(const TomlTable& t, const ObserverRow& row, ObserverContext& c) {
  Simulation& sim = c.sim;
  const fs::path& out_dir = c.directory;
  const System& system = sim.system();
  require_bodies(t, system.bodies);
  BodyRdfSettings settings;
  settings.every = read_key<std::uint64_t>(t, row.key("every"));
  settings.start = read_key<std::uint64_t>(t, row.key("start"));
  settings.bins = read_key<int>(t, row.key("bins"));
  settings.types = read_types(t, system.bodies);
  settings.length = find_key<double>(t, row.key("length"));
  const auto first_type =
      static_cast<std::size_t>(first_selected_type(system.bodies, settings.types));
  const double length = settings.length.value_or(system.bodies.type_length[first_type]);
  if (!(length > 0))
    t.fail("length",
           fmt::format("{} is needed: the first selected body type has no positive length",
                       t.key_path("length")));
  double half_box = std::numeric_limits<double>::infinity();
  for (int d = 0; d < 3; ++d)
    if (system.box.periodic(d)) half_box = std::min(half_box, 0.5 * system.box.length(d));
  // r_max is in units of `length`, as the CSV's r column.
  const double r_max_limit = half_box / length;
  const auto r_max = t.find<double>("r_max", capped_at(row.key("r_max").range, r_max_limit));
  if (!r_max && !std::isfinite(half_box))
    t.fail("r_max", fmt::format("{} is required when no axis is periodic", t.key_path("r_max")));
  settings.r_max = r_max.value_or(r_max_limit);
  const std::string file = read_key<std::string>(t, row.key("file"));
  sim.add_observer(
      std::make_unique<BodyRdfObserver>(output_path(out_dir, file), system.bodies, settings));
  t.finish();
}

void read_body_msd(const TomlTable& t, const ObserverRow& row, ObserverContext& c) {
  Simulation& sim = c.sim;
  const fs::path& out_dir = c.directory;
  const System& system = sim.system();
  require_bodies(t, system.bodies);
  BodyMsdSettings settings;
  settings.every = read_key<std::uint64_t>(t, row.key("every"));
  settings.start = read_key<std::uint64_t>(t, row.key("start"));
  settings.types = read_types(t, system.bodies);
  settings.remove_drift = read_key<bool>(t, row.key("remove_drift"));
  const std::string file = read_key<std::string>(t, row.key("file"));
  const auto fit_start = find_key<double>(t, row.key("fit_start"));
  const auto fit_end = find_key<double>(t, row.key("fit_end"));
  if (fit_start || fit_end) {
    if (!fit_start)
      t.fail("fit_end",
             fmt::format("{} needs {} too", t.key_path("fit_end"), t.key_path("fit_start")));
    if (!fit_end)
      t.fail("fit_start",
             fmt::format("{} needs {} too", t.key_path("fit_start"), t.key_path("fit_end")));
    if (!(*fit_end > *fit_start))
      t.fail("fit_end", fmt::format("{} = {} is out of range: must be > fit_start = {}",
                                    t.key_path("fit_end"), *fit_end, *fit_start));
    settings.fit = MsdFitWindow{*fit_start, *fit_end};
    settings.fit_path = output_path(out_dir, read_key<std::string>(t, row.key("fit_file")));
  } else {
    t.forbid("fit_file", "it is used only with fit_start and fit_end");
  }
  sim.add_observer(
      std::make_unique<BodyMsdObserver>(output_path(out_dir, file), system.bodies, settings));
  t.finish();
}

void read_order(const TomlTable& t, const ObserverRow& row, ObserverContext& c) {
  Simulation& sim = c.sim;
  const System& system = sim.system();
  require_bodies(t, system.bodies);
  OrderSettings settings;
  settings.every = read_key<std::uint64_t>(t, row.key("every"));
  settings.start = read_key<std::uint64_t>(t, row.key("start"));
  settings.types = read_types(t, system.bodies);
  const std::string axis = read_choice(t, row.key("axis"), {"x", "y", "z"});
  settings.axis = axis[0] - 'x';
  const std::string file = read_key<std::string>(t, row.key("file"));
  sim.add_observer(std::make_unique<OrderObserver>(output_path(c.directory, file), c.append,
                                                   system.bodies, settings));
  t.finish();
}

void read_fibre_network(const TomlTable& t, const ObserverRow& row, ObserverContext& c) {
  Simulation& sim = c.sim;
  const System& system = sim.system();
  require_bodies(t, system.bodies);
  FibreNetworkSettings settings;
  settings.every = read_key<std::uint64_t>(t, row.key("every"));
  settings.start = read_key<std::uint64_t>(t, row.key("start"));
  settings.types = read_types(t, system.bodies);
  FibreNetworkTableSettings& table = settings.table;
  table.delta = read_key<double>(t, row.key("delta"));
  table.conductance = read_key<bool>(t, row.key("conductance"));
  const std::string axis = read_choice(t, row.key("axis"), {"x", "y", "z"});
  table.axis = axis[0] - 'x';
  if (table.conductance) {
    const std::string law = read_choice(t, row.key("resistance"), {"constant", "tunnelling"});
    const double r0 = read_key<double>(t, row.key("r0"));
    double xi = 1.0;
    if (law == "tunnelling") {
      const StyleKey& xi_key = row.key("xi");
      xi = t.required<double>(xi_key.name, xi_key.range);
    } else {
      t.forbid("xi", "it is the tunnelling length: used only with resistance = \"tunnelling\"");
    }
    table.resistor = resistor_model_from_names(law, r0, xi, t.path());
  } else {
    for (const char* key : {"resistance", "r0", "xi"})
      t.forbid(key, "it is used only with conductance = true");
  }
  // The bodies must be rods, and the box longer than a rod plus delta: said now, at the keys,
  // rather than at the first observed step.
  const std::vector<int> types = resolve_body_types(system.bodies, settings.types, t.path());
  try {
    const FibreSet fibres = fibres_from_bodies(system, bodies_of_types(system.bodies, types),
                                               t.path());
    check_fibres(fibres, table.delta, t.path());
  } catch (const Error& e) {
    t.fail(e.message().find("delta") != std::string::npos ||
                   e.message().find("periodic image") != std::string::npos
               ? "delta"
               : (t.has("types") ? "types" : "every"),
           e.message(), e.hint());
  }
  const std::string file = read_key<std::string>(t, row.key("file"));
  sim.add_observer(std::make_unique<FibreNetworkObserver>(output_path(c.directory, file), c.append,
                                                          system.bodies, settings));
  t.finish();
}

void read_body_analysis(const TomlTable& analysis, const fs::path& out_dir, bool append,
                        Simulation& sim) {
  const GranularParts none;
  ObserverContext c{.sim = sim, .directory = out_dir, .append = append, .granular = &none};
  read_observer_rows(analysis_rows(), analysis, c, ObserverFamily::bodies);
}

}  // namespace mesopart
