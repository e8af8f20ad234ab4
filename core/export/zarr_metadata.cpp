// zarr v2 metadata and the zstd codec (core/export/zarr_metadata.hpp).
#include "core/export/zarr_metadata.hpp"

#include <algorithm>
#include <bit>
#include <cctype>

#include "core/errors.hpp"
#include "core/storage/file_util.hpp"

namespace seedumi {

// Chunks are written as the host's bytes and declared little-endian ("<f4").
static_assert(std::endian::native == std::endian::little,
              "zarr export assumes a little-endian host");

std::string_view zarr_dtype_string(ZarrDtype dtype) {
  switch (dtype) {
    case ZarrDtype::UInt8:
      return "|u1";
    case ZarrDtype::Int32:
      return "<i4";
    case ZarrDtype::Int64:
      return "<i8";
    case ZarrDtype::Float32:
      return "<f4";
    case ZarrDtype::Float64:
      return "<f8";
  }
  return "?";
}

namespace zarr_detail {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::optional<ZarrDtype> parse_dtype(const std::string& text) {
  for (const auto d : {ZarrDtype::UInt8, ZarrDtype::Int32, ZarrDtype::Int64, ZarrDtype::Float32,
                       ZarrDtype::Float64}) {
    if (text == zarr_dtype_string(d)) return d;
  }
  if (text == "<u1") return ZarrDtype::UInt8;  // numpy spells uint8 either way
  return std::nullopt;
}

bool is_float(ZarrDtype dtype) {
  return dtype == ZarrDtype::Float32 || dtype == ZarrDtype::Float64;
}

json compressor_json(const ZarrCompressor& c) {
  if (c.kind == ZarrCompressor::Kind::None) return nullptr;
  return {{"id", "zstd"}, {"level", c.level}};
}

json parse_json_file(const fs::path& path) {
  try {
    return json::parse(read_small_file(path));
  } catch (const json::exception& e) {
    throw FormatError(path.string() + ": not valid JSON: " + e.what());
  }
}

std::vector<std::uint8_t> zstd_decompress(std::span<const std::uint8_t> frame,
                                          const std::string& what) {
  const unsigned long long size = ZSTD_getFrameContentSize(frame.data(), frame.size());
  if (size == ZSTD_CONTENTSIZE_ERROR || size == ZSTD_CONTENTSIZE_UNKNOWN || size > kMaxChunkBytes) {
    throw FormatError(what + ": not a zstd frame with a known content size");
  }
  std::vector<std::uint8_t> out(static_cast<std::size_t>(size));
  const std::size_t n = ZSTD_decompress(out.data(), out.size(), frame.data(), frame.size());
  if (ZSTD_isError(n) || n != out.size()) throw FormatError(what + ": corrupt zstd chunk");
  return out;
}

}  // namespace

std::size_t dtype_size_bytes(ZarrDtype dtype) {
  switch (dtype) {
    case ZarrDtype::UInt8:
      return 1;
    case ZarrDtype::Int32:
    case ZarrDtype::Float32:
      return 4;
    case ZarrDtype::Int64:
    case ZarrDtype::Float64:
      return 8;
  }
  return 0;
}

std::string compressor_text(const ZarrCompressor& c) {
  return c.kind == ZarrCompressor::Kind::None ? "none" : "zstd(" + std::to_string(c.level) + ")";
}

std::string shape_text(const std::vector<std::uint64_t>& shape) {
  std::string s = "(";
  for (std::size_t i = 0; i < shape.size(); ++i) s += (i ? "," : "") + std::to_string(shape[i]);
  return s + ")";
}

void check_key(const std::string& key) {
  const bool ok =
      !key.empty() && key.front() != '.' && std::all_of(key.begin(), key.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
      });
  if (!ok) throw ConfigError("zarr array key '" + key + "': use letters, digits, '_', '-' or '.'");
}

std::vector<std::uint8_t> zstd_compress(ZSTD_CCtx* cctx, std::span<const std::uint8_t> raw,
                                        int level, const std::string& what) {
  std::vector<std::uint8_t> out(ZSTD_compressBound(raw.size()));
  const std::size_t n =
      ZSTD_compressCCtx(cctx, out.data(), out.size(), raw.data(), raw.size(), level);
  if (ZSTD_isError(n))
    throw FormatError(what + ": zstd compression failed: " + ZSTD_getErrorName(n));
  out.resize(n);
  // numcodecs 0.11's Zstd.decode sizes its output from the frame header.
  if (ZSTD_getFrameContentSize(out.data(), out.size()) != raw.size()) {
    throw FormatError(what + ": zstd frame lacks its content size");
  }
  return out;
}

ExistingArray read_existing_array(const fs::path& zarray_path, const std::string& name) {
  ExistingArray a;
  a.zarray = parse_json_file(zarray_path);
  const auto bad = [&](const std::string& why) {
    return FormatError(zarray_path.string() + ": " + name + ": " + why);
  };
  try {
    if (a.zarray.at("zarr_format").get<int>() != 2) throw bad("not zarr_format 2");
    const auto dtype = parse_dtype(a.zarray.at("dtype").get<std::string>());
    if (!dtype) throw bad("dtype " + a.zarray.at("dtype").dump() + " is not supported");
    a.dtype = *dtype;
    a.shape = a.zarray.at("shape").get<std::vector<std::uint64_t>>();
    const auto chunks = a.zarray.at("chunks").get<std::vector<std::uint64_t>>();
    if (a.shape.empty() || chunks.size() != a.shape.size() || chunks[0] == 0) {
      throw bad("shape " + shape_text(a.shape) + " / chunks " + shape_text(chunks) +
                " is not a step-major array");
    }
    if (!std::equal(chunks.begin() + 1, chunks.end(), a.shape.begin() + 1)) {
      throw bad("chunks " + shape_text(chunks) + " split more than the step dimension");
    }
    a.rows_per_chunk = chunks[0];
    if (a.zarray.value("order", "C") != "C") throw bad("order is not C");
    if (a.zarray.contains("filters") && !a.zarray.at("filters").is_null()) {
      throw bad("filters are not supported");
    }
    const auto& c = a.zarray.at("compressor");
    if (c.is_null()) {
      a.compressor = ZarrCompressor::none();
    } else if (c.at("id").get<std::string>() == "zstd" && !c.value("checksum", false)) {
      a.compressor = ZarrCompressor::zstd(c.at("level").get<int>());
    } else {
      throw bad("compressor " + c.dump() + " is not supported (only zstd or none)");
    }
    const std::string sep = a.zarray.value("dimension_separator", ".");
    if (sep != "." && sep != "/") throw bad("dimension_separator '" + sep + "'");
    a.separator = sep[0];
  } catch (const json::exception& e) {
    throw bad(std::string("malformed metadata: ") + e.what());
  }
  return a;
}

std::vector<std::uint8_t> read_chunk(const fs::path& path, const ZarrCompressor& compressor,
                                     std::size_t expected_bytes) {
  const std::string text = read_small_file(path);
  std::vector<std::uint8_t> raw(text.begin(), text.end());
  if (compressor.kind == ZarrCompressor::Kind::Zstd) raw = zstd_decompress(raw, path.string());
  if (raw.size() != expected_bytes) {
    throw FormatError(path.string() + ": chunk holds " + std::to_string(raw.size()) +
                      " bytes, expected " + std::to_string(expected_bytes));
  }
  return raw;
}

json new_zarray(const ZarrArraySpec& spec, std::uint64_t total_steps) {
  std::vector<std::uint64_t> shape{total_steps};
  std::vector<std::uint64_t> chunks{spec.rows_per_chunk};
  shape.insert(shape.end(), spec.row_shape.begin(), spec.row_shape.end());
  chunks.insert(chunks.end(), spec.row_shape.begin(), spec.row_shape.end());
  return {{"zarr_format", 2},
          {"shape", shape},
          {"chunks", chunks},
          {"dtype", zarr_dtype_string(spec.dtype)},
          {"compressor", compressor_json(spec.compressor)},
          {"fill_value", is_float(spec.dtype) ? json(0.0) : json(0)},
          {"order", "C"},
          {"filters", nullptr},
          {"dimension_separator", "."}};
}

json episode_ends_zarray(std::uint64_t count) {
  return {{"zarr_format", 2},
          {"shape", json::array({count})},
          {"chunks", json::array({std::max<std::uint64_t>(count, 1)})},
          {"dtype", "<i8"},
          {"compressor", nullptr},
          {"fill_value", 0},
          {"order", "C"},
          {"filters", nullptr},
          {"dimension_separator", "."}};
}

}  // namespace zarr_detail

}  // namespace seedumi
