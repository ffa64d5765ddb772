#include "mesopart/simulation/config_h5md.hpp"

#include <memory>

#include "mesopart/io/toml_schema.hpp"
#include "mesopart/simulation/config_util.hpp"
#include "mesopart/simulation/observers/h5md_writer.hpp"
#include "mesopart/simulation/simulation.hpp"

namespace mesopart {

void read_h5md_output(const TomlTable& output, const std::filesystem::path& dir, bool append,
                      bool rotating, Simulation& sim) {
  const TomlTable t = output.table("h5md");
  if (!t.present()) return;
  H5mdOptions o;
  o.path = config_detail::output_path(dir, t.optional<std::string>("file", "trajectory.h5"));
  o.every = t.optional<std::uint64_t>("every", 1000);
  o.velocity = t.optional<bool>("velocity", true);
  o.force = t.optional<bool>("force", false);
  o.compression = t.optional<int>("compression", 0, Range::closed(0, 9));
  o.author = t.optional<std::string>("author", "unknown");
  o.email = t.optional<std::string>("email", "");
  if (o.every > 0) {
    try {
      sim.add_observer(std::make_unique<H5mdWriter>(std::move(o), append, rotating));
    } catch (const Error& e) {
      t.fail("file", e.message(), e.hint());
    }
  }
  t.finish();
}

}  // namespace mesopart
