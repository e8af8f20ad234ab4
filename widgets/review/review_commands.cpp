#include "widgets/review/review_commands.hpp"

namespace seedumi {

TrimCommand::TrimCommand(Apply apply, TrimSpan before, TrimSpan after, const QString& text)
    : QUndoCommand(text), apply_(std::move(apply)), before_(before), after_(after) {}

MarkerCommand::MarkerCommand(Apply apply, std::vector<std::int64_t> before,
                             std::vector<std::int64_t> after, const QString& text)
    : QUndoCommand(text),
      apply_(std::move(apply)),
      before_(std::move(before)),
      after_(std::move(after)) {}

}  // namespace seedumi
