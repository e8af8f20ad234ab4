#include "core/episode/episode_reader.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <limits>

#include "core/episode/hdf5_support.hpp"
#include "core/errors.hpp"

namespace seedumi {

namespace {

constexpr int kSwmrReadAttempts = 3;
// HDF5 retries a failed metadata checksum in SWMR mode (a block the writer is
// rewriting), sleeping 1 ns, 2 ns, 4 ns... between tries. Its default of 100
// tries makes a truly corrupt block sleep ~2^100 ns, i.e. hang forever; 25
// tries give a live writer ~34 ms to finish a block.
constexpr unsigned kSwmrMetadataReadAttempts = 25;
constexpr std::size_t kDefaultChunkRows = 1024;

struct ColumnHandle {
  h5::Id dataset;
  h5::Id memory_type;
  std::size_t extent_rows = 0;
};

struct StreamHandle {
  std::vector<ColumnHandle> columns;
  std::size_t host_column = 0;
  std::size_t device_column = 0;
};

// Checks what the HDF5 library cannot: that the path names a readable,
// non-empty file starting with the HDF5 signature (we never write a user block).
void precheck_file(const std::filesystem::path& file, const std::string& name) {
  std::error_code ec;
  const auto status = std::filesystem::status(file, ec);
  if (!std::filesystem::exists(status)) throw IoError(name + ": no such file");
  if (std::filesystem::is_directory(status)) throw IoError(name + ": is a folder, not a file");
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw IoError(name + ": cannot open for reading: " + std::strerror(errno));
  struct stat st {};
  std::array<unsigned char, 8> signature{};
  const bool stat_ok = ::fstat(fd, &st) == 0;
  const ssize_t got = ::pread(fd, signature.data(), signature.size(), 0);
  const int read_errno = errno;
  ::close(fd);
  if (!stat_ok || got < 0) throw IoError(name + ": cannot read: " + std::strerror(read_errno));
  if (st.st_size == 0) throw FormatError(name + ": empty file (0 bytes), not an episode");
  constexpr std::array<unsigned char, 8> kHdf5Signature = {0x89, 'H',  'D',  'F',
                                                           '\r', '\n', 0x1a, '\n'};
  if (got != 8 || signature != kHdf5Signature) {
    throw FormatError(name + ": not an HDF5 file (no HDF5 signature at its start)");
  }
}

std::uint64_t size_on_disk(const std::filesystem::path& file) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(file, ec);
  return ec ? 0 : size;
}

herr_t collect_attribute_name(hid_t, const char* name, const H5A_info_t*, void* data) {
  static_cast<std::vector<std::string>*>(data)->emplace_back(name);
  return 0;
}

}  // namespace

struct EpisodeReader::Impl {
  std::filesystem::path file;
  std::string file_text;
  ReadMode mode = ReadMode::Closed;
  h5::Id fid;
  h5::Id flushed_rows;
  EpisodeFileHeader header;
  std::vector<StreamInfo> infos;
  std::vector<StreamHandle> streams;

  [[noreturn]] void fail(const std::string& what) const {
    throw FormatError(file_text + ": " + what);
  }

  template <class F>
  auto guarded(F&& body) const {
    h5::silence_error_printing();
    try {
      return body();
    } catch (const h5::Failure& e) {
      fail(e.what());
    }
  }

  // A SWMR reader can catch a chunk while the writer rewrites it (its checksum
  // then fails); refreshing and reading again resolves that.
  template <class F>
  void read_with_retries(hid_t dataset, F&& body) const {
    for (int attempt = 1;; ++attempt) {
      try {
        body();
        return;
      } catch (const h5::Failure&) {
        if (mode != ReadMode::Swmr || attempt == kSwmrReadAttempts) throw;
        H5Drefresh(dataset);
      }
    }
  }

  std::string required_string(hid_t object, const std::string& name) const {
    auto value = h5::read_string(object, name);
    if (!value) fail("missing attribute '" + name + "'");
    return *value;
  }
  std::int64_t required_int64(hid_t object, const std::string& name) const {
    auto value = h5::read_int64(object, name);
    if (!value) fail("missing attribute '" + name + "'");
    return *value;
  }

  void open_file();
  void read_header();
  void open_streams();
  void open_stream(hid_t streams_group, const std::string& name);
  void update_rows();
  void update_times(std::size_t index);

  std::size_t stream_index(std::string_view name) const {
    for (std::size_t i = 0; i < infos.size(); ++i) {
      if (infos[i].schema.name == name) return i;
    }
    fail("no stream '" + std::string(name) + "' in this episode");
  }
  std::size_t column_index(std::size_t stream, std::string_view column) const {
    const auto& columns = infos[stream].schema.columns;
    for (std::size_t i = 0; i < columns.size(); ++i) {
      if (columns[i].name == column) return i;
    }
    fail("stream '" + infos[stream].schema.name + "' has no column '" + std::string(column) + "'");
  }
  void check_range(std::size_t stream, std::size_t row_begin, std::size_t row_end) const {
    const StreamInfo& info = infos[stream];
    if (row_begin > row_end || row_end > info.rows) {
      throw ConfigError(file_text + ": rows [" + std::to_string(row_begin) + ", " +
                        std::to_string(row_end) + ") are outside stream '" + info.schema.name +
                        "', which has " + std::to_string(info.rows) + " rows");
    }
  }
  // `memory_type`: the type of `out`'s elements; the column's own by default
  // (anything else makes HDF5 convert while it reads).
  void read_column(std::size_t stream, std::size_t column, std::size_t row_begin,
                   std::size_t row_end, void* out, hid_t memory_type = H5I_INVALID_HID) const;
  TimeNs time_at(std::size_t stream, std::size_t column, std::size_t row) const {
    std::int64_t value = 0;
    read_column(stream, column, row, row + 1, &value);
    return value;
  }
  template <class T>
  std::vector<T> read_typed(std::string_view stream, std::string_view column, std::size_t row_begin,
                            std::size_t row_end, ColumnType expected) const {
    const std::size_t s = stream_index(stream);
    const std::size_t c = column_index(s, column);
    const ColumnSpec& spec = infos[s].schema.columns[c];
    if (spec.type != expected) {
      fail("column '" + std::string(stream) + "/" + std::string(column) + "' holds " +
           std::string(column_type_name(spec.type)) + ", not " +
           std::string(column_type_name(expected)));
    }
    check_range(s, row_begin, row_end);
    std::vector<T> values((row_end - row_begin) * spec.width * element_size(spec.type) / sizeof(T));
    read_column(s, c, row_begin, row_end, values.data());
    return values;
  }
  std::size_t time_column(std::size_t stream, TimeBase base) const;
  // First row in [0, rows) whose time is > t (strict) or >= t.
  std::size_t bound(std::size_t stream, std::size_t column, TimeNs t, bool strict) const;
};

void EpisodeReader::Impl::open_file() {
  h5::Id fapl = h5::make_plist(H5Pcreate(H5P_FILE_ACCESS), "create file access list");
  // Closing the file closes everything in it, so no handle outlives a reader.
  h5::check_status(H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_STRONG), "set close degree");
  h5::check_status(H5Pset_file_locking(fapl.get(), true, true), "set file locking");
  unsigned flags = H5F_ACC_RDONLY;
  if (mode == ReadMode::Swmr) {
    flags |= H5F_ACC_SWMR_READ;
    h5::check_status(H5Pset_metadata_read_attempts(fapl.get(), kSwmrMetadataReadAttempts),
                     "set metadata read attempts");
  }
  if (mode == ReadMode::Salvage) {
    // h5clear's switches (private properties of the file access list). On a
    // read-only open they only change what this process believes: the dead
    // writer's flags are ignored, and so is an end of file short of what the
    // superblock claims (a write that failed on a full disk). Reads past the
    // real end then fail their checksums instead of the whole open failing.
    for (const char* property : {"clear_status_flags", "skip_eof_check"}) {
      hbool_t on = true;
      if (H5Pexist(fapl.get(), property) <= 0 || H5Pset(fapl.get(), property, &on) < 0) {
        h5::take_error_description();
        fail(std::string("this HDF5 library lacks the '") + property +
             "' switch needed to salvage");
      }
    }
  }
  const hid_t id = H5Fopen(file_text.c_str(), flags, fapl.get());
  if (id < 0) {
    std::string why = h5::take_error_description();
    if (why.find("already open for write") != std::string::npos) {
      why += "; its writer is still running or died: open it with ReadMode::Swmr, or recover it";
    }
    fail("cannot open as HDF5 (corrupt or truncated?): " + why);
  }
  fid = h5::Id(id, H5Fclose);
}

void EpisodeReader::Impl::read_header() {
  const hid_t root = fid.get();
  const auto format = h5::read_string(root, "format");
  if (!format) fail("an HDF5 file without a 'format' attribute, not a SEED-UMI episode");
  if (*format != kEpisodeFormat) {
    fail("format is '" + *format + "', not '" + std::string(kEpisodeFormat) + "'");
  }
  header.format_version = required_int64(root, "format_version");
  if (header.format_version < 1 || header.format_version > kEpisodeFormatVersion) {
    fail("format_version " + std::to_string(header.format_version) +
         " is not supported (this reader knows 1 to " + std::to_string(kEpisodeFormatVersion) +
         ")");
  }
  EpisodeHeader& h = header.header;
  h.episode_uid = required_string(root, "episode_uid");
  h.session_uid = required_string(root, "session_uid");
  h.kind = required_string(root, "kind");
  h.task = required_string(root, "task");
  h.object = required_string(root, "object");
  h.operator_name = required_string(root, "operator_name");
  h.rig = required_string(root, "rig");
  h.mapping_uid = required_string(root, "mapping_uid");
  h.start_anchor.monotonic_ns = required_int64(root, "start_monotonic_ns");
  h.start_anchor.realtime_ns = required_int64(root, "start_realtime_ns");
  auto joints = h5::read_strings(root, "joint_names");
  if (!joints) fail("missing attribute 'joint_names'");
  h.joint_names = std::move(*joints);
  header.status = required_string(root, "status");

  h.extra.clear();
  h5::Id extra = h5::make_group(H5Gopen2(root, "extra", H5P_DEFAULT), "open group 'extra'");
  std::vector<std::string> keys;
  h5::check_status(
      H5Aiterate2(extra.get(), H5_INDEX_NAME, H5_ITER_INC, nullptr, collect_attribute_name, &keys),
      "list attributes of 'extra'");
  for (const auto& key : keys) h.extra[key] = required_string(extra.get(), key);

  header.footer.reset();
  if (h5::has_attribute(root, "end_monotonic_ns")) {
    EpisodeFooter footer;
    footer.end_monotonic_ns = required_int64(root, "end_monotonic_ns");
    footer.end_realtime_ns = required_int64(root, "end_realtime_ns");
    footer.status = header.status;
    header.footer = footer;
  }
}

void EpisodeReader::Impl::open_streams() {
  const hid_t root = fid.get();
  auto names = h5::read_strings(root, "streams");
  if (!names) fail("missing attribute 'streams'");
  h5::Id group = h5::make_group(H5Gopen2(root, "streams", H5P_DEFAULT), "open group 'streams'");
  for (const auto& name : *names) {
    if (std::any_of(infos.begin(), infos.end(),
                    [&](const StreamInfo& s) { return s.schema.name == name; })) {
      fail("stream '" + name + "' is listed twice");
    }
    open_stream(group.get(), name);
  }
  flushed_rows =
      h5::make_dataset(H5Dopen2(root, "flushed_rows", H5P_DEFAULT), "open dataset 'flushed_rows'");
  h5::Id type = h5::make_type(H5Dget_type(flushed_rows.get()), "read type of 'flushed_rows'");
  const auto dims = h5::dataset_dims(flushed_rows.get());
  if (h5::column_type_of(type.get()) != ColumnType::Int64 || dims.size() != 1 ||
      dims[0] != infos.size()) {
    fail("dataset 'flushed_rows' does not hold one int64 per stream");
  }
  if (header.footer) {
    for (const auto& info : infos) {
      if (info.counters) header.footer->streams.push_back(*info.counters);
    }
  }
}

void EpisodeReader::Impl::open_stream(hid_t streams_group, const std::string& name) {
  if (H5Lexists(streams_group, name.c_str(), H5P_DEFAULT) <= 0) {
    H5Eclear2(H5E_DEFAULT);
    fail("stream '" + name + "' is listed but its group /streams/" + name + " is missing");
  }
  h5::Id group = h5::make_group(H5Gopen2(streams_group, name.c_str(), H5P_DEFAULT),
                                "open group /streams/" + name);
  StreamInfo info;
  info.schema.name = name;
  auto rate = h5::read_double(group.get(), "nominal_rate_hz");
  if (!rate) fail("stream '" + name + "' lacks attribute 'nominal_rate_hz'");
  info.schema.nominal_rate_hz = *rate;
  const auto version = required_int64(group.get(), "schema_version");
  if (version != kStreamSchemaVersion) {
    fail("stream '" + name + "' has schema_version " + std::to_string(version));
  }
  auto columns = h5::read_strings(group.get(), "columns");
  if (!columns || columns->empty()) fail("stream '" + name + "' lacks attribute 'columns'");
  const auto received = h5::read_uint64(group.get(), "received");
  const auto written = h5::read_uint64(group.get(), "written");
  const auto dropped = h5::read_uint64(group.get(), "dropped");
  if (received && written && dropped)
    info.counters = StreamCounters{name, *received, *written, *dropped};

  StreamHandle handle;
  info.schema.chunk_rows = kDefaultChunkRows;
  for (const auto& column : *columns) {
    const std::string where = "column '" + name + "/" + column + "'";
    if (column.empty() || H5Lexists(group.get(), column.c_str(), H5P_DEFAULT) <= 0) {
      H5Eclear2(H5E_DEFAULT);
      fail("stream '" + name + "' lacks column '" + column + "'");
    }
    ColumnHandle c;
    c.dataset =
        h5::make_dataset(H5Dopen2(group.get(), column.c_str(), H5P_DEFAULT), "open " + where);
    h5::Id type = h5::make_type(H5Dget_type(c.dataset.get()), "read type of " + where);
    const auto column_type = h5::column_type_of(type.get());
    if (!column_type) fail(where + " has an unsupported element type");
    const auto dims = h5::dataset_dims(c.dataset.get());
    if (dims.empty() || dims.size() > 2 || (dims.size() == 2 && dims[1] == 0)) {
      fail(where + " has an unsupported shape");
    }
    ColumnSpec spec;
    spec.name = column;
    spec.type = *column_type;
    spec.width = dims.size() == 2 ? dims[1] : 1;
    spec.unit = h5::read_string(c.dataset.get(), "unit").value_or("");
    h5::Id dcpl = h5::make_plist(H5Dget_create_plist(c.dataset.get()), "read layout of " + where);
    if (H5Pget_layout(dcpl.get()) == H5D_CHUNKED) {
      std::array<hsize_t, H5S_MAX_RANK> chunk{};
      if (H5Pget_chunk(dcpl.get(), H5S_MAX_RANK, chunk.data()) >= 1 && chunk[0] > 0) {
        info.schema.chunk_rows = chunk[0];
      }
    }
    // Text is read with its stored type: HDF5 converts no character sets, and
    // other writers (h5py) store ASCII where ours is UTF-8.
    c.memory_type = spec.type == ColumnType::Text ? h5::make_type(H5Tcopy(type.get()), where)
                                                  : h5::memory_type(spec.type);
    c.extent_rows = dims[0];
    info.schema.columns.push_back(spec);
    handle.columns.push_back(std::move(c));
  }
  for (const auto* time_column : {"t_device_ns", "t_host_ns"}) {
    const auto it = std::find_if(info.schema.columns.begin(), info.schema.columns.end(),
                                 [&](const ColumnSpec& s) { return s.name == time_column; });
    if (it == info.schema.columns.end() || it->type != ColumnType::Int64 || it->width != 1) {
      fail("stream '" + name + "' lacks an int64 column '" + time_column + "'");
    }
    const auto index = static_cast<std::size_t>(it - info.schema.columns.begin());
    (std::string_view(time_column) == "t_host_ns" ? handle.host_column : handle.device_column) =
        index;
  }
  infos.push_back(std::move(info));
  streams.push_back(std::move(handle));
}

void EpisodeReader::Impl::update_rows() {
  // Row counts first, then extents: the writer commits counts only after the
  // rows they cover are on disk, so rows below the count are always readable.
  std::vector<std::int64_t> committed(infos.size(), 0);
  read_with_retries(flushed_rows.get(), [&] {
    if (mode == ReadMode::Swmr)
      h5::check_status(H5Drefresh(flushed_rows.get()), "refresh 'flushed_rows'");
    h5::check_status(H5Dread(flushed_rows.get(), H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT,
                             committed.data()),
                     "read 'flushed_rows'");
  });
  for (std::size_t s = 0; s < infos.size(); ++s) {
    if (committed[s] < 0) fail("stream '" + infos[s].schema.name + "' has a negative row count");
    std::size_t rows = static_cast<std::size_t>(committed[s]);
    for (auto& c : streams[s].columns) {
      if (mode == ReadMode::Swmr) h5::check_status(H5Drefresh(c.dataset.get()), "refresh dataset");
      c.extent_rows = h5::dataset_dims(c.dataset.get()).at(0);
      rows = std::min(rows, c.extent_rows);
    }
    infos[s].rows = rows;
  }
  // Our files never leave holes, so no column can hold more bytes than the
  // file: a larger claim means a corrupt or forged file, not a big read.
  const std::uint64_t size = size_on_disk(file);
  for (std::size_t s = 0; s < infos.size(); ++s) {
    for (const auto& spec : infos[s].schema.columns) {
      if (infos[s].rows > size / std::max<std::size_t>(spec.row_bytes(), 1)) {
        fail("stream '" + infos[s].schema.name + "' claims " + std::to_string(infos[s].rows) +
             " rows, more than the file's " + std::to_string(size) + " bytes can hold");
      }
    }
    update_times(s);
  }
}

void EpisodeReader::Impl::update_times(std::size_t s) {
  StreamInfo& info = infos[s];
  const StreamHandle& handle = streams[s];
  info.first_t_host_ns = info.last_t_host_ns = 0;
  info.first_t_device_ns = info.last_t_device_ns = kNoDeviceTime;
  info.measured_rate_hz = 0.0;
  info.problem.clear();
  if (info.rows == 0) return;
  try {
    info.first_t_host_ns = time_at(s, handle.host_column, 0);
    info.last_t_host_ns = time_at(s, handle.host_column, info.rows - 1);
    info.first_t_device_ns = time_at(s, handle.device_column, 0);
    info.last_t_device_ns = time_at(s, handle.device_column, info.rows - 1);
  } catch (const FormatError& e) {
    // A dead writer's torn tail must not hide the rest: report it per stream.
    if (mode == ReadMode::Closed) throw;
    info.first_t_host_ns = info.last_t_host_ns = 0;
    info.first_t_device_ns = info.last_t_device_ns = kNoDeviceTime;
    info.problem = std::string(e.what()).substr(file_text.size() + 2);
    return;
  }
  const TimeNs span_ns = info.last_t_host_ns - info.first_t_host_ns;
  info.measured_rate_hz = info.rows >= 2 && span_ns > 0 ? static_cast<double>(info.rows - 1) * 1e9 /
                                                              static_cast<double>(span_ns)
                                                        : 0.0;
}

void EpisodeReader::Impl::read_column(std::size_t stream, std::size_t column, std::size_t row_begin,
                                      std::size_t row_end, void* out, hid_t memory_type) const {
  check_range(stream, row_begin, row_end);
  const StreamInfo& info = infos[stream];
  const ColumnHandle& c = streams[stream].columns[column];
  const std::size_t width = info.schema.columns[column].width;
  const hid_t type = memory_type == H5I_INVALID_HID ? c.memory_type.get() : memory_type;
  guarded([&] {
    read_with_retries(c.dataset.get(), [&] {
      h5::read_rows(c.dataset.get(), type, row_begin, row_end, width, out);
    });
  });
}

std::size_t EpisodeReader::Impl::time_column(std::size_t stream, TimeBase base) const {
  if (base == TimeBase::Host) return streams[stream].host_column;
  if (infos[stream].rows > 0 && infos[stream].first_t_device_ns == kNoDeviceTime) {
    throw ConfigError(file_text + ": stream '" + infos[stream].schema.name +
                      "' has no device clock; search it by host time");
  }
  return streams[stream].device_column;
}

std::size_t EpisodeReader::Impl::bound(std::size_t stream, std::size_t column, TimeNs t,
                                       bool strict) const {
  std::size_t lo = 0;
  std::size_t hi = infos[stream].rows;
  while (lo < hi) {
    const std::size_t mid = lo + (hi - lo) / 2;
    const TimeNs value = time_at(stream, column, mid);
    if (strict ? value <= t : value < t) {
      lo = mid + 1;
    } else {
      hi = mid;
    }
  }
  return lo;
}

EpisodeReader::EpisodeReader(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
EpisodeReader::~EpisodeReader() = default;
EpisodeReader::EpisodeReader(EpisodeReader&&) noexcept = default;
EpisodeReader& EpisodeReader::operator=(EpisodeReader&&) noexcept = default;

EpisodeReader EpisodeReader::open(const std::filesystem::path& file, ReadMode mode) {
  auto impl = std::make_unique<Impl>();
  impl->file = file;
  impl->file_text = file.string();
  impl->mode = mode;
  precheck_file(file, impl->file_text);
  impl->guarded([&] {
    impl->open_file();
    impl->read_header();
    impl->open_streams();
    impl->update_rows();
  });
  return EpisodeReader(std::move(impl));
}

const std::filesystem::path& EpisodeReader::file() const {
  return impl_->file;
}
ReadMode EpisodeReader::mode() const {
  return impl_->mode;
}
const EpisodeFileHeader& EpisodeReader::header() const {
  return impl_->header;
}
const std::vector<StreamInfo>& EpisodeReader::streams() const {
  return impl_->infos;
}

bool EpisodeReader::has_stream(std::string_view stream) const {
  return std::any_of(impl_->infos.begin(), impl_->infos.end(),
                     [&](const StreamInfo& s) { return s.schema.name == stream; });
}

const StreamInfo& EpisodeReader::stream(std::string_view stream) const {
  return impl_->infos[impl_->stream_index(stream)];
}

void EpisodeReader::refresh() {
  if (impl_->mode != ReadMode::Swmr) return;
  impl_->guarded([&] { impl_->update_rows(); });
}

std::vector<std::int64_t> EpisodeReader::read_int64(std::string_view stream,
                                                    std::string_view column, std::size_t row_begin,
                                                    std::size_t row_end) const {
  return impl_->read_typed<std::int64_t>(stream, column, row_begin, row_end, ColumnType::Int64);
}
std::vector<std::int32_t> EpisodeReader::read_int32(std::string_view stream,
                                                    std::string_view column, std::size_t row_begin,
                                                    std::size_t row_end) const {
  return impl_->read_typed<std::int32_t>(stream, column, row_begin, row_end, ColumnType::Int32);
}
std::vector<std::uint32_t> EpisodeReader::read_uint32(std::string_view stream,
                                                      std::string_view column,
                                                      std::size_t row_begin,
                                                      std::size_t row_end) const {
  return impl_->read_typed<std::uint32_t>(stream, column, row_begin, row_end, ColumnType::UInt32);
}
std::vector<double> EpisodeReader::read_float64(std::string_view stream, std::string_view column,
                                                std::size_t row_begin, std::size_t row_end) const {
  return impl_->read_typed<double>(stream, column, row_begin, row_end, ColumnType::Float64);
}

std::vector<float> EpisodeReader::read_float64_as_float(std::string_view stream,
                                                        std::string_view column,
                                                        std::size_t row_begin,
                                                        std::size_t row_end) const {
  const std::size_t s = impl_->stream_index(stream);
  const std::size_t c = impl_->column_index(s, column);
  const ColumnSpec& spec = impl_->infos[s].schema.columns[c];
  if (spec.type != ColumnType::Float64) {
    impl_->fail("column '" + std::string(stream) + "/" + std::string(column) + "' holds " +
                std::string(column_type_name(spec.type)) + ", not float64");
  }
  impl_->check_range(s, row_begin, row_end);
  std::vector<float> values((row_end - row_begin) * spec.width);
  impl_->read_column(s, c, row_begin, row_end, values.data(), H5T_NATIVE_FLOAT);
  return values;
}

std::vector<std::string> EpisodeReader::read_text(std::string_view stream, std::string_view column,
                                                  std::size_t row_begin,
                                                  std::size_t row_end) const {
  const auto bytes = impl_->read_typed<char>(stream, column, row_begin, row_end, ColumnType::Text);
  const std::size_t width = element_size(ColumnType::Text);
  std::vector<std::string> texts;
  for (std::size_t offset = 0; offset + width <= bytes.size(); offset += width) {
    const char* begin = bytes.data() + offset;
    texts.emplace_back(begin, strnlen(begin, width));
  }
  return texts;
}

std::vector<std::byte> EpisodeReader::read_bytes(std::string_view stream, std::string_view column,
                                                 std::size_t row_begin, std::size_t row_end) const {
  const std::size_t s = impl_->stream_index(stream);
  const std::size_t c = impl_->column_index(s, column);
  impl_->check_range(s, row_begin, row_end);
  std::vector<std::byte> bytes((row_end - row_begin) *
                               impl_->infos[s].schema.columns[c].row_bytes());
  impl_->read_column(s, c, row_begin, row_end, bytes.data());
  return bytes;
}

std::optional<std::size_t> EpisodeReader::row_at_or_before(std::string_view stream, TimeNs t,
                                                           TimeBase base) const {
  const std::size_t s = impl_->stream_index(stream);
  const std::size_t after = impl_->bound(s, impl_->time_column(s, base), t, true);
  if (after == 0) return std::nullopt;
  return after - 1;
}

RowRange EpisodeReader::rows_in_range(std::string_view stream, TimeNs t0, TimeNs t1,
                                      TimeBase base) const {
  const std::size_t s = impl_->stream_index(stream);
  const std::size_t column = impl_->time_column(s, base);
  const std::size_t begin = impl_->bound(s, column, t0, false);
  if (t1 <= t0) return {begin, begin};
  return {begin, impl_->bound(s, column, t1, false)};
}

}  // namespace seedumi
