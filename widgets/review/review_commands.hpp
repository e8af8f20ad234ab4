#pragma once
// Undoable review edits. A trim command holds the span before and after;
// redo and undo each hand one of them to `apply`, which writes the catalog at
// once, so the catalog always holds what the screen shows.
#include <functional>
#include <vector>

#include <QUndoCommand>

#include "core/review/trim.hpp"

namespace seedumi {

class TrimCommand final : public QUndoCommand {
 public:
  using Apply = std::function<void(const TrimSpan&)>;
  TrimCommand(Apply apply, TrimSpan before, TrimSpan after, const QString& text);
  void undo() override { apply_(before_); }
  void redo() override { apply_(after_); }

 private:
  Apply apply_;
  TrimSpan before_;
  TrimSpan after_;
};

class MarkerCommand final : public QUndoCommand {
 public:
  using Apply = std::function<void(const std::vector<std::int64_t>&)>;
  MarkerCommand(Apply apply, std::vector<std::int64_t> before, std::vector<std::int64_t> after,
                const QString& text);
  void undo() override { apply_(before_); }
  void redo() override { apply_(after_); }

 private:
  Apply apply_;
  std::vector<std::int64_t> before_;
  std::vector<std::int64_t> after_;
};

}  // namespace seedumi
