#include "drivers/policy/msgpack_numpy.hpp"

#include <cstring>

#include <msgpack.hpp>

#include "core/policy/policy.hpp"

namespace seedumi::openpi {
namespace {

[[noreturn]] void protocol(const std::string& what) {
  throw PolicyError(PolicyFailure::Protocol, what);
}

bool is_key_type(const msgpack::object& o) {
  return o.type == msgpack::type::STR || o.type == msgpack::type::BIN;
}
std::string key_of(const msgpack::object& o) {
  if (o.type == msgpack::type::STR) return std::string(o.via.str.ptr, o.via.str.size);
  if (o.type == msgpack::type::BIN) return std::string(o.via.bin.ptr, o.via.bin.size);
  return {};
}
const msgpack::object* find(const msgpack::object& map, std::string_view key) {
  for (std::uint32_t i = 0; i < map.via.map.size; ++i) {
    const auto& kv = map.via.map.ptr[i];
    if (is_key_type(kv.key) && key_of(kv.key) == key) return &kv.val;
  }
  return nullptr;
}

bool is_ndarray(const msgpack::object& o) {
  return o.type == msgpack::type::MAP && find(o, "__ndarray__") != nullptr;
}

NdArray to_ndarray(const msgpack::object& o, const std::string& what) {
  NdArray a;
  const auto* data = find(o, "data");
  const auto* dtype = find(o, "dtype");
  const auto* shape = find(o, "shape");
  if (!data || !dtype || !shape)
    protocol(what + ": an __ndarray__ map without data, dtype and shape");
  if (!is_key_type(*data)) protocol(what + ": __ndarray__ data is not bytes");
  if (!is_key_type(*dtype)) protocol(what + ": __ndarray__ dtype is not a string");
  if (shape->type != msgpack::type::ARRAY) protocol(what + ": __ndarray__ shape is not a list");
  a.data = key_of(*data);
  a.dtype = key_of(*dtype);
  for (std::uint32_t i = 0; i < shape->via.array.size; ++i) {
    const auto& d = shape->via.array.ptr[i];
    if (d.type != msgpack::type::POSITIVE_INTEGER) protocol(what + ": a shape entry is not >= 0");
    a.shape.push_back(static_cast<std::size_t>(d.via.u64));
  }
  return a;
}

nlohmann::json to_json(const msgpack::object& o, const std::string& what) {
  switch (o.type) {
    case msgpack::type::NIL:
      return nullptr;
    case msgpack::type::BOOLEAN:
      return o.via.boolean;
    case msgpack::type::POSITIVE_INTEGER:
      return o.via.u64;
    case msgpack::type::NEGATIVE_INTEGER:
      return o.via.i64;
    case msgpack::type::FLOAT32:
    case msgpack::type::FLOAT64:
      return o.via.f64;
    case msgpack::type::STR:
    case msgpack::type::BIN:
      return key_of(o);
    case msgpack::type::ARRAY: {
      nlohmann::json j = nlohmann::json::array();
      for (std::uint32_t i = 0; i < o.via.array.size; ++i)
        j.push_back(to_json(o.via.array.ptr[i], what));
      return j;
    }
    case msgpack::type::MAP: {
      if (is_ndarray(o)) {
        const NdArray a = to_ndarray(o, what);
        return {{"__ndarray__", true},
                {"dtype", a.dtype},
                {"shape", a.shape},
                {"bytes", a.data.size()}};
      }
      if (const auto* g = find(o, "__npgeneric__"); g && find(o, "data"))
        return to_json(*find(o, "data"), what);
      nlohmann::json j = nlohmann::json::object();
      for (std::uint32_t i = 0; i < o.via.map.size; ++i) {
        const auto& kv = o.via.map.ptr[i];
        j[is_key_type(kv.key) ? key_of(kv.key) : to_json(kv.key, what).dump()] =
            to_json(kv.val, what);
      }
      return j;
    }
    case msgpack::type::EXT:
      protocol(what + ": a msgpack ext value, which openpi does not send");
  }
  return nullptr;
}

template <typename T>
void widen(const std::string& data, std::vector<double>& out) {
  for (std::size_t i = 0; i < out.size(); ++i) {
    T v;
    std::memcpy(&v, data.data() + i * sizeof(T), sizeof(T));
    out[i] = static_cast<double>(v);
  }
}

}  // namespace

std::size_t dtype_size(std::string_view d) {
  if (d.size() < 3) return 0;
  const char kind = d[1];
  if (kind != 'b' && kind != 'u' && kind != 'i' && kind != 'f') return 0;
  const int n = std::atoi(std::string(d.substr(2)).c_str());
  return n == 1 || n == 2 || n == 4 || n == 8 ? static_cast<std::size_t>(n) : 0;
}

std::size_t NdArray::element_count() const {
  std::size_t n = 1;
  for (std::size_t d : shape) n *= d;
  return n;
}

std::vector<double> NdArray::to_doubles() const {
  const std::size_t size = dtype_size(dtype);
  if (size == 0 || dtype[0] == '>')
    protocol("array of dtype '" + dtype +
             "': the studio reads little-endian bool, int and float arrays only");
  if (dtype == "<f2") protocol("array of dtype '<f2': float16 actions are not supported");
  const std::size_t n = element_count();
  if (data.size() != n * size)
    protocol("array of dtype " + dtype + " and " + std::to_string(n) + " elements has " +
             std::to_string(data.size()) + " bytes, not " + std::to_string(n * size));
  std::vector<double> out(n);
  const char kind = dtype[1];
  if (kind == 'f') {
    if (size == 4)
      widen<float>(data, out);
    else
      widen<double>(data, out);
  } else if (kind == 'u' || kind == 'b') {
    if (size == 1)
      widen<std::uint8_t>(data, out);
    else if (size == 2)
      widen<std::uint16_t>(data, out);
    else if (size == 4)
      widen<std::uint32_t>(data, out);
    else
      widen<std::uint64_t>(data, out);
  } else {
    if (size == 1)
      widen<std::int8_t>(data, out);
    else if (size == 2)
      widen<std::int16_t>(data, out);
    else if (size == 4)
      widen<std::int32_t>(data, out);
    else
      widen<std::int64_t>(data, out);
  }
  return out;
}

struct MapWriter::Impl {
  msgpack::sbuffer buffer;
  msgpack::sbuffer body;
  msgpack::packer<msgpack::sbuffer> pk{body};
  std::uint32_t entries = 0;
  void key(std::string_view k) {
    pk.pack_str(static_cast<std::uint32_t>(k.size()));
    pk.pack_str_body(k.data(), static_cast<std::uint32_t>(k.size()));
    ++entries;
  }
  void bin_key(std::string_view k) {
    pk.pack_bin(static_cast<std::uint32_t>(k.size()));
    pk.pack_bin_body(k.data(), static_cast<std::uint32_t>(k.size()));
  }
};

MapWriter::MapWriter() : impl_(new Impl) {}
MapWriter::~MapWriter() {
  delete impl_;
}

void MapWriter::array(std::string_view key, std::string_view dtype,
                      std::span<const std::size_t> shape, std::span<const std::uint8_t> bytes) {
  Impl& m = *impl_;
  m.key(key);
  m.pk.pack_map(4);
  m.bin_key("__ndarray__");
  m.pk.pack_true();
  m.bin_key("data");
  m.pk.pack_bin(static_cast<std::uint32_t>(bytes.size()));
  m.pk.pack_bin_body(reinterpret_cast<const char*>(bytes.data()),
                     static_cast<std::uint32_t>(bytes.size()));
  m.bin_key("dtype");
  m.pk.pack_str(static_cast<std::uint32_t>(dtype.size()));
  m.pk.pack_str_body(dtype.data(), static_cast<std::uint32_t>(dtype.size()));
  m.bin_key("shape");
  m.pk.pack_array(static_cast<std::uint32_t>(shape.size()));
  for (std::size_t d : shape) m.pk.pack_uint64(d);
}

void MapWriter::array_f32(std::string_view key, std::span<const std::size_t> shape,
                          std::span<const double> values) {
  std::vector<float> f(values.begin(), values.end());
  array(key, "<f4", shape,
        {reinterpret_cast<const std::uint8_t*>(f.data()), f.size() * sizeof(float)});
}

void MapWriter::string(std::string_view key, std::string_view value) {
  impl_->key(key);
  impl_->pk.pack_str(static_cast<std::uint32_t>(value.size()));
  impl_->pk.pack_str_body(value.data(), static_cast<std::uint32_t>(value.size()));
}

void MapWriter::integer(std::string_view key, std::int64_t value) {
  impl_->key(key);
  impl_->pk.pack_int64(value);
}

std::string MapWriter::finish() {
  Impl& m = *impl_;
  msgpack::sbuffer out;
  msgpack::packer<msgpack::sbuffer> head(out);
  head.pack_map(m.entries);
  std::string s(out.data(), out.size());
  s.append(m.body.data(), m.body.size());
  m.body.clear();
  m.entries = 0;
  return s;
}

const NdArray* Message::array(std::string_view key) const {
  for (const auto& [k, a] : arrays)
    if (k == key) return &a;
  return nullptr;
}

Message read_message(std::string_view bytes, std::string_view what_view) {
  const std::string what(what_view);
  msgpack::object_handle h;
  try {
    h = msgpack::unpack(bytes.data(), bytes.size());
  } catch (const std::exception& e) {
    protocol(what + ": not msgpack (" + e.what() + ")");
  }
  const msgpack::object& o = h.get();
  if (o.type != msgpack::type::MAP) protocol(what + ": not a msgpack map");
  Message m;
  for (std::uint32_t i = 0; i < o.via.map.size; ++i) {
    const auto& kv = o.via.map.ptr[i];
    if (!is_key_type(kv.key)) protocol(what + ": a map key that is not a string");
    const std::string key = key_of(kv.key);
    if (is_ndarray(kv.val))
      m.arrays.emplace_back(key, to_ndarray(kv.val, what + " '" + key + "'"));
    else
      m.fields[key] = to_json(kv.val, what + " '" + key + "'");
  }
  return m;
}

}  // namespace seedumi::openpi
