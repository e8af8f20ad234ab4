#include "widgets/review/review_commands.hpp"

namespace seedumi {

TrimCommand::TrimCommand(Apply apply, TrimSpan before, TrimSpan after, const QString& text)
    : QUndoCommand(text), apply_(std::move(apply)), before_(before), after_(after) {}

MarkerCommand::MarkerCommand(MarkerOps ops, Action action, EpisodeMarker marker,
                             const QString& text, Start start)
    : QUndoCommand(text),
      ops_(std::move(ops)),
      action_(action),
      marker_(std::move(marker)),
      start_(start) {}

void MarkerCommand::redo() {
  if (start_ == Start::Applied) {  // QUndoStack::push's redo: done already
    start_ = Start::NotApplied;
    return;
  }
  action_ == Action::Add ? put() : take();
}

void MarkerCommand::put() {
  const auto id = ops_.add(marker_.t_ns, marker_.label);
  if (id) {
    marker_.id = *id;
  } else {
    setObsolete(true);
  }
}

void MarkerCommand::take() {
  if (!ops_.remove(marker_.id)) setObsolete(true);
}

}  // namespace seedumi
