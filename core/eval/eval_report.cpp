#include "core/eval/eval_report.hpp"

#include <cstdio>
#include <sstream>

#include "core/errors.hpp"

namespace seedumi {
namespace {

std::string cond(ExportCondition c) {
  return std::string(export_condition_name(c));
}

std::string fixed(double v, int digits = 3) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

CellResult result_of(const CellState& s) {
  CellResult r;
  r.task = s.cell.task;
  r.backbone = s.cell.backbone;
  r.condition = s.cell.condition;
  r.planned = s.planned;
  r.done = s.counted();
  r.successes = s.successes();
  r.failures = s.failures();
  r.unlabelled = s.unlabelled();
  if (r.labelled() > 0) r.rate = static_cast<double>(r.successes) / r.labelled();
  r.interval = wilson_interval(r.successes, r.labelled());
  return r;
}

template <typename Pred>
ReportMean mean_of(const std::string& name, const std::vector<CellResult>& cells, Pred pred) {
  ReportMean m{name, std::nullopt, 0};
  double sum = 0.0;
  for (const auto& c : cells)
    if (pred(c) && c.rate) {
      sum += *c.rate;
      ++m.cells;
    }
  if (m.cells > 0) m.rate = sum / m.cells;
  return m;
}

bool has_condition(const EvalReport& r, ExportCondition c) {
  for (const auto& x : r.conditions)
    if (x == c) return true;
  return false;
}

std::string end_of(const RolloutOutcome& o) {
  if (!o.status) return "episode deleted";
  return o.end + ", " + std::string(episode_status_name(*o.status));
}

std::string label_of(const std::optional<bool>& success) {
  if (!success) return "unlabelled";
  return *success ? "success" : "failure";
}

std::string mean_text(const ReportMean& m) {
  return m.rate ? fixed(*m.rate) + " (" + std::to_string(m.cells) + " cells)" : "-";
}

void markdown_matrix(std::ostringstream& md, const EvalReport& r) {
  md << "| task |";
  for (const auto& b : r.backbones)
    for (const auto c : r.conditions) md << " " << b << " " << cond(c) << " |";
  md << " task mean |\n|---|";
  for (std::size_t i = 0; i < r.backbones.size() * r.conditions.size(); ++i) md << "---|";
  md << "---|\n";
  for (std::size_t t = 0; t < r.tasks.size(); ++t) {
    md << "| " << r.tasks[t] << " |";
    for (const auto& b : r.backbones)
      for (const auto c : r.conditions) {
        const CellResult& x = r.cell(r.tasks[t], b, c);
        md << " " << x.successes << "/" << x.labelled() << " " << format_rate(x.rate, x.interval);
        if (x.unlabelled > 0) md << ", " << x.unlabelled << " unlabelled";
        if (x.done < x.planned) md << ", " << x.done << "/" << x.planned << " done";
        md << " |";
      }
    md << " " << mean_text(r.task_means[t]) << " |\n";
  }
}

}  // namespace

std::string format_rate(const std::optional<double>& rate, const RateInterval& interval) {
  if (!rate) return "-";
  return fixed(*rate) + " [" + fixed(interval.low) + ", " + fixed(interval.high) + "]";
}

const CellResult& EvalReport::cell(const std::string& task, const std::string& backbone,
                                   ExportCondition condition) const {
  for (const auto& c : cells)
    if (c.task == task && c.backbone == backbone && c.condition == condition) return c;
  throw ConfigError("campaign " + campaign + " has no cell " + task + " / " + backbone + " / " +
                    cond(condition));
}

std::optional<double> EvalReport::condition_mean(ExportCondition condition) const {
  for (const auto& m : condition_means)
    if (m.name == cond(condition)) return m.rate;
  return std::nullopt;
}

EvalReport build_report(const CampaignState& state) {
  EvalReport r;
  r.campaign = state.campaign.name;
  r.tasks = state.campaign.tasks;
  r.backbones = state.campaign.backbones;
  for (const auto& c : state.campaign.conditions) r.conditions.push_back(c.condition);
  for (const auto& s : state.cells) {
    r.cells.push_back(result_of(s));
    r.planned += s.planned;
    r.done += r.cells.back().done;
    for (const auto& o : s.rollouts)
      r.rollouts.push_back({s.cell.task, s.cell.backbone, s.cell.condition, o});
  }
  for (const auto& t : r.tasks)
    r.task_means.push_back(mean_of(t, r.cells, [&](const CellResult& c) { return c.task == t; }));
  for (const auto c : r.conditions)
    r.condition_means.push_back(
        mean_of(cond(c), r.cells, [&](const CellResult& x) { return x.condition == c; }));
  if (has_condition(r, ExportCondition::PMinus) && has_condition(r, ExportCondition::PPlus)) {
    for (const auto& t : r.tasks)
      for (const auto& b : r.backbones) {
        const auto& minus = r.cell(t, b, ExportCondition::PMinus);
        const auto& plus = r.cell(t, b, ExportCondition::PPlus);
        ReportLift lift{t, b, std::nullopt};
        if (minus.rate && plus.rate) lift.lift = *plus.rate - *minus.rate;
        r.lifts.push_back(lift);
      }
  }
  return r;
}

std::string report_markdown(const EvalReport& r) {
  std::ostringstream md;
  md << "# Evaluation campaign " << r.campaign << "\n\n"
     << r.done << " of " << r.planned << " rollouts done. Each cell: successes/labelled, the "
     << "success rate and its Wilson 95 % interval; unlabelled rollouts are listed apart and "
     << "count neither way (docs/EVALUATION.md).\n\n";
  markdown_matrix(md, r);
  md << "\n## Condition means\n\n| condition | mean success rate |\n|---|---|\n";
  for (const auto& m : r.condition_means) md << "| " << m.name << " | " << mean_text(m) << " |\n";
  if (!r.lifts.empty()) {
    md << "\n## P+ minus P- lift\n\n| task | backbone | lift |\n|---|---|---|\n";
    for (const auto& l : r.lifts)
      md << "| " << l.task << " | " << l.backbone << " | "
         << (l.lift ? (*l.lift >= 0 ? "+" : "") + fixed(*l.lift) : "-") << " |\n";
  }
  md << "\n## Rollouts\n\n| task | backbone | condition | episode | end | counts | label |\n"
     << "|---|---|---|---|---|---|---|\n";
  for (const auto& d : r.rollouts)
    md << "| " << d.task << " | " << d.backbone << " | " << cond(d.condition) << " | "
       << d.outcome.episode_uid << " | " << end_of(d.outcome) << " | "
       << (d.outcome.counts ? "yes" : "no (redone)") << " | " << label_of(d.outcome.success)
       << " |\n";
  return md.str();
}

std::string report_csv(const EvalReport& r) {
  std::ostringstream csv;
  csv << "task,backbone,condition,planned,done,successes,failures,unlabelled,rate,"
         "wilson_low,wilson_high\n";
  for (const auto& c : r.cells) {
    csv << c.task << "," << c.backbone << "," << cond(c.condition) << "," << c.planned << ","
        << c.done << "," << c.successes << "," << c.failures << "," << c.unlabelled << ","
        << (c.rate ? fixed(*c.rate, 4) : "") << "," << fixed(c.interval.low, 4) << ","
        << fixed(c.interval.high, 4) << "\n";
  }
  return csv.str();
}

}  // namespace seedumi
