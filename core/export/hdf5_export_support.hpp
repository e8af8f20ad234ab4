#pragma once
// Private to core/export: what the ACT and robomimic writers share on top of
// core/episode/hdf5_support.hpp. Never include this from a public header (it
// pulls in hdf5.h). Helpers throw h5::Failure; ExportFile turns it into
// IoError prefixed with the file path.
#include <hdf5.h>

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/episode/hdf5_support.hpp"
#include "core/errors.hpp"

namespace seedumi::h5x {

// Creates `file` for writing; never overwrites (fails if it exists). The
// default (earliest) file format, as h5py writes it, so every HDF5 and h5py
// version reads it; the training loaders open with swmr=True, which works on it.
h5::Id create_file(const std::filesystem::path& file);

h5::Id create_group(hid_t parent, const std::string& name);

// A name for one object under its group: not empty, not ".", no '/'.
bool valid_object_name(const std::string& name);

// A scalar attribute of h5py's numpy-bool type (enum over int8 with FALSE=0,
// TRUE=1): h5py reads it back as numpy.bool_, so `root.attrs['sim']` is truthy.
void write_bool(hid_t object, const std::string& name, bool value);

// A scalar variable-length UTF-8 string attribute: what h5py writes for a
// Python str and reads back as str (json.loads takes it as is).
void write_vlen_string(hid_t object, const std::string& name, std::string_view value);

// A rank-1 dataset of fixed-length, null-padded ASCII strings: numpy dtype 'S<n>',
// as `np.array(names, dtype='S')` stores it; h5py reads bytes back.
void write_byte_strings(hid_t parent, const std::string& name,
                        const std::vector<std::string>& values);

// Rows for a chunk of rows of `row_bytes`: `expected_rows` when known, capped so
// a chunk stays within the default 1 MiB chunk cache.
hsize_t chunk_rows_for(std::size_t row_bytes, std::size_t expected_rows);

// A chunked dataset whose first dimension grows as rows are appended, so a
// writer holds one row in memory however long the episode is.
class GrowingDataset {
 public:
  struct Spec {
    std::string path;  // for messages: "/observations/qpos"
    hid_t file_type = H5I_INVALID_HID;
    std::vector<hsize_t> row_dims;  // dimensions after the first: {26}, {H, W, 3}, {} for (N,)
    std::vector<hsize_t> chunk;     // full chunk shape, rank 1 + row_dims.size()
    bool grow_row_dims = false;     // row dims unlimited too (padded JPEG rows)
    int deflate_level = -1;         // -1: no filter
    // Elements never written read as 0 (padding), stated explicitly rather
    // than left to the library's default fill behaviour.
    bool zero_fill = false;
  };

  GrowingDataset() = default;
  GrowingDataset(hid_t parent, const std::string& name, Spec spec);

  hsize_t rows() const { return dims_.empty() ? 0 : dims_.front(); }
  const std::vector<hsize_t>& dims() const { return dims_; }
  hid_t get() const { return dataset_.get(); }
  const std::string& path() const { return spec_.path; }

  // Extends by one row and writes a full row of `memory_type` elements.
  void append_row(hid_t memory_type, const void* row);
  // Sets the extent (rows and, with grow_row_dims, the row dims).
  void set_dims(const std::vector<hsize_t>& dims);
  // Writes the block at `start` of shape `count` (both full rank).
  void write_block(hid_t memory_type, const std::vector<hsize_t>& start,
                   const std::vector<hsize_t>& count, const void* data);

  void close(std::string_view what);
  void release() noexcept { dataset_.reset(); }

 private:
  h5::Id dataset_;
  Spec spec_;
  std::vector<hsize_t> dims_;
};

// For a failed file about to be deleted: points its descriptor at an anonymous
// in-memory file so that HDF5's closing writes cannot fail (HDF5 1.10 keeps an
// id whose close failed, and its exit handler later crashes on it), then
// closes it. Never throws.
void discard_file(h5::Id& file) noexcept;

// The file an HDF5 export writer owns, and the rule both writers follow: the
// first h5::Failure stops the writer (later calls throw IoError naming it) and
// deletes the file, since an unfinished file would read as a valid, shorter
// dataset. A writer's Impl derives from it and closes its own datasets and
// groups in release_handles(), which runs before the file is discarded.
struct ExportFile {
  // `writer_name` starts the writer's messages: "ACT episode writer".
  explicit ExportFile(std::string writer_name) : writer_name_(std::move(writer_name)) {}
  virtual ~ExportFile() = default;
  ExportFile(const ExportFile&) = delete;
  ExportFile& operator=(const ExportFile&) = delete;

  std::filesystem::path file;
  std::string file_text;  // file.string(): every message starts with it
  h5::Id fid;
  bool closed = false;
  std::string failure;  // first I/O failure; afterwards the writer refuses work

  // Sets `file` to `path` and runs `create`, which creates `fid` first. On an
  // h5::Failure it throws IoError, after deleting the file if `create` made it.
  template <class F>
  void create_guarded(std::filesystem::path path, F&& create) {
    file = std::move(path);
    file_text = file.string();
    h5::silence_error_printing();
    try {
      create();
    } catch (const h5::Failure& e) {
      // The file is ours only once created: never delete one that already existed.
      if (fid.valid()) {
        discard();
      } else {
        release_handles();
      }
      throw IoError(file_text + ": " + e.what());
    }
  }

  // Runs `body`; an h5::Failure in it fails the writer.
  template <class F>
  void guarded(F&& body) {
    h5::silence_error_printing();
    try {
      body();
    } catch (const h5::Failure& e) {
      fail(e.what());
    }
  }

  // ConfigError once closed, IoError after a failure.
  void require_usable() const;
  // Records the first failure, discards the file and throws IoError.
  [[noreturn]] void fail(const std::string& what);
  // Deletes the file: it is either unfinished or broken.
  void discard() noexcept;
  // For the writer's destructor and move assignment.
  void discard_unless_closed() noexcept {
    if (!closed) discard();
  }

 protected:
  virtual void release_handles() noexcept = 0;

 private:
  std::string writer_name_;
};

}  // namespace seedumi::h5x
