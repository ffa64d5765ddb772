#include "mesopart/integrators/groot_warren.hpp"

#include <fmt/format.h>

#include <cmath>
#include <unordered_map>

#include "mesopart/core/error.hpp"
#include "mesopart/core/parallel.hpp"

namespace mesopart {

namespace {

/// Reorders `values` (one per entry of `from_tags`) to follow the first n entries of
/// `to_tags`. The common case — same order — is a plain comparison; a spatial sort between
/// the two calls costs one hash map.
void follow_tags(std::vector<Vec3>& values, std::vector<std::int64_t>& from_tags,
                 const std::vector<std::int64_t>& to_tags, std::size_t n, const char* what) {
  if (from_tags.size() != n)
    throw Error(fmt::format("dpd_vv: {} hold {} particles but the system has {}", what,
                            from_tags.size(), n),
                "integrator.dpd_vv",
                "particles may not be added or removed between initial_integrate and "
                "final_integrate, nor between a checkpoint and its resume");
  if (std::equal(from_tags.begin(), from_tags.end(), to_tags.begin())) return;
  std::unordered_map<std::int64_t, std::size_t> index_of_tag;
  index_of_tag.reserve(n);
  for (std::size_t k = 0; k < n; ++k) index_of_tag.emplace(from_tags[k], k);
  std::vector<Vec3> reordered(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto it = index_of_tag.find(to_tags[i]);
    if (it == index_of_tag.end())
      throw Error(fmt::format("dpd_vv: particle tag {} has no entry in the {}", to_tags[i], what),
                  "integrator.dpd_vv");
    reordered[i] = values[it->second];
  }
  values = std::move(reordered);
  from_tags.assign(to_tags.begin(), to_tags.begin() + static_cast<long>(n));
}

}  // namespace

GrootWarrenVerlet::GrootWarrenVerlet(double lambda) : lambda_(lambda) {
  if (!(lambda >= 0.0 && lambda <= 1.0))
    throw Error(fmt::format("dpd_vv lambda = {} must lie in [0, 1]", lambda), "integrator.lambda",
                "Groot & Warren use 0.65; 0.5 is plain velocity Verlet");
}

void GrootWarrenVerlet::initial_integrate(System& system) {
  ParticleData& p = system.particles;
  const std::size_t n = p.n_local();
  if (!resumed_force_.empty()) {
    // First step after a resume: the set-up evaluated the forces from the final (not the
    // predicted) velocities and at the next step's random numbers; use the saved ones.
    follow_tags(resumed_force_, resumed_tag_, p.tag, n, "saved forces");
    std::copy(resumed_force_.begin(), resumed_force_.end(), p.f.begin());
    resumed_force_.clear();
    resumed_tag_.clear();
  }
  const double dt = system.dt;
  const double half_dt = 0.5 * dt;
  // For lambda = 0.5 this is exactly half_dt, so the prediction equals the half kick bit
  // for bit and the step is velocity Verlet's.
  const double lambda_dt = lambda_ * dt;
  kept_velocity_.resize(n);
  kept_tag_.assign(p.tag.begin(), p.tag.begin() + static_cast<long>(n));
#pragma omp parallel for schedule(static) if (n >= kParallelMinimum)
  for (std::size_t i = 0; i < n; ++i) {
    // The same operations as VelocityVerlet: v + f (dt/2)/m, then x += dt (that).
    const Vec3 half_kicked = p.v[i] + p.f[i] * (half_dt / p.mass[i]);
    p.x[i] += half_kicked * dt;
    kept_velocity_[i] = half_kicked;
    p.v[i] += p.f[i] * (lambda_dt / p.mass[i]);
  }
}

void GrootWarrenVerlet::final_integrate(System& system, const ForceTally&) {
  ParticleData& p = system.particles;
  const std::size_t n = p.n_local();
  follow_tags(kept_velocity_, kept_tag_, p.tag, n, "half-kicked velocities");
  const double half_dt = 0.5 * system.dt;
#pragma omp parallel for schedule(static) if (n >= kParallelMinimum)
  for (std::size_t i = 0; i < n; ++i) p.v[i] = kept_velocity_[i] + p.f[i] * (half_dt / p.mass[i]);
  last_force_.assign(p.f.begin(), p.f.begin() + static_cast<long>(n));
  last_tag_.assign(p.tag.begin(), p.tag.begin() + static_cast<long>(n));
}

void GrootWarrenVerlet::save_state(ByteWriter& w) const {
  w.put(lambda_);
  w.put_vector(last_tag_);
  w.put_vector(last_force_);
}

void GrootWarrenVerlet::load_state(ByteReader& r) {
  const auto lambda = r.get<double>();
  if (lambda != lambda_)
    throw Error(fmt::format("checkpoint was written with dpd_vv lambda = {} but the input sets {}",
                            lambda, lambda_),
                "checkpoint", "resume with the same input file that wrote the checkpoint");
  resumed_tag_ = r.get_vector<std::int64_t>();
  resumed_force_ = r.get_vector<Vec3>();
  if (resumed_tag_.size() != resumed_force_.size())
    throw Error("checkpoint holds a damaged dpd_vv force table", "checkpoint");
  // Saved before any step ran: the set-up's forces are the right ones.
  last_tag_ = resumed_tag_;
  last_force_ = resumed_force_;
}

}  // namespace mesopart
