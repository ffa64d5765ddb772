#include "mesopart/simulation/observers/writers.hpp"

#include <sstream>

#include <fmt/format.h>

#include "mesopart/core/error.hpp"
#include "mesopart/io/checkpoint_file.hpp"
#include "mesopart/io/extxyz.hpp"
#include "mesopart/io/lammps_dump.hpp"
#include "mesopart/simulation/simulation.hpp"

namespace mesopart {

ThermoWriter::ThermoWriter(std::string path, std::uint64_t every, bool append, bool bodies)
    : Observer(every),
      path_(std::move(path)),
      bodies_(bodies),
      out_(open_output(path_, append, header(bodies) + '\n')) {}

std::string ThermoWriter::header(bool bodies) {
  return std::string("step,time,temperature,kinetic_energy,potential_energy,total_energy,pressure,"
                     "pxx,pyy,pzz,density,particle_steps_per_second") +
         (bodies ? ",temperature_translational,temperature_rotational" : "");
}

void ThermoWriter::observe(const Simulation& sim) {
  const ThermoSample s = sim.thermo();
  *out_ << fmt::format("{},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},"
                       "{:.10g},{:.10g},{:.3e}",
                       s.step, s.time, s.temperature, s.kinetic_energy, s.potential_energy,
                       s.total_energy, s.pressure, s.pressure_tensor(0, 0),
                       s.pressure_tensor(1, 1), s.pressure_tensor(2, 2), s.number_density,
                       s.particle_steps_per_second);
  if (bodies_)
    *out_ << fmt::format(",{:.10g},{:.10g}", s.translational_temperature,
                         s.rotational_temperature);
  *out_ << '\n';
}

ExtxyzWriter::ExtxyzWriter(std::string path, std::uint64_t every, bool append,
                           std::optional<ExtxyzColumns> columns)
    : Observer(every), out_(open_output(path, append)), columns_(std::move(columns)) {}

void ExtxyzWriter::observe(const Simulation& sim) {
  if (columns_)
    write_extxyz_frame(*out_, sim.system(), *columns_);
  else
    write_extxyz_frame(*out_, sim.system());
}

LammpsDumpWriter::LammpsDumpWriter(std::string path, std::uint64_t every, bool append, bool omega)
    : Observer(every), out_(open_output(path, append)), omega_(omega) {}

void LammpsDumpWriter::observe(const Simulation& sim) {
  write_lammps_dump_frame(*out_, sim.system(), omega_ || !sim.system().bodies.empty());
}

namespace {
std::string history_header(const System& system, int keytrj) {
  std::ostringstream head;
  write_dlpoly_history_header(head, system, keytrj,
                              fmt::format("mesopart HISTORY, {} particles", system.particles.n_local()));
  return head.str();
}
}  // namespace

DlpolyHistoryWriter::DlpolyHistoryWriter(std::string path, std::uint64_t every, bool append,
                                         const System& system, DlpolyNames names, int keytrj)
    : Observer(every),
      out_(open_output(path, append, history_header(system, keytrj))),
      names_(std::move(names)),
      keytrj_(keytrj),
      atoms_(system.particles.n_local()),
      imcon_(dlpoly_imcon(system.box)) {}

void DlpolyHistoryWriter::observe(const Simulation& sim) {
  const System& system = sim.system();
  if (system.particles.n_local() != atoms_ || dlpoly_imcon(system.box) != imcon_)
    throw Error(fmt::format("HISTORY '{}' holds {} atoms in a cell of imcon {}; at step {} the "
                            "run has {} in a cell of imcon {}",
                            out_.path(), atoms_, imcon_, system.step, system.particles.n_local(),
                            dlpoly_imcon(system.box)),
                "DL_POLY HISTORY", "write an extxyz trajectory for a changing system");
  write_dlpoly_history_frame(*out_, system, names_, keytrj_);
}

std::string CheckpointWriter::path_for(std::uint64_t step) const {
  std::string p = path_;
  const auto at = p.find("{step}");
  if (at != std::string::npos) p.replace(at, 6, std::to_string(step));
  return p;
}

void CheckpointWriter::observe(const Simulation& sim) {
  write(sim, path_for(sim.system().step));
}

void CheckpointWriter::write(const Simulation& sim, const std::string& path) {
  write_checkpoint(path, sim.save_state());
}

}  // namespace mesopart
