#include "mesopart/simulation/observers/granular_observers.hpp"

#include <fmt/format.h>

#include <unordered_map>

#include "mesopart/analysis/csv.hpp"
#include "mesopart/core/deterministic_sum.hpp"
#include "mesopart/interactions/granular/granular_pair.hpp"
#include "mesopart/interactions/granular/walls.hpp"
#include "mesopart/simulation/observers/writers.hpp"
#include "mesopart/simulation/simulation.hpp"

namespace mesopart {

namespace {
std::string number(double v) { return format_csv_number(v); }
}  // namespace

std::pair<double, double> granular_kinetic_energy(const Simulation& sim) {
  const System& system = sim.system();
  const ParticleData& p = system.particles;
  struct Ke {
    double translation = 0, rotation = 0;
    Ke& operator+=(const Ke& o) {
      translation += o.translation;
      rotation += o.rotation;
      return *this;
    }
  };
  const Ke ke = block_sum<Ke>(p.n_local(), [&](std::size_t i) {
    Ke k;
    if (system.species[p.species[i]].frozen) return k;
    k.translation = 0.5 * p.mass[i] * norm2(p.v[i]);
    k.rotation = 0.5 * 0.4 * p.mass[i] * p.radius[i] * p.radius[i] * norm2(p.omega[i]);
    return k;
  });
  return {ke.translation, ke.rotation};
}

WallWriter::WallWriter(std::string path, std::uint64_t every, bool append, const Walls& walls)
    : Observer(every),
      walls_(&walls),
      out_(open_output(path, append,
                       "step,time,wall,position,fx,fy,fz,normal_force,stress,contacts\n")) {}

void WallWriter::observe(const Simulation& sim) {
  const System& s = sim.system();
  const auto& forces = walls_->wall_forces();
  for (std::size_t k = 0; k < walls_->specs().size(); ++k) {
    const WallSpec& w = walls_->specs()[k];
    const Vec3 point = walls_->wall_point(k, s.time);
    const Vec3& f = forces[k];
    const double normal_force = -dot(f, w.normal);
    double stress = std::nan("");
    try {
      stress = normal_force / walls_->wall_area(k, s.box);
    } catch (const Error&) {
      // A wall that is not axis-aligned has no box cross-section: stress stays nan.
    }
    *out_ << fmt::format("{},{},{},{},{},{},{},{},{},{}\n", s.step, number(s.time), w.name,
                         number(dot(point, w.normal)), number(f.x), number(f.y), number(f.z),
                         number(normal_force), number(stress), walls_->contact_counts()[k]);
  }
}

SubstrateWriter::SubstrateWriter(std::string path, std::uint64_t every, bool append,
                                 std::vector<int> species, Vec3 gravity)
    : Observer(every),
      species_(std::move(species)),
      gravity_(gravity),
      out_(open_output(path, append, "step,time,species,z_mean,fx,fy,fz,stress_z,gap,strain\n")) {}

void SubstrateWriter::observe(const Simulation& sim) {
  const System& s = sim.system();
  const ParticleData& p = s.particles;
  std::vector<Vec3> force(species_.size());
  std::vector<double> z_sum(species_.size(), 0.0);
  std::vector<std::size_t> count(species_.size(), 0);
  for (std::size_t i = 0; i < p.n_local(); ++i)
    for (std::size_t k = 0; k < species_.size(); ++k)
      if (p.species[i] == species_[k]) {
        force[k] += p.f[i] - gravity_ * p.mass[i];
        z_sum[k] += s.box.unwrap(p.x[i], p.image[i]).z;
        ++count[k];
      }
  std::vector<double> z_mean(species_.size());
  for (std::size_t k = 0; k < species_.size(); ++k)
    z_mean[k] = count[k] ? z_sum[k] / static_cast<double>(count[k]) : std::nan("");
  double gap = std::nan(""), strain = std::nan("");
  if (species_.size() >= 2) {
    gap = z_mean.back() - z_mean.front();
    // The bed's strain counts from the first sample at which the upper sheet carries a
    // contact force (it has reached the grains); 0 before.
    if (!initial_gap_ && norm2(force.back()) > 0.0) initial_gap_ = gap;
    strain = initial_gap_ ? 1.0 - gap / *initial_gap_ : 0.0;
  }
  const double area = s.box.length(0) * s.box.length(1);
  for (std::size_t k = 0; k < species_.size(); ++k)
    *out_ << fmt::format("{},{},{},{},{},{},{},{},{},{}\n", s.step, number(s.time),
                         s.species[species_[k]].name, number(z_mean[k]), number(force[k].x),
                         number(force[k].y), number(force[k].z), number(force[k].z / area),
                         number(gap), number(strain));
}

void SubstrateWriter::save_state(ByteWriter& w) const {
  w.put<std::uint8_t>(initial_gap_ ? 1 : 0);
  w.put(initial_gap_.value_or(0.0));
}

void SubstrateWriter::load_state(ByteReader& r) {
  const bool has = r.get<std::uint8_t>() != 0;
  const double gap = r.get<double>();
  if (has) initial_gap_ = gap;
}

GranularStatsWriter::GranularStatsWriter(std::string path, std::string histogram_path,
                                         std::uint64_t every, bool append, PackingOptions packing,
                                         CoordinationOptions coordination, const Walls* walls)
    : Observer(every),
      packing_(std::move(packing)),
      coordination_(std::move(coordination)),
      walls_(walls),
      out_(open_output(path, append,
                       "step,time,kinetic_energy,translational_ke,rotational_ke,packing_fraction,"
                       "mean_coordination,counted,contacts,mean_coordination_without_rattlers,"
                       "rattlers\n")) {
  if (!histogram_path.empty())
    histogram_ = open_output(histogram_path, append, "step,time,z,count\n");
}

void GranularStatsWriter::observe(const Simulation& sim) {
  const System& s = sim.system();
  const auto [translation, rotation] = granular_kinetic_energy(sim);
  const double phi = packing_fraction(s.particles, s.box, packing_);
  CoordinationOptions all = coordination_;
  all.remove_rattlers = false;
  const CoordinationResult z = coordination(s.particles, s.box, all);
  CoordinationOptions force_bearing = coordination_;
  force_bearing.remove_rattlers = true;
  // Support from a substrate or a wall keeps a grain from being a rattler.
  force_bearing.exclude_partner_species.assign(force_bearing.exclude_partner_species.size(),
                                               false);
  force_bearing.never_rattler_species.assign(static_cast<std::size_t>(s.species.size()), false);
  for (int k = 0; k < s.species.size(); ++k)
    if (s.species[k].frozen) force_bearing.never_rattler_species[static_cast<std::size_t>(k)] = true;
  if (walls_) {
    const ParticleData& p = s.particles;
    std::unordered_map<std::int64_t, std::size_t> index;
    for (std::size_t i = 0; i < p.n_local(); ++i) index[p.tag[i]] = i;
    force_bearing.extra_contacts.assign(p.n_local(), 0);
    for (const ContactRecord& c : walls_->contacts(s)) {
      const auto it = index.find(c.tag_i);
      if (it != index.end()) ++force_bearing.extra_contacts[it->second];
    }
  }
  const CoordinationResult zr = coordination(s.particles, s.box, force_bearing);
  *out_ << fmt::format("{},{},{},{},{},{},{},{},{},{},{}\n", s.step, number(s.time),
                       number(translation + rotation), number(translation), number(rotation),
                       number(phi), number(z.mean), z.counted, z.contacts, number(zr.mean),
                       zr.rattlers);
  if (histogram_)
    for (std::size_t k = 0; k < z.histogram.size(); ++k)
      *histogram_ << fmt::format("{},{},{},{}\n", s.step, number(s.time), k, z.histogram[k]);
}

void GranularStatsWriter::finish(const Simulation&) {
  out_.flush();
  histogram_.flush();
}

std::vector<OutputFile*> GranularStatsWriter::appended_files() {
  if (histogram_) return {&out_, &histogram_};
  return {&out_};
}

ContactWriter::ContactWriter(std::string path, std::uint64_t every, bool append,
                             const GranularPair* pair, const Walls* walls)
    : Observer(every),
      pair_(pair),
      walls_(walls),
      out_(open_output(path, append,
                       "step,time,tag_i,partner,px,py,pz,nx,ny,nz,overlap,fn,ftx,fty,ftz\n")) {}

void ContactWriter::observe(const Simulation& sim) {
  const System& s = sim.system();
  std::vector<ContactRecord> all;
  if (pair_) all = pair_->contacts(s, sim.neighbor_list());
  if (walls_) {
    const std::vector<ContactRecord> w = walls_->contacts(s);
    all.insert(all.end(), w.begin(), w.end());
  }
  for (const ContactRecord& c : all)
    *out_ << fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", s.step,
                         number(s.time), c.tag_i, c.partner, number(c.point.x),
                         number(c.point.y), number(c.point.z), number(c.normal.x),
                         number(c.normal.y), number(c.normal.z), number(c.overlap),
                         number(c.f_n), number(c.f_t.x), number(c.f_t.y), number(c.f_t.z));
}

}  // namespace mesopart
