#include "mesopart/simulation/output_lengths.hpp"

#include <filesystem>
#include <map>

#include <fmt/format.h>

#include "mesopart/core/error.hpp"
#include "mesopart/io/output_file.hpp"

namespace mesopart {

namespace {

/// What names a file across a resume: its writer and its file name.
template <class File>
std::string entry_key(const Observer& o, const File& file) {
  return o.name() + "/" + std::filesystem::path(file.path()).filename().string();
}

}  // namespace

void save_output_lengths(ByteWriter& w, const std::vector<std::unique_ptr<Observer>>& observers) {
  w.put(kOutputLengthsTag);
  std::uint64_t n = 0;
  for (const auto& o : observers)
    n += o->appended_files().size() + o->appended_frame_outputs().size();
  w.put<std::uint64_t>(n);
  for (const auto& o : observers)
    for (OutputFile* file : o->appended_files()) {
      w.put_string(entry_key(*o, *file));
      w.put<std::uint64_t>(file->sync());
    }
  for (const auto& o : observers)
    for (FrameOutput* file : o->appended_frame_outputs()) {
      w.put_string(entry_key(*o, *file));
      w.put<std::uint64_t>(file->sync());
    }
}

void load_output_lengths(ByteReader& r, const std::vector<std::unique_ptr<Observer>>& observers,
                         const std::string& source) {
  if (r.at_end()) return;  // written before output lengths were recorded
  if (r.get<std::uint32_t>() != kOutputLengthsTag)
    throw Error("the checkpoint's output-file record is damaged", source);
  // Read the whole record first: a refused checkpoint sets no file's length.
  const auto n = r.get<std::uint64_t>();
  if (n > 1000000) throw Error("the checkpoint's output-file record is damaged", source);
  std::map<std::string, std::uint64_t> lengths;
  for (std::uint64_t k = 0; k < n; ++k) {
    std::string key = r.get_string();
    const auto length = r.get<std::uint64_t>();
    if (!lengths.emplace(std::move(key), length).second)
      throw Error("the checkpoint's output-file record names a file twice", source);
  }
  for (const auto& o : observers)
    for (OutputFile* file : o->appended_files())
      if (auto it = lengths.find(entry_key(*o, *file)); it != lengths.end())
        file->resume_at(it->second, source);
  for (const auto& o : observers)
    for (FrameOutput* file : o->appended_frame_outputs())
      if (auto it = lengths.find(entry_key(*o, *file)); it != lengths.end())
        file->resume_at(it->second, source);
}

}  // namespace mesopart
