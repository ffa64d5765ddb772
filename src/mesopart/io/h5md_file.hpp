// H5mdFile: an HDF5 file in the H5MD 1.1 layout (https://www.nongnu.org/h5md/h5md.html), the
// only place that calls the HDF5 C library. It knows H5MD's building blocks, not what a run
// writes (simulation/observers/h5md_writer decides that): the /h5md metadata group, attributes,
// time-independent elements (plain datasets) and time-dependent elements (a group of `step`,
// `time` and `value`, chunked and extendable along the first axis; elements sampled together
// hard-link one element's step and time, as the spec asks of image and box). HDF5 is not a byte
// stream, so where the text outputs are cut back to a length on a resume, an H5mdFile is cut
// back to a number of frames: truncate() shrinks every element with H5Dset_extent.
// Every HDF5 failure is an Error naming the file and the object, with HDF5's own reason; HDF5's
// automatic printing of error stacks to stderr is turned off.
#pragma once
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace mesopart {

/// The number types of H5MD data written here (native little-endian in the file).
enum class H5mdType { f64, i32, i64 };

/// The attributes of the /h5md group besides version = [1, 1].
struct H5mdMetadata {
  std::string author = "unknown";  ///< author/name (mandatory in H5MD)
  std::string email;               ///< author/email, written when not empty
  std::string creator = "mesopart";
  std::string creator_version;
};

class H5mdFile {
 public:
  /// Creates `path` (replacing any file there) with the /h5md group.
  static H5mdFile create(const std::string& path, const H5mdMetadata& meta);
  /// Opens an existing H5MD file to append to it. Error naming the file when it is missing,
  /// not an HDF5 file, or has no /h5md group with version 1.x.
  static H5mdFile open(const std::string& path);

  H5mdFile(H5mdFile&& other) noexcept;
  H5mdFile& operator=(H5mdFile&& other) noexcept;
  H5mdFile(const H5mdFile&) = delete;
  H5mdFile& operator=(const H5mdFile&) = delete;
  /// Closes the file (what was appended is written by HDF5 on close).
  ~H5mdFile();

  const std::string& path() const { return path_; }

  /// Fixed-length string attributes (H5MD's string type), a scalar or a rank-1 array, and an
  /// integer scalar, on the group or dataset `object` (created as groups when missing).
  void set_attribute(const std::string& object, const std::string& name, const std::string& value);
  void set_attribute(const std::string& object, const std::string& name,
                     const std::vector<std::string>& values);
  void set_attribute(const std::string& object, const std::string& name, std::int32_t value);

  /// A time-independent element: the dataset `path` of shape [n] (components == 1) or
  /// [n][components], n = values.size() / components.
  void write_fixed(const std::string& path, std::span<const double> values, int components = 1);
  void write_fixed(const std::string& path, std::span<const std::int32_t> values,
                   int components = 1);
  void write_fixed(const std::string& path, std::span<const std::int64_t> values,
                   int components = 1);
  /// An Enumeration dataset [n] (H5MD's type for species): value k is named names[k].
  void write_fixed_enum(const std::string& path, std::span<const std::int32_t> values,
                        const std::vector<std::string>& names);
  /// Reads a time-independent integer element back (any integer type in the file).
  std::vector<std::int64_t> read_fixed_i64(const std::string& path) const;

  /// Declares the time-dependent element `path`, each sample of shape `item` ({} for a scalar,
  /// {n, 3} for a vector per particle). `clock`: the element (declared before) whose step and
  /// time it hard-links, or "" for its own. In a created file this creates it (value chunked,
  /// deflated at `compression` 1-9, 0: not); in an opened one it opens it and checks that it is
  /// there, of that type and shape (Error naming the element otherwise). Returns its index for
  /// append().
  std::size_t declare_series(const std::string& path, H5mdType type,
                             std::vector<std::uint64_t> item, const std::string& clock = {},
                             int compression = 0);
  /// Appends one sample to series k: its value (the product of `item` numbers of its type),
  /// and, when it keeps its own clock, `step` and `time`. The value goes first: a sample
  /// broken off before its step is written is one that frames() does not count.
  void append(std::size_t k, std::span<const double> value, std::uint64_t step, double time);
  void append(std::size_t k, std::span<const std::int32_t> value, std::uint64_t step,
              double time);
  void append(std::size_t k, std::span<const std::int64_t> value, std::uint64_t step,
              double time);

  /// Whole samples: the fewest rows of any declared value, step or time dataset.
  std::uint64_t frames() const;
  /// Cuts every declared series back to `frames` samples. Error naming the file when one holds
  /// fewer (the file is not the one the frames were counted in).
  void truncate(std::uint64_t frames);
  /// H5Fflush: what was appended is in the file, which reads whole even if the process is
  /// killed now (the operating system still writes it out).
  void flush();
  /// flush(), then fsync: it is on the disk too (a power cut keeps it).
  void sync();

  /// Whether `path` names a group or dataset in the file.
  bool exists(const std::string& path) const;

 private:
  struct Series;
  explicit H5mdFile(std::string path, std::int64_t file);
  void append_raw(std::size_t k, H5mdType type, std::size_t count, const void* value,
                  std::uint64_t step, double time);
  template <class T>
  void write_fixed_typed(const std::string& path, std::span<const T> values, int components,
                         H5mdType type);

  std::string path_;
  std::int64_t file_ = -1;  ///< hid_t
  bool created_ = false;    ///< by create(): declare_series creates; else it opens and checks
  std::vector<Series> series_;
};

}  // namespace mesopart
