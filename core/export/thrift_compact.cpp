#include "core/export/thrift_compact.hpp"

namespace seedumi::thrift {

void CompactWriter::varint(std::uint64_t v) {
  while (v >= 0x80) {
    out_.push_back(static_cast<char>((v & 0x7f) | 0x80));
    v >>= 7;
  }
  out_.push_back(static_cast<char>(v));
}

void CompactWriter::field_header(std::int16_t id, Type type) {
  const int delta = id - last_id_;
  const auto type_bits = static_cast<unsigned>(type);
  if (delta > 0 && delta <= 15) {
    out_.push_back(static_cast<char>((static_cast<unsigned>(delta) << 4) | type_bits));
  } else {
    out_.push_back(static_cast<char>(type_bits));
    varint(zigzag(id));
  }
  last_id_ = id;
}

void CompactWriter::field_i16(std::int16_t id, std::int16_t value) {
  field_header(id, Type::I16);
  varint(zigzag(value));
}

void CompactWriter::field_i32(std::int16_t id, std::int32_t value) {
  field_header(id, Type::I32);
  varint(zigzag(value));
}

void CompactWriter::field_i64(std::int16_t id, std::int64_t value) {
  field_header(id, Type::I64);
  varint(zigzag(value));
}

void CompactWriter::field_bool(std::int16_t id, bool value) {
  field_header(id, value ? Type::BoolTrue : Type::BoolFalse);
}

void CompactWriter::field_binary(std::int16_t id, std::string_view bytes) {
  field_header(id, Type::Binary);
  element_binary(bytes);
}

void CompactWriter::element_binary(std::string_view bytes) {
  varint(bytes.size());
  out_.append(bytes);
}

void CompactWriter::field_struct_begin(std::int16_t id) {
  field_header(id, Type::Struct);
  outer_ids_.push_back(last_id_);
  last_id_ = 0;
}

void CompactWriter::element_struct_begin() {
  outer_ids_.push_back(last_id_);
  last_id_ = 0;
}

void CompactWriter::field_list_begin(std::int16_t id, Type element, std::size_t size) {
  field_header(id, Type::List);
  const auto type_bits = static_cast<unsigned>(element);
  if (size < 15) {
    out_.push_back(static_cast<char>((size << 4) | type_bits));
  } else {
    out_.push_back(static_cast<char>(0xf0 | type_bits));
    varint(size);
  }
}

void CompactWriter::struct_end() {
  out_.push_back(0);  // field stop
  if (!outer_ids_.empty()) {
    last_id_ = outer_ids_.back();
    outer_ids_.pop_back();
  } else {
    last_id_ = 0;
  }
}

}  // namespace seedumi::thrift
