// `mesopart shape cube|rod|sphere|file ...`: builds a rigid body of fused spheres with the
// bodies/ shape library, prints what the user gets (sphere count and radius, volume, mass,
// principal moments, the cube's excluded-volume factor), optionally the second virial
// coefficient of two such soft bodies and the hard cube/sphere with the same one, and writes the
// constituent spheres as extended XYZ (species, position, radius), for OVITO/ASE or as a body
// file.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <memory>
#include <sstream>

#include "commands.hpp"
#include "mesopart/bodies/second_virial.hpp"
#include "mesopart/bodies/shape.hpp"
#include "mesopart/core/error.hpp"
#include "mesopart/interactions/registry.hpp"
#include "mesopart/io/atomic_file.hpp"
#include "mesopart/io/extxyz.hpp"
#include "mesopart/io/sphere_file.hpp"
#include "mesopart/particles/system.hpp"

namespace mesopart::cli {

namespace {

struct ShapeOptions {
  int n = 2;
  double edge = 1.0;
  double mass = 1.0;
  std::string rule = "excluded_volume";
  int spheres = 5;
  double diameter = 1.0;
  double overlap = 0.5;
  double radius = 0.5;
  std::string file;
  std::string out;
  // --second-virial: B2 of two such bodies whose spheres repel with eps (sigma/r)^n.
  bool second_virial = false;
  double exponent = 25;
  double sigma = 0;   // 0: twice the (first) sphere radius, touching spheres at contact
  double cutoff = 0;  // 0: the inverse_power pair's default, sigma 10^(6/n), at most 3 sigma
  double kT = 1;      // in units of eps
  std::uint64_t samples = 200'000;
};

void report(const Shape& shape, const std::string& extra) {
  fmt::print("shape {}: {} spheres{}\n", shape.name, shape.spheres.size(), extra);
  fmt::print("  volume {:.6g}, mass {:.6g}, reference length {:.6g}\n", shape.volume, shape.mass,
             shape.reference_length);
  fmt::print("  principal moments {:.6g} {:.6g} {:.6g}\n", shape.principal_moments.x,
             shape.principal_moments.y, shape.principal_moments.z);
}

/// The constituents as one extended-XYZ frame, in a bounded box around them.
void write_shape(const Shape& shape, const std::string& path) {
  Vec3 lo{HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi{-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  for (const ShapeSphere& s : shape.spheres)
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], s.offset[d] - s.radius);
      hi[d] = std::max(hi[d], s.offset[d] + s.radius);
    }
  for (int d = 0; d < 3; ++d) {  // a margin, and room for point sites
    lo[d] -= 0.1 * shape.reference_length + 1e-9;
    hi[d] += 0.1 * shape.reference_length + 1e-9;
  }
  System system;
  system.box = Box(lo, hi, {false, false, false});
  system.species.add({"S", shape.mass / static_cast<double>(shape.spheres.size()), 0.5});
  std::int64_t tag = 1;
  for (const ShapeSphere& s : shape.spheres)
    system.particles.add(s.offset, {}, shape.mass / static_cast<double>(shape.spheres.size()),
                         s.radius, 0, tag++);
  std::ostringstream text;
  write_extxyz_frame(text, system);
  write_file_atomically(path, text.str());
  fmt::print("  wrote {} (extended XYZ: species, position, radius)\n", path);
}

/// B2 of two copies of `shape` and the hard cube and hard sphere with the same B2.
void report_second_virial(const Shape& shape, const ShapeOptions& opt) {
  const double sigma = opt.sigma > 0 ? opt.sigma : 2.0 * shape.spheres.front().radius;
  PairCoefficients coefficients;
  coefficients.sigma = sigma;
  coefficients.n = opt.exponent;
  coefficients.cutoff = opt.cutoff;  // 0: the pair style's own default
  const double cutoff = resolved_cutoff(pair_style("inverse_power"), coefficients);
  const SecondVirial b =
      soft_body_second_virial(shape, shape, InversePower::make(1.0, sigma, opt.exponent, cutoff),
                              {.kT = opt.kT, .samples = opt.samples});
  fmt::print(
      "  second virial coefficient B2 = {:.6g} +- {:.2g} ({} samples; spheres repel with "
      "U = eps (sigma/r)^{:g}, sigma = {:.6g}, cut-off {:.6g}, kT = {:g} eps)\n",
      b.b2, b.standard_error, b.samples, opt.exponent, sigma, cutoff, opt.kT);
  const double edge = hard_cube_edge_with_second_virial(b.b2);
  fmt::print(
      "  the same B2 as a hard cube of edge {:.6g} (+- {:.2g}; B2 = 5.5 a^3) or a hard "
      "sphere of diameter {:.6g} (B2 = 2 pi d^3 / 3)\n",
      edge, edge * b.standard_error / (3 * b.b2), hard_sphere_diameter_with_second_virial(b.b2));
}

}  // namespace

Command add_shape_command(CLI::App& app) {
  auto opt = std::make_shared<ShapeOptions>();
  CLI::App* sub = app.add_subcommand("shape", "Build a rigid body of fused spheres and show it");
  sub->require_subcommand(1);
  auto out_option = [&](CLI::App* a) {
    a->add_option("--out,-o", opt->out, "Write the constituent spheres (extended XYZ)");
    a->add_flag("--second-virial", opt->second_virial,
                "Also compute B2 of two such bodies (Monte Carlo) and the hard cube and sphere "
                "with the same B2");
    a->add_option("--exponent", opt->exponent, "--second-virial: n of U = eps (sigma/r)^n")
        ->capture_default_str()
        ->check(CLI::Range(1.0, 1000.0));
    a->add_option("--sigma", opt->sigma, "--second-virial: sigma (default twice the sphere radius)")
        ->check(CLI::PositiveNumber);
    a->add_option("--cutoff", opt->cutoff,
                  "--second-virial: pair cut-off (default sigma 10^(6/n), at most 3 sigma)")
        ->check(CLI::PositiveNumber);
    a->add_option("--kT", opt->kT, "--second-virial: temperature in units of eps")
        ->capture_default_str()
        ->check(CLI::PositiveNumber);
    a->add_option("--samples", opt->samples, "--second-virial: Monte Carlo samples")
        ->capture_default_str()
        ->check(CLI::PositiveNumber);
  };
  CLI::App* cube = sub->add_subcommand("cube", "A cube subdivided into N^3 spheres");
  cube->add_option("--n", opt->n, "Spheres per edge (1..8)")
      ->capture_default_str()
      ->check(CLI::Range(1, 8));
  cube->add_option("--edge", opt->edge, "Edge of the parent cube")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cube->add_option("--mass", opt->mass, "Mass of the body")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cube->add_option("--rule", opt->rule,
                   "Sphere radius rule: excluded_volume (the paper) or exact_union")
      ->capture_default_str()
      ->check(CLI::IsMember({"excluded_volume", "exact_union"}));
  out_option(cube);
  CLI::App* rod = sub->add_subcommand("rod", "A line of overlapping spheres (a fibre)");
  rod->add_option("--spheres", opt->spheres, "Number of spheres")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  rod->add_option("--diameter", opt->diameter, "Sphere diameter")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  rod->add_option("--overlap", opt->overlap,
                  "Overlap of neighbours, fraction of the diameter [0, 1)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 0.999));
  rod->add_option("--mass", opt->mass, "Mass of the body")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  out_option(rod);
  CLI::App* sphere = sub->add_subcommand("sphere", "A single sphere (the trivial body)");
  sphere->add_option("--radius", opt->radius, "Radius")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  sphere->add_option("--mass", opt->mass, "Mass")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  out_option(sphere);
  CLI::App* file = sub->add_subcommand("file", "Any shape: a file of sphere centres and radii");
  file->add_option("spheres", opt->file, "Text file, one \"x y z r\" per line")->required();
  file->add_option("--mass", opt->mass, "Mass of the body (default: unit density)");
  out_option(file);

  return [opt, cube, rod, sphere, file]() -> int {
    Shape shape;
    std::string extra;
    if (cube->parsed()) {
      const CubeVolumeRule rule = opt->rule == "exact_union" ? CubeVolumeRule::exact_union
                                                             : CubeVolumeRule::excluded_volume;
      shape = cube_of_spheres(opt->n, opt->edge, opt->mass, rule);
      extra = fmt::format(
          " of radius {:.6g} (rule {}); A_c = {:.6g}, r_c / r_equal-volume-sphere "
          "= {:.5f}",
          shape.spheres.front().radius, opt->rule, cube_excluded_volume_factor(opt->n),
          cube_sphere_radius_over_equal_volume_sphere(opt->n));
    } else if (rod->parsed()) {
      shape = rod_of_spheres(opt->spheres, opt->diameter, opt->overlap, opt->mass);
      extra =
          fmt::format(", aspect ratio L/D = {:.6g}", rod_aspect_ratio(opt->spheres, opt->overlap));
    } else if (sphere->parsed()) {
      shape = single_sphere(opt->radius, opt->mass);
    } else if (file->parsed()) {
      std::optional<double> mass;
      if (file->count("--mass") > 0) mass = opt->mass;
      shape = shape_from_spheres(read_sphere_file(opt->file), mass);
      shape.name = opt->file;
    } else {
      return 2;
    }
    report(shape, extra);
    if (opt->second_virial) report_second_virial(shape, *opt);
    if (!opt->out.empty()) write_shape(shape, opt->out);
    return 0;
  };
}

}  // namespace mesopart::cli
