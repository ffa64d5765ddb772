#include "mesopart/simulation/observer_tables.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "mesopart/analysis/coordination.hpp"
#include "mesopart/simulation/config_body_analysis.hpp"
#include "mesopart/simulation/config_granular.hpp"
#include "mesopart/simulation/config_h5md.hpp"
#include "mesopart/simulation/config_outputs.hpp"
#include "mesopart/simulation/config_snapshot_outputs.hpp"

namespace mesopart {

namespace {

// Key makers: a row reads as a list of what a user may write.
StyleKey count(std::string name, double fallback, Range range, std::string meaning) {
  return {std::move(name), true, fallback, range, std::move(meaning)};
}
/// An integer key whose default the reader computes (`default_text` says how).
StyleKey computed_count(std::string name, std::string default_text, Range range,
                        std::string meaning) {
  return {std::move(name),    true, std::nullopt,           range,
          std::move(meaning), {},   std::move(default_text)};
}
StyleKey real(std::string name, std::optional<double> fallback, Range range, std::string meaning,
              std::string default_text = {}) {
  return {std::move(name), false, fallback, range, std::move(meaning), {}, std::move(default_text)};
}
StyleKey typed(std::string type, std::string name, std::string default_text, std::string meaning) {
  return {std::move(name),    false,           std::nullopt,           Range::any(),
          std::move(meaning), std::move(type), std::move(default_text)};
}
StyleKey text(std::string name, std::string default_text, std::string meaning) {
  return typed("string", std::move(name), std::move(default_text), std::move(meaning));
}
StyleKey choice(std::string name, std::string default_text, std::string meaning) {
  return typed("choice", std::move(name), std::move(default_text), std::move(meaning));
}
StyleKey flag(std::string name, bool fallback, std::string meaning) {
  return typed("bool", std::move(name), fallback ? "true" : "false", std::move(meaning));
}

/// `every` of a writer: 0 writes nothing.
StyleKey writer_every(double fallback) {
  return count("every", fallback, Range::non_negative(), "Steps between samples; 0 writes none.");
}
/// `every` of an analysis: it must sample.
StyleKey analysis_every() {
  return count("every", 100, Range::positive(), "Steps between samples.");
}
StyleKey analysis_start() {
  return count("start", 0, Range::non_negative(),
               "First step sampled (the first multiple of every at or after it).");
}
/// `every` of a snapshot file, which is always written at the end of the run.
StyleKey snapshot_every() {
  return count("every", 0, Range::non_negative(),
               "Steps between rewrites during the run; 0: only at the end.");
}
StyleKey file(std::string fallback, std::string meaning = "The file, in the output directory.") {
  return text("file", std::move(fallback), std::move(meaning));
}
StyleKey levcfg(std::string only) {
  return count("levcfg", 1, Range::closed(0, 2),
               only +
                   "what each atom's record holds: 0 positions, 1 and velocities, 2 and "
                   "forces (DL_POLY's levcfg/keytrj).");
}
StyleKey dlpoly_names(std::string only) {
  return choice("names", "element",
                only +
                    "the atom names: \"element\" (each species' element symbol) or "
                    "\"species\" (its name, at most 8 characters).");
}
StyleKey body_types() {
  return typed("string or list of strings", "types", "every body type",
               "The body types ([[body]] name) taken.");
}
StyleKey fit_start() {
  return real("fit_start", std::nullopt, Range::non_negative(),
              "Start of the fit window of MSD = 6 D t + c (a lag time); give both or neither.",
              "none: no fit");
}
StyleKey fit_end() {
  return real("fit_end", std::nullopt, Range::positive(),
              "End of the fit window; must be > fit_start.", "none: no fit");
}
StyleKey axis(std::string meaning) {
  return choice("axis", "z", std::move(meaning));
}

std::vector<ObserverRow> make_output_rows() {
  using namespace config_detail;
  std::vector<ObserverRow> rows;
  rows.push_back({"output.thermo",
                  "the thermodynamic quantities as CSV rows (always written, even without the "
                  "table)",
                  ObserverFamily::particles,
                  true,
                  {writer_every(100), file("thermo.csv")},
                  read_thermo});
  rows.push_back(
      {"output.trajectory",
       "frames of the particles: extended XYZ, a LAMMPS dump or a DL_POLY HISTORY",
       ObserverFamily::particles,
       false,
       {choice("format", "extxyz",
               "\"extxyz\" (extended XYZ), \"lammps\" (a LAMMPS text dump) or "
               "\"dlpoly_history\" (a DL_POLY HISTORY)."),
        text("file", "trajectory.xyz, trajectory.lammpstrj or HISTORY (by format)",
             "The file, in the output directory."),
        writer_every(1000), levcfg("dlpoly_history only: "), dlpoly_names("dlpoly_history only: ")},
       read_trajectory});
  rows.push_back(
      {"output.vtk",
       "VTK PolyData frames and a .pvd time series for ParaView (and the contact "
       "network)",
       ObserverFamily::particles,
       false,
       {writer_every(1000),
        file("trajectory.pvd",
             "The .pvd index; frames go into the directory of the same name without .pvd."),
        flag("contacts", false, "Also write the contact network; needs a [granular] contact law.")},
       read_vtk});
  rows.push_back({"output.h5md",
                  "the trajectory as an H5MD 1.1 (HDF5) file",
                  ObserverFamily::particles,
                  false,
                  {file("trajectory.h5"), writer_every(1000),
                   flag("velocity", true, "Write particles/all/velocity."),
                   flag("force", false, "Write particles/all/force."),
                   count("compression", 0, Range::closed(0, 9),
                         "gzip level of the per-particle elements; 0: none."),
                   text("author", "unknown", "h5md/author/name."),
                   text("email", "", "h5md/author/email, written when given.")},
                  read_h5md});
  rows.push_back({"output.checkpoint",
                  "the whole state, for --resume (the writer is the last observer)",
                  ObserverFamily::particles,
                  false,
                  {file("checkpoint.bin", "The file; {step} in it is replaced by the step number."),
                   count("every", 0, Range::non_negative(),
                         "Steps between checkpoints; 0: only the final one."),
                   flag("final", true, "Write one more at the end of the run.")},
                  read_checkpoint});
  rows.push_back({"output.progress",
                  "progress lines on the terminal",
                  ObserverFamily::particles,
                  true,
                  {computed_count("every", "max(1, steps/100)", Range::non_negative(),
                                  "Steps between progress lines; 0: none.")},
                  read_progress});
  rows.push_back({"output.dlpoly_config",
                  "the state as a DL_POLY CONFIG (REVCON), at the end and every so often",
                  ObserverFamily::particles,
                  false,
                  {file("REVCON"), snapshot_every(), levcfg(""), dlpoly_names("")},
                  read_dlpoly_config});
  rows.push_back({"output.lammps_data",
                  "the state as a LAMMPS data file, at the end and every so often",
                  ObserverFamily::particles,
                  false,
                  {file("final.data"), snapshot_every(),
                   choice("atom_style", "sphere when the particles turn, else atomic",
                          "\"atomic\" (a Masses section) or \"sphere\" (diameter and density "
                          "per particle).")},
                  read_lammps_data});
  rows.push_back({"output.walls",
                  "per wall: position, force, normal stress, touching spheres (needs a [[wall]])",
                  ObserverFamily::granular,
                  false,
                  {writer_every(100), file("walls.csv")},
                  read_walls_output});
  rows.push_back({"output.substrates",
                  "per frozen species: height, contact force, stress, gap and strain",
                  ObserverFamily::granular,
                  false,
                  {writer_every(100), file("substrates.csv")},
                  read_substrates_output});
  rows.push_back({"output.contacts",
                  "every sphere-sphere and sphere-wall contact of the sample step",
                  ObserverFamily::granular,
                  false,
                  {writer_every(1000), file("contacts.csv")},
                  read_contacts_output});
  return rows;
}

std::vector<ObserverRow> make_analysis_rows() {
  using namespace config_detail;
  std::vector<ObserverRow> rows;
  rows.push_back({"analysis.rdf",
                  "the radial distribution function g(r), total and per species pair, and the "
                  "coordination numbers n(r)",
                  ObserverFamily::particles,
                  false,
                  {analysis_every(), analysis_start(),
                   real("r_max", std::nullopt, Range::positive(),
                        "Largest distance; at most half the shortest periodic box length.",
                        "half the shortest periodic box length; required when no axis is "
                        "periodic"),
                   count("bins", 200, Range::closed(1, 1e6), "Number of bins of width r_max/bins."),
                   file("rdf.csv")},
                  read_rdf});
  rows.push_back({"analysis.msd",
                  "the mean-squared displacement, and optionally the diffusion coefficient",
                  ObserverFamily::particles,
                  false,
                  {analysis_every(), file("msd.csv"), fit_start(), fit_end(),
                   text("fit_file", "msd_fit.csv", "With a fit window: the fitted D.")},
                  read_msd});
  rows.push_back(
      {"analysis.granular",
       "kinetic energy, packing fraction and coordination of a granular packing over time",
       ObserverFamily::granular,
       false,
       {analysis_every(), file("granular.csv"),
        text("histogram_file", "",
             "When given, the coordination histogram of every sample goes here."),
        typed("3-vector", "region_lo", "the whole box",
              "Lower corner of the region measured; with region_hi."),
        typed("3-vector", "region_hi", "the whole box",
              "Upper corner of the region measured; > region_lo on every axis."),
        count("rattler_threshold", CoordinationOptions{}.rattler_threshold, Range::closed(1, 12),
              "A particle with fewer contacts is a rattler (removed iteratively)."),
        real("contact_tolerance", 0.0, Range::non_negative(),
             "Spheres touch when |r_ij| < r_i + r_j + tolerance.")},
       read_granular_stats});
  rows.push_back(
      {"analysis.body_rdf",
       "g(r) of the rigid bodies' centres of mass, in units of a body length",
       ObserverFamily::bodies,
       false,
       {analysis_every(), analysis_start(),
        count("bins", 200, Range::closed(1, 1e6), "Number of bins up to r_max."), body_types(),
        real("length", std::nullopt, Range::positive(), "The unit of r and of r_max.",
             "the first selected type's reference length"),
        real("r_max", std::nullopt, Range::positive(), "Largest distance, in units of length.",
             "half the shortest periodic box length, over length; required when no "
             "axis is periodic"),
        file("body_rdf.csv")},
       read_body_rdf});
  rows.push_back(
      {"analysis.body_msd",
       "the mean-squared displacement of the bodies' centres of mass",
       ObserverFamily::bodies,
       false,
       {analysis_every(), analysis_start(), body_types(),
        flag("remove_drift", true, "Subtract the mean displacement of the followed bodies."),
        file("body_msd.csv"), fit_start(), fit_end(),
        text("fit_file", "body_msd_fit.csv", "With a fit window: the fitted D.")},
       read_body_msd});
  rows.push_back({"analysis.order",
                  "the orientational order of the bodies over time: S2, P4, autocorrelations",
                  ObserverFamily::bodies,
                  false,
                  {analysis_every(), analysis_start(), body_types(),
                   axis("The body-frame axis \"x\", \"y\" or \"z\" used by S2 and the "
                        "autocorrelations."),
                   file("order.csv")},
                  read_order});
  rows.push_back(
      {"analysis.fibre_network",
       "the contact network of rod bodies: clusters, percolation, Kirchhoff conductance",
       ObserverFamily::bodies,
       false,
       {analysis_every(), analysis_start(), body_types(),
        real("delta", 0.0, Range::non_negative(), "Connectivity distance, surface to surface."),
        flag("conductance", true, "Solve the Kirchhoff network at every row."),
        axis("The conductance axis, \"x\", \"y\" or \"z\"."),
        choice("resistance", "constant",
               "Contact resistance: \"constant\" (R = r0) or \"tunnelling\" "
               "(R = r0 exp(gap / xi))."),
        real("r0", 1.0, Range::positive(), "R0; the conductance is in units of 1/R0."),
        real("xi", std::nullopt, Range::positive(), "Tunnelling length.",
             "required with resistance = \"tunnelling\""),
        file("fibre_network.csv")},
       read_fibre_network});
  return rows;
}

}  // namespace

std::string_view ObserverRow::name() const {
  return std::string_view(path).substr(path.find('.') + 1);
}

const StyleKey& ObserverRow::key(std::string_view name) const {
  for (const StyleKey& k : keys)
    if (k.name == name) return k;
  throw std::logic_error(fmt::format("observer row {} has no key '{}'", path, name));
}

const std::vector<ObserverRow>& output_rows() {
  static const std::vector<ObserverRow> rows = make_output_rows();
  return rows;
}

const std::vector<ObserverRow>& analysis_rows() {
  static const std::vector<ObserverRow> rows = make_analysis_rows();
  return rows;
}

void read_observer_rows(const std::vector<ObserverRow>& rows, const TomlTable& parent,
                        ObserverContext& c, std::optional<ObserverFamily> family) {
  for (const ObserverRow& row : rows) {
    if (family && row.family != *family) continue;
    const TomlTable t = parent.table(row.name());
    if (t.present() || row.always) row.read(t, row, c);
  }
}

namespace {

std::logic_error no_default(const StyleKey& k) {
  return std::logic_error(fmt::format("key '{}' has no fixed default in its row", k.name));
}

}  // namespace

template <class T>
T read_key(const TomlTable& t, const StyleKey& k) {
  if constexpr (std::is_same_v<T, std::string>) {
    return t.optional<std::string>(k.name, k.default_text);
  } else if constexpr (std::is_same_v<T, bool>) {
    if (k.default_text != "true" && k.default_text != "false") throw no_default(k);
    return t.optional<bool>(k.name, k.default_text == "true");
  } else {
    if (!k.fallback) throw no_default(k);
    return t.optional<T>(k.name, static_cast<T>(*k.fallback), k.range);
  }
}

template std::uint64_t read_key(const TomlTable&, const StyleKey&);
template std::int64_t read_key(const TomlTable&, const StyleKey&);
template int read_key(const TomlTable&, const StyleKey&);
template double read_key(const TomlTable&, const StyleKey&);
template bool read_key(const TomlTable&, const StyleKey&);
template std::string read_key(const TomlTable&, const StyleKey&);

std::string read_choice(const TomlTable& t, const StyleKey& k,
                        const std::vector<std::string>& choices) {
  return t.optional_choice(k.name, k.default_text, choices);
}

}  // namespace mesopart
