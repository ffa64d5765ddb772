#include "mesopart/simulation/observers/snapshot_writer.hpp"

#include <sstream>

#include "mesopart/io/atomic_file.hpp"
#include "mesopart/simulation/simulation.hpp"

namespace mesopart {

SnapshotWriter::SnapshotWriter(std::string format, std::string path, std::uint64_t every,
                               Format write)
    : Observer(every), format_(std::move(format)), path_(std::move(path)), write_(std::move(write)) {}

void SnapshotWriter::write(const Simulation& sim) {
  std::ostringstream bytes;
  write_(bytes, sim.system());
  write_file_atomically(path_, bytes.str());
  written_step_ = sim.system().step;
}

void SnapshotWriter::observe(const Simulation& sim) { write(sim); }

void SnapshotWriter::complete(const Simulation& sim) {
  if (written_step_ != sim.system().step) write(sim);
}

}  // namespace mesopart
