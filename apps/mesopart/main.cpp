// mesopart: the command line. `mesopart run FILE`, `mesopart analyze rdf|msd TRAJ`,
// `mesopart shape cube|rod|sphere|file`,
// `--help` on each, `--version`. Library errors arrive as mesopart::Error and are printed as
// one clear message (where: what, then the hint); the exit code is 1 for those, 2 for usage.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <new>

#include "commands.hpp"
#include "openmp_waits.hpp"
#include "mesopart/core/error.hpp"

int main(int argc, char** argv) {
  mesopart::cli::default_openmp_spin_count(argv);
  CLI::App app{"mesopart: dynamics of mesoscopic particles (soft spheres, DPD, grains, rigid "
               "bodies)",
               "mesopart"};
  app.set_version_flag("--version", std::string("mesopart ") + MESOPART_VERSION);
  app.require_subcommand(1);
  const auto run = mesopart::cli::add_run_command(app);
  const auto analyze = mesopart::cli::add_analyze_command(app);
  const auto shape = mesopart::cli::add_shape_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    if (app.got_subcommand("run")) return run();
    if (app.got_subcommand("analyze")) return analyze();
    if (app.got_subcommand("shape")) return shape();
  } catch (const mesopart::Error& e) {
    fmt::print(stderr, "mesopart: error: {}\n", e.what());
    return 1;
  } catch (const std::bad_alloc&) {
    // The builders refuse inputs too large for the machine before allocating (run_bounds);
    // what still runs out of memory is reported as the user's problem, not a crash.
    fmt::print(stderr,
               "mesopart: error: out of memory\n  hint: use fewer particles or bodies, or a "
               "machine with more memory\n");
    return 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "mesopart: internal error: {}\n", e.what());
    return 3;
  }
  return 2;
}
