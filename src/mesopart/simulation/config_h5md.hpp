// [output.h5md]: reads the table and adds the H5MD writer (simulation/observers/h5md_writer).
// The reader of its row in observer_tables; internal to the TOML builder.
#pragma once
#include "mesopart/simulation/observer_tables.hpp"

namespace mesopart {

/// The [output.h5md] table `t` (present): files go to `c.directory`; `c.append`: a resume;
/// `c.rotating`: the particles turn, so frames carry omega.
void read_h5md(const TomlTable& t, const ObserverRow& row, ObserverContext& c);

}  // namespace mesopart
