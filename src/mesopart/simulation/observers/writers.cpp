#include "mesopart/simulation/observers/writers.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "mesopart/core/error.hpp"
#include "mesopart/io/checkpoint_file.hpp"
#include "mesopart/io/extxyz.hpp"
#include "mesopart/io/lammps_dump.hpp"
#include "mesopart/simulation/simulation.hpp"

namespace mesopart {

OutputFile::OutputFile(std::string path, bool append, std::string header)
    : path_(std::move(path)), append_(append), header_(std::move(header)) {
  // Can it be written? Appending creates nothing new in an existing file and truncates
  // nothing; a file that did not exist is removed again so a failed set-up leaves no trace.
  const bool existed = std::filesystem::exists(path_);
  {
    std::ofstream probe(path_, std::ios::out | std::ios::app);
    if (!probe)
      throw Error(fmt::format("cannot open '{}' for writing: {}", path_, std::strerror(errno)),
                  "output", "check that the directory exists and is writable");
  }
  if (!existed) {
    std::error_code ignored;
    std::filesystem::remove(path_, ignored);
  }
}

std::ostream& OutputFile::operator*() {
  if (!out_) {
    out_ = std::make_unique<std::ofstream>(
        path_, append_ ? std::ios::out | std::ios::app : std::ios::out | std::ios::trunc);
    if (!*out_)
      throw Error(fmt::format("cannot open '{}' for writing: {}", path_, std::strerror(errno)),
                  "output", "check that the directory exists and is writable");
    if (!append_ && !header_.empty()) *out_ << header_;
  }
  return *out_;
}

void OutputFile::flush() {
  if (path_.empty()) return;
  (**this).flush();  // at the end of a run: a file with no rows still gets its header
}

OutputFile open_output(const std::string& path, bool append, std::string header) {
  return OutputFile(path, append, std::move(header));
}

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
                       "{:.10g},{:.10g},{:.4g}",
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
