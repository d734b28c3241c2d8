#include "dosator/io/hdf5.hpp"

#include "dosator/error.hpp"
#include "dosator/io/atomic_file.hpp"
#include "dosator/io/seal.hpp"

#include <hdf5.h>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <limits>
#include <type_traits>

namespace dosator {

static_assert(std::is_same_v<hid_t, std::int64_t>, "HDF5 >= 1.10 with 64-bit identifiers is required");
static_assert(sizeof(Vec3) == 3 * sizeof(double) && std::is_standard_layout_v<Vec3>,
              "Vec3 must be three packed doubles (it is written as an N x 3 array)");

namespace h5 {
namespace {

void ensure_initialised() {
  static const bool done = [] {
    // No H5close at exit: our handles are RAII objects that close in order (objects, then their file), and a
    // library shut down by atexit before them -- or one that still holds a file whose close failed, which
    // HDF5 1.10's H5F_term_package dereferences after freeing (a segfault at exit) -- must never be reached.
    // Every file we write is closed (flushed) before it is sealed and renamed (write_hdf5_atomically), so
    // at exit there is nothing of ours left to flush.
    H5dont_atexit();
    if (H5open() < 0) throw Error("HDF5: cannot initialise the library");
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); // errors become exceptions, not stderr noise
    // HDF5 keeps freed blocks in its own free lists for reuse, by default up to 1 + 4 + 16 MiB in all
    // (H5set_free_list_limits, HDF5 reference manual), which a run's resident memory would keep after the
    // bed is read; 64 KiB per kind is plenty for reuse between datasets.
    if (H5set_free_list_limits(1 << 16, 1 << 14, 1 << 16, 1 << 14, 1 << 16, 1 << 14) < 0)
      throw Error("HDF5: cannot set the free list limits");
    return true;
  }();
  (void)done;
}

// The most specific message on HDF5's error stack (then cleared), e.g. "truncated file: eof = ...".
std::string hdf5_detail() {
  std::string detail;
  auto walk = [](unsigned /*n*/, const H5E_error2_t* e, void* data) -> herr_t {
    auto* out = static_cast<std::string*>(data);
    if (out->empty() && e->desc != nullptr && e->desc[0] != '\0') *out = e->desc;
    return 0;
  };
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, walk, &detail);
  H5Eclear2(H5E_DEFAULT);
  return detail;
}

herr_t close_id(hid_t id) {
  switch (H5Iget_type(id)) {
  case H5I_FILE:
    return H5Fclose(id);
  case H5I_GROUP:
    return H5Gclose(id);
  case H5I_DATASET:
    return H5Dclose(id);
  case H5I_ATTR:
    return H5Aclose(id);
  case H5I_DATASPACE:
    return H5Sclose(id);
  case H5I_DATATYPE:
    return H5Tclose(id);
  case H5I_GENPROP_LST:
    return H5Pclose(id);
  default:
    return -1;
  }
}

std::string join(const std::string& parent, const std::string& name) {
  if (parent.empty() || parent == "/") return "/" + name;
  return parent + "/" + name;
}

// HDF5 types of the element types we store: native for memory, little-endian in the file.
template <class T>
struct TypeOf;
template <>
struct TypeOf<double> {
  static hid_t memory() { return H5T_NATIVE_DOUBLE; }
  static hid_t file() { return H5T_IEEE_F64LE; }
  static constexpr H5T_class_t cls = H5T_FLOAT;
  static constexpr H5T_sign_t sign = H5T_SGN_ERROR;
  static constexpr const char* name = "float64";
};
#define DOSATOR_H5_INTEGER(T, MEM, FILE_TYPE, SIGN, NAME)                                                    \
  template <>                                                                                                \
  struct TypeOf<T> {                                                                                         \
    static hid_t memory() { return MEM; }                                                                    \
    static hid_t file() { return FILE_TYPE; }                                                                \
    static constexpr H5T_class_t cls = H5T_INTEGER;                                                          \
    static constexpr H5T_sign_t sign = SIGN;                                                                 \
    static constexpr const char* name = NAME;                                                                \
  };
DOSATOR_H5_INTEGER(std::int64_t, H5T_NATIVE_INT64, H5T_STD_I64LE, H5T_SGN_2, "int64")
DOSATOR_H5_INTEGER(std::uint64_t, H5T_NATIVE_UINT64, H5T_STD_U64LE, H5T_SGN_NONE, "uint64")
DOSATOR_H5_INTEGER(std::uint32_t, H5T_NATIVE_UINT32, H5T_STD_U32LE, H5T_SGN_NONE, "uint32")
DOSATOR_H5_INTEGER(std::uint16_t, H5T_NATIVE_UINT16, H5T_STD_U16LE, H5T_SGN_NONE, "uint16")
DOSATOR_H5_INTEGER(std::uint8_t, H5T_NATIVE_UINT8, H5T_STD_U8LE, H5T_SGN_NONE, "uint8")
#undef DOSATOR_H5_INTEGER

// True when the stored type `type` holds exactly the values of T (no narrowing, no float/int change).
template <class T>
bool same_kind(hid_t type) {
  if (H5Tget_class(type) != TypeOf<T>::cls || H5Tget_size(type) != sizeof(T)) return false;
  if constexpr (TypeOf<T>::cls == H5T_INTEGER) return H5Tget_sign(type) == TypeOf<T>::sign;
  return true;
}

std::string type_description(hid_t type) {
  const H5T_class_t c = H5Tget_class(type);
  const std::size_t size = H5Tget_size(type);
  switch (c) {
  case H5T_FLOAT:
    return "float" + std::to_string(8 * size);
  case H5T_INTEGER:
    return (H5Tget_sign(type) == H5T_SGN_NONE ? "uint" : "int") + std::to_string(8 * size);
  case H5T_STRING:
    return "string";
  default:
    return "type class " + std::to_string(static_cast<int>(c));
  }
}

} // namespace

void release_free_memory() {
  ensure_initialised();
  H5garbage_collect();
#if defined(__GLIBC__)
  malloc_trim(0);
#endif
}

std::int64_t open_object_count() {
  ensure_initialised();
  return static_cast<std::int64_t>(H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL));
}

// ---- Handle -----------------------------------------------------------------------------------------------

Handle::Handle(std::int64_t id, std::string file, std::string object)
    : id_(id), file_(std::move(file)), object_(std::move(object)) {}

Handle::~Handle() {
  if (id_ >= 0) {
    close_id(id_);
    H5Eclear2(H5E_DEFAULT);
  }
}

Handle::Handle(Handle&& o) noexcept : id_(o.id_), file_(std::move(o.file_)), object_(std::move(o.object_)) {
  o.id_ = -1;
}

Handle& Handle::operator=(Handle&& o) noexcept {
  if (this != &o) {
    if (id_ >= 0) close_id(id_);
    id_ = o.id_;
    file_ = std::move(o.file_);
    object_ = std::move(o.object_);
    o.id_ = -1;
  }
  return *this;
}

void Handle::close() {
  if (id_ < 0) return;
  const hid_t id = id_;
  id_ = -1;
  if (close_id(id) < 0) fail("cannot close (flush failed, or objects of the file are still open)");
}

void Handle::fail(const std::string& what) const {
  const std::string detail = hdf5_detail();
  throw Error(file_ + ": " + (object_.empty() ? "/" : object_) + ": " + what +
              (detail.empty() ? "" : " (HDF5: " + detail + ")"));
}

namespace {

// A temporary handle for a dataspace/type/property list/attribute; failures are reported against `owner`.
Handle checked(hid_t id, const Handle& owner, const std::string& what) {
  if (id < 0) owner.fail(what);
  return Handle(id, owner.file(), owner.object());
}

void check(herr_t status, const Handle& owner, const std::string& what) {
  if (status < 0) owner.fail(what);
}

} // namespace

// ---- attributes -------------------------------------------------------------------------------------------

namespace {

// Creates (replacing) scalar attribute `name` of file type `file_type` and writes `data` of `mem_type`.
void write_attribute(const Object& o, const std::string& name, hid_t file_type, hid_t mem_type,
                     const void* data) {
  const std::string what = "attribute '" + name + "'";
  const htri_t exists = H5Aexists(o.id(), name.c_str());
  if (exists < 0) o.fail("cannot query " + what);
  if (exists > 0) check(H5Adelete(o.id(), name.c_str()), o, "cannot replace " + what);
  Handle space = checked(H5Screate(H5S_SCALAR), o, "cannot create the dataspace of " + what);
  Handle attr = checked(H5Acreate2(o.id(), name.c_str(), file_type, space.id(), H5P_DEFAULT, H5P_DEFAULT), o,
                        "cannot create " + what);
  check(H5Awrite(attr.id(), mem_type, data), o, "cannot write " + what);
  attr.close();
}

Handle open_attribute(const Object& o, const std::string& name) {
  const htri_t exists = H5Aexists(o.id(), name.c_str());
  if (exists < 0) o.fail("cannot query attribute '" + name + "'");
  if (exists == 0) o.fail("attribute '" + name + "' is missing");
  Handle attr =
      checked(H5Aopen(o.id(), name.c_str(), H5P_DEFAULT), o, "cannot open attribute '" + name + "'");
  Handle space = checked(H5Aget_space(attr.id()), o, "cannot read the dataspace of attribute '" + name + "'");
  const hssize_t points = H5Sget_simple_extent_npoints(space.id());
  if (points != 1) o.fail("attribute '" + name + "' is not a scalar");
  return attr;
}

template <class T>
T read_numeric_attribute(const Object& o, const std::string& name) {
  Handle attr = open_attribute(o, name);
  Handle type = checked(H5Aget_type(attr.id()), o, "cannot read the type of attribute '" + name + "'");
  if (!same_kind<T>(type.id()))
    o.fail("attribute '" + name + "' is " + type_description(type.id()) + ", expected " + TypeOf<T>::name);
  T value{};
  check(H5Aread(attr.id(), TypeOf<T>::memory(), &value), o, "cannot read attribute '" + name + "'");
  return value;
}

} // namespace

void Object::set_string_attribute(const std::string& name, const std::string& value) const {
  Handle type = checked(H5Tcopy(H5T_C_S1), *this, "cannot create a string type");
  check(H5Tset_size(type.id(), H5T_VARIABLE), *this, "cannot create a string type");
  check(H5Tset_cset(type.id(), H5T_CSET_UTF8), *this, "cannot create a string type");
  const char* p = value.c_str();
  write_attribute(*this, name, type.id(), type.id(), &p);
}

void Object::set_double_attribute(const std::string& name, double value) const {
  write_attribute(*this, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &value);
}
void Object::set_int64_attribute(const std::string& name, std::int64_t value) const {
  write_attribute(*this, name, H5T_STD_I64LE, H5T_NATIVE_INT64, &value);
}
void Object::set_uint64_attribute(const std::string& name, std::uint64_t value) const {
  write_attribute(*this, name, H5T_STD_U64LE, H5T_NATIVE_UINT64, &value);
}

bool Object::has_attribute(const std::string& name) const {
  const htri_t exists = H5Aexists(id(), name.c_str());
  if (exists < 0) fail("cannot query attribute '" + name + "'");
  return exists > 0;
}

std::vector<std::string> Object::attribute_names() const {
  std::vector<std::string> names;
  auto collect = [](hid_t, const char* n, const H5A_info_t*, void* data) -> herr_t {
    static_cast<std::vector<std::string>*>(data)->emplace_back(n);
    return 0;
  };
  hsize_t index = 0;
  check(H5Aiterate2(id(), H5_INDEX_NAME, H5_ITER_INC, &index, collect, &names), *this,
        "cannot list the attributes");
  return names;
}

AttributeKind Object::attribute_kind(const std::string& name) const {
  Handle attr = open_attribute(*this, name);
  Handle type = checked(H5Aget_type(attr.id()), *this, "cannot read the type of attribute '" + name + "'");
  switch (H5Tget_class(type.id())) {
  case H5T_STRING:
    return AttributeKind::text;
  case H5T_FLOAT:
    return AttributeKind::real;
  case H5T_INTEGER:
    return AttributeKind::integer;
  default:
    return AttributeKind::other;
  }
}

std::string Object::string_attribute(const std::string& name) const {
  Handle attr = open_attribute(*this, name);
  Handle type = checked(H5Aget_type(attr.id()), *this, "cannot read the type of attribute '" + name + "'");
  if (H5Tget_class(type.id()) != H5T_STRING)
    fail("attribute '" + name + "' is " + type_description(type.id()) + ", expected a string");
  const htri_t variable = H5Tis_variable_str(type.id());
  if (variable < 0) fail("cannot read the type of attribute '" + name + "'");
  if (variable > 0) {
    Handle mem = checked(H5Tcopy(H5T_C_S1), *this, "cannot create a string type");
    check(H5Tset_size(mem.id(), H5T_VARIABLE), *this, "cannot create a string type");
    check(H5Tset_cset(mem.id(), H5Tget_cset(type.id())), *this, "cannot create a string type");
    char* p = nullptr;
    check(H5Aread(attr.id(), mem.id(), &p), *this, "cannot read attribute '" + name + "'");
    std::string value = p != nullptr ? std::string(p) : std::string();
    if (p != nullptr) H5free_memory(p);
    return value;
  }
  const std::size_t size = H5Tget_size(type.id());
  std::string value(size, '\0');
  if (size > 0)
    check(H5Aread(attr.id(), type.id(), value.data()), *this, "cannot read attribute '" + name + "'");
  value.resize(std::strlen(value.c_str())); // fixed-length: up to the first NUL (padding)
  return value;
}

double Object::double_attribute(const std::string& name) const {
  Handle attr = open_attribute(*this, name);
  Handle type = checked(H5Aget_type(attr.id()), *this, "cannot read the type of attribute '" + name + "'");
  if (H5Tget_class(type.id()) == H5T_INTEGER) {
    // Accepted when exactly representable (files written by other tools store counts as integers).
    if (H5Tget_sign(type.id()) == H5T_SGN_NONE) {
      const std::uint64_t v = uint64_attribute(name);
      const double d = static_cast<double>(v);
      if (d >= 18446744073709551616.0 || static_cast<std::uint64_t>(d) != v)
        fail("attribute '" + name + "' = " + std::to_string(v) + " is not exactly representable as a double");
      return d;
    }
    const std::int64_t v = int64_attribute(name);
    const double d = static_cast<double>(v);
    if (d >= 9223372036854775808.0 || static_cast<std::int64_t>(d) != v)
      fail("attribute '" + name + "' = " + std::to_string(v) + " is not exactly representable as a double");
    return d;
  }
  return read_numeric_attribute<double>(*this, name);
}

std::int64_t Object::int64_attribute(const std::string& name) const {
  return read_numeric_attribute<std::int64_t>(*this, name);
}
std::uint64_t Object::uint64_attribute(const std::string& name) const {
  return read_numeric_attribute<std::uint64_t>(*this, name);
}

// ---- datasets ---------------------------------------------------------------------------------------------

std::vector<std::uint64_t> Dataset::shape() const {
  Handle space = checked(H5Dget_space(id()), *this, "cannot read the dataspace");
  const int rank = H5Sget_simple_extent_ndims(space.id());
  if (rank < 0) fail("cannot read the dataspace");
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  if (rank > 0 && H5Sget_simple_extent_dims(space.id(), dims.data(), nullptr) < 0)
    fail("cannot read the dataspace");
  return {dims.begin(), dims.end()};
}

namespace {

// The number of rows of `d` after checking its type (that of T) and shape (1-D for `width` = 1, else
// N x `width`); Error otherwise.
template <class T>
std::size_t checked_rows(const Dataset& d, std::size_t width) {
  Handle type = checked(H5Dget_type(d.id()), d, "cannot read the type");
  if (!same_kind<T>(type.id())) d.fail("is " + type_description(type.id()) + ", expected " + TypeOf<T>::name);
  const std::vector<std::uint64_t> shape = d.shape();
  const bool ok = width == 1 ? shape.size() == 1 : (shape.size() == 2 && shape[1] == width);
  if (!ok) {
    std::string s;
    for (std::uint64_t n : shape)
      s += (s.empty() ? "" : " x ") + std::to_string(n);
    d.fail("has shape (" + s + "), expected " +
           (width == 1 ? std::string("N") : "N x " + std::to_string(width)));
  }
  if (shape[0] > std::numeric_limits<std::size_t>::max() / (width * sizeof(T))) d.fail("is too large");
  return static_cast<std::size_t>(shape[0]);
}

// Reads the whole dataset into `out`, `count` elements of T (rows x width, checked_rows).
template <class T>
void read_into(const Dataset& d, T* out, std::size_t count) {
  if (count > 0)
    check(H5Dread(d.id(), TypeOf<T>::memory(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out), d, "cannot read");
}

template <class T>
std::vector<T> read_1d(const Dataset& d) {
  std::vector<T> v(checked_rows<T>(d, 1));
  read_into(d, v.data(), v.size());
  return v;
}

// Creates the dataset `name` of rows x width values of T in `g` (the layout of Group::write), unwritten.
template <class T>
Dataset create_dataset(const Group& g, const std::string& name, std::size_t rows, std::size_t width) {
  const std::string object = join(g.object(), name);
  const Handle owner(-1, g.file(), object);
  const htri_t exists = H5Lexists(g.id(), name.c_str(), H5P_DEFAULT);
  if (exists != 0) owner.fail(exists < 0 ? "invalid name" : "already exists");
  const int rank = width == 1 ? 1 : 2;
  const hsize_t dims[2] = {rows, width};
  Handle space = checked(H5Screate_simple(rank, dims, nullptr), owner, "cannot create the dataspace");
  Handle dcpl = checked(H5Pcreate(H5P_DATASET_CREATE), owner, "cannot create the creation properties");
  const std::size_t elements = rows * width;
  if (rows > 0 && g.storage() == Storage::compressed) {
    // Chunked with a Fletcher-32 checksum, so that corrupted data is detected on reading; large datasets
    // are also shuffled and deflated. Chunks of up to Dataset::block_bytes / 8 elements (128 KiB of
    // doubles): each chunk written passes through HDF5's filter pipeline and free lists, a few buffers of
    // its size held beside the state at a checkpoint, the run's memory peak (bench/RESULTS.md, "The
    // rebuild's scratch kept"); 512 KiB chunks until 2026-12-25, which are read as they are.
    constexpr hsize_t chunk_elements = Dataset::block_bytes / sizeof(double);
    const hsize_t chunk_rows = std::min<hsize_t>(rows, std::max<hsize_t>(1, chunk_elements / width));
    const hsize_t chunk[2] = {chunk_rows, width};
    check(H5Pset_chunk(dcpl.id(), rank, chunk), owner, "cannot set the chunk size");
    if (elements > Group::compression_threshold) {
      check(H5Pset_shuffle(dcpl.id()), owner, "cannot enable the shuffle filter");
      if (H5Zfilter_avail(H5Z_FILTER_DEFLATE) > 0)
        check(H5Pset_deflate(dcpl.id(), 6), owner, "cannot enable the deflate filter");
    }
    check(H5Pset_fletcher32(dcpl.id()), owner, "cannot enable the checksum filter");
  }
  Dataset d(
      H5Dcreate2(g.id(), name.c_str(), TypeOf<T>::file(), space.id(), H5P_DEFAULT, dcpl.id(), H5P_DEFAULT),
      g.file(), object);
  if (!d.valid()) owner.fail("cannot create the dataset");
  return d;
}

template <class T>
Dataset write_dataset(const Group& g, const std::string& name, const T* data, std::size_t rows,
                      std::size_t width) {
  Dataset d = create_dataset<T>(g, name, rows, width);
  if (rows * width > 0)
    check(H5Dwrite(d.id(), TypeOf<T>::memory(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data), d, "cannot write");
  return d;
}

} // namespace

std::vector<double> Dataset::read_double() const {
  return read_1d<double>(*this);
}
std::vector<std::int64_t> Dataset::read_int64() const {
  return read_1d<std::int64_t>(*this);
}
std::vector<std::uint64_t> Dataset::read_uint64() const {
  return read_1d<std::uint64_t>(*this);
}
std::vector<std::uint32_t> Dataset::read_uint32() const {
  return read_1d<std::uint32_t>(*this);
}
std::vector<std::uint16_t> Dataset::read_uint16() const {
  return read_1d<std::uint16_t>(*this);
}
std::vector<std::uint8_t> Dataset::read_uint8() const {
  return read_1d<std::uint8_t>(*this);
}

std::vector<Vec3> Dataset::read_vec3() const {
  // Straight into the Vec3s (three packed doubles, as written): no flat copy beside them.
  std::vector<Vec3> v(checked_rows<double>(*this, 3));
  read_into(*this, reinterpret_cast<double*>(v.data()), 3 * v.size());
  return v;
}

template <class T>
std::vector<T> Dataset::read() const {
  if constexpr (std::is_same_v<T, Vec3>)
    return read_vec3();
  else
    return read_1d<T>(*this);
}

template std::vector<double> Dataset::read<double>() const;
template std::vector<std::int64_t> Dataset::read<std::int64_t>() const;
template std::vector<std::uint64_t> Dataset::read<std::uint64_t>() const;
template std::vector<std::uint32_t> Dataset::read<std::uint32_t>() const;
template std::vector<std::uint16_t> Dataset::read<std::uint16_t>() const;
template std::vector<std::uint8_t> Dataset::read<std::uint8_t>() const;
template std::vector<Vec3> Dataset::read<Vec3>() const;

namespace {

// Reads (`write` false) or writes rows [first, first + rows) of `d` (width values of S each) from or into
// `data`: a hyperslab of the file's dataspace, a matching one in memory.
template <class S>
void transfer_rows(const Dataset& d, std::size_t width, std::size_t first, std::size_t rows, S* data,
                   bool write) {
  const int rank = width == 1 ? 1 : 2;
  const hsize_t start[2] = {first, 0}, count[2] = {rows, width};
  Handle file_space = checked(H5Dget_space(d.id()), d, "cannot read the dataspace");
  check(H5Sselect_hyperslab(file_space.id(), H5S_SELECT_SET, start, nullptr, count, nullptr), d,
        "cannot select rows");
  Handle memory_space = checked(H5Screate_simple(rank, count, nullptr), d, "cannot create the dataspace");
  const herr_t status =
      write ? H5Dwrite(d.id(), TypeOf<S>::memory(), memory_space.id(), file_space.id(), H5P_DEFAULT, data)
            : H5Dread(d.id(), TypeOf<S>::memory(), memory_space.id(), file_space.id(), H5P_DEFAULT, data);
  check(status, d, write ? "cannot write" : "cannot read");
}

// The element type as stored (Vec3: three doubles), the values per row and the rows of a block.
template <class T>
struct Blocks {
  static constexpr bool vec3 = std::is_same_v<T, Vec3>;
  using Scalar = std::conditional_t<vec3, double, T>;
  static constexpr std::size_t width = vec3 ? 3 : 1;
  static constexpr std::size_t rows =
      std::max<std::size_t>(1, Dataset::block_bytes / (width * sizeof(Scalar)));
};

} // namespace

// The rows of one chunk of d as stored (the file's own chunking: older files have larger chunks), or
// `otherwise` for a dataset that is not chunked. A block of whole chunks decompresses each chunk once.
std::size_t stored_chunk_rows(const Dataset& d, std::size_t otherwise) {
  Handle dcpl = checked(H5Dget_create_plist(d.id()), d, "cannot read the creation properties");
  if (H5Pget_layout(dcpl.id()) != H5D_CHUNKED) return otherwise;
  hsize_t chunk[2] = {0, 0};
  if (H5Pget_chunk(dcpl.id(), 2, chunk) < 1 || chunk[0] == 0) return otherwise;
  return static_cast<std::size_t>(chunk[0]);
}

template <class T>
std::size_t Dataset::read_blocks(const std::function<void(std::size_t, const std::vector<T>&)>& each) const {
  using B = Blocks<T>;
  const std::size_t rows = checked_rows<typename B::Scalar>(*this, B::width);
  const std::size_t block_rows = stored_chunk_rows(*this, B::rows);
  std::vector<T> block;
  for (std::size_t first = 0; first < rows; first += block_rows) {
    block.resize(std::min(block_rows, rows - first));
    transfer_rows(*this, B::width, first, block.size(), reinterpret_cast<typename B::Scalar*>(block.data()),
                  false);
    each(first, block);
  }
  return rows;
}

template <class T>
Dataset Group::write_blocks(const std::string& name, std::size_t rows,
                            const std::function<void(std::size_t, std::vector<T>&)>& fill) const {
  using B = Blocks<T>;
  Dataset d = create_dataset<typename B::Scalar>(*this, name, rows, B::width);
  std::vector<T> block;
  for (std::size_t first = 0; first < rows; first += B::rows) {
    block.resize(std::min(B::rows, rows - first));
    fill(first, block);
    transfer_rows(d, B::width, first, block.size(), reinterpret_cast<typename B::Scalar*>(block.data()),
                  true);
  }
  return d;
}

template Dataset
Group::write_blocks<double>(const std::string&, std::size_t,
                            const std::function<void(std::size_t, std::vector<double>&)>&) const;
template Dataset
Group::write_blocks<std::uint8_t>(const std::string&, std::size_t,
                                  const std::function<void(std::size_t, std::vector<std::uint8_t>&)>&) const;
template Dataset Group::write_blocks<Vec3>(const std::string&, std::size_t,
                                           const std::function<void(std::size_t, std::vector<Vec3>&)>&) const;
template std::size_t
Dataset::read_blocks<double>(const std::function<void(std::size_t, const std::vector<double>&)>&) const;
template std::size_t Dataset::read_blocks<std::uint8_t>(
    const std::function<void(std::size_t, const std::vector<std::uint8_t>&)>&) const;
template std::size_t
Dataset::read_blocks<Vec3>(const std::function<void(std::size_t, const std::vector<Vec3>&)>&) const;

Dataset Group::write(const std::string& name, const std::vector<double>& v) const {
  return write_dataset(*this, name, v.data(), v.size(), 1);
}
Dataset Group::write(const std::string& name, const std::vector<std::int64_t>& v) const {
  return write_dataset(*this, name, v.data(), v.size(), 1);
}
Dataset Group::write(const std::string& name, const std::vector<std::uint64_t>& v) const {
  return write_dataset(*this, name, v.data(), v.size(), 1);
}
Dataset Group::write(const std::string& name, const std::vector<std::uint32_t>& v) const {
  return write_dataset(*this, name, v.data(), v.size(), 1);
}
Dataset Group::write(const std::string& name, const std::vector<std::uint16_t>& v) const {
  return write_dataset(*this, name, v.data(), v.size(), 1);
}
Dataset Group::write(const std::string& name, const std::vector<std::uint8_t>& v) const {
  return write_dataset(*this, name, v.data(), v.size(), 1);
}
Dataset Group::write(const std::string& name, const std::vector<Vec3>& v) const {
  return write_dataset(*this, name, reinterpret_cast<const double*>(v.data()), v.size(), 3);
}

// ---- groups and files -------------------------------------------------------------------------------------

Group Group::create_group(const std::string& name, bool track_order) const {
  const std::string object = join(this->object(), name);
  const Handle owner(-1, file(), object);
  Handle gcpl = checked(H5Pcreate(H5P_GROUP_CREATE), owner, "cannot create the group properties");
  if (track_order)
    check(H5Pset_link_creation_order(gcpl.id(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED), owner,
          "cannot track the creation order");
  Group g(H5Gcreate2(id(), name.c_str(), H5P_DEFAULT, gcpl.id(), H5P_DEFAULT), file(), object);
  if (!g.valid()) owner.fail("cannot create the group");
  g.storage_ = storage_;
  return g;
}

bool Group::has_link(const std::string& name) const {
  const htri_t exists = H5Lexists(id(), name.c_str(), H5P_DEFAULT);
  if (exists < 0) fail("cannot look up '" + name + "'");
  return exists > 0;
}

Group Group::open_group(const std::string& name) const {
  const std::string object = join(this->object(), name);
  const Handle owner(-1, file(), object);
  if (!has_link(name)) owner.fail("is missing");
  Group g(H5Gopen2(id(), name.c_str(), H5P_DEFAULT), file(), object);
  if (!g.valid()) owner.fail("cannot open as a group");
  g.storage_ = storage_;
  return g;
}

Dataset Group::open_dataset(const std::string& name) const {
  const std::string object = join(this->object(), name);
  const Handle owner(-1, file(), object);
  if (!has_link(name)) owner.fail("is missing");
  Dataset d(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), file(), object);
  if (!d.valid()) owner.fail("cannot open as a dataset");
  return d;
}

std::vector<std::string> Group::link_names() const {
  Handle self = checked(H5Gopen2(id(), ".", H5P_DEFAULT), *this, "cannot open the group");
  Handle gcpl = checked(H5Gget_create_plist(self.id()), *this, "cannot read the group properties");
  unsigned flags = 0;
  check(H5Pget_link_creation_order(gcpl.id(), &flags), *this, "cannot read the group properties");
  const H5_index_t index = (flags & H5P_CRT_ORDER_INDEXED) != 0 ? H5_INDEX_CRT_ORDER : H5_INDEX_NAME;
  std::vector<std::string> names;
  auto collect = [](hid_t, const char* n, const H5L_info_t*, void* data) -> herr_t {
    static_cast<std::vector<std::string>*>(data)->emplace_back(n);
    return 0;
  };
  hsize_t position = 0;
  check(H5Literate(self.id(), index, H5_ITER_INC, &position, collect, &names), *this,
        "cannot list the members");
  return names;
}

File File::create(const std::filesystem::path& on_disk, const std::string& name, Storage storage) {
  ensure_initialised();
  const Handle owner(-1, name, "/");
  Handle fapl = checked(H5Pcreate(H5P_FILE_ACCESS), owner, "cannot create the file access properties");
  // Written to `on_disk` as it is built (HDF5's default sec2 driver: pwrite), never held whole in memory.
  check(H5Pset_fapl_sec2(fapl.id()), owner, "cannot select the POSIX file driver");
  // v1.8+ object headers and superblock carry checksums (corrupted metadata is detected); still readable
  // by HDF5 1.10. SEMI: closing fails (instead of silently staying open) while objects are open.
  check(H5Pset_libver_bounds(fapl.id(), H5F_LIBVER_V18, H5F_LIBVER_V110), owner,
        "cannot set the format version");
  check(H5Pset_fclose_degree(fapl.id(), H5F_CLOSE_SEMI), owner, "cannot set the close degree");
  // No chunk cache here either (see open_hdf5): every write is of whole chunks (Group::write, write_blocks in
  // chunk-sized blocks), each chunk written once, so a cached chunk only waits beside the next one for the
  // flush (1 MiB at a checkpoint's peak: bench/RESULTS.md, "A restored list's room").
  check(H5Pset_cache(fapl.id(), 0, 0, 0, 1.0), owner, "cannot turn the chunk cache off");
  Handle fcpl = checked(H5Pcreate(H5P_FILE_CREATE), owner, "cannot create the file creation properties");
  check(H5Pset_userblock(fcpl.id(), seal::block_size), owner, "cannot reserve the user block for the seal");
  const hid_t id = H5Fcreate(on_disk.c_str(), H5F_ACC_TRUNC, fcpl.id(), fapl.id());
  if (id < 0) owner.fail("cannot create " + on_disk.string());
  File f(id, name, "/");
  f.storage_ = storage;
  return f;
}

namespace {

File open_hdf5(const std::filesystem::path& path) {
  const Handle owner(-1, path.string(), "/");
  const htri_t is_hdf5 = H5Fis_hdf5(path.c_str());
  if (is_hdf5 == 0) owner.fail("not an HDF5 file");
  if (is_hdf5 < 0) owner.fail("cannot read the file");
  // No chunk cache (HDF5's default: 1 MiB per open dataset): every read here is of whole chunks, each
  // read once (Dataset::read, read_blocks in chunk-sized blocks), so a cached chunk is never read again;
  // without it a decompressed chunk is freed once copied out instead of staying beside the next one (a
  // state file's read peaks ~0.8 MB lower: bench/RESULTS.md "Memory at peak"). File::create turns it off for
  // writing too.
  Handle fapl = checked(H5Pcreate(H5P_FILE_ACCESS), owner, "cannot create the file access properties");
  check(H5Pset_cache(fapl.id(), 0, 0, 0, 1.0), owner, "cannot turn the chunk cache off");
  const hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl.id());
  if (id < 0) owner.fail("cannot open the HDF5 file (truncated or corrupt?)");
  return File(id, path.string(), "/");
}

} // namespace

seal::Verdict seal_verdict(const std::filesystem::path& path) {
  const Handle owner(-1, path.string(), "/");
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) owner.fail("no such file");
  try {
    return seal::check(path);
  } catch (const std::runtime_error& e) {
    throw Error(e.what());
  }
}

File File::open(const std::filesystem::path& path) {
  ensure_initialised();
  const seal::Verdict v = seal_verdict(path);
  // The file could be replaced between the check and H5Fopen; dosator's writers replace files by rename
  // only, so a reader sees the checked file or a complete sealed one.
  if (v.state != seal::State::sealed) throw Error(path.string() + ": " + v.reason);
  return open_hdf5(path);
}

File File::open_unsealed(const std::filesystem::path& path) {
  ensure_initialised();
  const seal::Verdict v = seal_verdict(path);
  if (v.state != seal::State::unsealed)
    throw Error(path.string() + ": " + (v.state == seal::State::sealed ? "already sealed" : v.reason));
  return open_hdf5(path);
}

// ---- reading and copying everything (dosator seal) --------------------------------------------------------

namespace {

// The elements of an attribute or dataset as raw bytes of their own type: reading them runs HDF5's
// checksums and filters; variable-length data is given back to the library after.
class RawValues {
public:
  RawValues(const Handle& owner, hid_t type, hid_t space, std::uint64_t byte_limit)
      : type_(type), space_(space) {
    const hssize_t points = H5Sget_simple_extent_npoints(space);
    const std::size_t size = H5Tget_size(type);
    if (points < 0 || size == 0) owner.fail("cannot read the dataspace or type");
    const auto n = static_cast<std::uint64_t>(points);
    if (n > byte_limit / size)
      owner.fail("declares " + std::to_string(n) + " elements, more than the file can hold");
    bytes_.resize(n * size);
    variable_ = H5Tdetect_class(type, H5T_VLEN) > 0 || H5Tis_variable_str(type) > 0;
  }
  ~RawValues() {
    if (variable_ && read_) H5Dvlen_reclaim(type_, space_, H5P_DEFAULT, bytes_.data());
  }
  RawValues(const RawValues&) = delete;
  RawValues& operator=(const RawValues&) = delete;
  void* data() { return bytes_.data(); }
  void mark_read() { read_ = true; }

private:
  hid_t type_, space_;
  std::vector<unsigned char> bytes_;
  bool variable_ = false, read_ = false;
};

// Deflate expands at most 1032:1 (zlib's technical details); a dataset that claims more data than that
// times the file size is damaged, and is refused before a huge allocation.
std::uint64_t data_limit(const File& f) {
  hsize_t size = 0;
  if (H5Fget_filesize(f.id(), &size) < 0) f.fail("cannot read the file size");
  return 1032 * static_cast<std::uint64_t>(size) + (std::uint64_t{1} << 20);
}

void read_attributes(const Handle& object, std::uint64_t limit) {
  H5O_info_t info;
  check(H5Oget_info2(object.id(), &info, H5O_INFO_NUM_ATTRS), object, "cannot read the object header");
  for (hsize_t k = 0; k < info.num_attrs; ++k) {
    Handle attr =
        checked(H5Aopen_by_idx(object.id(), ".", H5_INDEX_NAME, H5_ITER_INC, k, H5P_DEFAULT, H5P_DEFAULT),
                object, "cannot open attribute " + std::to_string(k));
    Handle type = checked(H5Aget_type(attr.id()), object, "cannot read the type of an attribute");
    Handle space = checked(H5Aget_space(attr.id()), object, "cannot read the dataspace of an attribute");
    RawValues values(object, type.id(), space.id(), limit);
    check(H5Aread(attr.id(), type.id(), values.data()), object, "cannot read an attribute");
    values.mark_read();
  }
}

void read_dataset_raw(const Handle& d, std::uint64_t limit) {
  Handle type = checked(H5Dget_type(d.id()), d, "cannot read the type");
  Handle space = checked(H5Dget_space(d.id()), d, "cannot read the dataspace");
  RawValues values(d, type.id(), space.id(), limit);
  check(H5Dread(d.id(), type.id(), H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), d, "cannot read");
  values.mark_read();
}

struct Visit {
  const File* file;
  std::uint64_t limit;
  std::string error;
};

herr_t read_visited(hid_t root, const char* name, const H5O_info_t* info, void* data) {
  auto* v = static_cast<Visit*>(data);
  try {
    const std::string object = std::string(name) == "." ? "/" : "/" + std::string(name);
    Handle o(H5Oopen(root, name, H5P_DEFAULT), v->file->file(), object);
    if (!o.valid()) o.fail("cannot open");
    if (info->type == H5O_TYPE_DATASET) read_dataset_raw(o, v->limit);
    read_attributes(o, v->limit);
    o.close();
  } catch (const Error& e) {
    v->error = e.what();
    return -1;
  }
  return 0;
}

} // namespace

void read_every_object(const File& f) {
  Visit v{&f, data_limit(f), {}};
  const herr_t status = H5Ovisit2(f.id(), H5_INDEX_NAME, H5_ITER_INC, read_visited, &v, H5O_INFO_BASIC);
  if (!v.error.empty()) throw Error(v.error);
  if (status < 0) f.fail("cannot visit the objects of the file");
}

void copy_contents(const File& from, const File& to) {
  std::vector<std::string> names;
  auto collect = [](hid_t, const char* n, const H5L_info_t* info, void* data) -> herr_t {
    if (info->type != H5L_TYPE_HARD) return -1; // soft and external links are not copied
    static_cast<std::vector<std::string>*>(data)->emplace_back(n);
    return 0;
  };
  hsize_t position = 0;
  check(H5Literate(from.id(), H5_INDEX_NAME, H5_ITER_INC, &position, collect, &names), from,
        "cannot list the members (only hard links can be sealed)");
  for (const std::string& name : names)
    check(H5Ocopy(from.id(), name.c_str(), to.id(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT), from,
          "cannot copy /" + name);
  const std::uint64_t limit = data_limit(from);
  for (const std::string& name : from.attribute_names()) {
    Handle attr =
        checked(H5Aopen(from.id(), name.c_str(), H5P_DEFAULT), from, "cannot open attribute '" + name + "'");
    Handle type = checked(H5Aget_type(attr.id()), from, "cannot read the type of attribute '" + name + "'");
    Handle space =
        checked(H5Aget_space(attr.id()), from, "cannot read the dataspace of attribute '" + name + "'");
    RawValues values(from, type.id(), space.id(), limit);
    check(H5Aread(attr.id(), type.id(), values.data()), from, "cannot read attribute '" + name + "'");
    values.mark_read();
    Handle copy = checked(H5Acreate2(to.id(), name.c_str(), type.id(), space.id(), H5P_DEFAULT, H5P_DEFAULT),
                          to, "cannot create attribute '" + name + "'");
    check(H5Awrite(copy.id(), type.id(), values.data()), to, "cannot write attribute '" + name + "'");
    copy.close();
  }
}

} // namespace h5

// ---- atomic writing ---------------------------------------------------------------------------------------

namespace {

// Creates (or truncates) `tmp` with open(2), so that a folder that is missing or not writable is reported
// as the system reports it ("<path>: cannot write <tmp>: Permission denied") before HDF5 opens it.
void create_empty(const std::filesystem::path& tmp, const std::filesystem::path& path) {
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0 || ::close(fd) != 0)
    throw std::runtime_error(path.string() + ": cannot write " + tmp.string() + ": " + std::strerror(errno));
}

} // namespace

void write_hdf5_atomically(const std::filesystem::path& path, const std::function<void(h5::File&)>& write,
                           h5::Storage storage) {
  replace_file_atomically(path, [&](const std::filesystem::path& tmp) {
    create_empty(tmp, path);
    {
      h5::File f = h5::File::create(tmp, path.string(), storage);
      write(f);
      f.close();
    }
    seal::seal_file(tmp, path.string());
  });
}

bool seal_hdf5_file(const std::filesystem::path& path) {
  try {
    if (h5::seal_verdict(path).state == seal::State::sealed) {
      h5::read_every_object(h5::File::open(path));
      return false;
    }
    h5::read_every_object(h5::File::open_unsealed(path));
    write_hdf5_atomically(path, [&](h5::File& f) {
      h5::File source = h5::File::open_unsealed(path);
      h5::copy_contents(source, f);
      source.close();
    });
    h5::read_every_object(h5::File::open(path));
  } catch (const h5::Error& e) {
    throw InputError(e.what());
  }
  return true;
}

} // namespace dosator
