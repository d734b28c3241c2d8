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

// Gives the blocks HDF5 keeps in its free lists back to the heap (H5garbage_collect) and the heap's free
// pages back to the system (glibc's malloc_trim; nothing elsewhere). Called between the columns of a file
// being read (state_file.cpp) and by release_free_memory (process/memory_report.hpp).
void release_free_memory();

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
  // The same checks as read<T>(), then the rows handed to `each` block by block, in order, with the index
  // of each block's first row: blocks of one chunk as stored (block_bytes for the files written now), so
  // that a large column is never whole in memory beside what it is copied into. Returns the number of rows.
  template <class T>
  std::size_t
  read_blocks(const std::function<void(std::size_t first, const std::vector<T>& block)>& each) const;

  static constexpr std::size_t block_bytes = std::size_t{1} << 17; // 128 KiB, = the chunk size of write
};

extern template std::vector<double> Dataset::read<double>() const;
extern template std::vector<std::int64_t> Dataset::read<std::int64_t>() const;
extern template std::vector<std::uint64_t> Dataset::read<std::uint64_t>() const;
extern template std::vector<std::uint32_t> Dataset::read<std::uint32_t>() const;
extern template std::vector<std::uint16_t> Dataset::read<std::uint16_t>() const;
extern template std::vector<std::uint8_t> Dataset::read<std::uint8_t>() const;
extern template std::vector<Vec3> Dataset::read<Vec3>() const;
extern template std::size_t
Dataset::read_blocks<double>(const std::function<void(std::size_t, const std::vector<double>&)>&) const;
extern template std::size_t Dataset::read_blocks<std::uint8_t>(
    const std::function<void(std::size_t, const std::vector<std::uint8_t>&)>&) const;

// How a file's datasets are stored. compressed: chunked with a Fletcher-32 checksum, large ones shuffled and
// deflated (the files that are kept: beds, traces). plain: contiguous, no filter (a checkpoint: rewritten
// every few minutes and read at most once, its integrity checked by the seal's digest): no filter
// pipeline, chunk index or zlib state beside the simulation at the run's memory peak (bench/RESULTS.md,
// "The rebuild's scratch kept"), and no deflate time. Readers read both alike.
enum class Storage { compressed, plain };

class Group : public Object {
public:
  using Object::Object;
  Storage storage() const { return storage_; } // of the file it is in (File::create), for new datasets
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
  // The same dataset as write(name, v) for a v of `rows` elements, filled block by block: `fill` gets the
  // index of the block's first row and the block (sized, to be filled), in order; blocks of
  // Dataset::block_bytes, so that a column made from other data is never whole in memory.
  template <class T>
  Dataset write_blocks(const std::string& name, std::size_t rows,
                       const std::function<void(std::size_t first, std::vector<T>& block)>& fill) const;

protected:
  Storage storage_ = Storage::compressed;
};

extern template std::size_t
Dataset::read_blocks<Vec3>(const std::function<void(std::size_t, const std::vector<Vec3>&)>&) const;
extern template Dataset
Group::write_blocks<double>(const std::string&, std::size_t,
                            const std::function<void(std::size_t, std::vector<double>&)>&) const;
extern template Dataset
Group::write_blocks<std::uint8_t>(const std::string&, std::size_t,
                                  const std::function<void(std::size_t, std::vector<std::uint8_t>&)>&) const;
extern template Dataset
Group::write_blocks<Vec3>(const std::string&, std::size_t,
                          const std::function<void(std::size_t, std::vector<Vec3>&)>&) const;

// An HDF5 file; as an Object/Group it is its root group "/".
class File : public Group {
public:
  File() = default;
  // Creates a new, empty file at `on_disk` (truncated if it exists; HDF5's POSIX sec2 driver: written as
  // it is built, never held whole in memory) with a seal::block_size user block, which HDF5 leaves zero;
  // `name` names it in messages. write_hdf5_atomically creates it at a temporary path, closes it and seals
  // it (seal::seal_file) before it is renamed.
  static File create(const std::filesystem::path& on_disk, const std::string& name,
                     Storage storage = Storage::compressed);
  // Opens a sealed file read-only. The seal (seal.hpp) is checked with plain file I/O first: a file that is
  // damaged, truncated, not sealed or not HDF5 is refused (Error naming the file and the reason) before the
  // HDF5 library parses any of it.
  static File open(const std::filesystem::path& path);
  // Opens a plain HDF5 file that has no seal (for `dosator seal`); Error if it has one or is not HDF5.
  static File open_unsealed(const std::filesystem::path& path);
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
// created at a temporary path next to `path` (File::create), which is closed, sealed in place (seal.hpp: the
// content read back in fixed pieces, the seal written into the user block), flushed to disk and renamed
// over `path`. On any exception -- an h5::Error "... (HDF5: ... No space left on device ...)" for a full
// disk -- the temporary file is removed, `path` is untouched and the exception propagates. All handles
// opened by `write` must be closed when it returns.
void write_hdf5_atomically(const std::filesystem::path& path, const std::function<void(h5::File&)>& write,
                           h5::Storage storage = h5::Storage::compressed);

// `dosator seal`: a plain HDF5 file at `path` is read object by object (read_every_object), rewritten
// atomically as a sealed file with the same content (copy_contents) and read back; returns true. A file
// sealed already is verified (seal and every object) and left as it is; returns false. InputError naming
// the file and the reason for a damaged, foreign or unreadable file.
bool seal_hdf5_file(const std::filesystem::path& path);

} // namespace dosator
