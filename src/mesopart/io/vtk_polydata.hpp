// VTK XML PolyData (.vtp) and ParaView's time-series index (.pvd), written by mesopart for
// ParaView and VTK's own readers (vtkXMLPolyDataReader, vtkPVDReader). Data go in one
// appended raw binary block (little-endian, UInt64 block headers): no base64 and no ASCII
// formatting, so a frame costs about what its bytes cost to write.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "mesopart/core/vec3.hpp"

namespace mesopart {

/// One named data array: `components` values per tuple, stored as the bytes of `type`.
struct VtkArray {
  enum class Type { Float64, Int64, Int32, UInt8 };
  std::string name;
  Type type = Type::Float64;
  int components = 1;
  std::vector<unsigned char> bytes;  ///< tuples x components values, native layout

  static VtkArray of(std::string name, const std::vector<double>& values);
  static VtkArray of(std::string name, const std::vector<Vec3>& values);
  static VtkArray of(std::string name, const std::vector<std::int64_t>& values);
  static VtkArray of(std::string name, const std::vector<std::int32_t>& values);
  static VtkArray of(std::string name, const std::vector<std::uint8_t>& values);
  /// `values.size() / components` tuples of `components` doubles.
  static VtkArray of(std::string name, const std::vector<double>& values, int components);
  std::size_t tuples() const;
};

/// Points with their per-point arrays, drawn either as one vertex per point (particles) or as
/// line segments between pairs of points (contacts), which carry per-line arrays.
struct VtkPolyData {
  std::vector<Vec3> points;
  std::vector<VtkArray> point_data;
  bool vertices = false;  ///< one vertex cell per point
  std::vector<std::pair<std::int64_t, std::int64_t>> lines;
  std::vector<VtkArray> line_data;  ///< one tuple per line
  std::vector<VtkArray> field_data;  ///< e.g. TimeValue, one tuple each
};

/// The .vtp document: XML header, then the appended block. Throws Error when an array's length
/// does not match its points or lines (a bug, not a user error).
std::string vtp_document(const VtkPolyData& data);

/// One entry of a .pvd time series: the data file (relative to the .pvd) at `time`.
struct PvdEntry {
  double time = 0.0;
  std::uint64_t step = 0;
  std::string file;
};

std::string pvd_document(const std::vector<PvdEntry>& entries);

/// The entries of a .pvd that pvd_document wrote (the step is read from each file name's
/// "_<step>.vtp" ending); empty when the file does not exist. Throws Error naming the file when
/// it exists but is not a series mesopart wrote.
std::vector<PvdEntry> read_pvd(const std::string& path);

}  // namespace mesopart
