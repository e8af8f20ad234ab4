#pragma once
// A write-only encoder for the Thrift compact protocol, just enough for the
// Parquet footer and page headers (parquet.thrift). Parquet has no schema-less
// form: the structs are spelled out field by field by the caller, who passes
// each field's id from parquet.thrift.
//
// Compact protocol in short: a field header is one byte (field-id delta << 4 |
// type) when the id grows by 1..15, else the type byte and a zigzag varint id;
// integers are zigzag varints; binary is a varint length and the bytes; bools
// live in the field header's type nibble; a struct ends with a 0 byte.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace seedumi::thrift {

class CompactWriter {
 public:
  // Element types as they appear in field headers and list headers.
  enum class Type : std::uint8_t {
    BoolTrue = 1,
    BoolFalse = 2,
    Byte = 3,
    I16 = 4,
    I32 = 5,
    I64 = 6,
    Double = 7,
    Binary = 8,
    List = 9,
    Set = 10,
    Map = 11,
    Struct = 12,
  };

  // Fields of the current struct. Ids must grow within one struct.
  void field_i16(std::int16_t id, std::int16_t value);
  void field_i32(std::int16_t id, std::int32_t value);
  void field_i64(std::int16_t id, std::int64_t value);
  void field_bool(std::int16_t id, bool value);
  void field_binary(std::int16_t id, std::string_view bytes);
  // Opens a nested struct as field `id`; close it with struct_end().
  void field_struct_begin(std::int16_t id);
  // Opens a list field of `size` elements of `element`; then write exactly
  // `size` elements with the element_* calls (structs: element_struct_begin).
  void field_list_begin(std::int16_t id, Type element, std::size_t size);

  void element_i32(std::int32_t value) { varint(zigzag(value)); }
  void element_binary(std::string_view bytes);
  void element_struct_begin();

  // Ends the struct opened last (or the top-level one when none is open).
  void struct_end();

  const std::string& bytes() const { return out_; }

 private:
  static std::uint64_t zigzag(std::int64_t v) {
    return (static_cast<std::uint64_t>(v) << 1) ^ static_cast<std::uint64_t>(v >> 63);
  }
  void varint(std::uint64_t v);
  void field_header(std::int16_t id, Type type);

  std::string out_;
  std::int16_t last_id_ = 0;
  std::vector<std::int16_t> outer_ids_;  // last field id of each enclosing struct
};

}  // namespace seedumi::thrift
