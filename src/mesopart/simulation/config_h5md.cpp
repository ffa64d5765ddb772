#include "mesopart/simulation/config_h5md.hpp"

#include <memory>

#include "mesopart/io/toml_schema.hpp"
#include "mesopart/simulation/config_util.hpp"
#include "mesopart/simulation/observers/h5md_writer.hpp"
#include "mesopart/simulation/simulation.hpp"

namespace mesopart {

void read_h5md(const TomlTable& t, const ObserverRow& row, ObserverContext& c) {
  H5mdOptions o;
  o.path = config_detail::output_path(c.directory, read_key<std::string>(t, row.key("file")));
  o.every = read_key<std::uint64_t>(t, row.key("every"));
  o.velocity = read_key<bool>(t, row.key("velocity"));
  o.force = read_key<bool>(t, row.key("force"));
  o.compression = read_key<int>(t, row.key("compression"));
  o.author = read_key<std::string>(t, row.key("author"));
  o.email = read_key<std::string>(t, row.key("email"));
  if (o.every > 0) {
    try {
      c.sim.add_observer(std::make_unique<H5mdWriter>(std::move(o), c.append, c.rotating));
    } catch (const Error& e) {
      t.fail("file", e.message(), e.hint());
    }
  }
  t.finish();
}

}  // namespace mesopart
