#pragma once
// openpi's msgpack encoding of numpy arrays (openpi_client/msgpack_numpy.py):
// an array is a map with the byte-string keys __ndarray__ (true), data (the
// raw bytes, C order), dtype (numpy's dtype.str: "|u1", "<f4", ...) and shape
// (an array of ints); a numpy scalar is __npgeneric__, data (the value) and
// dtype. Plain strings, numbers, maps and lists are themselves. Python's
// msgpack packs bytes keys as bin and str keys as str: both are accepted as
// keys here, and the four array keys are written as bin like numpy's side.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace seedumi::openpi {

struct NdArray {
  std::string dtype;  // numpy dtype.str
  std::vector<std::size_t> shape;
  std::string data;  // raw bytes, C order
  std::size_t element_count() const;
  // The values as doubles; PolicyError(Protocol) for a dtype that is not bool,
  // an int or a float, big-endian, or data that does not fill the shape.
  std::vector<double> to_doubles() const;
};

std::size_t dtype_size(std::string_view dtype);  // 0 for dtypes the studio does not read

// A msgpack map being written, key by key. Values: arrays (bytes with their
// dtype and shape), strings, numbers, and nested maps.
class MapWriter {
 public:
  MapWriter();
  ~MapWriter();
  MapWriter(const MapWriter&) = delete;
  MapWriter& operator=(const MapWriter&) = delete;
  void array(std::string_view key, std::string_view dtype, std::span<const std::size_t> shape,
             std::span<const std::uint8_t> bytes);
  void array_f32(std::string_view key, std::span<const std::size_t> shape,
                 std::span<const double> values);
  void string(std::string_view key, std::string_view value);
  void integer(std::string_view key, std::int64_t value);
  // The finished map; the writer is then empty again.
  std::string finish();

 private:
  struct Impl;
  Impl* impl_;
};

struct Message {
  std::vector<std::pair<std::string, NdArray>> arrays;  // top-level array values, in order
  nlohmann::json fields = nlohmann::json::object();     // every other value (nested arrays:
                                                        // {"__ndarray__", dtype, shape, bytes})
  const NdArray* array(std::string_view key) const;
};

// PolicyError(Protocol) naming what is wrong when `bytes` is not a msgpack map.
Message read_message(std::string_view bytes, std::string_view what);

}  // namespace seedumi::openpi
