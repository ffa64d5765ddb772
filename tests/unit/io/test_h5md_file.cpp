// io/h5md_file: what it writes is read back with the HDF5 C API itself (not through
// H5mdFile), so the layout is checked as another H5MD reader sees it.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <array>
#include <cstring>
#include <string>
#include <vector>

#include "mesopart/core/error.hpp"
#include "mesopart/io/h5md_file.hpp"
#include "scratch_dir.hpp"

using namespace mesopart;
using mesopart::testing_io::ScratchDir;

namespace {

/// Opens files read-only with the C API and closes them again.
struct Reader {
  explicit Reader(const std::string& path) : file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT)) {}
  ~Reader() {
    if (file >= 0) H5Fclose(file);
  }
  std::vector<hsize_t> dims(const std::string& dataset) const {
    const hid_t d = H5Dopen2(file, dataset.c_str(), H5P_DEFAULT);
    EXPECT_GE(d, 0) << dataset;
    const hid_t s = H5Dget_space(d);
    std::vector<hsize_t> out(static_cast<std::size_t>(H5Sget_simple_extent_ndims(s)));
    H5Sget_simple_extent_dims(s, out.data(), nullptr);
    H5Sclose(s);
    H5Dclose(d);
    return out;
  }
  template <class T>
  std::vector<T> read(const std::string& dataset, hid_t memory_type) const {
    std::size_t n = 1;
    for (hsize_t d : dims(dataset)) n *= d;
    std::vector<T> out(n);
    const hid_t d = H5Dopen2(file, dataset.c_str(), H5P_DEFAULT);
    EXPECT_GE(H5Dread(d, memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), 0) << dataset;
    H5Dclose(d);
    return out;
  }
  std::string string_attribute(const std::string& object, const std::string& name) const {
    const hid_t a = H5Aopen_by_name(file, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
    EXPECT_GE(a, 0) << object << " " << name;
    const hid_t t = H5Aget_type(a);
    EXPECT_EQ(H5Tget_class(t), H5T_STRING);
    EXPECT_FALSE(H5Tis_variable_str(t)) << "H5MD strings are fixed-length";
    std::string s(H5Tget_size(t), '\0');
    H5Aread(a, t, s.data());
    H5Tclose(t);
    H5Aclose(a);
    return s.substr(0, s.find('\0'));
  }
  hid_t file;
};

/// A created file with position (its own clock), image (the position's clock, a hard link)
/// and a scalar observable, three frames of two particles.
void write_three_frames(const std::string& path) {
  H5mdMetadata meta;
  meta.author = "Ada";
  meta.creator_version = "9.9";
  H5mdFile f = H5mdFile::create(path, meta);
  f.write_fixed("particles/all/id", std::vector<std::int64_t>{4, 7});
  f.write_fixed_enum("particles/all/species", std::vector<std::int32_t>{1, 0}, {"A", "B"});
  f.set_attribute("particles/all/box", "dimension", 3);
  f.set_attribute("particles/all/box", "boundary", std::vector<std::string>{"periodic", "none", "periodic"});
  const std::size_t pos = f.declare_series("particles/all/position", H5mdType::f64, {2, 3});
  const std::size_t img =
      f.declare_series("particles/all/image", H5mdType::i32, {2, 3}, "particles/all/position");
  const std::size_t temp =
      f.declare_series("observables/temperature", H5mdType::f64, {}, "particles/all/position");
  for (int k = 0; k < 3; ++k) {
    const double x = k;
    f.append(img, std::vector<std::int32_t>{k, 0, 0, 0, -k, 0}, 10u * k, 0.5 * k);
    f.append(temp, std::vector<double>{1.0 + x}, 10u * k, 0.5 * k);
    f.append(pos, std::vector<double>{x, 1, 2, 3, 4, 5 + x}, 10u * k, 0.5 * k);
    f.flush();
  }
}

}  // namespace

TEST(H5mdFile, WritesTheH5mdLayout) {
  ScratchDir dir;
  const std::string path = dir.file("t.h5");
  write_three_frames(path);
  Reader r(path);
  ASSERT_GE(r.file, 0);
  // /h5md: version [1, 1], author and creator as fixed-length strings
  std::array<std::int32_t, 2> version{};
  const hid_t a = H5Aopen_by_name(r.file, "h5md", "version", H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(a, 0);
  H5Aread(a, H5T_NATIVE_INT32, version.data());
  H5Aclose(a);
  EXPECT_EQ(version, (std::array<std::int32_t, 2>{1, 1}));
  EXPECT_EQ(r.string_attribute("h5md/author", "name"), "Ada");
  EXPECT_EQ(r.string_attribute("h5md/creator", "name"), "mesopart");
  EXPECT_EQ(r.string_attribute("h5md/creator", "version"), "9.9");
  EXPECT_EQ(H5Aexists_by_name(r.file, "h5md/author", "email", H5P_DEFAULT), 0);
  // time-dependent elements: [frames][N][3], step and time [frames]
  EXPECT_EQ(r.dims("particles/all/position/value"), (std::vector<hsize_t>{3, 2, 3}));
  EXPECT_EQ(r.read<double>("particles/all/position/value", H5T_NATIVE_DOUBLE)[12], 2.0);
  EXPECT_EQ(r.read<double>("particles/all/position/value", H5T_NATIVE_DOUBLE)[17], 7.0);
  EXPECT_EQ(r.read<std::int64_t>("particles/all/position/step", H5T_NATIVE_INT64),
            (std::vector<std::int64_t>{0, 10, 20}));
  EXPECT_EQ(r.read<double>("particles/all/position/time", H5T_NATIVE_DOUBLE),
            (std::vector<double>{0.0, 0.5, 1.0}));
  EXPECT_EQ(r.read<std::int32_t>("particles/all/image/value", H5T_NATIVE_INT32)[16], -2);
  // Nothing writes image/step but the position's clock: that it reads the steps shows the link.
  EXPECT_EQ(r.read<std::int64_t>("particles/all/image/step", H5T_NATIVE_INT64),
            (std::vector<std::int64_t>{0, 10, 20}));
  EXPECT_EQ(r.read<double>("observables/temperature/value", H5T_NATIVE_DOUBLE),
            (std::vector<double>{1.0, 2.0, 3.0}));
  // extendable along time, chunked
  {
    const hid_t d = H5Dopen2(r.file, "particles/all/position/value", H5P_DEFAULT);
    const hid_t s = H5Dget_space(d);
    hsize_t max[3];
    H5Sget_simple_extent_dims(s, nullptr, max);
    EXPECT_EQ(max[0], H5S_UNLIMITED);
    EXPECT_EQ(max[1], 2u);
    const hid_t plist = H5Dget_create_plist(d);
    EXPECT_EQ(H5Pget_layout(plist), H5D_CHUNKED);
    H5Pclose(plist);
    H5Sclose(s);
    H5Dclose(d);
  }
  // time-independent: id, and species as an Enumeration with the names
  EXPECT_EQ(r.read<std::int64_t>("particles/all/id", H5T_NATIVE_INT64),
            (std::vector<std::int64_t>{4, 7}));
  const hid_t sp = H5Dopen2(r.file, "particles/all/species", H5P_DEFAULT);
  const hid_t t = H5Dget_type(sp);
  ASSERT_EQ(H5Tget_class(t), H5T_ENUM);
  char* name = H5Tget_member_name(t, 1);
  EXPECT_STREQ(name, "B");
  H5free_memory(name);
  H5Tclose(t);
  H5Dclose(sp);
  EXPECT_EQ(r.read<std::int32_t>("particles/all/species", H5T_NATIVE_INT32),
            (std::vector<std::int32_t>{1, 0}));
  // box attributes
  const hid_t bnd = H5Aopen_by_name(r.file, "particles/all/box", "boundary", H5P_DEFAULT, H5P_DEFAULT);
  const hid_t bt = H5Aget_type(bnd);
  const std::size_t width = H5Tget_size(bt);
  std::vector<char> b(3 * width);
  H5Aread(bnd, bt, b.data());
  EXPECT_STREQ(b.data() + width, "none");
  EXPECT_STREQ(b.data() + 2 * width, "periodic");
  H5Tclose(bt);
  H5Aclose(bnd);
}

TEST(H5mdFile, ReopenedFileIsCutBackToFramesAndAppended) {
  ScratchDir dir;
  const std::string path = dir.file("t.h5");
  write_three_frames(path);
  {
    H5mdFile f = H5mdFile::open(path);
    const std::size_t pos = f.declare_series("particles/all/position", H5mdType::f64, {2, 3});
    const std::size_t img =
        f.declare_series("particles/all/image", H5mdType::i32, {2, 3}, "particles/all/position");
    const std::size_t temp =
        f.declare_series("observables/temperature", H5mdType::f64, {}, "particles/all/position");
    EXPECT_EQ(f.frames(), 3u);
    EXPECT_EQ(f.read_fixed_i64("particles/all/id"), (std::vector<std::int64_t>{4, 7}));
    EXPECT_EQ(f.read_fixed_i64("particles/all/species"), (std::vector<std::int64_t>{1, 0}));
    EXPECT_THROW(f.truncate(4), Error);
    f.truncate(2);
    EXPECT_EQ(f.frames(), 2u);
    f.append(img, std::vector<std::int32_t>(6, 9), 15, 0.75);
    f.append(temp, std::vector<double>{-1.0}, 15, 0.75);
    f.append(pos, std::vector<double>(6, -3.0), 15, 0.75);
    EXPECT_EQ(f.frames(), 3u);
    // A sample broken off before the clock's element: not a whole frame.
    f.append(img, std::vector<std::int32_t>(6, 1), 20, 1.0);
    EXPECT_EQ(f.frames(), 3u);
    f.sync();
  }
  Reader r(path);
  EXPECT_EQ(r.read<std::int64_t>("particles/all/position/step", H5T_NATIVE_INT64),
            (std::vector<std::int64_t>{0, 10, 15}));
  EXPECT_EQ(r.read<std::int64_t>("observables/temperature/step", H5T_NATIVE_INT64),
            (std::vector<std::int64_t>{0, 10, 15}));
  EXPECT_EQ(r.read<double>("observables/temperature/value", H5T_NATIVE_DOUBLE),
            (std::vector<double>{1.0, 2.0, -1.0}));
  EXPECT_EQ(r.read<double>("particles/all/position/value", H5T_NATIVE_DOUBLE)[12], -3.0);
  EXPECT_EQ(r.dims("particles/all/image/value"), (std::vector<hsize_t>{4, 2, 3}));
  H5Fclose(r.file);
  r.file = -1;
  // Opened again, the broken sample is not counted and a cut drops it.
  H5mdFile f = H5mdFile::open(path);
  f.declare_series("particles/all/position", H5mdType::f64, {2, 3});
  f.declare_series("particles/all/image", H5mdType::i32, {2, 3}, "particles/all/position");
  EXPECT_EQ(f.frames(), 3u);
  f.truncate(f.frames());
}

TEST(H5mdFile, RefusesFilesItCannotAppendTo) {
  ScratchDir dir;
  const auto message = [](auto&& f) {
    try {
      f();
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string missing = dir.file("missing.h5");
  EXPECT_NE(message([&] { H5mdFile::open(missing); }).find(missing + ": does not exist"),
            std::string::npos);
  const std::string text = dir.write("text.h5", "not hdf5\n");
  EXPECT_NE(message([&] { H5mdFile::open(text); }).find("is not an HDF5 file"), std::string::npos);
  const std::string plain = dir.file("plain.h5");
  H5Fclose(H5Fcreate(plain.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
  EXPECT_NE(message([&] { H5mdFile::open(plain); }).find("not an H5MD 1.x file"),
            std::string::npos);

  const std::string path = dir.file("t.h5");
  write_three_frames(path);
  H5mdFile f = H5mdFile::open(path);
  // another number of particles, another type, an element the file lacks
  EXPECT_NE(message([&] { f.declare_series("particles/all/position", H5mdType::f64, {3, 3}); })
                .find("holds 'particles/all/position' in another layout than this run writes "
                      "(its samples have shape [2, 3], this run's [3, 3])"),
            std::string::npos);
  EXPECT_NE(message([&] { f.declare_series("particles/all/position", H5mdType::i32, {2, 3}); })
                .find("is not of 32-bit integer type"),
            std::string::npos);
  EXPECT_NE(message([&] { f.declare_series("particles/all/force", H5mdType::f64, {2, 3}); })
                .find("has no element 'particles/all/force'"),
            std::string::npos);
  // a sample of the wrong size
  const std::size_t pos = f.declare_series("particles/all/position", H5mdType::f64, {2, 3});
  EXPECT_THROW(f.append(pos, std::vector<double>(5, 0.0), 30, 1.5), Error);
  // a file that cannot be created
  EXPECT_NE(message([&] { H5mdFile::create(dir.file("no/such/dir.h5"), {}); })
                .find("cannot create the H5MD file"),
            std::string::npos);
}
