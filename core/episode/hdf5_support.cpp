#include "core/episode/hdf5_support.hpp"

#include <algorithm>
#include <cstring>

namespace seedumi::h5 {

Id& Id::operator=(Id&& other) noexcept {
  if (this != &other) {
    reset();
    id_ = other.id_;
    closer_ = other.closer_;
    other.id_ = H5I_INVALID_HID;
  }
  return *this;
}

bool Id::reset() noexcept {
  bool ok = true;
  if (id_ >= 0 && closer_ != nullptr) ok = closer_(id_) >= 0;
  id_ = H5I_INVALID_HID;
  return ok;
}

void silence_error_printing() {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

namespace {
herr_t innermost(unsigned n, const H5E_error2_t* error, void* data) {
  auto* out = static_cast<std::string*>(data);
  // Walking upward, entry 0 is where the error was first detected: the most specific text.
  if (n == 0 && error->desc != nullptr) *out = error->desc;
  return 0;
}
}  // namespace

std::string take_error_description() {
  std::string description;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, innermost, &description);
  H5Eclear2(H5E_DEFAULT);
  // HDF5 embeds ctime() output, which ends in a newline; keep messages on one line.
  std::replace(description.begin(), description.end(), '\n', ' ');
  if (description.empty()) description = "no HDF5 error description";
  return description;
}

hid_t check(hid_t id, std::string_view what) {
  if (id < 0) throw Failure(std::string(what) + ": " + take_error_description());
  return id;
}

void check_status(herr_t status, std::string_view what) {
  if (status < 0) throw Failure(std::string(what) + ": " + take_error_description());
}

void close_checked(Id& id, std::string_view what) {
  check_status(id.reset() ? 0 : -1, what);
}

Id make_file(hid_t id, std::string_view what) {
  return Id(check(id, what), H5Fclose);
}
Id make_group(hid_t id, std::string_view what) {
  return Id(check(id, what), H5Gclose);
}
Id make_dataset(hid_t id, std::string_view what) {
  return Id(check(id, what), H5Dclose);
}
Id make_space(hid_t id, std::string_view what) {
  return Id(check(id, what), H5Sclose);
}
Id make_type(hid_t id, std::string_view what) {
  return Id(check(id, what), H5Tclose);
}
Id make_plist(hid_t id, std::string_view what) {
  return Id(check(id, what), H5Pclose);
}
Id make_attr(hid_t id, std::string_view what) {
  return Id(check(id, what), H5Aclose);
}

Id string_type(std::size_t bytes) {
  Id type = make_type(H5Tcopy(H5T_C_S1), "copy string type");
  check_status(H5Tset_size(type.get(), std::max<std::size_t>(bytes, 1)), "set string size");
  check_status(H5Tset_strpad(type.get(), H5T_STR_NULLPAD), "set string padding");
  check_status(H5Tset_cset(type.get(), H5T_CSET_UTF8), "set string character set");
  return type;
}

namespace {
Id copy_type(hid_t predefined) {
  return make_type(H5Tcopy(predefined), "copy datatype");
}
}  // namespace

Id memory_type(ColumnType type) {
  switch (type) {
    case ColumnType::Int64:
      return copy_type(H5T_NATIVE_INT64);
    case ColumnType::Int32:
      return copy_type(H5T_NATIVE_INT32);
    case ColumnType::UInt32:
      return copy_type(H5T_NATIVE_UINT32);
    case ColumnType::Float64:
      return copy_type(H5T_NATIVE_DOUBLE);
    case ColumnType::Text:
      return string_type(element_size(ColumnType::Text));
  }
  throw Failure("unknown column type");
}

Id file_type(ColumnType type) {
  switch (type) {
    case ColumnType::Int64:
      return copy_type(H5T_STD_I64LE);
    case ColumnType::Int32:
      return copy_type(H5T_STD_I32LE);
    case ColumnType::UInt32:
      return copy_type(H5T_STD_U32LE);
    case ColumnType::Float64:
      return copy_type(H5T_IEEE_F64LE);
    case ColumnType::Text:
      return string_type(element_size(ColumnType::Text));
  }
  throw Failure("unknown column type");
}

std::optional<ColumnType> column_type_of(hid_t type) {
  const std::size_t size = H5Tget_size(type);
  switch (H5Tget_class(type)) {
    case H5T_INTEGER: {
      const bool is_signed = H5Tget_sign(type) == H5T_SGN_2;
      if (size == 8 && is_signed) return ColumnType::Int64;
      if (size == 4 && is_signed) return ColumnType::Int32;
      if (size == 4 && !is_signed) return ColumnType::UInt32;
      return std::nullopt;
    }
    case H5T_FLOAT:
      if (size == 8) return ColumnType::Float64;
      return std::nullopt;
    case H5T_STRING:
      if (H5Tis_variable_str(type) <= 0 && size == element_size(ColumnType::Text)) {
        return ColumnType::Text;
      }
      return std::nullopt;
    default:
      return std::nullopt;
  }
}

bool has_attribute(hid_t object, const std::string& name) {
  const htri_t exists = H5Aexists(object, name.c_str());
  check_status(exists < 0 ? -1 : 0, "check attribute '" + name + "'");
  return exists > 0;
}

void delete_attribute_if_present(hid_t object, const std::string& name) {
  if (has_attribute(object, name)) {
    check_status(H5Adelete(object, name.c_str()), "delete attribute '" + name + "'");
  }
}

namespace {
void write_attribute(hid_t object, const std::string& name, hid_t file_type, hid_t space,
                     hid_t memory_type, const void* data) {
  delete_attribute_if_present(object, name);
  const std::string what = "write attribute '" + name + "'";
  Id attr =
      make_attr(H5Acreate2(object, name.c_str(), file_type, space, H5P_DEFAULT, H5P_DEFAULT), what);
  check_status(H5Awrite(attr.get(), memory_type, data), what);
}

Id scalar_space() {
  return make_space(H5Screate(H5S_SCALAR), "create scalar dataspace");
}

template <class T>
void write_scalar(hid_t object, const std::string& name, hid_t file_type, hid_t memory_type,
                  T value) {
  Id space = scalar_space();
  write_attribute(object, name, file_type, space.get(), memory_type, &value);
}
}  // namespace

void write_string(hid_t object, const std::string& name, std::string_view value) {
  std::vector<char> padded(std::max<std::size_t>(value.size(), 1), '\0');
  std::memcpy(padded.data(), value.data(), value.size());
  Id type = string_type(padded.size());
  Id space = scalar_space();
  write_attribute(object, name, type.get(), space.get(), type.get(), padded.data());
}

void write_strings(hid_t object, const std::string& name, const std::vector<std::string>& values) {
  std::size_t width = 1;
  for (const auto& v : values) width = std::max(width, v.size());
  std::vector<char> packed(values.size() * width, '\0');
  for (std::size_t i = 0; i < values.size(); ++i) {
    std::memcpy(packed.data() + i * width, values[i].data(), values[i].size());
  }
  Id type = string_type(width);
  const hsize_t dims[1] = {values.size()};
  Id space = make_space(H5Screate_simple(1, dims, nullptr), "create dataspace");
  write_attribute(object, name, type.get(), space.get(), type.get(), packed.data());
}

void write_int64(hid_t object, const std::string& name, std::int64_t value) {
  write_scalar(object, name, H5T_STD_I64LE, H5T_NATIVE_INT64, value);
}
void write_uint64(hid_t object, const std::string& name, std::uint64_t value) {
  write_scalar(object, name, H5T_STD_U64LE, H5T_NATIVE_UINT64, value);
}
void write_double(hid_t object, const std::string& name, double value) {
  write_scalar(object, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, value);
}

namespace {
// Guards allocations against absurd sizes; our attributes are all small.
constexpr std::size_t kMaxAttributeBytes = 1 << 20;

struct OpenAttribute {
  Id attr;
  Id type;
  hssize_t points = 0;
};

std::optional<OpenAttribute> open_attribute(hid_t object, const std::string& name) {
  if (!has_attribute(object, name)) return std::nullopt;
  const std::string what = "read attribute '" + name + "'";
  OpenAttribute a;
  a.attr = make_attr(H5Aopen(object, name.c_str(), H5P_DEFAULT), what);
  a.type = make_type(H5Aget_type(a.attr.get()), what);
  Id space = make_space(H5Aget_space(a.attr.get()), what);
  a.points = H5Sget_simple_extent_npoints(space.get());
  if (a.points < 0) check_status(-1, what);
  return a;
}

std::string strip_padding(const char* data, std::size_t bytes) {
  std::size_t end = bytes;
  while (end > 0 && data[end - 1] == '\0') --end;
  return std::string(data, end);
}

std::vector<std::string> read_string_values(const OpenAttribute& a, const std::string& name) {
  if (H5Tget_class(a.type.get()) != H5T_STRING) {
    throw Failure("attribute '" + name + "' is not a string");
  }
  const auto count = static_cast<std::size_t>(a.points);
  const std::string what = "read attribute '" + name + "'";
  std::vector<std::string> values;
  if (H5Tis_variable_str(a.type.get()) > 0) {
    // Written by other tools (h5py's default); ours are fixed-length.
    if (count > kMaxAttributeBytes) throw Failure("attribute '" + name + "' is too large");
    // HDF5 converts no character sets: read with the stored one.
    Id mem = make_type(H5Tcopy(H5T_C_S1), what);
    check_status(H5Tset_size(mem.get(), H5T_VARIABLE), what);
    check_status(H5Tset_cset(mem.get(), H5Tget_cset(a.type.get())), what);
    std::vector<char*> pointers(count, nullptr);
    check_status(H5Aread(a.attr.get(), mem.get(), pointers.data()), what);
    for (char* p : pointers) {
      values.emplace_back(p == nullptr ? "" : p);
      H5free_memory(p);
    }
    return values;
  }
  const std::size_t width = H5Tget_size(a.type.get());
  if (width == 0 || width > kMaxAttributeBytes || count > kMaxAttributeBytes / width) {
    throw Failure("attribute '" + name + "' has an implausible size");
  }
  Id mem = make_type(H5Tcopy(a.type.get()), what);  // stored bytes as they are
  std::vector<char> buffer(count * width);
  if (count > 0) check_status(H5Aread(a.attr.get(), mem.get(), buffer.data()), what);
  for (std::size_t i = 0; i < count; ++i)
    values.push_back(strip_padding(&buffer[i * width], width));
  return values;
}

template <class T>
std::optional<T> read_scalar(hid_t object, const std::string& name, hid_t memory_type,
                             bool accept_float) {
  auto a = open_attribute(object, name);
  if (!a) return std::nullopt;
  const H5T_class_t cls = H5Tget_class(a->type.get());
  if (!(cls == H5T_INTEGER || (accept_float && cls == H5T_FLOAT)) || a->points != 1) {
    throw Failure("attribute '" + name + "' is not a numeric scalar");
  }
  T value{};
  check_status(H5Aread(a->attr.get(), memory_type, &value), "read attribute '" + name + "'");
  return value;
}
}  // namespace

std::optional<std::string> read_string(hid_t object, const std::string& name) {
  auto a = open_attribute(object, name);
  if (!a) return std::nullopt;
  auto values = read_string_values(*a, name);
  if (values.size() != 1) throw Failure("attribute '" + name + "' is not a single string");
  return values.front();
}

std::optional<std::vector<std::string>> read_strings(hid_t object, const std::string& name) {
  auto a = open_attribute(object, name);
  if (!a) return std::nullopt;
  return read_string_values(*a, name);
}

std::optional<std::int64_t> read_int64(hid_t object, const std::string& name) {
  return read_scalar<std::int64_t>(object, name, H5T_NATIVE_INT64, false);
}
std::optional<std::uint64_t> read_uint64(hid_t object, const std::string& name) {
  return read_scalar<std::uint64_t>(object, name, H5T_NATIVE_UINT64, false);
}
std::optional<double> read_double(hid_t object, const std::string& name) {
  return read_scalar<double>(object, name, H5T_NATIVE_DOUBLE, true);
}

std::vector<hsize_t> dataset_dims(hid_t dataset) {
  Id space = make_space(H5Dget_space(dataset), "get dataspace");
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0 || rank > H5S_MAX_RANK) check_status(-1, "get dataspace rank");
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  if (rank > 0)
    check_status(H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr), "get dims");
  return dims;
}

void read_rows(hid_t dataset, hid_t memory_type, std::size_t row_begin, std::size_t row_end,
               std::size_t width, void* out) {
  if (row_end <= row_begin) return;
  Id file_space = make_space(H5Dget_space(dataset), "get dataspace");
  const int rank = H5Sget_simple_extent_ndims(file_space.get());
  if (rank != 1 && rank != 2) throw Failure("dataset has rank " + std::to_string(rank));
  const hsize_t start[2] = {row_begin, 0};
  const hsize_t count[2] = {row_end - row_begin, width};
  check_status(
      H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start, nullptr, count, nullptr),
      "select rows");
  // The memory space has the file selection's shape: with another rank HDF5
  // maps every element to its chunk one by one (seconds for a long episode);
  // with the same shape it copies whole chunk rows.
  Id memory_space = make_space(H5Screate_simple(rank, count, nullptr), "create memory dataspace");
  check_status(
      H5Dread(dataset, memory_type, memory_space.get(), file_space.get(), H5P_DEFAULT, out),
      "read rows");
}

}  // namespace seedumi::h5
