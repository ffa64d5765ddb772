// The one table of [integrator] styles: the name users type, the keys each reads (with their
// type, default, range and meaning), what it can move, and its factory. The TOML reader
// (config.cpp, read_integrator) builds from these rows, the Python API lists them
// (mesopart.styles()), and a docs test checks that docs/input-reference.md names every style
// and key. A new integrator = its class in integrators/ + one row in integrator_styles.cpp.
#pragma once
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mesopart/integrators/integrator.hpp"
#include "mesopart/io/toml_schema.hpp"
#include "mesopart/simulation/style_key.hpp"

namespace mesopart {

class DpdThermostat;

/// One key of a style's table (`dt` and `style`, which every style has, are not listed).
using IntegratorKey = StyleKey;

/// What a factory gets: the values of its keys, and the DPD thermostats of the input's pairs.
struct IntegratorInputs {
  std::map<std::string, double, std::less<>> values;
  std::vector<DpdThermostat*> thermostats;
  double operator[](std::string_view key) const { return values.find(key)->second; }
};

struct IntegratorStyle {
  std::string name;
  std::string summary;
  bool rigid = false;                   ///< moves rigid bodies: the only kind allowed with [[body]]
  bool honours_frozen = false;          ///< keeps frozen species still (granular substrates)
  bool rescales_velocities = false;     ///< a velocity thermostat: refused beside a DPD thermostat
  bool needs_one_dpd_thermostat = false;  ///< integrates the one DPD thermostat itself
  std::vector<IntegratorKey> keys;
  std::function<std::unique_ptr<Integrator>(const IntegratorInputs&)> make;
};

/// Every style, in the order the input reference lists them.
const std::vector<IntegratorStyle>& integrator_styles();
/// The style called `name`, or null.
const IntegratorStyle* find_integrator_style(std::string_view name);

}  // namespace mesopart
