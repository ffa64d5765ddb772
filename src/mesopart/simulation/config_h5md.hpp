// [output.h5md]: reads the table and adds the H5MD writer (simulation/observers/h5md_writer).
// Internal to the TOML builder (config.cpp).
#pragma once
#include <filesystem>

namespace mesopart {

class TomlTable;
class Simulation;

/// The [output.h5md] table of `output`, when present: files go to `dir`; `append`: a resume;
/// `rotating`: the particles turn, so frames carry omega.
void read_h5md_output(const TomlTable& output, const std::filesystem::path& dir, bool append,
                      bool rotating, Simulation& sim);

}  // namespace mesopart
