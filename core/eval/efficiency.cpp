#include "core/eval/efficiency.hpp"

#include <algorithm>
#include <cstdio>
#include <map>
#include <sstream>

namespace seedumi {
namespace {

constexpr const char* kSeedUmi = "SEED-UMI";
constexpr const char* kTeleop = "T";

const char* method_of(EpisodeKind kind) {
  if (kind == EpisodeKind::HumanDemo) return kSeedUmi;
  if (kind == EpisodeKind::Teleoperation) return kTeleop;
  return nullptr;
}

bool finished(const EpisodeRecord& e) {
  return e.ended_ns && *e.ended_ns >= e.started_ns &&
         (e.status == EpisodeStatus::Complete || e.status == EpisodeStatus::Recovered);
}

struct Span {
  TimeNs first_start = 0;
  TimeNs last_end = 0;
  int episodes = 0;
  int successes = 0;
  int unlabelled = 0;
};

void add_to(Span& s, const EpisodeRecord& e) {
  if (s.episodes == 0 || e.started_ns < s.first_start) s.first_start = e.started_ns;
  if (s.episodes == 0 || *e.ended_ns > s.last_end) s.last_end = *e.ended_ns;
  ++s.episodes;
  if (e.success == true) ++s.successes;
  if (!e.success) ++s.unlabelled;
}

// Spans keyed by what they sum into (a method, or a method and an operator),
// then by session: a sessionless episode is a span of its own (its uid).
using SpanKey = std::pair<std::string, std::string>;  // (operator or "", session or uid)
using Spans = std::map<SpanKey, Span>;

EfficiencyRow row_of(const std::string& method, const std::string& op, const Spans& spans) {
  EfficiencyRow r{method, op, 0, 0, 0, 0, 0.0, std::nullopt};
  for (const auto& [key, s] : spans) {
    if (key.first != op) continue;
    ++r.sessions;
    r.episodes += s.episodes;
    r.successes += s.successes;
    r.unlabelled += s.unlabelled;
    r.collection_s += static_cast<double>(s.last_end - s.first_start) / 1e9;
  }
  if (r.collection_s > 0.0)
    r.successes_per_window = r.successes / (r.collection_s / kEfficiencyWindowS);
  return r;
}

std::string fixed(double v, int digits) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string opt(const std::optional<double>& v, int digits = 2) {
  return v ? fixed(*v, digits) : "-";
}

}  // namespace

EfficiencyReport compute_efficiency(const std::vector<EpisodeRecord>& episodes,
                                    const std::string& task,
                                    const std::optional<PolicySuccess>& policy) {
  // Per method: spans of the whole method (operator "") and per operator.
  std::map<std::string, Spans> by_method;
  std::map<std::string, std::vector<std::string>> operators;
  for (const auto& e : episodes) {
    const char* method = method_of(e.kind);
    // Task demos only: a calibration demo (no task) is not what the throughput counts.
    if (!method || !finished(e) || (task.empty() ? e.task.empty() : e.task != task)) continue;
    const std::string span = e.session_uid.empty() ? "episode:" + e.uid : e.session_uid;
    Spans& spans = by_method[method];
    add_to(spans[{"", span}], e);
    const std::string op = e.operator_name.empty() ? "(none)" : e.operator_name;
    add_to(spans[{op, span}], e);
    auto& ops = operators[method];
    if (std::find(ops.begin(), ops.end(), op) == ops.end()) ops.push_back(op);
  }
  EfficiencyReport r;
  for (const char* method : {kSeedUmi, kTeleop}) {
    r.methods.push_back(row_of(method, "", by_method[method]));
    auto ops = operators[method];
    std::sort(ops.begin(), ops.end());
    for (const auto& op : ops) r.operators.push_back(row_of(method, op, by_method[method]));
  }
  const auto& seed = r.methods[0].successes_per_window;
  const auto& teleop = r.methods[1].successes_per_window;
  if (seed && teleop && *teleop > 0.0) r.raw_ratio = *seed / *teleop;
  r.policy = policy;
  if (policy && policy->p_plus && policy->t && *policy->t > 0.0) {
    const double weight = *policy->p_plus / *policy->t;
    if (r.raw_ratio) r.normalised_ratio = *r.raw_ratio * weight;
    if (seed) r.normalised_seed_umi_per_window = *seed * weight;
  }
  return r;
}

std::string efficiency_markdown(const EfficiencyReport& r) {
  std::ostringstream md;
  md << "# Collection efficiency\n\n"
     << "Successful demos per 30 minutes of collection time (per session: first episode start "
        "to last episode end; docs/EVALUATION.md).\n\n"
     << "| method | operator | sessions | episodes | successes | unlabelled | collection min | "
        "successes / 30 min |\n|---|---|---|---|---|---|---|---|\n";
  auto line = [&](const EfficiencyRow& x) {
    md << "| " << x.method << " | " << (x.operator_name.empty() ? "all" : x.operator_name) << " | "
       << x.sessions << " | " << x.episodes << " | " << x.successes << " | " << x.unlabelled
       << " | " << fixed(x.collection_s / 60.0, 1) << " | " << opt(x.successes_per_window, 1)
       << " |\n";
  };
  for (const auto& x : r.methods) line(x);
  for (const auto& x : r.operators) line(x);
  md << "\nRaw ratio SEED-UMI / T: " << opt(r.raw_ratio) << "x\n";
  if (r.policy) {
    md << "\nRollout success in campaign " << r.policy->campaign << ": P+ "
       << opt(r.policy->p_plus, 3) << ", T " << opt(r.policy->t, 3) << "\n\n"
       << "Success-normalised ratio (raw x P+ / T): " << opt(r.normalised_ratio) << "x\n";
  }
  return md.str();
}

std::string efficiency_csv(const EfficiencyReport& r) {
  std::ostringstream csv;
  csv << "method,operator,sessions,episodes,successes,unlabelled,collection_s,"
         "successes_per_30min\n";
  auto line = [&](const EfficiencyRow& x) {
    csv << x.method << "," << x.operator_name << "," << x.sessions << "," << x.episodes << ","
        << x.successes << "," << x.unlabelled << "," << fixed(x.collection_s, 3) << ","
        << (x.successes_per_window ? fixed(*x.successes_per_window, 4) : "") << "\n";
  };
  for (const auto& x : r.methods) line(x);
  for (const auto& x : r.operators) line(x);
  csv << "ratio,raw,,,,,," << (r.raw_ratio ? fixed(*r.raw_ratio, 4) : "") << "\n";
  csv << "ratio,success_normalised,,,,,,"
      << (r.normalised_ratio ? fixed(*r.normalised_ratio, 4) : "") << "\n";
  return csv.str();
}

}  // namespace seedumi
