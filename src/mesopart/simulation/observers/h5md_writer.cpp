#include "mesopart/simulation/observers/h5md_writer.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>

#include "mesopart/core/error.hpp"
#include "mesopart/particles/tag_order.hpp"
#include "mesopart/simulation/simulation.hpp"

namespace fs = std::filesystem;

namespace mesopart {

namespace {

constexpr const char* kGroup = "particles/all";
constexpr const char* kResumeHint =
    "resume into the output directory of the run that wrote the checkpoint, with its files as "
    "they were";

std::vector<double> gathered(const std::vector<Vec3>& v, const std::vector<std::size_t>& order) {
  std::vector<double> out(3 * order.size());
  for (std::size_t k = 0; k < order.size(); ++k)
    for (int d = 0; d < 3; ++d) out[3 * k + static_cast<std::size_t>(d)] = v[order[k]][d];
  return out;
}

std::string element(const std::string& name) { return std::string(kGroup) + "/" + name; }

}  // namespace

H5mdWriter::H5mdWriter(H5mdOptions options, bool append, bool omega)
    : Observer(options.every), options_(std::move(options)), append_(append), omega_(omega) {
  // As OutputFile does: can it be written? A file that was not there is removed again, so a
  // failed set-up leaves no trace.
  const bool existed = fs::exists(options_.path);
  {
    std::ofstream probe(options_.path, std::ios::out | std::ios::app);
    if (!probe)
      throw Error(fmt::format("cannot open '{}' for writing: {}", options_.path,
                              std::strerror(errno)),
                  "output", "check that the directory exists and is writable");
  }
  if (!existed) {
    std::error_code ignored;
    fs::remove(options_.path, ignored);
  }
}

void H5mdWriter::resume_at(std::uint64_t frames, const std::string&) { resume_frames_ = frames; }

void H5mdWriter::open_file(const System& system) {
  const std::vector<std::size_t> order = local_tag_order(system.particles);
  std::vector<std::int64_t> ids(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) ids[k] = system.particles.tag[order[k]];

  // A resume appends to the file it finds; a checkpoint that does not know this writer (it was
  // added on the resume) leaves no count: then whole frames are kept and appended to, and a
  // file that is not there yet is started.
  std::error_code ec;
  const bool found = fs::is_regular_file(options_.path, ec) && fs::file_size(options_.path, ec) > 0;
  const bool start = !append_ || (!found && resume_frames_.value_or(0) == 0);
  if (!start) {
    try {
      file_.emplace(H5mdFile::open(options_.path));
      declare_series(system);
      // An element this run does not write would keep the frames the checkpoint dropped.
      for (const auto& [name, written] :
           {std::pair{"velocity", series_.velocity.has_value()},
            {"force", series_.force.has_value()}, {"omega", series_.omega.has_value()},
            {"orientation", series_.orientation.has_value()}})
        if (!written && file_->exists(element(name)))
          throw Error(fmt::format("holds the element '{}', which this run does not write (was "
                                  "the file written with other [output.h5md] settings?)",
                                  element(name)),
                      options_.path);
      if (file_->read_fixed_i64(element("id")) != ids)
        throw Error("holds other particles than this run's (its particles/all/id differ)",
                    options_.path);
      file_->truncate(resume_frames_.value_or(file_->frames()));
    } catch (const Error& e) {
      file_.reset();
      throw Error(e.message(), e.where(),
                  resume_frames_
                      ? fmt::format("the checkpoint recorded {} frames of it; {}",
                                    *resume_frames_, kResumeHint)
                      : std::string(kResumeHint));
    }
    frames_ = file_->frames();
    return;
  }

  H5mdMetadata meta;
  meta.author = options_.author;
  meta.email = options_.email;
  meta.creator_version = MESOPART_VERSION;
  file_.emplace(H5mdFile::create(options_.path, meta));
  H5mdFile& f = *file_;
  const ParticleData& p = system.particles;
  const std::size_t n = order.size();
  std::vector<std::int32_t> species(n);
  std::vector<double> mass(n), radius(n);
  for (std::size_t k = 0; k < n; ++k) {
    species[k] = p.species[order[k]];
    mass[k] = p.mass[order[k]];
    radius[k] = p.radius[order[k]];
  }
  std::vector<std::string> names;
  for (const Species& s : system.species.all()) names.push_back(s.name);
  f.write_fixed(element("id"), std::span<const std::int64_t>(ids));
  f.write_fixed_enum(element("species"), species, names);
  f.write_fixed(element("mass"), std::span<const double>(mass));
  f.write_fixed(element("radius"), std::span<const double>(radius));
  if (!system.bodies.empty()) {
    std::vector<std::int32_t> body(n);
    for (std::size_t k = 0; k < n; ++k) body[k] = p.body[order[k]];
    f.write_fixed(element("body"), std::span<const std::int32_t>(body));
  }
  f.set_attribute(element("box"), "dimension", 3);
  std::vector<std::string> boundary;
  for (int d = 0; d < 3; ++d) boundary.emplace_back(system.box.periodic(d) ? "periodic" : "none");
  f.set_attribute(element("box"), "boundary", boundary);
  declare_series(system);
  frames_ = 0;
}

void H5mdWriter::declare_series(const System& system) {
  H5mdFile& f = *file_;
  const std::uint64_t n = system.particles.n_local();
  const int z = options_.compression;
  const std::string clock = element("position");
  Series& s = series_;
  s = Series{};
  s.position = f.declare_series(clock, H5mdType::f64, {n, 3}, {}, z);
  s.image = f.declare_series(element("image"), H5mdType::i32, {n, 3}, clock, z);
  // The cuboid box as a diagonal 3 x 3 matrix of edge vectors (H5MD's triclinic form) rather
  // than the vector of its diagonal: both are H5MD, but MDAnalysis before 2.5 (Debian 12 has
  // 2.4.2) reads only the matrix (its issue #4075).
  s.edges = f.declare_series(element("box/edges"), H5mdType::f64, {3, 3}, clock);
  // Not part of H5MD 1.1: the box's lower corner (mesopart boxes are [lo, hi), and a barostat
  // moves lo as it scales the box about its centre).
  s.offset = f.declare_series(element("box/offset"), H5mdType::f64, {3}, clock);
  if (options_.velocity)
    s.velocity = f.declare_series(element("velocity"), H5mdType::f64, {n, 3}, clock, z);
  if (options_.force)
    s.force = f.declare_series(element("force"), H5mdType::f64, {n, 3}, clock, z);
  if (omega_ || !system.bodies.empty())
    s.omega = f.declare_series(element("omega"), H5mdType::f64, {n, 3}, clock, z);
  if (!system.bodies.empty())
    s.orientation = f.declare_series(element("orientation"), H5mdType::f64, {n, 4}, clock, z);
  const auto observable = [&](const char* name, std::vector<std::uint64_t> item = {}) {
    return f.declare_series(std::string("observables/") + name, H5mdType::f64, std::move(item),
                            clock);
  };
  s.temperature = observable("temperature");
  s.kinetic_energy = observable("kinetic_energy");
  s.potential_energy = observable("potential_energy");
  s.total_energy = observable("total_energy");
  s.pressure = observable("pressure");
  s.pressure_tensor = observable("pressure_tensor", {3, 3});
  s.number_density = observable("number_density");
  if (!system.bodies.empty()) {
    s.temperature_translational = observable("temperature_translational");
    s.temperature_rotational = observable("temperature_rotational");
  }
}

void H5mdWriter::begin(const Simulation& sim) {
  if (!file_) open_file(sim.system());
}

void H5mdWriter::observe(const Simulation& sim) {
  const System& system = sim.system();
  const ParticleData& p = system.particles;
  H5mdFile& f = *file_;
  const std::vector<std::size_t> order = local_tag_order(p);
  const std::uint64_t step = system.step;
  const double time = system.time;
  const auto put = [&](std::size_t series, const std::vector<double>& v) {
    f.append(series, std::span<const double>(v), step, time);
  };
  // The clock's element goes last: until its step is written the frame does not count.
  std::vector<std::int32_t> image(3 * order.size());
  for (std::size_t k = 0; k < order.size(); ++k)
    for (std::size_t d = 0; d < 3; ++d) image[3 * k + d] = p.image[order[k]][d];
  f.append(series_.image, std::span<const std::int32_t>(image), step, time);
  const Vec3 lengths = system.box.lengths(), lo = system.box.lo();
  put(series_.edges, {lengths.x, 0, 0, 0, lengths.y, 0, 0, 0, lengths.z});
  put(series_.offset, {lo.x, lo.y, lo.z});
  if (series_.velocity) put(*series_.velocity, gathered(p.v, order));
  if (series_.force) put(*series_.force, gathered(p.f, order));
  if (series_.omega) put(*series_.omega, gathered(p.omega, order));
  if (series_.orientation) {
    std::vector<double> q(4 * order.size());
    for (std::size_t k = 0; k < order.size(); ++k) {
      const std::int32_t b = p.body[order[k]];
      const Quat o = b >= 0 ? system.bodies.orientation[static_cast<std::size_t>(b)]
                            : Quat::identity();
      const double xyzw[4] = {o.x, o.y, o.z, o.w};
      std::copy(xyzw, xyzw + 4, q.begin() + static_cast<std::ptrdiff_t>(4 * k));
    }
    put(*series_.orientation, q);
  }
  const ThermoSample t = sim.thermo();
  put(series_.temperature, {t.temperature});
  put(series_.kinetic_energy, {t.kinetic_energy});
  put(series_.potential_energy, {t.potential_energy});
  put(series_.total_energy, {t.total_energy});
  put(series_.pressure, {t.pressure});
  std::vector<double> tensor(9);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) tensor[static_cast<std::size_t>(3 * i + j)] = t.pressure_tensor(i, j);
  put(series_.pressure_tensor, tensor);
  put(series_.number_density, {t.number_density});
  if (series_.temperature_translational) {
    put(*series_.temperature_translational, {t.translational_temperature});
    put(*series_.temperature_rotational, {t.rotational_temperature});
  }
  put(series_.position, gathered(p.x, order));
  f.flush();
  ++frames_;
}

void H5mdWriter::finish(const Simulation&) {
  if (file_) file_->flush();
}

std::uint64_t H5mdWriter::sync() {
  if (!file_) return resume_frames_.value_or(0);  // never begun: the file is as it was
  file_->sync();
  return frames_;
}

}  // namespace mesopart
