#include "mesopart/io/checkpoint_file.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string_view>

#include <fmt/format.h>

#include "mesopart/core/error.hpp"
#include "mesopart/io/atomic_file.hpp"

namespace mesopart {

namespace {

// Integers are stored little-endian byte by byte so the header reads the same on any host.
template <class T>
void put_le(unsigned char* out, T value) {
  for (std::size_t k = 0; k < sizeof(T); ++k)
    out[k] = static_cast<unsigned char>((value >> (8 * k)) & 0xffu);
}
template <class T>
T get_le(const unsigned char* in) {
  T value = 0;
  for (std::size_t k = 0; k < sizeof(T); ++k) value |= static_cast<T>(in[k]) << (8 * k);
  return value;
}

}  // namespace

std::uint64_t fnv1a_64(const unsigned char* data, std::size_t size) {
  std::uint64_t hash = 0xcbf29ce484222325ull;  // FNV-1a 64-bit offset basis
  for (std::size_t k = 0; k < size; ++k) {
    hash ^= data[k];
    hash *= 0x100000001b3ull;  // FNV 64-bit prime
  }
  return hash;
}

std::vector<unsigned char> encode_checkpoint(const std::vector<unsigned char>& payload) {
  std::vector<unsigned char> out(kCheckpointHeaderSize + payload.size());
  unsigned char* p = out.data();
  std::memcpy(p, kCheckpointMagic.data(), kCheckpointMagic.size());
  p += kCheckpointMagic.size();
  put_le<std::uint32_t>(p, kCheckpointVersion);
  put_le<std::uint64_t>(p + 4, payload.size());
  put_le<std::uint64_t>(p + 12, fnv1a_64(payload.data(), payload.size()));
  if (!payload.empty())
    std::memcpy(out.data() + kCheckpointHeaderSize, payload.data(), payload.size());
  return out;
}

std::vector<unsigned char> decode_checkpoint(const std::vector<unsigned char>& file_bytes,
                                             const std::string& source) {
  const std::size_t magic_size = kCheckpointMagic.size();
  const std::size_t n_magic_present = std::min(file_bytes.size(), magic_size);
  if (!std::equal(file_bytes.begin(), file_bytes.begin() + n_magic_present,
                  kCheckpointMagic.begin()))
    throw Error("not a mesopart checkpoint (its first bytes are not 'MESOPART-CKPT')", source,
                "give the path of a file written by mesopart's checkpoint writer");
  if (file_bytes.size() < kCheckpointHeaderSize)
    throw Error(fmt::format("checkpoint is truncated: {} bytes, shorter than its {}-byte header",
                            file_bytes.size(), kCheckpointHeaderSize),
                source, "the run that wrote it was probably interrupted; use an older checkpoint");

  const unsigned char* header = file_bytes.data() + magic_size;
  const auto version = get_le<std::uint32_t>(header);
  const auto payload_size = get_le<std::uint64_t>(header + 4);
  const auto stored_checksum = get_le<std::uint64_t>(header + 12);
  if (version < kCheckpointVersion)
    throw Error(fmt::format("checkpoint format version {} was written by an older mesopart; this "
                            "build reads version {} only (checkpoints now record the input that "
                            "wrote them, and a resume checks it)",
                            version, kCheckpointVersion),
                source,
                "finish the run with the mesopart version that wrote the checkpoint, or start "
                "it again from its input");
  if (version != kCheckpointVersion)
    throw Error(fmt::format("checkpoint format version {} was written by a newer mesopart; this "
                            "build reads version {} only",
                            version, kCheckpointVersion),
                source, "resume with the mesopart version that wrote the checkpoint");

  const std::size_t present = file_bytes.size() - kCheckpointHeaderSize;
  if (payload_size > present)
    throw Error(fmt::format("checkpoint is truncated: header announces {} payload bytes, the file "
                            "holds {}",
                            payload_size, present),
                source, "the run that wrote it was probably interrupted; use an older checkpoint");
  if (payload_size < present)
    throw Error(fmt::format("checkpoint is corrupt: {} unexpected bytes after the {}-byte payload",
                            present - payload_size, payload_size),
                source);

  const unsigned char* payload = file_bytes.data() + kCheckpointHeaderSize;
  const std::uint64_t checksum = fnv1a_64(payload, payload_size);
  if (checksum != stored_checksum)
    throw Error(fmt::format("checkpoint is corrupt: checksum mismatch (stored {:#018x}, computed "
                            "{:#018x})",
                            stored_checksum, checksum),
                source, "the file was damaged after writing; use an older checkpoint");
  return {payload, payload + payload_size};
}

void write_checkpoint(const std::string& path, const std::vector<unsigned char>& payload) {
  const std::vector<unsigned char> image = encode_checkpoint(payload);
  write_file_atomically(
      path, std::string_view(reinterpret_cast<const char*>(image.data()), image.size()));
}

std::vector<unsigned char> read_checkpoint(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw Error(fmt::format("cannot open checkpoint: {}", std::strerror(errno)), path,
                "check the path and that the file exists");
  std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)),
                                   std::istreambuf_iterator<char>());
  if (in.bad()) throw Error("cannot read checkpoint: I/O error", path);
  return decode_checkpoint(bytes, path);
}

}  // namespace mesopart
