// Checkpoint file container: a fixed header (magic, format version, payload size, FNV-1a-64
// checksum of the payload) followed by the payload that the System and the other stateful
// components wrote through ByteWriter. It says clearly when a file is not ours, too new or old,
// truncated or corrupt, and it is written atomically so a crash never destroys the last one.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace mesopart {

/// Bumped whenever the payload layout changes; readers refuse other versions.
/// 1: the first layout (restored the species table over the input's and recorded nothing
/// of the input). 2: the payload starts with the input's fingerprint (checkpoint_fingerprint).
inline constexpr std::uint32_t kCheckpointVersion = 2;
/// The first 16 bytes of every checkpoint file.
inline constexpr std::array<unsigned char, 16> kCheckpointMagic = {
    'M', 'E', 'S', 'O', 'P', 'A', 'R', 'T', '-', 'C', 'K', 'P', 'T', 0, 0, 0};
/// The first 4 payload bytes say which engine wrote the state, so each kind refuses the other's
/// clearly: a step-based Simulation ("MPS1", its layout 1) or an event-driven run ("EVDR").
inline constexpr std::uint32_t kSimulationStateMagic = 0x4d505331;
inline constexpr std::uint32_t kEventDrivenStateMagic = 0x52445645;
/// magic + u32 version + u64 payload size + u64 checksum, integers little-endian.
inline constexpr std::size_t kCheckpointHeaderSize = kCheckpointMagic.size() + 4 + 8 + 8;

/// FNV-1a, 64-bit: small, fast and good enough to catch flipped or lost bytes (not tampering).
std::uint64_t fnv1a_64(const unsigned char* data, std::size_t size);

/// The whole file image (header + payload) for `payload`.
std::vector<unsigned char> encode_checkpoint(const std::vector<unsigned char>& payload);
/// Checks a file image and returns its payload; `source` names the file in errors.
std::vector<unsigned char> decode_checkpoint(const std::vector<unsigned char>& file_bytes,
                                             const std::string& source);

/// Writes header + payload to `path` atomically (temp file, fsync, rename).
void write_checkpoint(const std::string& path, const std::vector<unsigned char>& payload);
/// Reads and checks `path`; throws Error for a missing, foreign, unsupported, truncated or
/// corrupt file.
std::vector<unsigned char> read_checkpoint(const std::string& path);

}  // namespace mesopart
