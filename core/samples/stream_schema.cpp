#include "core/samples/stream_schema.hpp"

#include <algorithm>

#include "core/errors.hpp"

namespace seedumi {

std::size_t element_size(ColumnType type) {
  switch (type) {
    case ColumnType::Int64:
      return 8;
    case ColumnType::Int32:
      return 4;
    case ColumnType::UInt32:
      return 4;
    case ColumnType::Float64:
      return 8;
    case ColumnType::Text:
      return kEventTextBytes;
  }
  return 0;
}

std::string_view column_type_name(ColumnType type) {
  switch (type) {
    case ColumnType::Int64:
      return "int64";
    case ColumnType::Int32:
      return "int32";
    case ColumnType::UInt32:
      return "uint32";
    case ColumnType::Float64:
      return "float64";
    case ColumnType::Text:
      return "text";
  }
  return "unknown";
}

std::size_t StreamSchema::column_index(std::string_view column) const {
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (columns[i].name == column) return i;
  }
  throw ConfigError("stream '" + name + "' has no column '" + std::string(column) + "'");
}

namespace {
std::vector<ColumnSpec> time_columns() {
  return {{"t_device_ns", ColumnType::Int64, 1, "ns"}, {"t_host_ns", ColumnType::Int64, 1, "ns"}};
}

StreamSchema make(StreamKind kind, std::vector<ColumnSpec> extra, double rate_hz,
                  std::size_t chunk_rows) {
  StreamSchema s;
  s.name = std::string(stream_name(kind));
  s.columns = time_columns();
  s.columns.insert(s.columns.end(), extra.begin(), extra.end());
  s.nominal_rate_hz = rate_hz;
  s.chunk_rows = chunk_rows;
  return s;
}
}  // namespace

StreamSchema schema_for(StreamKind kind) {
  switch (kind) {
    case StreamKind::HumanEncoders:
    case StreamKind::RobotEncoders:
      return make(kind,
                  {{"seq", ColumnType::UInt32, 1, ""},
                   {"angle_rad", ColumnType::Float64, kJointCount, "rad"},
                   {"error_flags", ColumnType::UInt32, 1, "bitmask"}},
                  1000.0, 1024);
    case StreamKind::RobotCommands:
      return make(kind, {{"position_rad", ColumnType::Float64, kJointCount, "rad"}}, 1000.0, 1024);
    case StreamKind::RobotJointState:
      return make(kind,
                  {{"position_rad", ColumnType::Float64, kJointCount, "rad"},
                   {"effort_nm", ColumnType::Float64, kJointCount, "N.m"},
                   {"error_code", ColumnType::UInt32, 1, ""}},
                  1000.0, 1024);
    case StreamKind::WristPose:
      return make(kind,
                  {{"position_m", ColumnType::Float64, 3, "m"},
                   {"orientation_wxyz", ColumnType::Float64, 4, ""},
                   {"tracker_confidence", ColumnType::UInt32, 1, ""}},
                  200.0, 256);
    case StreamKind::Fisheye:
      return make(
          kind,
          {{"frame_index", ColumnType::Int64, 1, ""}, {"video_pts_us", ColumnType::Int64, 1, "us"}},
          30.0, 64);
    case StreamKind::Events:
      return make(kind,
                  {{"kind", ColumnType::Int32, 1, ""}, {"text", ColumnType::Text, 1, "utf-8"}}, 0.0,
                  16);
  }
  throw ConfigError("unknown stream kind");
}

ColumnBatch::ColumnBatch(const StreamSchema& schema) : columns_(schema.columns.size()) {}

void ColumnBatch::clear() {
  for (auto& c : columns_) c.clear();
  rows_ = 0;
}

void ColumnBatch::put(std::size_t column, const void* data, std::size_t bytes) {
  auto& c = columns_[column];
  const auto* p = static_cast<const std::byte*>(data);
  c.insert(c.end(), p, p + bytes);
}

namespace {
void put_time(ColumnBatch& b, const Timestamp& t) {
  b.put(0, &t.device_ns, sizeof t.device_ns);
  b.put(1, &t.host_ns, sizeof t.host_ns);
}
}  // namespace

void append_row(ColumnBatch& b, const EncoderSample& s) {
  put_time(b, s.t);
  b.put(2, &s.seq, sizeof s.seq);
  b.put(3, s.angle_rad.data(), sizeof s.angle_rad);
  b.put(4, &s.error_flags, sizeof s.error_flags);
  b.end_row();
}

void append_row(ColumnBatch& b, const JointCommandSample& s) {
  put_time(b, s.t);
  b.put(2, s.position_rad.data(), sizeof s.position_rad);
  b.end_row();
}

void append_row(ColumnBatch& b, const JointStateSample& s) {
  put_time(b, s.t);
  b.put(2, s.position_rad.data(), sizeof s.position_rad);
  b.put(3, s.effort_nm.data(), sizeof s.effort_nm);
  b.put(4, &s.error_code, sizeof s.error_code);
  b.end_row();
}

void append_row(ColumnBatch& b, const PoseSample& s) {
  put_time(b, s.t);
  b.put(2, s.position_m.data(), sizeof s.position_m);
  b.put(3, s.orientation_wxyz.data(), sizeof s.orientation_wxyz);
  b.put(4, &s.tracker_confidence, sizeof s.tracker_confidence);
  b.end_row();
}

void append_row(ColumnBatch& b, const FrameSample& s, std::int64_t video_pts_us) {
  put_time(b, s.t);
  const auto index = static_cast<std::int64_t>(s.frame_index);
  b.put(2, &index, sizeof index);
  b.put(3, &video_pts_us, sizeof video_pts_us);
  b.end_row();
}

void append_row(ColumnBatch& b, const EventSample& s) {
  put_time(b, s.t);
  const auto kind = static_cast<std::int32_t>(s.kind);
  b.put(2, &kind, sizeof kind);
  char text[kEventTextBytes] = {};
  std::memcpy(text, s.text.data(), std::min(s.text.size(), kEventTextBytes - 1));
  b.put(3, text, sizeof text);
  b.end_row();
}

}  // namespace seedumi
