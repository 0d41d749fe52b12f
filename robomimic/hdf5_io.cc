#include "robomimic/hdf5_io.h"

#include <algorithm>
#include <filesystem>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "base/input_error.h"

namespace ltldmp::robomimic::internal {
namespace {

std::recursive_mutex& Hdf5Mutex() {
  static std::recursive_mutex mutex;
  return mutex;
}

herr_t KeepFirstMessage(unsigned /*n*/, const H5E_error2_t* entry, void* data) {
  auto* message = static_cast<std::string*>(data);
  if (message->empty() && entry->desc != nullptr) *message = entry->desc;
  return 0;
}

std::vector<hsize_t> Dims(const std::vector<std::size_t>& shape) {
  return std::vector<hsize_t>(shape.begin(), shape.end());
}

std::size_t Count(const std::vector<std::size_t>& shape) {
  std::size_t count = 1;
  for (std::size_t n : shape) count *= n;
  return count;
}

Handle StringType(std::size_t size) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.get(), size);
  return type;
}

// A string type to read `file_type`'s strings into: HDF5 converts between ASCII and UTF-8
// strings not at all, so the memory type takes the file's character set, and (fixed length) its
// padding, since converting null-padded to null-terminated strings of the same size would cut
// the last character.
Handle StringTypeFor(hid_t file_type, std::size_t size) {
  Handle type = StringType(size);
  H5Tset_cset(type.get(), H5Tget_cset(file_type));
  if (size != H5T_VARIABLE) H5Tset_strpad(type.get(), H5Tget_strpad(file_type));
  return type;
}

}  // namespace

Session::Session() : lock_(Hdf5Mutex()) {
  H5Eget_auto2(H5E_DEFAULT, &saved_function_, &saved_data_);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

Session::~Session() {
  H5Eclear2(H5E_DEFAULT);
  H5Eset_auto2(H5E_DEFAULT, saved_function_, saved_data_);
}

std::string TakeHdf5Error() {
  std::string message;
  // Upward: the entry where the error was detected comes first, the API call last.
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, KeepFirstMessage, &message);
  H5Eclear2(H5E_DEFAULT);
  return message;
}

Handle& Handle::operator=(Handle&& other) noexcept {
  if (this != &other) {
    Reset();
    id_ = std::exchange(other.id_, -1);
    close_ = other.close_;
  }
  return *this;
}

void Handle::Reset() {
  if (id_ >= 0 && close_ != nullptr) close_(id_);
  id_ = -1;
}

// --- Writer ----------------------------------------------------------------------------------

Writer::Writer(std::string path) : path_(std::move(path)) {
  file_ = Handle(H5Fcreate(path_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
  if (!file_.valid()) Fail("cannot create the file", "");
}

void Writer::Close() {
  if (!file_.valid()) return;
  const hid_t id = file_.Release();  // not closed again if the close fails
  if (H5Fclose(id) < 0) Fail("cannot close (flush) the file", "");
}

void Writer::Fail(const std::string& what, const std::string& where) const {
  const std::string reason = TakeHdf5Error();
  throw std::runtime_error(path_ + (where.empty() ? "" : ": " + where) + ": " + what +
                           (reason.empty() ? "" : " (HDF5: " + reason + ")"));
}

Handle Writer::CreateGroup(hid_t parent, const std::string& name, const std::string& where) {
  Handle group(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  if (!group.valid()) Fail("cannot create the group", where);
  return group;
}

void Writer::WriteArray(hid_t parent, const std::string& name,
                        const std::vector<std::size_t>& shape, hid_t file_type, hid_t memory_type,
                        const void* values, const std::string& where) {
  const std::vector<hsize_t> dims = Dims(shape);
  Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose);
  if (!space.valid()) Fail("cannot make the dataspace", where);
  Handle dataset(H5Dcreate2(parent, name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT,
                            H5P_DEFAULT),
                 H5Dclose);
  if (!dataset.valid()) Fail("cannot create the dataset", where);
  // HDF5 reads nothing for an empty dataset, but wants a buffer all the same.
  static const double kNothing = 0;
  if (H5Dwrite(dataset.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT,
               Count(shape) == 0 ? &kNothing : values) < 0) {
    Fail("cannot write the dataset", where);
  }
}

void Writer::WriteDoubles(hid_t parent, const std::string& name,
                          const std::vector<std::size_t>& shape, const double* values,
                          const std::string& where) {
  WriteArray(parent, name, shape, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, values, where);
}

void Writer::WriteInt64s(hid_t parent, const std::string& name,
                         const std::vector<std::size_t>& shape, const std::int64_t* values,
                         const std::string& where) {
  WriteArray(parent, name, shape, H5T_STD_I64LE, H5T_NATIVE_INT64, values, where);
}

void Writer::WriteBytes(hid_t parent, const std::string& name,
                        const std::vector<std::size_t>& shape, const std::uint8_t* values,
                        const std::string& where) {
  WriteArray(parent, name, shape, H5T_STD_U8LE, H5T_NATIVE_UINT8, values, where);
}

void Writer::WriteStrings(hid_t parent, const std::string& name,
                          const std::vector<std::string>& values, const std::string& where) {
  std::size_t width = 1;  // HDF5 has no zero-length fixed strings
  for (const std::string& value : values) width = std::max(width, value.size());
  Handle type = StringType(width);
  H5Tset_strpad(type.get(), H5T_STR_NULLPAD);
  std::string buffer(values.size() * width, '\0');
  for (std::size_t i = 0; i < values.size(); ++i)
    buffer.replace(i * width, values[i].size(), values[i]);
  WriteArray(parent, name, {values.size()}, type.get(), type.get(), buffer.data(), where);
}

void Writer::WriteInt64Attribute(hid_t object, const std::string& name, std::int64_t value,
                                 const std::string& where) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle attribute(
      H5Acreate2(object, name.c_str(), H5T_STD_I64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT),
      H5Aclose);
  if (!attribute.valid() || H5Awrite(attribute.get(), H5T_NATIVE_INT64, &value) < 0) {
    Fail("cannot write the attribute " + name, where);
  }
}

void Writer::WriteStringAttribute(hid_t object, const std::string& name, const std::string& value,
                                  const std::string& where) {
  Handle type = StringType(H5T_VARIABLE);
  H5Tset_cset(type.get(), H5T_CSET_UTF8);
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle attribute(
      H5Acreate2(object, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
      H5Aclose);
  const char* text = value.c_str();
  if (!attribute.valid() || H5Awrite(attribute.get(), type.get(), &text) < 0) {
    Fail("cannot write the attribute " + name, where);
  }
}

// --- Reader ----------------------------------------------------------------------------------

Reader::Reader(std::string path) : path_(std::move(path)) {
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(path_, error);
  if (!std::filesystem::exists(status)) throw base::InputError(path_ + ": no such file");
  if (std::filesystem::is_directory(status)) {
    throw base::InputError(path_ + ": is a folder, expected an HDF5 file");
  }
  if (H5Fis_hdf5(path_.c_str()) <= 0) {
    TakeHdf5Error();
    throw base::InputError(path_ + ": not an HDF5 file (no HDF5 signature)");
  }
  file_ = Handle(H5Fopen(path_.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!file_.valid()) {
    const std::string reason = TakeHdf5Error();
    throw base::InputError(path_ + ": cannot open the HDF5 file" +
                           (reason.empty() ? "" : " (HDF5: " + reason + ")"));
  }
}

void Reader::Fail(const std::string& where, const std::string& what) const {
  TakeHdf5Error();
  throw base::InputError(path_ + ": " + (where.empty() ? "" : where + ": ") + what);
}

bool Reader::Has(hid_t parent, const std::string& name) const {
  const htri_t exists = H5Lexists(parent, name.c_str(), H5P_DEFAULT);
  TakeHdf5Error();
  return exists > 0;
}

bool Reader::IsGroup(hid_t parent, const std::string& name) const {
  Handle object(H5Oopen(parent, name.c_str(), H5P_DEFAULT), H5Oclose);
  const bool group = object.valid() && H5Iget_type(object.get()) == H5I_GROUP;
  TakeHdf5Error();
  return group;
}

Handle Reader::OpenGroup(hid_t parent, const std::string& name, const std::string& where) const {
  if (!Has(parent, name)) Fail(where, "no such group");
  if (!IsGroup(parent, name)) Fail(where, "expected a group, found a dataset or another object");
  Handle group(H5Gopen2(parent, name.c_str(), H5P_DEFAULT), H5Gclose);
  if (!group.valid()) Fail(where, "cannot open the group");
  return group;
}

std::vector<std::string> Reader::Members(hid_t group, const std::string& where) const {
  H5G_info_t info;
  if (H5Gget_info(group, &info) < 0) Fail(where, "cannot list the group");
  std::vector<std::string> names;
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    const ssize_t size =
        H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    if (size < 0) Fail(where, "cannot list the group");
    std::string name(static_cast<std::size_t>(size) + 1, '\0');
    H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(), name.size(),
                       H5P_DEFAULT);
    name.resize(static_cast<std::size_t>(size));
    names.push_back(std::move(name));
  }
  return names;
}

Handle Reader::OpenDataset(hid_t parent, const std::string& name, const std::string& where) const {
  if (!Has(parent, name)) Fail(where, "no such dataset");
  Handle object(H5Oopen(parent, name.c_str(), H5P_DEFAULT), H5Oclose);
  if (!object.valid() || H5Iget_type(object.get()) != H5I_DATASET) {
    Fail(where, "expected a dataset, found a group or another object");
  }
  Handle dataset(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!dataset.valid()) Fail(where, "cannot open the dataset");
  return dataset;
}

DatasetInfo Reader::Info(hid_t dataset, const std::string& where) const {
  DatasetInfo info;
  Handle space(H5Dget_space(dataset), H5Sclose);
  const int rank = space.valid() ? H5Sget_simple_extent_ndims(space.get()) : -1;
  if (rank < 0) Fail(where, "cannot read the dataset's shape");
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  info.shape.assign(dims.begin(), dims.end());

  Handle type(H5Dget_type(dataset), H5Tclose);
  const std::size_t bits = 8 * H5Tget_size(type.get());
  switch (H5Tget_class(type.get())) {
    case H5T_FLOAT:
      info.kind = DatasetInfo::Kind::kFloat;
      info.type_text = "float" + std::to_string(bits);
      break;
    case H5T_INTEGER: {
      const bool is_unsigned = H5Tget_sign(type.get()) == H5T_SGN_NONE;
      info.kind =
          is_unsigned && bits == 8 ? DatasetInfo::Kind::kUnsigned8 : DatasetInfo::Kind::kInteger;
      info.type_text = (is_unsigned ? "uint" : "int") + std::to_string(bits);
      break;
    }
    case H5T_ENUM:
      // h5py stores numpy's bool as an enum {FALSE = 0, TRUE = 1} of int8.
      if (H5Tget_nmembers(type.get()) == 2 && bits == 8) {
        info.kind = DatasetInfo::Kind::kBoolean;
        info.type_text = "bool";
      } else {
        info.type_text = "enum";
      }
      break;
    case H5T_STRING:
      info.kind = DatasetInfo::Kind::kString;
      info.type_text = "string";
      break;
    default:
      info.type_text = "a compound, opaque or reference type";
      break;
  }
  return info;
}

std::vector<double> Reader::ReadDoubles(hid_t dataset, std::size_t count,
                                        const std::string& where) const {
  std::vector<double> values(std::max<std::size_t>(count, 1));
  if (H5Dread(dataset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0) {
    Fail(where, "cannot read the values as float64 (HDF5: " + TakeHdf5Error() + ")");
  }
  values.resize(count);
  return values;
}

std::vector<std::int64_t> Reader::ReadInt64s(hid_t dataset, std::size_t count,
                                             const std::string& where) const {
  std::vector<std::int64_t> values(std::max<std::size_t>(count, 1));
  if (H5Dread(dataset, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0) {
    Fail(where, "cannot read the values as int64 (HDF5: " + TakeHdf5Error() + ")");
  }
  values.resize(count);
  return values;
}

std::vector<std::uint8_t> Reader::ReadBytes(hid_t dataset, std::size_t count,
                                            const std::string& where) const {
  std::vector<std::uint8_t> values(std::max<std::size_t>(count, 1));
  if (H5Dread(dataset, H5T_NATIVE_UINT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0) {
    Fail(where, "cannot read the values as uint8 (HDF5: " + TakeHdf5Error() + ")");
  }
  values.resize(count);
  return values;
}

std::vector<std::int64_t> Reader::ReadBooleans(hid_t dataset, std::size_t count,
                                               const std::string& where) const {
  Handle file_type(H5Dget_type(dataset), H5Tclose);
  Handle memory_type(H5Tget_native_type(file_type.get(), H5T_DIR_DEFAULT), H5Tclose);
  std::vector<std::int8_t> raw(std::max<std::size_t>(count, 1));
  if (!memory_type.valid() ||
      H5Dread(dataset, memory_type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, raw.data()) < 0) {
    Fail(where, "cannot read the booleans (HDF5: " + TakeHdf5Error() + ")");
  }
  return std::vector<std::int64_t>(raw.begin(), raw.begin() + static_cast<std::ptrdiff_t>(count));
}

std::vector<std::string> Reader::ReadStrings(hid_t dataset, const std::string& where) const {
  const DatasetInfo info = Info(dataset, where);
  if (info.kind != DatasetInfo::Kind::kString || info.shape.size() != 1) {
    Fail(where, "expected a 1-D dataset of strings, got " + info.type_text + " of " +
                    std::to_string(info.shape.size()) + " dimensions");
  }
  const std::size_t count = info.shape[0];
  std::vector<std::string> values;
  Handle file_type(H5Dget_type(dataset), H5Tclose);
  if (H5Tis_variable_str(file_type.get()) > 0) {
    Handle memory_type = StringTypeFor(file_type.get(), H5T_VARIABLE);
    std::vector<char*> pointers(std::max<std::size_t>(count, 1), nullptr);
    if (H5Dread(dataset, memory_type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, pointers.data()) < 0) {
      Fail(where, "cannot read the strings");
    }
    for (std::size_t i = 0; i < count; ++i) {
      values.emplace_back(pointers[i] != nullptr ? pointers[i] : "");
      H5free_memory(pointers[i]);
    }
    return values;
  }
  const std::size_t width = H5Tget_size(file_type.get());
  Handle memory_type = StringTypeFor(file_type.get(), width);
  std::string buffer(std::max<std::size_t>(count * width, 1), '\0');
  if (H5Dread(dataset, memory_type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer.data()) < 0) {
    Fail(where, "cannot read the strings");
  }
  const bool space_padded = H5Tget_strpad(file_type.get()) == H5T_STR_SPACEPAD;
  for (std::size_t i = 0; i < count; ++i) {
    std::string value = buffer.substr(i * width, width);
    value.resize(std::min(value.size(), value.find('\0')));
    if (space_padded) value.erase(value.find_last_not_of(' ') + 1);
    values.push_back(std::move(value));
  }
  return values;
}

std::vector<std::string> Reader::AttributeNames(hid_t object, const std::string& where) const {
  std::vector<std::string> names;
  auto collect = [](hid_t, const char* name, const H5A_info_t*, void* data) -> herr_t {
    static_cast<std::vector<std::string>*>(data)->emplace_back(name);
    return 0;
  };
  if (H5Aiterate2(object, H5_INDEX_NAME, H5_ITER_INC, nullptr, collect, &names) < 0) {
    Fail(where, "cannot list the attributes");
  }
  return names;
}

bool Reader::IsIntegerAttribute(hid_t object, const std::string& name) const {
  Handle attribute(H5Aopen(object, name.c_str(), H5P_DEFAULT), H5Aclose);
  if (!attribute.valid()) return false;
  Handle type(H5Aget_type(attribute.get()), H5Tclose);
  Handle space(H5Aget_space(attribute.get()), H5Sclose);
  const bool integer =
      H5Tget_class(type.get()) == H5T_INTEGER && H5Sget_simple_extent_npoints(space.get()) == 1;
  TakeHdf5Error();
  return integer;
}

std::optional<std::int64_t> Reader::IntegerAttribute(hid_t object, const std::string& name,
                                                     const std::string& where) const {
  if (H5Aexists(object, name.c_str()) <= 0) {
    TakeHdf5Error();
    return std::nullopt;
  }
  if (!IsIntegerAttribute(object, name)) {
    Fail(where, "attribute " + name + ": expected an integer");
  }
  Handle attribute(H5Aopen(object, name.c_str(), H5P_DEFAULT), H5Aclose);
  std::int64_t value = 0;
  if (H5Aread(attribute.get(), H5T_NATIVE_INT64, &value) < 0) {
    Fail(where, "attribute " + name + ": cannot read it as an int64");
  }
  return value;
}

std::optional<std::string> Reader::StringAttribute(hid_t object, const std::string& name,
                                                   const std::string& where) const {
  if (H5Aexists(object, name.c_str()) <= 0) {
    TakeHdf5Error();
    return std::nullopt;
  }
  Handle attribute(H5Aopen(object, name.c_str(), H5P_DEFAULT), H5Aclose);
  Handle type(H5Aget_type(attribute.get()), H5Tclose);
  Handle space(H5Aget_space(attribute.get()), H5Sclose);
  if (H5Tget_class(type.get()) != H5T_STRING || H5Sget_simple_extent_npoints(space.get()) != 1) {
    Fail(where, "attribute " + name + ": expected a string");
  }
  if (H5Tis_variable_str(type.get()) > 0) {
    Handle memory_type = StringTypeFor(type.get(), H5T_VARIABLE);
    char* text = nullptr;
    if (H5Aread(attribute.get(), memory_type.get(), &text) < 0) {
      Fail(where, "attribute " + name + ": cannot read the string");
    }
    std::string value = text != nullptr ? text : "";
    H5free_memory(text);
    return value;
  }
  const std::size_t width = H5Tget_size(type.get());
  Handle memory_type = StringTypeFor(type.get(), width);
  std::string value(width, '\0');
  if (H5Aread(attribute.get(), memory_type.get(), value.data()) < 0) {
    Fail(where, "attribute " + name + ": cannot read the string");
  }
  value.resize(std::min(value.size(), value.find('\0')));
  return value;
}

}  // namespace ltldmp::robomimic::internal
