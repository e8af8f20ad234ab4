#pragma once
// Undoable review edits. A trim command holds the span before and after;
// redo and undo each hand one of them to `apply`, which writes the catalog at
// once, so the catalog always holds what the screen shows.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include <QUndoCommand>

#include "core/catalog/catalog_types.hpp"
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

// Adding a catalog marker (redo adds, undo removes) or removing one (the
// reverse). Each step writes the catalog at once through MarkerOps. Putting
// a removed marker back makes a new catalog row (a new id, the same time and
// label), which the command then follows. The panel writes the first step
// before pushing (Applied): a refusal then pushes nothing and keeps the redo
// history. A later undo or redo the catalog refuses makes the command
// obsolete, so QUndoStack drops it instead of keeping a step that no longer
// matches the catalog.
struct MarkerOps {
  // The new marker's id; nullopt when the catalog refused (the op says why).
  std::function<std::optional<std::int64_t>(TimeNs t_ns, const std::string& label)> add;
  // false when the catalog refused.
  std::function<bool(std::int64_t marker_id)> remove;
};

class MarkerCommand final : public QUndoCommand {
 public:
  enum class Action : std::uint8_t { Add = 0, Remove };
  // Applied: the action is already in the catalog (`marker` is the row it
  // added or removed); the push's redo then writes nothing.
  enum class Start : std::uint8_t { Applied = 0, NotApplied };
  MarkerCommand(MarkerOps ops, Action action, EpisodeMarker marker, const QString& text,
                Start start = Start::NotApplied);
  void redo() override;
  void undo() override { action_ == Action::Add ? take() : put(); }
  const EpisodeMarker& marker() const { return marker_; }

 private:
  void put();
  void take();
  MarkerOps ops_;
  Action action_;
  EpisodeMarker marker_;
  Start start_;
};

}  // namespace seedumi
