#pragma once
// Private to core/export/zarr_*.cpp: where the zarr writer puts its keys. A
// folder (one file per key, each written to "<key>.tmp" and renamed) or one
// zip file (entries STORED, written front to back to "<root>.tmp" and renamed
// into place by finish()).
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>

namespace seedumi::zarr_detail {

// The zarr key/value interface, reduced to what a streaming writer needs.
class Store {
 public:
  virtual ~Store() = default;
  virtual void put(const std::string& key, std::span<const std::uint8_t> value) = 0;
  virtual void finish() = 0;   // everything durable under the final name
  virtual void abandon() = 0;  // best effort, never throws
};

// `root` must exist. abandon() removes it when `remove_on_abandon` (a created
// dataset), else leaves it (an appended one keeps its old metadata).
std::unique_ptr<Store> make_directory_store(std::filesystem::path root, bool remove_on_abandon);

// Creates "<final_path>.tmp"; finish() renames it to `final_path`, abandon() deletes it.
std::unique_ptr<Store> make_zip_store(std::filesystem::path final_path);

}  // namespace seedumi::zarr_detail
