// A small RAII layer over the HDF5 C API: files, groups, datasets (chunked, Fletcher-32 checksummed,
// large ones shuffled and deflated) and scalar attributes. The file layouts built on it are in
// trace_file.hpp and state_file.hpp (docs/file-formats.md).
//
// Every HDF5 failure becomes an h5::Error naming the file and the object (HDF5's own error printing is
// switched off). write_hdf5_atomically builds a file through atomic_file.hpp: `path` is replaced only by a
// complete, sealed file; File::open reads only files whose seal is intact (seal.hpp).
//
// This header does not include <hdf5.h> (HDF5 is a private dependency of dosator_io): identifiers are held
// as std::int64_t (hid_t in HDF5 >= 1.10).
#pragma once
#include "dosator/core/vec3.hpp"
#include "dosator/io/seal.hpp"

#include <cstdint>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace dosator {

namespace h5 {

// A failure of the HDF5 library or of the file system while reading or writing; the message names the
// file and the object ("out.h5: /particles/position: cannot write").
class Error : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

// Number of HDF5 objects (files, groups, datasets, attributes, committed types) open in this process; 0 when
// every File and its objects have been closed (a check for handle leaks).
std::int64_t open_object_count();

// Owns one HDF5 identifier (file, group, dataset, attribute, dataspace, datatype or property list) and
// closes it with the matching H5?close in the destructor. Move-only. `file` and `object` are kept for
// messages only.
class Handle {
public:
  Handle() = default;
  Handle(std::int64_t id, std::string file, std::string object);
  ~Handle();
  Handle(Handle&& o) noexcept;
  Handle& operator=(Handle&& o) noexcept;
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;

  std::int64_t id() const { return id_; }
  bool valid() const { return id_ >= 0; }
  const std::string& file() const { return file_; }
  const std::string& object() const { return object_; }
  // Closes now and throws Error if HDF5 reports a failure (the destructor ignores failures).
  void close();
  // Throws Error("<file>: <object>: <what>").
  [[noreturn]] void fail(const std::string& what) const;

private:
  std::int64_t id_ = -1;
  std::string file_, object_;
};

enum class AttributeKind { text, real, integer, other };

// A group, dataset or file (= its root group): something that carries attributes. Scalar attributes
// only; strings are variable-length UTF-8.
class Object : public Handle {
public:
  using Handle::Handle;
  void set_string_attribute(const std::string& name, const std::string& value) const;
  void set_double_attribute(const std::string& name, double value) const;
  void set_int64_attribute(const std::string& name, std::int64_t value) const;
  void set_uint64_attribute(const std::string& name, std::uint64_t value) const;

  bool has_attribute(const std::string& name) const;
  std::vector<std::string> attribute_names() const; // in name order
  AttributeKind attribute_kind(const std::string& name) const;
  // Readers throw Error when the attribute is missing or of another kind (an integer attribute may be
  // read as double when it is exactly representable; nothing else is converted).
  std::string string_attribute(const std::string& name) const;
  double double_attribute(const std::string& name) const;
  std::int64_t int64_attribute(const std::string& name) const;
  std::uint64_t uint64_attribute(const std::string& name) const;
};

class Dataset : public Object {
public:
  using Object::Object;
  std::vector<std::uint64_t> shape() const;
  // Readers check the stored type (class, size and sign must match exactly, no conversion) and the shape
  // (1-D, or N x 3 for read_vec3), and throw Error otherwise.
  std::vector<double> read_double() const;
  std::vector<std::int64_t> read_int64() const;
  std::vector<std::uint64_t> read_uint64() const;
  std::vector<std::uint32_t> read_uint32() const;
  std::vector<std::uint16_t> read_uint16() const;
  std::vector<std::uint8_t> read_uint8() const;
  std::vector<Vec3> read_vec3() const;
  // The same by element type, for generic code (the counterpart of Group::write): T is one of double,
  // std::int64_t, std::uint64_t, std::uint32_t, std::uint16_t, std::uint8_t, Vec3.
  template <class T>
  std::vector<T> read() const;
};

extern template std::vector<double> Dataset::read<double>() const;
extern template std::vector<std::int64_t> Dataset::read<std::int64_t>() const;
extern template std::vector<std::uint64_t> Dataset::read<std::uint64_t>() const;
extern template std::vector<std::uint32_t> Dataset::read<std::uint32_t>() const;
extern template std::vector<std::uint16_t> Dataset::read<std::uint16_t>() const;
extern template std::vector<std::uint8_t> Dataset::read<std::uint8_t>() const;
extern template std::vector<Vec3> Dataset::read<Vec3>() const;

class Group : public Object {
public:
  using Object::Object;
  // Creates a sub-group; with track_order, link_names() lists its members in creation order.
  Group create_group(const std::string& name, bool track_order = false) const;
  Group open_group(const std::string& name) const;
  Dataset open_dataset(const std::string& name) const;
  bool has_link(const std::string& name) const;
  // Member names, in creation order where the group tracks it, else in name order.
  std::vector<std::string> link_names() const;

  // 1-D datasets (N x 3 for Vec3), little-endian file types. Datasets of more than
  // `compression_threshold` elements are chunked with shuffle + deflate (level 6).
  Dataset write(const std::string& name, const std::vector<double>& v) const;
  Dataset write(const std::string& name, const std::vector<std::int64_t>& v) const;
  Dataset write(const std::string& name, const std::vector<std::uint64_t>& v) const;
  Dataset write(const std::string& name, const std::vector<std::uint32_t>& v) const;
  Dataset write(const std::string& name, const std::vector<std::uint16_t>& v) const;
  Dataset write(const std::string& name, const std::vector<std::uint8_t>& v) const;
  Dataset write(const std::string& name, const std::vector<Vec3>& v) const;

  static constexpr std::size_t compression_threshold = 512; // elements (N x 3 counts 3 N)
};

// An HDF5 file; as an Object/Group it is its root group "/".
class File : public Group {
public:
  File() = default;
  // Creates a new, empty file in memory (HDF5's core driver) with a seal::block_size user block; `name`
  // names it in messages. Nothing reaches the disk here: write_hdf5_atomically writes the sealed image with
  // plain write(2), so that a full disk is one clean error and never a failing H5Fclose (after which HDF5
  // 1.10 keeps a half-closed file that crashes the library's shutdown at exit, in H5F__close_cb).
  static File create(const std::string& name);
  // Opens a sealed file read-only. The seal (seal.hpp) is checked with plain file I/O first: a file that is
  // damaged, truncated, not sealed or not HDF5 is refused (Error naming the file and the reason) before the
  // HDF5 library parses any of it.
  static File open(const std::filesystem::path& path);
  // Opens a plain HDF5 file that has no seal (for `dosator seal`); Error if it has one or is not HDF5.
  static File open_unsealed(const std::filesystem::path& path);
  // The bytes of a file made by create(), which is closed (every object of it must be closed before).
  std::vector<unsigned char> close_to_image();
  using Group::Group;
};

// Reads every dataset (all elements, whatever their type) and every attribute of `f` through the HDF5
// library, so that each checksum (Fletcher-32 of chunks, of v2 object headers) and each filter is
// exercised: Error naming the first object that cannot be read.
void read_every_object(const File& f);

// Copies every member of the root group of `from` (H5Ocopy: datasets keep their types, chunking, filters
// and attributes; groups their creation order) and every root attribute into `to`.
void copy_contents(const File& from, const File& to);

} // namespace h5

namespace h5 {
// The seal of `path` (seal::check); Error when it is not a regular file or cannot be read.
seal::Verdict seal_verdict(const std::filesystem::path& path);
} // namespace h5

// Writes a sealed HDF5 file atomically (replace_file_atomically, atomic_file.hpp): `write` fills a new file
// in memory (File::create), which is closed, sealed (seal.hpp) and written to a temporary path, flushed to
// disk and renamed over `path`. On any exception -- std::runtime_error "<path>: cannot write <temporary>: No
// space left on device" for a full disk -- the temporary file is removed, `path` is untouched and the
// exception propagates. All handles opened by `write` must be closed when it returns.
void write_hdf5_atomically(const std::filesystem::path& path, const std::function<void(h5::File&)>& write);

// `dosator seal`: a plain HDF5 file at `path` is read object by object (read_every_object), rewritten
// atomically as a sealed file with the same content (copy_contents) and read back; returns true. A file
// sealed already is verified (seal and every object) and left as it is; returns false. InputError naming
// the file and the reason for a damaged, foreign or unreadable file.
bool seal_hdf5_file(const std::filesystem::path& path);

} // namespace dosator
