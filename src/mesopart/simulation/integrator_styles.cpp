#include "mesopart/simulation/integrator_styles.hpp"

#include "mesopart/integrators/berendsen.hpp"
#include "mesopart/integrators/groot_warren.hpp"
#include "mesopart/integrators/nve_sphere.hpp"
#include "mesopart/integrators/rigid_body.hpp"
#include "mesopart/integrators/shardlow.hpp"
#include "mesopart/integrators/velocity_verlet.hpp"

namespace mesopart {

namespace {

IntegratorKey temperature_key() {
  return {"temperature", false, std::nullopt, Range::positive(), "Target kT."};
}
IntegratorKey tau_key() {
  return {"tau", false, std::nullopt, Range::positive(),
          "Relaxation time: after each step v is scaled by sqrt(1 + (dt/tau)(T0/T - 1))."};
}
IntegratorKey rotation_substeps_key() {
  return {"rotation_substeps", true, 1.0, Range::closed(1, 1000),
          "NO_SQUISH free-rotation substeps per step."};
}

std::vector<IntegratorStyle> make_styles() {
  std::vector<IntegratorStyle> s;
  {
    IntegratorStyle v;
    v.name = "nve";
    v.summary = "velocity Verlet (NVE)";
    v.make = [](const IntegratorInputs&) { return std::make_unique<VelocityVerlet>(); };
    s.push_back(std::move(v));
  }
  {
    IntegratorStyle v;
    v.name = "nve_sphere";
    v.summary = "velocity Verlet for the translation and rotation of spheres, frozen species "
                "kept still (granular runs)";
    v.honours_frozen = true;
    v.make = [](const IntegratorInputs&) { return std::make_unique<NveSphere>(); };
    s.push_back(std::move(v));
  }
  {
    IntegratorStyle v;
    v.name = "berendsen";
    v.summary = "velocity Verlet with a Berendsen thermostat";
    v.rescales_velocities = true;
    v.keys = {temperature_key(), tau_key()};
    v.make = [](const IntegratorInputs& in) {
      return std::make_unique<Berendsen>(in["temperature"], in["tau"]);
    };
    s.push_back(std::move(v));
  }
  {
    IntegratorStyle v;
    v.name = "dpd_vv";
    v.summary = "Groot and Warren's modified velocity Verlet for DPD";
    v.keys = {{"lambda", false, 0.65, Range::closed(0.0, 1.0),
               "Forces evaluated with the predicted velocities v + lambda dt f/m."}};
    v.make = [](const IntegratorInputs& in) {
      return std::make_unique<GrootWarrenVerlet>(in["lambda"]);
    };
    s.push_back(std::move(v));
  }
  {
    IntegratorStyle v;
    v.name = "shardlow";
    v.summary = "Shardlow's S1 splitting for DPD (integrates the DPD thermostat pair by pair)";
    v.needs_one_dpd_thermostat = true;
    v.make = [](const IntegratorInputs& in) {
      return std::make_unique<ShardlowS1>(*in.thermostats.front());
    };
    s.push_back(std::move(v));
  }
  {
    IntegratorStyle v;
    v.name = "rigid_nve";
    v.summary = "rigid bodies (NO_SQUISH) and free particles in NVE";
    v.rigid = true;
    v.keys = {rotation_substeps_key()};
    v.make = [](const IntegratorInputs& in) {
      return std::make_unique<RigidNve>(static_cast<int>(in["rotation_substeps"]));
    };
    s.push_back(std::move(v));
  }
  {
    IntegratorStyle v;
    v.name = "rigid_berendsen";
    v.summary = "rigid bodies and free particles with a Berendsen thermostat";
    v.rigid = true;
    v.rescales_velocities = true;
    v.keys = {temperature_key(), tau_key(), rotation_substeps_key()};
    v.make = [](const IntegratorInputs& in) {
      return std::make_unique<RigidBerendsen>(in["temperature"], in["tau"],
                                              static_cast<int>(in["rotation_substeps"]));
    };
    s.push_back(std::move(v));
  }
  return s;
}

}  // namespace

const std::vector<IntegratorStyle>& integrator_styles() {
  static const std::vector<IntegratorStyle> styles = make_styles();
  return styles;
}

const IntegratorStyle* find_integrator_style(std::string_view name) {
  for (const IntegratorStyle& s : integrator_styles())
    if (s.name == name) return &s;
  return nullptr;
}

}  // namespace mesopart
