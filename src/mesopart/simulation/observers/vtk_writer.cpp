#include "mesopart/simulation/observers/vtk_writer.hpp"

#include <filesystem>
#include <unordered_map>

#include <fmt/format.h>

#include "mesopart/core/error.hpp"
#include "mesopart/interactions/granular/granular_pair.hpp"
#include "mesopart/interactions/granular/walls.hpp"
#include "mesopart/io/atomic_file.hpp"
#include "mesopart/simulation/simulation.hpp"

namespace fs = std::filesystem;

namespace mesopart {

namespace {

std::vector<VtkArray> time_fields(const System& s) {
  return {VtkArray::of("TimeValue", std::vector<double>{s.time}),
          VtkArray::of("Step", std::vector<std::int64_t>{static_cast<std::int64_t>(s.step)})};
}

std::string frame_path(const std::string& pattern, std::uint64_t step) {
  std::string p = pattern;
  p.replace(p.find("{step}"), 6, std::to_string(step));
  return p;
}

}  // namespace

VtkPolyData particle_polydata(const System& system, bool omega) {
  const ParticleData& p = system.particles;
  const std::size_t n = p.n_local();
  VtkPolyData d;
  d.vertices = true;
  d.points.assign(p.x.begin(), p.x.begin() + static_cast<std::ptrdiff_t>(n));
  const auto first = [n](const auto& v) {
    using T = typename std::decay_t<decltype(v)>::value_type;
    return std::vector<T>(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(n));
  };
  std::vector<std::int32_t> species(n), image(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    species[i] = p.species[i];
    for (int k = 0; k < 3; ++k) image[3 * i + k] = p.image[i][k];
  }
  d.point_data.push_back(VtkArray::of("id", first(p.tag)));
  d.point_data.push_back(VtkArray::of("species", species));
  d.point_data.push_back(VtkArray::of("radius", first(p.radius)));
  d.point_data.push_back(VtkArray::of("mass", first(p.mass)));
  d.point_data.push_back(VtkArray::of("velocity", first(p.v)));
  d.point_data.push_back(VtkArray::of("force", first(p.f)));
  VtkArray img = VtkArray::of("image", image);
  img.components = 3;
  d.point_data.push_back(std::move(img));
  if (omega) d.point_data.push_back(VtkArray::of("omega", first(p.omega)));
  if (!system.bodies.empty()) {
    std::vector<std::int32_t> body(n);
    std::vector<double> orientation(4 * n);
    for (std::size_t i = 0; i < n; ++i) {
      body[i] = p.body[i];
      const Quat q = p.body[i] >= 0
                         ? system.bodies.orientation[static_cast<std::size_t>(p.body[i])]
                         : Quat::identity();
      const double xyzw[4] = {q.x, q.y, q.z, q.w};
      std::copy(xyzw, xyzw + 4, orientation.begin() + static_cast<std::ptrdiff_t>(4 * i));
    }
    d.point_data.push_back(VtkArray::of("body", body));
    d.point_data.push_back(VtkArray::of("orientation", orientation, 4));
  }
  d.field_data = time_fields(system);
  return d;
}

VtkPolyData contact_polydata(const System& system, const std::vector<ContactRecord>& contacts) {
  const ParticleData& p = system.particles;
  std::unordered_map<std::int64_t, std::size_t> index_of;
  index_of.reserve(p.n_local());
  for (std::size_t i = 0; i < p.n_local(); ++i) index_of.emplace(p.tag[i], i);
  VtkPolyData d;
  std::vector<std::int64_t> tag_i, partner;
  std::vector<double> f_n, overlap;
  std::vector<Vec3> f_t;
  std::vector<std::uint8_t> sliding;
  for (const ContactRecord& c : contacts) {
    const auto at = index_of.find(c.tag_i);
    if (at == index_of.end()) continue;
    const Vec3 xi = p.x[at->second];
    Vec3 other = c.point;  // a wall: the contact point
    if (c.partner >= 0) {
      // n points from j to i and the centres are r_i + r_j - overlap apart: the image of j
      // in reach, not its stored (wrapped) position, so a line never spans the box.
      const auto j = index_of.find(c.partner);
      const double rj = j != index_of.end() ? p.radius[j->second] : p.radius[at->second];
      other = xi - c.normal * (p.radius[at->second] + rj - c.overlap);
    }
    const auto k = static_cast<std::int64_t>(d.points.size());
    d.points.push_back(xi);
    d.points.push_back(other);
    d.lines.emplace_back(k, k + 1);
    tag_i.push_back(c.tag_i);
    partner.push_back(c.partner);
    f_n.push_back(c.f_n);
    f_t.push_back(c.f_t);
    overlap.push_back(c.overlap);
    sliding.push_back(c.sliding ? 1 : 0);
  }
  d.line_data.push_back(VtkArray::of("tag_i", tag_i));
  d.line_data.push_back(VtkArray::of("partner", partner));
  d.line_data.push_back(VtkArray::of("normal_force", f_n));
  d.line_data.push_back(VtkArray::of("tangential_force", f_t));
  d.line_data.push_back(VtkArray::of("overlap", overlap));
  d.line_data.push_back(VtkArray::of("sliding", sliding));
  d.field_data = time_fields(system);
  return d;
}

VtkWriter::VtkWriter(std::string pvd_path, std::uint64_t every, bool append, bool omega,
                     const GranularPair* contacts_pair, const Walls* contacts_walls)
    : Observer(every),
      append_(append),
      omega_(omega),
      contacts_(contacts_pair != nullptr || contacts_walls != nullptr),
      pair_(contacts_pair),
      walls_(contacts_walls) {
  fs::path pvd(pvd_path);
  if (pvd.extension() != ".pvd")
    throw Error(fmt::format("file = '{}' must end in .pvd (the series' index; the frames go in "
                            "a directory of the same name)",
                            pvd_path),
                "[output.vtk] file", "e.g. file = \"trajectory.pvd\"");
  const std::string stem = pvd.stem().string();
  const fs::path dir = pvd.parent_path() / stem;
  frames_dir_ = dir.string();
  particles_.pvd = pvd.string();
  particles_.pattern = (dir / (stem + "_{step}.vtp")).string();
  if (contacts_) {
    contact_series_.pvd = (pvd.parent_path() / (stem + "_contacts.pvd")).string();
    contact_series_.pattern = (dir / (stem + "_contacts_{step}.vtp")).string();
  }
}

std::vector<std::string> VtkWriter::replaced_files() const {
  std::vector<std::string> files = {particles_.pvd, particles_.pattern};
  if (contacts_) files.insert(files.end(), {contact_series_.pvd, contact_series_.pattern});
  return files;
}

void VtkWriter::begin(const Simulation& sim) {
  std::error_code ec;
  fs::create_directories(frames_dir_, ec);
  if (ec)
    throw Error(fmt::format("cannot create the frame directory '{}': {}", frames_dir_,
                            ec.message()),
                "[output.vtk]", "check the output directory's permissions");
  const std::uint64_t start = sim.system().step;
  for (Series* s : {&particles_, &contact_series_}) {
    s->entries.clear();
    if (!append_ || s->pvd.empty()) continue;
    // A resume: keep the frames up to the checkpoint; those of the killed run after it go.
    const fs::path base = fs::path(s->pvd).parent_path();
    for (PvdEntry& e : read_pvd(s->pvd)) {
      if (e.step <= start)
        s->entries.push_back(std::move(e));
      else
        fs::remove(base / e.file, ec);
    }
  }
}

void VtkWriter::append_frame(Series& series, const Simulation& sim, const VtkPolyData& data) {
  const std::uint64_t step = sim.system().step;
  const std::string path = frame_path(series.pattern, step);
  write_file_atomically(path, vtp_document(data));
  while (!series.entries.empty() && series.entries.back().step >= step) series.entries.pop_back();
  series.entries.push_back(
      {sim.system().time, step,
       (fs::path(frames_dir_).filename() / fs::path(path).filename()).generic_string()});
  write_file_atomically(series.pvd, pvd_document(series.entries));
}

void VtkWriter::observe(const Simulation& sim) {
  const System& s = sim.system();
  append_frame(particles_, sim, particle_polydata(s, omega_ || !s.bodies.empty()));
  if (contacts_) {
    std::vector<ContactRecord> all;
    if (pair_) all = pair_->contacts(s, sim.neighbor_list());
    if (walls_) {
      const std::vector<ContactRecord> w = walls_->contacts(s);
      all.insert(all.end(), w.begin(), w.end());
    }
    append_frame(contact_series_, sim, contact_polydata(s, all));
  }
}

}  // namespace mesopart
