#include "mesopart/io/vtk_polydata.hpp"

#include <bit>
#include <cstring>
#include <fstream>
#include <iterator>
#include <regex>
#include <sstream>

#include <fmt/format.h>

#include "mesopart/core/error.hpp"

namespace mesopart {

// The appended block is the machine's own bytes, declared little-endian in the header.
static_assert(std::endian::native == std::endian::little,
              "the VTK writer declares byte_order=\"LittleEndian\"");

namespace {

template <class T>
std::vector<unsigned char> bytes_of(const T* data, std::size_t count) {
  std::vector<unsigned char> b(count * sizeof(T));
  if (count > 0) std::memcpy(b.data(), data, b.size());
  return b;
}

std::size_t type_size(VtkArray::Type t) {
  switch (t) {
    case VtkArray::Type::Float64:
    case VtkArray::Type::Int64: return 8;
    case VtkArray::Type::Int32: return 4;
    case VtkArray::Type::UInt8: return 1;
  }
  return 1;
}

const char* type_name(VtkArray::Type t) {
  switch (t) {
    case VtkArray::Type::Float64: return "Float64";
    case VtkArray::Type::Int64: return "Int64";
    case VtkArray::Type::Int32: return "Int32";
    case VtkArray::Type::UInt8: return "UInt8";
  }
  return "";
}

/// Builds the XML (with each array's offset into the appended block) and the block itself.
class Document {
 public:
  void array(const VtkArray& a, std::size_t expected_tuples, const char* where) {
    if (a.tuples() != expected_tuples)
      throw Error(fmt::format("VTK array '{}' has {} tuples, its {} {}", a.name, a.tuples(),
                              where, expected_tuples),
                  "vtk writer", "this is a bug in mesopart; please report it");
    xml_ += fmt::format(
        "        <DataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\" "
        "NumberOfTuples=\"{}\" format=\"appended\" offset=\"{}\"/>\n",
        type_name(a.type), a.name, a.components, a.tuples(), block_.size());
    const auto n = static_cast<std::uint64_t>(a.bytes.size());
    const auto* header = reinterpret_cast<const unsigned char*>(&n);
    block_.insert(block_.end(), header, header + sizeof n);
    block_.insert(block_.end(), a.bytes.begin(), a.bytes.end());
  }
  void line(std::string_view s) { xml_ += s; }
  std::string finish() {
    std::string out = std::move(xml_);
    out += "  <AppendedData encoding=\"raw\">\n   _";
    out.append(reinterpret_cast<const char*>(block_.data()), block_.size());
    out += "\n  </AppendedData>\n</VTKFile>\n";
    return out;
  }

 private:
  std::string xml_;
  std::vector<unsigned char> block_;
};

}  // namespace

VtkArray VtkArray::of(std::string name, const std::vector<double>& values) {
  return {std::move(name), Type::Float64, 1, bytes_of(values.data(), values.size())};
}
VtkArray VtkArray::of(std::string name, const std::vector<Vec3>& values) {
  std::vector<double> flat;
  flat.reserve(3 * values.size());
  for (const Vec3& v : values) flat.insert(flat.end(), {v.x, v.y, v.z});
  return {std::move(name), Type::Float64, 3, bytes_of(flat.data(), flat.size())};
}
VtkArray VtkArray::of(std::string name, const std::vector<std::int64_t>& values) {
  return {std::move(name), Type::Int64, 1, bytes_of(values.data(), values.size())};
}
VtkArray VtkArray::of(std::string name, const std::vector<std::int32_t>& values) {
  return {std::move(name), Type::Int32, 1, bytes_of(values.data(), values.size())};
}
VtkArray VtkArray::of(std::string name, const std::vector<std::uint8_t>& values) {
  return {std::move(name), Type::UInt8, 1, bytes_of(values.data(), values.size())};
}
VtkArray VtkArray::of(std::string name, const std::vector<double>& values, int components) {
  return {std::move(name), Type::Float64, components, bytes_of(values.data(), values.size())};
}

std::size_t VtkArray::tuples() const {
  return bytes.size() / (type_size(type) * static_cast<std::size_t>(components));
}

std::string vtp_document(const VtkPolyData& d) {
  const std::size_t n = d.points.size();
  const std::size_t n_verts = d.vertices ? n : 0;
  Document doc;
  doc.line(
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" "
      "header_type=\"UInt64\">\n  <PolyData>\n");
  if (!d.field_data.empty()) {
    doc.line("    <FieldData>\n");
    for (const VtkArray& a : d.field_data) doc.array(a, a.tuples(), "field");
    doc.line("    </FieldData>\n");
  }
  doc.line(fmt::format("    <Piece NumberOfPoints=\"{}\" NumberOfVerts=\"{}\" NumberOfLines=\"{}\" "
                       "NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n",
                       n, n_verts, d.lines.size()));
  doc.line("      <PointData>\n");
  for (const VtkArray& a : d.point_data) doc.array(a, n, "points");
  doc.line("      </PointData>\n      <CellData>\n");
  // Cell data run over vertices first, then lines: a vertex has none of the line arrays, so
  // they are written only for a data set of lines alone.
  if (n_verts == 0)
    for (const VtkArray& a : d.line_data) doc.array(a, d.lines.size(), "lines");
  doc.line("      </CellData>\n      <Points>\n");
  doc.array(VtkArray::of("Points", d.points), n, "points");
  doc.line("      </Points>\n");
  std::vector<std::int64_t> connectivity, offsets;
  if (n_verts > 0) {
    connectivity.resize(n_verts);
    offsets.resize(n_verts);
    for (std::size_t i = 0; i < n_verts; ++i) {
      connectivity[i] = static_cast<std::int64_t>(i);
      offsets[i] = static_cast<std::int64_t>(i + 1);
    }
  }
  doc.line("      <Verts>\n");
  doc.array(VtkArray::of("connectivity", connectivity), n_verts, "vertices");
  doc.array(VtkArray::of("offsets", offsets), n_verts, "vertices");
  doc.line("      </Verts>\n      <Lines>\n");
  connectivity.clear();
  offsets.clear();
  for (const auto& [a, b] : d.lines) {
    connectivity.insert(connectivity.end(), {a, b});
    offsets.push_back(static_cast<std::int64_t>(connectivity.size()));
  }
  doc.array(VtkArray::of("connectivity", connectivity), 2 * d.lines.size(), "lines' ends");
  doc.array(VtkArray::of("offsets", offsets), d.lines.size(), "lines");
  doc.line("      </Lines>\n    </Piece>\n  </PolyData>\n");
  return doc.finish();
}

std::string pvd_document(const std::vector<PvdEntry>& entries) {
  std::string s =
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      "  <Collection>\n";
  for (const PvdEntry& e : entries)
    s += fmt::format("    <DataSet timestep=\"{}\" group=\"\" part=\"0\" file=\"{}\"/>\n", e.time,
                     e.file);
  s += "  </Collection>\n</VTKFile>\n";
  return s;
}

std::vector<PvdEntry> read_pvd(const std::string& path) {
  std::ifstream in(path);
  if (!in) return {};
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (text.find("type=\"Collection\"") == std::string::npos)
    throw Error(fmt::format("'{}' is not a VTK time series (.pvd)", path), "[output.vtk]",
                "remove it or write the series under another file name");
  static const std::regex dataset(
      R"re(<DataSet timestep="([^"]*)"[^>]*file="([^"]*_([0-9]+)\.vtp)")re");
  std::vector<PvdEntry> entries;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), dataset);
       it != std::sregex_iterator(); ++it) {
    PvdEntry e;
    try {
      e.time = std::stod((*it)[1].str());
      e.step = std::stoull((*it)[3].str());
    } catch (const std::exception&) {
      throw Error(fmt::format("'{}' has an entry mesopart did not write: {}", path,
                              (*it)[0].str()),
                  "[output.vtk]", "remove it or write the series under another file name");
    }
    e.file = (*it)[2].str();
    entries.push_back(std::move(e));
  }
  return entries;
}

}  // namespace mesopart
