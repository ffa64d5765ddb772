#include "mesopart/io/system_state.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <type_traits>

#include "mesopart/core/error.hpp"

namespace mesopart {

namespace {

// A section marker guards against reading a payload whose sections are out of order.
// "SYS3": state only (SYS2 also held the species, restored over the input's: issue 13).
constexpr std::uint32_t kSystemSectionMarker = 0x53595333;

/// Writes the first n entries of `values` in ByteWriter::put_vector's layout (count, raw bytes),
/// so ByteReader::get_vector reads them back; copying the local part first is avoided.
template <class T>
void put_prefix(ByteWriter& out, const std::vector<T>& values, std::size_t n) {
  out.put<std::uint64_t>(n);
  const auto* p = reinterpret_cast<const unsigned char*>(values.data());
  out.bytes().insert(out.bytes().end(), p, p + sizeof(T) * n);
}

template <class T>
std::vector<T> get_sized(ByteReader& in, std::size_t n, const char* name) {
  std::vector<T> values = in.get_vector<T>();
  if (values.size() != n)
    throw Error(
        fmt::format("checkpoint holds {} particles but {} entries of '{}'", n, values.size(), name),
        "checkpoint", "the file is corrupt or was written by another version");
  return values;
}

/// Positions reach Box::wrap on the first set-up; a coordinate that is not finite or lies
/// more box lengths away than the 32-bit image counter holds would make that undefined.
void check_wrappable(const Box& box, const std::vector<Vec3>& x, const std::vector<Image>& image) {
  for (std::size_t i = 0; i < x.size(); ++i)
    for (int d = 0; d < 3; ++d) {
      const double crossed =
          box.periodic(d) ? std::floor((x[i][d] - box.lo()[d]) / box.length(d)) + image[i][d] : 0;
      if (!std::isfinite(x[i][d]) ||
          !(std::abs(crossed) <= std::numeric_limits<std::int32_t>::max()))
        throw Error(fmt::format("particle {} of the checkpoint is at {} = {}, which no box "
                                "wrapping can bring back",
                                i, "xyz"[d], x[i][d]),
                    "checkpoint", "the file is corrupt");
    }
}

}  // namespace

void save_system(ByteWriter& out, const System& system) {
  out.put(kSystemSectionMarker);
  out.put(system.box.lo());
  out.put(system.box.hi());
  for (int d = 0; d < 3; ++d) out.put<std::uint8_t>(system.box.periodic(d) ? 1 : 0);

  out.put(system.seed);
  out.put(system.step);
  out.put(system.time);
  out.put(system.dt);
  out.put<std::int32_t>(system.constrained_dof);

  const ParticleData& p = system.particles;
  const std::size_t n = p.n_local();
  put_prefix(out, p.x, n);
  put_prefix(out, p.v, n);
  put_prefix(out, p.f, n);
  put_prefix(out, p.omega, n);
  put_prefix(out, p.torque, n);
  put_prefix(out, p.mass, n);
  put_prefix(out, p.radius, n);
  put_prefix(out, p.species, n);
  put_prefix(out, p.tag, n);
  put_prefix(out, p.image, n);
  put_prefix(out, p.body, n);

  const BodyData& b = system.bodies;
  out.put_vector(b.com);
  out.put_vector(b.momentum);
  out.put_vector(b.orientation);
  out.put_vector(b.angular_moment);
  out.put_vector(b.mass);
  out.put_vector(b.principal_moments);
  out.put_vector(b.force);
  out.put_vector(b.torque);
  out.put_vector(b.type);
  out.put<std::uint64_t>(b.type_names.size());
  for (const std::string& name : b.type_names) out.put_string(name);
  out.put_vector(b.type_length);
  out.put_vector(b.member_start);
  out.put_vector(b.member_tag);
  out.put_vector(b.member_offset);
}

double load_system(ByteReader& in, System& system) {
  if (in.get<std::uint32_t>() != kSystemSectionMarker)
    throw Error("checkpoint payload does not start with a System section", "checkpoint",
                "the file is corrupt or was written by another version");
  const auto lo = in.get<Vec3>();
  const auto hi = in.get<Vec3>();
  std::array<bool, 3> periodic{};
  for (int d = 0; d < 3; ++d) periodic[static_cast<std::size_t>(d)] = in.get<std::uint8_t>() != 0;
  Box box(lo, hi, periodic);

  const auto seed = in.get<std::uint64_t>();
  const auto step = in.get<std::uint64_t>();
  const auto time = in.get<double>();
  const auto dt = in.get<double>();
  const auto constrained_dof = in.get<std::int32_t>();

  std::vector<Vec3> x = in.get_vector<Vec3>();
  const std::size_t n = x.size();
  std::vector<Vec3> v = get_sized<Vec3>(in, n, "v");
  std::vector<Vec3> f = get_sized<Vec3>(in, n, "f");
  std::vector<Vec3> omega = get_sized<Vec3>(in, n, "omega");
  std::vector<Vec3> torque = get_sized<Vec3>(in, n, "torque");
  std::vector<double> mass = get_sized<double>(in, n, "mass");
  std::vector<double> radius = get_sized<double>(in, n, "radius");
  std::vector<int> species_index = get_sized<int>(in, n, "species");
  std::vector<std::int64_t> tag = get_sized<std::int64_t>(in, n, "tag");
  std::vector<Image> image = get_sized<Image>(in, n, "image");
  std::vector<std::int32_t> body = get_sized<std::int32_t>(in, n, "body");
  check_wrappable(box, x, image);

  BodyData bodies;
  bodies.com = in.get_vector<Vec3>();
  const std::size_t nb = bodies.com.size();
  auto per_body = [&](auto& values, const char* name) {
    values = in.get_vector<typename std::decay_t<decltype(values)>::value_type>();
    if (values.size() != nb)
      throw Error(fmt::format("checkpoint holds {} rigid bodies but {} entries of '{}'", nb,
                              values.size(), name),
                  "checkpoint", "the file is corrupt or was written by another version");
  };
  per_body(bodies.momentum, "body momentum");
  per_body(bodies.orientation, "body orientation");
  per_body(bodies.angular_moment, "body angular momentum");
  per_body(bodies.mass, "body mass");
  per_body(bodies.principal_moments, "body moments");
  per_body(bodies.force, "body force");
  per_body(bodies.torque, "body torque");
  per_body(bodies.type, "body type");
  const auto n_types = in.get<std::uint64_t>();
  for (std::uint64_t k = 0; k < n_types; ++k) bodies.type_names.push_back(in.get_string());
  bodies.type_length = in.get_vector<double>();
  bodies.member_start = in.get_vector<std::uint32_t>();
  bodies.member_tag = in.get_vector<std::int64_t>();
  bodies.member_offset = in.get_vector<Vec3>();
  if (bodies.type_length.size() != n_types || bodies.member_start.size() != nb + 1 ||
      bodies.member_start.back() != bodies.member_tag.size() ||
      bodies.member_offset.size() != bodies.member_tag.size())
    throw Error("checkpoint holds inconsistent rigid-body tables", "checkpoint",
                "the file is corrupt or was written by another version");
  for (std::size_t i = 0; i < n; ++i)
    if (species_index[i] < 0 || species_index[i] >= system.species.size())
      throw Error(fmt::format("particle with tag {} has species index {}, but the input "
                              "defines {} species",
                              tag[i], species_index[i], system.species.size()),
                  "checkpoint", "resume with the input that wrote the checkpoint");

  // Rebuild through ParticleData::add so its local count is right, then restore the arrays
  // that add() initialises to zero.
  ParticleData particles;
  for (std::size_t i = 0; i < n; ++i)
    particles.add(x[i], v[i], mass[i], radius[i], species_index[i], tag[i]);
  particles.f = std::move(f);
  particles.omega = std::move(omega);
  particles.torque = std::move(torque);
  particles.image = std::move(image);
  particles.body = std::move(body);

  // Assign only after everything was read, so a failed load leaves `system` untouched.
  system.box = box;
  system.seed = seed;
  system.step = step;
  system.time = time;
  system.constrained_dof = constrained_dof;
  system.particles = std::move(particles);
  system.bodies = std::move(bodies);  // member_index is derived: refreshed on first use
  return dt;
}

}  // namespace mesopart
