#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "scratch_dir.hpp"
#include "mesopart/core/error.hpp"
#include "mesopart/io/checkpoint_file.hpp"

using namespace mesopart;
namespace fs = std::filesystem;

namespace {

using testing_io::ScratchDir;

std::vector<unsigned char> read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
void write_bytes(const std::string& path, const std::vector<unsigned char>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
}

std::vector<unsigned char> sample_payload() {
  std::vector<unsigned char> payload(1000);
  for (std::size_t k = 0; k < payload.size(); ++k)
    payload[k] = static_cast<unsigned char>((k * 37 + 11) % 256);
  return payload;
}

/// Runs `read`, expects an Error, checks where() and that the message holds `needle`.
Error expect_error(const std::function<void()>& read, const std::string& where,
                   const std::string& needle) {
  try {
    read();
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), where);
    EXPECT_NE(e.message().find(needle), std::string::npos)
        << "message '" << e.message() << "' lacks '" << needle << "'";
    return e;
  }
  ADD_FAILURE() << "expected an Error containing '" << needle << "'";
  return Error("none");
}

}  // namespace

TEST(Checkpoint, Fnv1a64MatchesPublishedVectors) {
  const auto hash = [](const std::string& s) {
    return fnv1a_64(reinterpret_cast<const unsigned char*>(s.data()), s.size());
  };
  EXPECT_EQ(hash(""), 0xcbf29ce484222325ull);
  EXPECT_EQ(hash("a"), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(hash("foobar"), 0x85944171f73967e8ull);
}

TEST(Checkpoint, RoundTripKeepsPayloadAndHeaderLayout) {
  ScratchDir dir;
  const std::string path = dir.file("run.ckpt");
  const auto payload = sample_payload();
  write_checkpoint(path, payload);
  EXPECT_EQ(read_checkpoint(path), payload);

  const auto bytes = read_bytes(path);
  ASSERT_EQ(bytes.size(), kCheckpointHeaderSize + payload.size());
  EXPECT_EQ(std::string(bytes.begin(), bytes.begin() + 13), "MESOPART-CKPT");
  EXPECT_EQ(bytes[16], 2u);  // version 2, little-endian
  EXPECT_EQ(bytes[17] | bytes[18] | bytes[19], 0u);
  EXPECT_EQ(bytes[20] + 256 * bytes[21], 1000);  // payload size, little-endian

  write_checkpoint(path, {});  // an empty payload is legal and replaces the old file
  EXPECT_TRUE(read_checkpoint(path).empty());
  EXPECT_EQ(read_bytes(path).size(), kCheckpointHeaderSize);
}

TEST(Checkpoint, MissingFile) {
  ScratchDir dir;
  const std::string path = dir.file("absent.ckpt");
  expect_error([&] { read_checkpoint(path); }, path, "cannot open checkpoint");
}

TEST(Checkpoint, WrongMagic) {
  ScratchDir dir;
  const std::string path = dir.file("notes.txt");
  const std::string text = "this is a text file that is long enough to hold a header\n";
  write_bytes(path, {text.begin(), text.end()});
  expect_error([&] { read_checkpoint(path); }, path, "not a mesopart checkpoint");
}

TEST(Checkpoint, UnsupportedVersionSaysWhichIsSupported) {
  ScratchDir dir;
  const std::string path = dir.file("future.ckpt");
  write_checkpoint(path, sample_payload());
  auto bytes = read_bytes(path);
  bytes[16] = 7;
  write_bytes(path, bytes);
  const Error e = expect_error([&] { read_checkpoint(path); }, path, "version 7");
  EXPECT_NE(e.message().find("newer mesopart"), std::string::npos) << e.message();
  EXPECT_NE(e.message().find("reads version 2"), std::string::npos) << e.message();
}

TEST(Checkpoint, OldVersionSaysItIsOlderAndHowToGoOn) {
  ScratchDir dir;
  const std::string path = dir.file("old.ckpt");
  write_checkpoint(path, sample_payload());
  auto bytes = read_bytes(path);
  bytes[16] = 1;  // the layout before checkpoints held the input's fingerprint
  write_bytes(path, bytes);
  const Error e = expect_error([&] { read_checkpoint(path); }, path, "version 1");
  EXPECT_NE(e.message().find("older mesopart"), std::string::npos) << e.message();
  EXPECT_NE(e.hint().find("start it again"), std::string::npos) << e.hint();
}

TEST(Checkpoint, TruncatedPayloadOrHeader) {
  ScratchDir dir;
  const std::string path = dir.file("cut.ckpt");
  write_checkpoint(path, sample_payload());
  const auto full = read_bytes(path);
  for (const std::size_t keep :
       {full.size() - 1, kCheckpointHeaderSize, std::size_t{20}, std::size_t{5}, std::size_t{0}}) {
    write_bytes(path, {full.begin(), full.begin() + static_cast<std::ptrdiff_t>(keep)});
    SCOPED_TRACE(keep);
    expect_error([&] { read_checkpoint(path); }, path, "truncated");
  }
}

TEST(Checkpoint, FlippedPayloadByteIsCorrupt) {
  ScratchDir dir;
  const std::string path = dir.file("flip.ckpt");
  write_checkpoint(path, sample_payload());
  auto bytes = read_bytes(path);
  bytes[kCheckpointHeaderSize + 500] ^= 0x04;
  write_bytes(path, bytes);
  expect_error([&] { read_checkpoint(path); }, path, "corrupt: checksum mismatch");
}

TEST(Checkpoint, TrailingBytesAreCorrupt) {
  ScratchDir dir;
  const std::string path = dir.file("long.ckpt");
  write_checkpoint(path, sample_payload());
  auto bytes = read_bytes(path);
  bytes.push_back(0);
  write_bytes(path, bytes);
  expect_error([&] { read_checkpoint(path); }, path, "corrupt");
}
