#pragma once
// The few HDF5 C API calls dataset.cc needs, with handles that close themselves and errors that
// name the file and the object: writing float64, int64 and uint8 arrays, integer and string
// attributes, fixed-length string lists; reading them back with HDF5's own type conversion.
// The C API rather than the C++ one: it is the part of HDF5 every distribution ships and its
// ABI is stable; the wrappers here are all of C++ that ltldmp needs around it.
//
// Debian's HDF5 is built without thread safety, and its error printing is process-wide, so every
// call happens inside a Session: a process-wide lock (sweeps write from several threads, and a
// Python session may hold h5py files) that also turns HDF5's printing to stderr off for its
// lifetime and restores the caller's setting afterwards.
//
// Internal to robomimic/; the public interface is dataset.h.

#include <hdf5.h>

#include <cstddef>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace ltldmp::robomimic::internal {

class Session {
 public:
  Session();
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

 private:
  std::unique_lock<std::recursive_mutex> lock_;
  H5E_auto2_t saved_function_ = nullptr;
  void* saved_data_ = nullptr;
};

/// The message of the innermost entry of HDF5's error stack (empty if none); clears the stack.
std::string TakeHdf5Error();

/// An HDF5 identifier closed by its own close function.
class Handle {
 public:
  Handle() = default;
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Handle() { Reset(); }
  Handle(Handle&& other) noexcept : id_(other.id_), close_(other.close_) { other.id_ = -1; }
  Handle& operator=(Handle&& other) noexcept;
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;

  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  void Reset();
  /// Gives up ownership: the caller closes the returned identifier.
  hid_t Release() { return std::exchange(id_, -1); }

 private:
  hid_t id_ = -1;
  herr_t (*close_)(hid_t) = nullptr;
};

/// Writes into an open file; every failure is a std::runtime_error naming the file, the object
/// and HDF5's reason (a full disk, a file system without the needed locks).
class Writer {
 public:
  /// Creates (truncates) `path`.
  explicit Writer(std::string path);
  /// Closes the file; throws if HDF5 cannot flush it.
  void Close();

  Handle CreateGroup(hid_t parent, const std::string& name, const std::string& where);
  void WriteDoubles(hid_t parent, const std::string& name, const std::vector<std::size_t>& shape,
                    const double* values, const std::string& where);
  void WriteInt64s(hid_t parent, const std::string& name, const std::vector<std::size_t>& shape,
                   const std::int64_t* values, const std::string& where);
  void WriteBytes(hid_t parent, const std::string& name, const std::vector<std::size_t>& shape,
                  const std::uint8_t* values, const std::string& where);
  /// A 1-D dataset of fixed-length, null-padded byte strings (numpy's "S" dtype, as robomimic
  /// writes its masks).
  void WriteStrings(hid_t parent, const std::string& name, const std::vector<std::string>& values,
                    const std::string& where);
  void WriteInt64Attribute(hid_t object, const std::string& name, std::int64_t value,
                           const std::string& where);
  /// A variable-length UTF-8 string attribute (what h5py writes for a Python str).
  void WriteStringAttribute(hid_t object, const std::string& name, const std::string& value,
                            const std::string& where);

  hid_t file() const { return file_.get(); }

 private:
  void WriteArray(hid_t parent, const std::string& name, const std::vector<std::size_t>& shape,
                  hid_t file_type, hid_t memory_type, const void* values, const std::string& where);
  [[noreturn]] void Fail(const std::string& what, const std::string& where) const;

  std::string path_;
  Handle file_;
};

/// A dataset's shape and what kind of numbers it holds.
struct DatasetInfo {
  enum class Kind { kFloat, kInteger, kUnsigned8, kBoolean, kString, kOther };
  std::vector<std::size_t> shape;
  Kind kind = Kind::kOther;
  std::string type_text;  // for messages: "float32", "int64", "uint8", "bool", "string", ...
};

/// Reads from an open file; every failure is a base::InputError naming the file and the object.
class Reader {
 public:
  /// Opens `path` read-only. InputError for a missing file, a folder or a file that is not HDF5.
  explicit Reader(std::string path);

  const std::string& path() const { return path_; }
  hid_t file() const { return file_.get(); }

  /// Whether `parent` has a link `name` (one level, no '/').
  bool Has(hid_t parent, const std::string& name) const;
  /// Opens the group `name` of `parent`; InputError if there is none or it is not a group.
  Handle OpenGroup(hid_t parent, const std::string& name, const std::string& where) const;
  /// The names of the links of a group, in HDF5's name order.
  std::vector<std::string> Members(hid_t group, const std::string& where) const;
  /// Whether `name` in `parent` is a group (false for a dataset or anything else).
  bool IsGroup(hid_t parent, const std::string& name) const;

  Handle OpenDataset(hid_t parent, const std::string& name, const std::string& where) const;
  DatasetInfo Info(hid_t dataset, const std::string& where) const;
  /// All values converted to float64 / int64 / uint8 / bool (as 0 and 1), row-major.
  std::vector<double> ReadDoubles(hid_t dataset, std::size_t count, const std::string& where) const;
  std::vector<std::int64_t> ReadInt64s(hid_t dataset, std::size_t count,
                                       const std::string& where) const;
  std::vector<std::uint8_t> ReadBytes(hid_t dataset, std::size_t count,
                                      const std::string& where) const;
  std::vector<std::int64_t> ReadBooleans(hid_t dataset, std::size_t count,
                                         const std::string& where) const;
  /// A 1-D dataset of fixed- or variable-length strings (trailing NULs removed).
  std::vector<std::string> ReadStrings(hid_t dataset, const std::string& where) const;

  /// The attribute `name` of `object` when it exists and is a scalar (or one-element) integer;
  /// nullopt when it does not exist; InputError when it exists but is not such an integer.
  std::optional<std::int64_t> IntegerAttribute(hid_t object, const std::string& name,
                                               const std::string& where) const;
  /// The names of the attributes of `object`.
  std::vector<std::string> AttributeNames(hid_t object, const std::string& where) const;
  /// Whether attribute `name` of `object` is a scalar (or one-element) integer.
  bool IsIntegerAttribute(hid_t object, const std::string& name) const;
  /// A string attribute (fixed- or variable-length); nullopt when it does not exist, InputError
  /// when it is not a string.
  std::optional<std::string> StringAttribute(hid_t object, const std::string& name,
                                             const std::string& where) const;

 private:
  [[noreturn]] void Fail(const std::string& where, const std::string& what) const;

  std::string path_;
  Handle file_;
};

}  // namespace ltldmp::robomimic::internal
