#pragma once
// Private to core/export/zarr_*.cpp: zarr v2 as the ReplayBuffer writer
// speaks it. The .zarray metadata it writes and the existing ones it can
// continue, the dtypes and the zstd codec (what numcodecs decodes), and the
// messages' spelling of shapes and compressors.
#include <zstd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/export/zarr_writer.hpp"

namespace seedumi::zarr_detail {

// numcodecs and Blosc refuse buffers past 2 GiB; a chunk that large is a mistake anyway.
inline constexpr std::uint64_t kMaxChunkBytes = (std::uint64_t{1} << 31) - 1;

std::size_t dtype_size_bytes(ZarrDtype dtype);

// "none", "zstd(3)": for messages.
std::string compressor_text(const ZarrCompressor& c);
// "(224,224,3)": for messages.
std::string shape_text(const std::vector<std::uint64_t>& shape);

// ConfigError unless `key` is letters, digits, '_', '-' or '.', not starting with '.'.
void check_key(const std::string& key);

// A zstd frame that records its content size (numcodecs 0.11 needs it); `what` names the
// array in errors.
std::vector<std::uint8_t> zstd_compress(ZSTD_CCtx* cctx, std::span<const std::uint8_t> raw,
                                        int level, const std::string& what);

// What an existing data/<key>/.zarray says, for Append.
struct ExistingArray {
  nlohmann::json zarray;  // kept whole, so fields this writer does not set survive the rewrite
  ZarrDtype dtype = ZarrDtype::UInt8;
  std::vector<std::uint64_t> shape;
  std::uint64_t rows_per_chunk = 0;
  ZarrCompressor compressor;
  char separator = '.';
};

// Reads one .zarray the way this writer can continue it: C order, no filters,
// chunked along the first dimension only. FormatError naming `name` otherwise.
ExistingArray read_existing_array(const std::filesystem::path& zarray_path,
                                  const std::string& name);

// One chunk file, decompressed; FormatError unless it holds `expected_bytes`.
std::vector<std::uint8_t> read_chunk(const std::filesystem::path& path,
                                     const ZarrCompressor& compressor, std::size_t expected_bytes);

// The .zarray of a new data/<key> array holding `total_steps` rows.
nlohmann::json new_zarray(const ZarrArraySpec& spec, std::uint64_t total_steps);

// meta/episode_ends/.zarray: `count` int64 ends in one uncompressed chunk.
nlohmann::json episode_ends_zarray(std::uint64_t count);

}  // namespace seedumi::zarr_detail
