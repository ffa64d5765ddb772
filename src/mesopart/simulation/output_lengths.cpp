#include "mesopart/simulation/output_lengths.hpp"

#include <fmt/format.h>

#include "mesopart/core/error.hpp"
#include "mesopart/io/output_file.hpp"

namespace mesopart {

void save_output_lengths(ByteWriter& w, const std::vector<std::unique_ptr<Observer>>& observers) {
  w.put(kOutputLengthsTag);
  for (const auto& o : observers) {
    const std::vector<OutputFile*> files = o->appended_files();
    w.put<std::uint64_t>(files.size());
    for (OutputFile* file : files) w.put<std::uint64_t>(file->sync());
  }
}

void load_output_lengths(ByteReader& r, const std::vector<std::unique_ptr<Observer>>& observers,
                         const std::string& source) {
  if (r.at_end()) return;  // written before output lengths were recorded
  if (r.get<std::uint32_t>() != kOutputLengthsTag)
    throw Error("the checkpoint's output-file record is damaged", source);
  // Read the whole record first: a refused checkpoint sets no file's length.
  std::vector<std::vector<std::uint64_t>> lengths;
  for (const auto& o : observers) {
    const std::vector<OutputFile*> files = o->appended_files();
    const auto n = r.get<std::uint64_t>();
    if (n != files.size())
      throw Error(fmt::format("the checkpoint's '{}' output wrote {} files, this input's {}",
                              o->name(), n, files.size()),
                  source, "resume with the input file that wrote the checkpoint");
    lengths.emplace_back();
    for (std::uint64_t k = 0; k < n; ++k) lengths.back().push_back(r.get<std::uint64_t>());
  }
  for (std::size_t k = 0; k < observers.size(); ++k) {
    const std::vector<OutputFile*> files = observers[k]->appended_files();
    for (std::size_t f = 0; f < files.size(); ++f) files[f]->resume_at(lengths[k][f], source);
  }
}

}  // namespace mesopart
