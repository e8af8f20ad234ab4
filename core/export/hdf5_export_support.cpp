#include "core/export/hdf5_export_support.hpp"

#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <system_error>

namespace seedumi::h5x {

namespace {
// HDF5's default chunk cache per dataset; a chunk larger than it bypasses the
// cache and a partly written one would be read back and rewritten per row.
constexpr std::size_t kChunkCacheBytes = 1 << 20;
constexpr hsize_t kDefaultChunkRows = 256;
constexpr hsize_t kMaxChunkRows = 4096;
}  // namespace

h5::Id create_file(const std::filesystem::path& file) {
  h5::Id fapl = h5::make_plist(H5Pcreate(H5P_FILE_ACCESS), "create file access list");
  // Some filesystems (network, overlay) refuse flock; do without the lock there.
  h5::check_status(H5Pset_file_locking(fapl.get(), true, true), "set file locking");
  return h5::make_file(H5Fcreate(file.c_str(), H5F_ACC_EXCL, H5P_DEFAULT, fapl.get()),
                       "cannot create the file");
}

h5::Id create_group(hid_t parent, const std::string& name) {
  return h5::make_group(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                        "create group '" + name + "'");
}

bool valid_object_name(const std::string& name) {
  return !name.empty() && name != "." && name.find('/') == std::string::npos;
}

namespace {
h5::Id scalar_space() {
  return h5::make_space(H5Screate(H5S_SCALAR), "create scalar dataspace");
}

void write_attribute(hid_t object, const std::string& name, hid_t type, hid_t space,
                     const void* data) {
  h5::delete_attribute_if_present(object, name);
  const std::string what = "write attribute '" + name + "'";
  h5::Id attr =
      h5::make_attr(H5Acreate2(object, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), what);
  h5::check_status(H5Awrite(attr.get(), type, data), what);
  h5::close_checked(attr, what);
}
}  // namespace

void write_bool(hid_t object, const std::string& name, bool value) {
  const std::string what = "create bool type for '" + name + "'";
  h5::Id type = h5::make_type(H5Tenum_create(H5T_STD_I8LE), what);
  const std::int8_t false_value = 0;
  const std::int8_t true_value = 1;
  h5::check_status(H5Tenum_insert(type.get(), "FALSE", &false_value), what);
  h5::check_status(H5Tenum_insert(type.get(), "TRUE", &true_value), what);
  const std::int8_t stored = value ? true_value : false_value;
  h5::Id space = scalar_space();
  write_attribute(object, name, type.get(), space.get(), &stored);
}

void write_vlen_string(hid_t object, const std::string& name, std::string_view value) {
  const std::string what = "create string type for '" + name + "'";
  h5::Id type = h5::make_type(H5Tcopy(H5T_C_S1), what);
  h5::check_status(H5Tset_size(type.get(), H5T_VARIABLE), what);
  h5::check_status(H5Tset_strpad(type.get(), H5T_STR_NULLTERM), what);
  h5::check_status(H5Tset_cset(type.get(), H5T_CSET_UTF8), what);
  const std::string text(value);  // HDF5 reads a variable-length string up to its NUL
  const char* pointer = text.c_str();
  h5::Id space = scalar_space();
  write_attribute(object, name, type.get(), space.get(), &pointer);
}

void write_byte_strings(hid_t parent, const std::string& name,
                        const std::vector<std::string>& values) {
  const std::string what = "write dataset '" + name + "'";
  std::size_t width = 1;  // numpy gives an empty list dtype 'S1'
  for (const auto& v : values) width = std::max(width, v.size());
  std::vector<char> packed(values.size() * width, '\0');
  for (std::size_t i = 0; i < values.size(); ++i) {
    std::memcpy(packed.data() + i * width, values[i].data(), values[i].size());
  }
  h5::Id type = h5::make_type(H5Tcopy(H5T_C_S1), what);
  h5::check_status(H5Tset_size(type.get(), width), what);
  h5::check_status(H5Tset_strpad(type.get(), H5T_STR_NULLPAD), what);
  h5::check_status(H5Tset_cset(type.get(), H5T_CSET_ASCII), what);
  const hsize_t dims[1] = {values.size()};
  h5::Id space = h5::make_space(H5Screate_simple(1, dims, nullptr), what);
  h5::Id dataset = h5::make_dataset(H5Dcreate2(parent, name.c_str(), type.get(), space.get(),
                                               H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                                    what);
  if (!values.empty()) {
    h5::check_status(
        H5Dwrite(dataset.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, packed.data()), what);
  }
  h5::close_checked(dataset, what);
}

hsize_t chunk_rows_for(std::size_t row_bytes, std::size_t expected_rows) {
  const hsize_t wanted = expected_rows > 0 ? expected_rows : kDefaultChunkRows;
  const hsize_t fitting =
      std::max<hsize_t>(1, kChunkCacheBytes / std::max<std::size_t>(row_bytes, 1));
  return std::clamp<hsize_t>(std::min(wanted, fitting), 1, kMaxChunkRows);
}

GrowingDataset::GrowingDataset(hid_t parent, const std::string& name, Spec spec)
    : spec_(std::move(spec)) {
  const std::string what = "create dataset '" + spec_.path + "'";
  const int rank = static_cast<int>(1 + spec_.row_dims.size());
  if (spec_.chunk.size() != static_cast<std::size_t>(rank)) {
    throw h5::Failure(what + ": chunk rank does not match");
  }
  dims_.assign(1, 0);
  dims_.insert(dims_.end(), spec_.row_dims.begin(), spec_.row_dims.end());
  std::vector<hsize_t> max_dims = dims_;
  max_dims.front() = H5S_UNLIMITED;
  if (spec_.grow_row_dims) std::fill(max_dims.begin() + 1, max_dims.end(), H5S_UNLIMITED);
  h5::Id space = h5::make_space(H5Screate_simple(rank, dims_.data(), max_dims.data()), what);
  h5::Id dcpl = h5::make_plist(H5Pcreate(H5P_DATASET_CREATE), what);
  h5::check_status(H5Pset_chunk(dcpl.get(), rank, spec_.chunk.data()), what);
  if (spec_.zero_fill) {
    const std::uint64_t zero = 0;  // converted to the file type, any width up to 8 bytes
    h5::check_status(H5Pset_fill_value(dcpl.get(), H5T_NATIVE_UINT64, &zero), what);
    h5::check_status(H5Pset_fill_time(dcpl.get(), H5D_FILL_TIME_ALLOC), what);
  } else {
    // Every row inside the extent is written before the file is kept, so no
    // chunk needs pre-filling: HDF5's default zero-fills each new image chunk
    // first (3 % of an ACT export, bench_export).
    h5::check_status(H5Pset_fill_time(dcpl.get(), H5D_FILL_TIME_NEVER), what);
  }
  if (spec_.deflate_level >= 0) {
    h5::check_status(H5Pset_deflate(dcpl.get(), static_cast<unsigned>(spec_.deflate_level)), what);
  }
  dataset_ = h5::make_dataset(H5Dcreate2(parent, name.c_str(), spec_.file_type, space.get(),
                                         H5P_DEFAULT, dcpl.get(), H5P_DEFAULT),
                              what);
}

void GrowingDataset::set_dims(const std::vector<hsize_t>& dims) {
  h5::check_status(H5Dset_extent(dataset_.get(), dims.data()), "extend '" + spec_.path + "'");
  dims_ = dims;
}

void GrowingDataset::write_block(hid_t memory_type, const std::vector<hsize_t>& start,
                                 const std::vector<hsize_t>& count, const void* data) {
  const std::string what = "write '" + spec_.path + "' at row " + std::to_string(start.front());
  h5::Id file_space = h5::make_space(H5Dget_space(dataset_.get()), what);
  h5::check_status(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr,
                                       count.data(), nullptr),
                   what);
  // Same shape in memory as selected in the file: HDF5 then copies whole rows.
  h5::Id memory_space =
      h5::make_space(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr), what);
  h5::check_status(H5Dwrite(dataset_.get(), memory_type, memory_space.get(), file_space.get(),
                            H5P_DEFAULT, data),
                   what);
}

void GrowingDataset::append_row(hid_t memory_type, const void* row) {
  std::vector<hsize_t> dims = dims_;
  ++dims.front();
  set_dims(dims);
  std::vector<hsize_t> start(dims.size(), 0);
  start.front() = dims.front() - 1;
  std::vector<hsize_t> count = dims;
  count.front() = 1;
  write_block(memory_type, start, count, row);
}

void GrowingDataset::close(std::string_view what) {
  h5::close_checked(dataset_, std::string(what) + " '" + spec_.path + "'");
}

void discard_file(h5::Id& file) noexcept {
  if (!file.valid()) return;
  void* handle = nullptr;
  if (H5Fget_vfd_handle(file.get(), H5P_DEFAULT, &handle) >= 0 && handle != nullptr) {
    const int descriptor = *static_cast<int*>(handle);
    const int sink = ::memfd_create("seedumi-discarded-export", MFD_CLOEXEC);
    if (descriptor >= 0 && sink >= 0) ::dup2(sink, descriptor);
    if (sink >= 0) ::close(sink);
  }
  file.reset();
  H5Eclear2(H5E_DEFAULT);
}

void ExportFile::require_usable() const {
  if (closed) throw ConfigError(file_text + ": " + writer_name_ + " is already closed");
  if (!failure.empty()) {
    throw IoError(file_text + ": " + writer_name_ + " stopped after an earlier error: " + failure);
  }
}

void ExportFile::fail(const std::string& what) {
  if (failure.empty()) failure = what;
  discard();
  throw IoError(file_text + ": " + what);
}

void ExportFile::discard() noexcept {
  release_handles();
  discard_file(fid);
  std::error_code ignored;
  std::filesystem::remove(file, ignored);
}

}  // namespace seedumi::h5x
