// Names of kinds and statuses, uid helpers, and the validation and row
// reading shared by the catalog's feature files.
#include <array>
#include <cstdio>
#include <ctime>

#include "core/catalog/catalog_internal.hpp"
#include "core/errors.hpp"

namespace seedumi {
namespace {

constexpr std::array<std::string_view, kEpisodeKindCount> kKindNames{
    "human_demo", "robot_replay", "babbling", "teleoperation", "rollout"};
constexpr std::array<std::string_view, kEpisodeStatusCount> kStatusNames{"recording", "complete",
                                                                         "recovered", "discarded"};

std::string make_uid(std::string_view prefix, TimeNs realtime_ns, std::uint32_t random) {
  if (realtime_ns < 0) {
    throw ConfigError("cannot make a " + std::string(prefix) +
                      " uid for a time before 1970 (realtime " + std::to_string(realtime_ns) +
                      " ns): is the clock set?");
  }
  const std::time_t seconds = static_cast<std::time_t>(realtime_ns / kNsPerSecond);
  const int millis = static_cast<int>((realtime_ns % kNsPerSecond) / kNsPerMs);
  std::tm tm{};
  gmtime_r(&seconds, &tm);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*s-%04d%02d%02dT%02d%02d%02d-%03d-%08x",
                static_cast<int>(prefix.size()), prefix.data(), tm.tm_year + 1900, tm.tm_mon + 1,
                tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, millis, random);
  return buf;
}

}  // namespace

std::string_view episode_kind_name(EpisodeKind kind) {
  return kKindNames.at(static_cast<std::size_t>(kind));
}

std::optional<EpisodeKind> episode_kind_from_name(std::string_view name) {
  for (std::size_t i = 0; i < kKindNames.size(); ++i) {
    if (kKindNames[i] == name) return static_cast<EpisodeKind>(i);
  }
  return std::nullopt;
}

std::string_view episode_status_name(EpisodeStatus status) {
  return kStatusNames.at(static_cast<std::size_t>(status));
}

std::optional<EpisodeStatus> episode_status_from_name(std::string_view name) {
  for (std::size_t i = 0; i < kStatusNames.size(); ++i) {
    if (kStatusNames[i] == name) return static_cast<EpisodeStatus>(i);
  }
  return std::nullopt;
}

namespace {
constexpr std::array<std::string_view, 4> kMappingStatusNames{"candidate", "active", "retired",
                                                              "rejected"};
}  // namespace

std::string_view mapping_status_name(MappingStatus status) {
  return kMappingStatusNames.at(static_cast<std::size_t>(status));
}

std::optional<MappingStatus> mapping_status_from_name(std::string_view name) {
  for (std::size_t i = 0; i < kMappingStatusNames.size(); ++i) {
    if (kMappingStatusNames[i] == name) return static_cast<MappingStatus>(i);
  }
  return std::nullopt;
}

namespace {

// The export enums start at 1, so index = value - 1; an out-of-range value
// (a cast from an int) has no name rather than a wrong one.
template <typename Enum, std::size_t N>
std::string_view name_from_one(const std::array<std::string_view, N>& names, Enum value) {
  const auto index = static_cast<std::size_t>(value);
  return index >= 1 && index <= N ? names[index - 1] : std::string_view();
}

template <typename Enum, std::size_t N>
std::optional<Enum> enum_from_one(const std::array<std::string_view, N>& names,
                                  std::string_view name) {
  for (std::size_t i = 0; i < N; ++i) {
    if (names[i] == name) return static_cast<Enum>(i + 1);
  }
  return std::nullopt;
}

constexpr std::array<std::string_view, 4> kExportFormatNames{"lerobot", "act", "robomimic", "zarr"};
constexpr std::array<std::string_view, 3> kExportConditionNames{"T", "P-", "P+"};
constexpr std::array<std::string_view, 4> kExportStatusNames{"writing", "complete", "failed",
                                                             "cancelled"};

}  // namespace

std::string_view export_format_name(ExportFormat format) {
  return name_from_one(kExportFormatNames, format);
}

std::optional<ExportFormat> export_format_from_name(std::string_view name) {
  return enum_from_one<ExportFormat>(kExportFormatNames, name);
}

std::string_view export_condition_name(ExportCondition condition) {
  return name_from_one(kExportConditionNames, condition);
}

std::optional<ExportCondition> export_condition_from_name(std::string_view name) {
  return enum_from_one<ExportCondition>(kExportConditionNames, name);
}

std::string_view export_status_name(ExportStatus status) {
  return name_from_one(kExportStatusNames, status);
}

std::optional<ExportStatus> export_status_from_name(std::string_view name) {
  return enum_from_one<ExportStatus>(kExportStatusNames, name);
}

std::string make_episode_uid(TimeNs realtime_ns, std::uint32_t random) {
  return make_uid("ep", realtime_ns, random);
}

std::string make_session_uid(TimeNs realtime_ns, std::uint32_t random) {
  return make_uid("ss", realtime_ns, random);
}

std::string make_mapping_uid(TimeNs realtime_ns, std::uint32_t random) {
  return make_uid("map", realtime_ns, random);
}

std::string make_export_uid(TimeNs realtime_ns, std::uint32_t random) {
  return make_uid("exp", realtime_ns, random);
}

namespace catalog_detail {

using catalog_sql::Database;
using catalog_sql::Statement;

const char* const kEpisodeColumns =
    "id, uid, session_uid, kind, task, object, operator, started_ns, ended_ns, status, "
    "status_before_discard, success, trim_in_ns, trim_out_ns, notes, relative_path, "
    "mapping_uid, created_ns, updated_ns";

EpisodeRecord read_episode(const Database& db, const Statement& row) {
  EpisodeRecord e;
  e.id = row.column_int64(0);
  e.uid = row.column_text(1);
  e.session_uid = row.column_text(2);
  // The CHECK constraints keep these valid; a hand-edited file may not.
  const auto kind = episode_kind_from_name(row.column_text(3));
  const auto status = episode_status_from_name(row.column_text(9));
  if (!kind || !status) {
    throw FormatError("catalog " + db.name() + ": episode '" + e.uid + "' has unknown kind '" +
                      row.column_text(3) + "' or status '" + row.column_text(9) + "'");
  }
  e.kind = *kind;
  e.status = *status;
  e.task = row.column_text(4);
  e.object = row.column_text(5);
  e.operator_name = row.column_text(6);
  e.started_ns = row.column_int64(7);
  e.ended_ns = row.column_optional_int64(8);
  if (!row.is_null(10)) e.status_before_discard = episode_status_from_name(row.column_text(10));
  if (!row.is_null(11)) e.success = row.column_int64(11) != 0;
  e.trim_in_ns = row.column_optional_int64(12);
  e.trim_out_ns = row.column_optional_int64(13);
  e.notes = row.column_text(14);
  e.relative_path = row.column_text(15);
  e.mapping_uid = row.column_text(16);
  e.created_ns = row.column_int64(17);
  e.updated_ns = row.column_int64(18);
  return e;
}

std::optional<EpisodeRecord> find_episode(Database& db, std::string_view uid) {
  Statement query(db, std::string("SELECT ") + kEpisodeColumns + " FROM episodes WHERE uid = ?");
  query.bind_text(1, uid);
  if (!query.step()) return std::nullopt;
  return read_episode(db, query);
}

EpisodeRecord require_episode(Database& db, std::string_view uid) {
  auto episode = find_episode(db, uid);
  if (!episode) {
    throw ConfigError("catalog " + db.name() + " has no episode with uid '" + std::string(uid) +
                      "'");
  }
  return *std::move(episode);
}

void check_uid(std::string_view what, std::string_view uid) {
  const auto bad = [&](const std::string& why) {
    throw ConfigError(std::string(what) + " '" + std::string(uid) + "' is not a valid uid: " + why);
  };
  if (uid.empty()) bad("it is empty");
  if (uid.size() > 128) bad("it is longer than 128 characters");
  if (uid.front() == '.') bad("it starts with '.'");
  for (const char c : uid) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '-' || c == '_' || c == '.';
    if (!ok) bad("only letters, digits, '-', '_' and '.' are allowed (it names a folder)");
  }
}

void check_identifier(std::string_view what, std::string_view name) {
  bool ok = !name.empty() && name.size() <= 64 && name.front() >= 'a' && name.front() <= 'z';
  for (const char c : name) {
    ok = ok && ((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_');
  }
  if (!ok) {
    throw ConfigError(std::string(what) + " '" + std::string(name) +
                      "' is not valid: use 1 to 64 of a-z, 0-9 and '_', starting with a letter");
  }
}

void check_relative_path(std::string_view uid, std::string_view relative_path) {
  const std::filesystem::path p(relative_path);
  const auto normal = p.lexically_normal();
  bool escapes = false;
  for (const auto& part : normal) escapes = escapes || part == "..";
  // empty_bin hands this path to a callback that deletes it: it must never
  // name the data root itself or anything outside it.
  if (relative_path.empty() || p.is_absolute() || p.has_root_name() || escapes || normal == "." ||
      normal.empty()) {
    throw ConfigError("episode '" + std::string(uid) + "': folder path '" +
                      std::string(relative_path) +
                      "' must be relative to the data root and stay inside it");
  }
}

void check_trim(std::string_view uid, std::optional<TimeNs> trim_in_ns,
                std::optional<TimeNs> trim_out_ns) {
  const std::string who = "episode '" + std::string(uid) + "': ";
  if (trim_in_ns && *trim_in_ns < 0) {
    throw ConfigError(who + "trim in " + std::to_string(*trim_in_ns) + " ns is negative");
  }
  if (trim_out_ns && *trim_out_ns < 0) {
    throw ConfigError(who + "trim out " + std::to_string(*trim_out_ns) + " ns is negative");
  }
  if (trim_in_ns && trim_out_ns && *trim_in_ns >= *trim_out_ns) {
    throw ConfigError(who + "trim in " + std::to_string(*trim_in_ns) +
                      " ns must be before trim out " + std::to_string(*trim_out_ns) + " ns");
  }
}

void ensure_operator(Database& db, std::string_view name) {
  if (name.empty()) return;
  Statement insert(db, "INSERT OR IGNORE INTO operators (name, created_ns) VALUES (?, ?)");
  insert.bind_text(1, name).bind_int64(2, realtime_now_ns()).run();
}

}  // namespace catalog_detail
}  // namespace seedumi
