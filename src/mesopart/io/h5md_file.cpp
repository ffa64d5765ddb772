#include "mesopart/io/h5md_file.hpp"

#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <limits>
#include <type_traits>
#include <utility>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "mesopart/core/error.hpp"

namespace mesopart {

static_assert(std::is_same_v<hid_t, std::int64_t>, "H5mdFile keeps hid_t as std::int64_t");

namespace {

/// HDF5's most specific reason for the last failure ("unable to open file: ... errno = 2,
/// error message = 'No such file or directory'"), or "" when it left none.
std::string hdf5_reason() {
  std::string reason;
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_UPWARD,
      [](unsigned n, const H5E_error2_t* e, void* out) -> herr_t {
        if (n == 0 && e->desc) *static_cast<std::string*>(out) = e->desc;
        return 0;
      },
      &reason);
  H5Eclear2(H5E_DEFAULT);
  return reason;
}

/// Our errors carry the message; HDF5's own stack printing would only repeat it on stderr.
void quiet_hdf5() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

[[noreturn]] void fail(const std::string& file, const std::string& what) {
  const std::string reason = hdf5_reason();
  throw Error(reason.empty() ? what : what + ": " + reason, file);
}

/// An HDF5 identifier closed on scope exit (H5Idec_ref closes any kind but files).
class Id {
 public:
  Id(hid_t id, const std::string& file, const std::string& what) : id_(id) {
    if (id_ < 0) fail(file, what);
  }
  ~Id() {
    if (id_ >= 0) H5Idec_ref(id_);
  }
  Id(const Id&) = delete;
  Id& operator=(const Id&) = delete;
  operator hid_t() const { return id_; }
  /// Hands the identifier over to the caller, who closes it.
  hid_t release() { return std::exchange(id_, -1); }

 private:
  hid_t id_;
};

void check(herr_t status, const std::string& file, const std::string& what) {
  if (status < 0) fail(file, what);
}

hid_t native(H5mdType type) {
  switch (type) {
    case H5mdType::f64: return H5T_NATIVE_DOUBLE;
    case H5mdType::i32: return H5T_NATIVE_INT32;
    case H5mdType::i64: return H5T_NATIVE_INT64;
  }
  return -1;
}

/// The type in the file: little-endian IEEE/two's complement whatever the writing machine.
hid_t stored(H5mdType type) {
  switch (type) {
    case H5mdType::f64: return H5T_IEEE_F64LE;
    case H5mdType::i32: return H5T_STD_I32LE;
    case H5mdType::i64: return H5T_STD_I64LE;
  }
  return -1;
}

const char* type_name(H5mdType type) {
  switch (type) {
    case H5mdType::f64: return "64-bit float";
    case H5mdType::i32: return "32-bit integer";
    case H5mdType::i64: return "64-bit integer";
  }
  return "?";
}

/// Whether a dataset's stored type holds `type` exactly (class and size).
bool same_type(hid_t dataset, H5mdType type) {
  const hid_t t = H5Dget_type(dataset);
  if (t < 0) return false;
  const H5T_class_t cls = H5Tget_class(t);
  const std::size_t size = H5Tget_size(t);
  H5Tclose(t);
  const H5T_class_t want = type == H5mdType::f64 ? H5T_FLOAT : H5T_INTEGER;
  return cls == want && size == (type == H5mdType::i32 ? 4u : 8u);
}

std::vector<hsize_t> extent(hid_t dataset, const std::string& file, const std::string& what) {
  Id space(H5Dget_space(dataset), file, what);
  const int rank = H5Sget_simple_extent_ndims(space);
  if (rank < 0) fail(file, what);
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  if (rank > 0) H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  return dims;
}

/// Creates the groups along `path` (a/b/c) that are missing.
hid_t link_creation_plist(const std::string& file) {
  Id plist(H5Pcreate(H5P_LINK_CREATE), file, "cannot create a property list");
  check(H5Pset_create_intermediate_group(plist, 1), file, "cannot create a property list");
  return plist.release();
}

/// A fixed-length, NUL-terminated ASCII string type of `length` characters (H5MD's strings).
hid_t string_type(std::size_t length, const std::string& file) {
  Id t(H5Tcopy(H5T_C_S1), file, "cannot make a string type");
  check(H5Tset_size(t, std::max<std::size_t>(1, length)), file, "cannot make a string type");
  check(H5Tset_strpad(t, H5T_STR_NULLTERM), file, "cannot make a string type");
  return t.release();
}

/// The object `path` (a group), created with its parents when missing.
hid_t group_at(hid_t file_id, const std::string& path, const std::string& file) {
  if (path == "/" || path.empty()) return H5Gopen2(file_id, "/", H5P_DEFAULT);
  if (H5Lexists(file_id, path.c_str(), H5P_DEFAULT) <= 0) {
    Id lcpl(link_creation_plist(file), file, "cannot create a property list");
    return H5Gcreate2(file_id, path.c_str(), lcpl, H5P_DEFAULT, H5P_DEFAULT);
  }
  return H5Oopen(file_id, path.c_str(), H5P_DEFAULT);
}

/// Writes attribute `name` of `object`, replacing one of that name.
void put_attribute(hid_t file_id, const std::string& object, const std::string& name,
                   hid_t file_type, hid_t memory_type, hid_t space, const void* data,
                   const std::string& file) {
  const std::string what = fmt::format("cannot write the attribute '{}' of '{}'", name, object);
  Id obj(group_at(file_id, object, file), file, what);
  if (H5Aexists(obj, name.c_str()) > 0) check(H5Adelete(obj, name.c_str()), file, what);
  Id attr(H5Acreate2(obj, name.c_str(), file_type, space, H5P_DEFAULT, H5P_DEFAULT), file, what);
  check(H5Awrite(attr, memory_type, data), file, what);
}

/// Samples per chunk of a value, step or time dataset: chunks of about 64 KiB, at least one
/// sample and at most 1024 (a chunk takes its whole size in the file as soon as it is begun:
/// 8 KiB, not 64, for each scalar series of a short run).
hsize_t rows_per_chunk(std::size_t sample_bytes) {
  return std::clamp<hsize_t>((64 * 1024) / std::max<std::size_t>(1, sample_bytes), 1, 1024);
}

/// An extendable dataset [0][item...] with chunks of whole samples.
hid_t create_series_dataset(hid_t parent, const char* name, H5mdType type,
                            const std::vector<hsize_t>& item, int compression,
                            const std::string& file, const std::string& what) {
  std::vector<hsize_t> dims{0}, max{H5S_UNLIMITED}, chunk;
  std::size_t sample = 8;
  for (hsize_t d : item) sample *= static_cast<std::size_t>(d);
  if (type == H5mdType::i32) sample /= 2;
  chunk.push_back(rows_per_chunk(sample));
  for (hsize_t d : item) {
    dims.push_back(d);
    max.push_back(d);
    chunk.push_back(std::max<hsize_t>(1, d));
  }
  Id space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), max.data()), file, what);
  Id dcpl(H5Pcreate(H5P_DATASET_CREATE), file, what);
  check(H5Pset_chunk(dcpl, static_cast<int>(chunk.size()), chunk.data()), file, what);
  if (compression > 0) {
    check(H5Pset_shuffle(dcpl), file, what);
    check(H5Pset_deflate(dcpl, static_cast<unsigned>(compression)), file, what);
  }
  return H5Dcreate2(parent, name, stored(type), space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
}

/// Appends one row to the extendable dataset `dataset` of `rows` rows.
void append_row(hid_t dataset, hsize_t rows, hid_t memory_type, const std::vector<hsize_t>& item,
                const void* data, const std::string& file, const std::string& what) {
  std::vector<hsize_t> dims{rows + 1}, start{rows}, count{1};
  for (hsize_t d : item) {
    dims.push_back(d);
    start.push_back(0);
    count.push_back(d);
  }
  check(H5Dset_extent(dataset, dims.data()), file, what);
  Id space(H5Dget_space(dataset), file, what);
  check(H5Sselect_hyperslab(space, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr),
        file, what);
  Id memory(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr), file, what);
  check(H5Dwrite(dataset, memory_type, memory, space, H5P_DEFAULT, data), file, what);
}

void set_rows(hid_t dataset, hsize_t rows, const std::string& file, const std::string& what) {
  std::vector<hsize_t> dims = extent(dataset, file, what);
  dims.at(0) = rows;
  check(H5Dset_extent(dataset, dims.data()), file, what);
}

}  // namespace

struct H5mdFile::Series {
  std::string path;
  H5mdType type;
  std::vector<hsize_t> item;
  std::size_t count = 1;  ///< numbers per sample
  hid_t value = -1, step = -1, time = -1;
  bool own_clock = true;
  std::uint64_t value_rows = 0, step_rows = 0, time_rows = 0;
};

H5mdFile::H5mdFile(std::string path, std::int64_t file) : path_(std::move(path)), file_(file) {}

H5mdFile::H5mdFile(H5mdFile&& other) noexcept
    : path_(std::move(other.path_)),
      file_(std::exchange(other.file_, -1)),
      created_(other.created_),
      series_(std::move(other.series_)) {}

H5mdFile& H5mdFile::operator=(H5mdFile&& other) noexcept {
  if (this != &other) {
    H5mdFile gone(std::move(*this));
    path_ = std::move(other.path_);
    file_ = std::exchange(other.file_, -1);
    created_ = other.created_;
    series_ = std::move(other.series_);
  }
  return *this;
}

H5mdFile::~H5mdFile() {
  for (const Series& s : series_)
    for (hid_t id : {s.value, s.step, s.time})
      if (id >= 0) H5Dclose(id);
  if (file_ >= 0) H5Fclose(file_);
}

H5mdFile H5mdFile::create(const std::string& path, const H5mdMetadata& meta) {
  quiet_hdf5();
  const hid_t id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (id < 0) fail(path, "cannot create the H5MD file");
  H5mdFile f(path, id);
  f.created_ = true;
  const std::int32_t version[2] = {1, 1};
  const hsize_t two = 2;
  Id space(H5Screate_simple(1, &two, nullptr), path, "cannot write /h5md");
  put_attribute(id, "h5md", "version", H5T_STD_I32LE, H5T_NATIVE_INT32, space, version, path);
  f.set_attribute("h5md/author", "name", meta.author);
  if (!meta.email.empty()) f.set_attribute("h5md/author", "email", meta.email);
  f.set_attribute("h5md/creator", "name", meta.creator);
  f.set_attribute("h5md/creator", "version", meta.creator_version);
  return f;
}

H5mdFile H5mdFile::open(const std::string& path) {
  quiet_hdf5();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw Error("does not exist (or is not a regular file)", path);
#if H5_VERSION_GE(1, 12, 0)
  const htri_t hdf5 = H5Fis_accessible(path.c_str(), H5P_DEFAULT);
#else
  const htri_t hdf5 = H5Fis_hdf5(path.c_str());
#endif
  H5Eclear2(H5E_DEFAULT);
  if (hdf5 <= 0) throw Error("is not an HDF5 file (empty, cut short or of another format)", path);
  const hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  if (id < 0) fail(path, "cannot open the H5MD file for appending");
  H5mdFile f(path, id);
  std::int32_t version[2] = {0, 0};
  const bool ok = H5Aexists_by_name(id, "h5md", "version", H5P_DEFAULT) > 0 && [&] {
    const hid_t attr = H5Aopen_by_name(id, "h5md", "version", H5P_DEFAULT, H5P_DEFAULT);
    if (attr < 0) return false;
    const hid_t space = H5Aget_space(attr);
    const bool pair = H5Sget_simple_extent_npoints(space) == 2 &&
                      H5Aread(attr, H5T_NATIVE_INT32, version) >= 0;
    H5Sclose(space);
    H5Aclose(attr);
    return pair;
  }();
  H5Eclear2(H5E_DEFAULT);
  if (!ok || version[0] != 1)
    throw Error("is an HDF5 file but not an H5MD 1.x file (no /h5md version = [1, x])", path);
  return f;
}

void H5mdFile::set_attribute(const std::string& object, const std::string& name,
                             const std::string& value) {
  Id type(string_type(value.size() + 1, path_), path_, "cannot make a string type");
  Id space(H5Screate(H5S_SCALAR), path_, "cannot make a dataspace");
  put_attribute(file_, object, name, type, type, space, value.c_str(), path_);
}

void H5mdFile::set_attribute(const std::string& object, const std::string& name,
                             const std::vector<std::string>& values) {
  std::size_t width = 1;
  for (const std::string& v : values) width = std::max(width, v.size() + 1);
  std::vector<char> packed(width * values.size(), '\0');
  for (std::size_t k = 0; k < values.size(); ++k)
    std::copy(values[k].begin(), values[k].end(), packed.begin() + static_cast<long>(k * width));
  Id type(string_type(width, path_), path_, "cannot make a string type");
  const hsize_t n = values.size();
  Id space(H5Screate_simple(1, &n, nullptr), path_, "cannot make a dataspace");
  put_attribute(file_, object, name, type, type, space, packed.data(), path_);
}

void H5mdFile::set_attribute(const std::string& object, const std::string& name,
                             std::int32_t value) {
  Id space(H5Screate(H5S_SCALAR), path_, "cannot make a dataspace");
  put_attribute(file_, object, name, H5T_STD_I32LE, H5T_NATIVE_INT32, space, &value, path_);
}

template <class T>
void H5mdFile::write_fixed_typed(const std::string& path, std::span<const T> values,
                                 int components, H5mdType type) {
  const std::string what = fmt::format("cannot write '{}'", path);
  std::vector<hsize_t> dims{values.size() / static_cast<std::size_t>(components)};
  if (components > 1) dims.push_back(static_cast<hsize_t>(components));
  Id space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), path_, what);
  Id lcpl(link_creation_plist(path_), path_, what);
  Id set(H5Dcreate2(file_, path.c_str(), stored(type), space, lcpl, H5P_DEFAULT, H5P_DEFAULT),
         path_, what);
  check(H5Dwrite(set, native(type), H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), path_, what);
}

void H5mdFile::write_fixed(const std::string& path, std::span<const double> values,
                           int components) {
  write_fixed_typed(path, values, components, H5mdType::f64);
}
void H5mdFile::write_fixed(const std::string& path, std::span<const std::int32_t> values,
                           int components) {
  write_fixed_typed(path, values, components, H5mdType::i32);
}
void H5mdFile::write_fixed(const std::string& path, std::span<const std::int64_t> values,
                           int components) {
  write_fixed_typed(path, values, components, H5mdType::i64);
}

void H5mdFile::write_fixed_enum(const std::string& path, std::span<const std::int32_t> values,
                                const std::vector<std::string>& names) {
  const std::string what = fmt::format("cannot write '{}'", path);
  Id type(H5Tenum_create(H5T_STD_I32LE), path_, what);
  for (std::size_t k = 0; k < names.size(); ++k) {
    const auto v = static_cast<std::int32_t>(k);
    check(H5Tenum_insert(type, names[k].c_str(), &v), path_, what);
  }
  const hsize_t n = values.size();
  Id space(H5Screate_simple(1, &n, nullptr), path_, what);
  Id lcpl(link_creation_plist(path_), path_, what);
  Id set(H5Dcreate2(file_, path.c_str(), type, space, lcpl, H5P_DEFAULT, H5P_DEFAULT), path_,
         what);
  // Memory and file share the enumeration type: the values are written as they are.
  check(H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), path_, what);
}

std::vector<std::int64_t> H5mdFile::read_fixed_i64(const std::string& path) const {
  const std::string what = fmt::format("cannot read '{}'", path);
  Id set(H5Dopen2(file_, path.c_str(), H5P_DEFAULT), path_, what);
  const std::vector<hsize_t> dims = extent(set, path_, what);
  hsize_t n = 1;
  for (hsize_t d : dims) n *= d;
  std::vector<std::int64_t> values(n);
  // An enumeration reads through its integer base type.
  Id type(H5Dget_type(set), path_, what);
  if (H5Tget_class(type) == H5T_ENUM) {
    std::vector<std::int32_t> raw(n);
    check(H5Dread(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, raw.data()), path_, what);
    std::copy(raw.begin(), raw.end(), values.begin());
  } else {
    check(H5Dread(set, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), path_,
          what);
  }
  return values;
}

bool H5mdFile::exists(const std::string& path) const {
  // H5Lexists needs every parent to exist: walk the path.
  std::size_t at = 0;
  while (true) {
    const std::size_t next = path.find('/', at);
    const std::string prefix = path.substr(0, next);
    if (H5Lexists(file_, prefix.c_str(), H5P_DEFAULT) <= 0) {
      H5Eclear2(H5E_DEFAULT);
      return false;
    }
    if (next == std::string::npos) return true;
    at = next + 1;
  }
}

std::size_t H5mdFile::declare_series(const std::string& path, H5mdType type,
                                     std::vector<std::uint64_t> item, const std::string& clock,
                                     int compression) {
  const std::string what = fmt::format("cannot set up the element '{}'", path);
  Series s;
  s.path = path;
  s.type = type;
  s.item.assign(item.begin(), item.end());
  for (hsize_t d : s.item) s.count *= static_cast<std::size_t>(d);
  s.own_clock = clock.empty();
  // A failure below closes what was opened, so that the file itself can close.
  struct CloseOnFailure {
    Series& series;
    bool armed = true;
    ~CloseOnFailure() {
      if (armed)
        for (hid_t id : {series.value, series.step, series.time})
          if (id >= 0) H5Dclose(id);
    }
  } guard{s};
  const Series* owner = nullptr;
  if (!s.own_clock) {
    const auto it = std::find_if(series_.begin(), series_.end(),
                                 [&](const Series& o) { return o.path == clock && o.own_clock; });
    if (it == series_.end())
      throw Error(fmt::format("element '{}' takes its clock from '{}', which is not declared",
                              path, clock),
                  path_);
    owner = &*it;
  }
  const bool existing = exists(path);
  if (!existing && !created_)
    throw Error(fmt::format("has no element '{}', which this run writes (was the file written "
                            "with other [output.h5md] settings, or by another input?)",
                            path),
                path_);
  if (!existing) {
    Id group(group_at(file_, path, path_), path_, what);
    s.value = create_series_dataset(group, "value", type, s.item, compression, path_, what);
    if (s.value < 0) fail(path_, what);
    if (s.own_clock) {
      s.step = create_series_dataset(group, "step", H5mdType::i64, {}, 0, path_, what);
      s.time = create_series_dataset(group, "time", H5mdType::f64, {}, 0, path_, what);
      if (s.step < 0 || s.time < 0) fail(path_, what);
    } else {
      check(H5Lcreate_hard(file_, (clock + "/step").c_str(), group, "step", H5P_DEFAULT,
                           H5P_DEFAULT),
            path_, what);
      check(H5Lcreate_hard(file_, (clock + "/time").c_str(), group, "time", H5P_DEFAULT,
                           H5P_DEFAULT),
            path_, what);
    }
  } else {
    // An element of an earlier run: its layout must be the one this run writes.
    const std::string wrong =
        fmt::format("holds '{}' in another layout than this run writes", path);
    const auto open = [&](const std::string& name) {
      const std::string full = path + "/" + name;
      if (!exists(full)) throw Error(fmt::format("has no '{}'", full), path_);
      return H5Dopen2(file_, full.c_str(), H5P_DEFAULT);
    };
    s.value = open("value");
    if (s.value < 0) fail(path_, what);
    if (!same_type(s.value, type))
      throw Error(fmt::format("{} ({}/value is not of {} type)", wrong, path, type_name(type)),
                  path_);
    std::vector<hsize_t> dims = extent(s.value, path_, what);
    s.value_rows = dims.empty() ? 0 : dims[0];
    if (dims.size() != s.item.size() + 1 || !std::equal(s.item.begin(), s.item.end(), dims.begin() + 1))
      throw Error(fmt::format("{} (its samples have shape [{}], this run's [{}])", wrong,
                              fmt::join(dims.begin() + (dims.empty() ? 0 : 1), dims.end(), ", "),
                              fmt::join(s.item, ", ")),
                  path_);
    if (s.own_clock) {
      s.step = open("step");
      s.time = open("time");
      if (s.step < 0 || s.time < 0) fail(path_, what);
      s.step_rows = extent(s.step, path_, what).at(0);
      s.time_rows = extent(s.time, path_, what).at(0);
    } else {
      // Hard links to the clock's datasets: they must be there, as long as the clock's.
      for (const char* name : {"step", "time"}) {
        const hid_t mine = open(name);
        if (mine < 0) fail(path_, what);
        const std::uint64_t rows = extent(mine, path_, what).at(0);
        H5Dclose(mine);
        if (rows != (std::string(name) == "step" ? owner->step_rows : owner->time_rows))
          throw Error(fmt::format("{} ({}/{} is not {}/{})", wrong, path, name, clock, name),
                      path_);
      }
    }
  }
  series_.push_back(s);
  guard.armed = false;
  return series_.size() - 1;
}

void H5mdFile::append_raw(std::size_t k, H5mdType type, std::size_t count, const void* value,
                          std::uint64_t step, double time) {
  Series& s = series_.at(k);
  if (type != s.type || count != s.count)
    throw Error(fmt::format("a sample of '{}' must hold {} numbers of {} type, not {} of {}",
                            s.path, s.count, type_name(s.type), count, type_name(type)),
                path_);
  const std::string what = fmt::format("cannot append to '{}'", s.path);
  append_row(s.value, s.value_rows, native(type), s.item, value, path_, what);
  ++s.value_rows;
  if (s.own_clock) {
    const auto step64 = static_cast<std::int64_t>(step);
    append_row(s.step, s.step_rows, H5T_NATIVE_INT64, {}, &step64, path_, what);
    ++s.step_rows;
    append_row(s.time, s.time_rows, H5T_NATIVE_DOUBLE, {}, &time, path_, what);
    ++s.time_rows;
  }
}

void H5mdFile::append(std::size_t k, std::span<const double> value, std::uint64_t step,
                      double time) {
  append_raw(k, H5mdType::f64, value.size(), value.data(), step, time);
}
void H5mdFile::append(std::size_t k, std::span<const std::int32_t> value, std::uint64_t step,
                      double time) {
  append_raw(k, H5mdType::i32, value.size(), value.data(), step, time);
}
void H5mdFile::append(std::size_t k, std::span<const std::int64_t> value, std::uint64_t step,
                      double time) {
  append_raw(k, H5mdType::i64, value.size(), value.data(), step, time);
}

std::uint64_t H5mdFile::frames() const {
  std::uint64_t n = std::numeric_limits<std::uint64_t>::max();
  for (const Series& s : series_) {
    n = std::min(n, s.value_rows);
    if (s.own_clock) n = std::min({n, s.step_rows, s.time_rows});
  }
  return series_.empty() ? 0 : n;
}

void H5mdFile::truncate(std::uint64_t frames) {
  for (const Series& s : series_) {
    const std::uint64_t have =
        s.own_clock ? std::min({s.value_rows, s.step_rows, s.time_rows}) : s.value_rows;
    if (have < frames)
      throw Error(fmt::format("'{}' holds {} samples, fewer than the {} expected", s.path, have,
                              frames),
                  path_);
  }
  for (Series& s : series_) {
    const std::string what = fmt::format("cannot cut back '{}'", s.path);
    set_rows(s.value, frames, path_, what);
    s.value_rows = frames;
    if (s.own_clock) {
      set_rows(s.step, frames, path_, what);
      set_rows(s.time, frames, path_, what);
      s.step_rows = s.time_rows = frames;
    }
  }
}

void H5mdFile::flush() {
  check(H5Fflush(file_, H5F_SCOPE_GLOBAL), path_, "cannot flush the H5MD file");
}

void H5mdFile::sync() {
  flush();
  void* handle = nullptr;
  check(H5Fget_vfd_handle(file_, H5P_DEFAULT, &handle), path_, "cannot flush the H5MD file");
  if (handle && ::fsync(*static_cast<int*>(handle)) != 0)
    throw Error("cannot put the H5MD file on the disk (fsync failed)", path_);
}

}  // namespace mesopart
