// ReviewPanel: trims, markers and keys (the editing half of the panel).
#include <algorithm>

#include <QEvent>
#include <QKeyEvent>
#include <QUndoStack>

#include "core/errors.hpp"
#include "widgets/review/discrepancy_plot.hpp"
#include "widgets/review/review_commands.hpp"
#include "widgets/review/review_panel.hpp"
#include "widgets/review/review_timeline.hpp"

namespace seedumi {
namespace {

// The keys the review takes from the studio's application-wide shortcuts
// (the session panel's Space) while it has focus.
bool is_review_key(const QKeyEvent& e) {
  if (e.modifiers() & (Qt::ControlModifier | Qt::AltModifier | Qt::MetaModifier)) return false;
  switch (e.key()) {
    case Qt::Key_Space:
    case Qt::Key_I:
    case Qt::Key_O:
    case Qt::Key_M:
    case Qt::Key_BracketLeft:
    case Qt::Key_BracketRight:
    case Qt::Key_Left:
    case Qt::Key_Right:
    case Qt::Key_Home:
    case Qt::Key_End:
      return true;
    default:
      return false;
  }
}

}  // namespace

bool ReviewPanel::event(QEvent* event) {
  if (event->type() == QEvent::ShortcutOverride && is_review_key(*static_cast<QKeyEvent*>(event))) {
    event->accept();  // delivered to keyPressEvent instead of any shortcut
    return true;
  }
  return QWidget::event(event);
}

void ReviewPanel::keyPressEvent(QKeyEvent* event) {
  if (!is_review_key(*event)) {
    QWidget::keyPressEvent(event);
    return;
  }
  switch (event->key()) {
    case Qt::Key_Space:
      togglePlay();
      break;
    case Qt::Key_I:
      setInAtPlayhead();
      break;
    case Qt::Key_O:
      setOutAtPlayhead();
      break;
    case Qt::Key_M:
      addMarkerAtPlayhead();
      break;
    case Qt::Key_BracketLeft:
      jumpToPreviousMarker();
      break;
    case Qt::Key_BracketRight:
      jumpToNextMarker();
      break;
    case Qt::Key_Left:
      stepFrames(-1);
      break;
    case Qt::Key_Right:
      stepFrames(1);
      break;
    case Qt::Key_Home:
      pause();
      seek(0);
      break;
    case Qt::Key_End:
      pause();
      if (episode_) seek(episode_->duration_ns());
      break;
    default:
      break;
  }
  event->accept();
}

void ReviewPanel::applyTrim(const TrimSpan& trim) {
  if (!episode_) return;
  try {
    // Catalog first: if it refuses (locked, gone), the screen keeps showing what the catalog holds.
    catalog_->set_trim(episode_->uid(), trim);
    episode_->set_trim(trim);
  } catch (const Error& e) {
    showMessage(tr("Trim not saved: %1").arg(QString::fromStdString(e.what())), true);
    return;
  }
  timeline_->setTrim(trim);
  discrepancy_->setTrim(trim);
  updateLabels();
  emit trimChanged(episodeUid());
}

void ReviewPanel::pushTrim(const TrimSpan& next, const QString& text) {
  const TrimSpan before = episode_->trim();
  if (next == before) return;
  undo_->push(new TrimCommand([this](const TrimSpan& t) { applyTrim(t); }, before, next, text));
  showMessage(text, false);
}

void ReviewPanel::setInAtPlayhead() {
  if (!episode_) return;
  try {
    pushTrim(trim_with_in(episode_->trim(), playhead_ns_, episode_->duration_ns(), episode_->uid()),
             tr("In point at %1 s").arg(double(playhead_ns_) * 1e-9, 0, 'f', 3));
  } catch (const ConfigError& e) {
    showMessage(QString::fromStdString(e.what()), true);
  }
}

void ReviewPanel::setOutAtPlayhead() {
  if (!episode_) return;
  try {
    pushTrim(
        trim_with_out(episode_->trim(), playhead_ns_, episode_->duration_ns(), episode_->uid()),
        tr("Out point at %1 s").arg(double(playhead_ns_) * 1e-9, 0, 'f', 3));
  } catch (const ConfigError& e) {
    showMessage(QString::fromStdString(e.what()), true);
  }
}

void ReviewPanel::clearTrim() {
  if (!episode_ || !episode_->trim().trimmed()) return;
  pushTrim(TrimSpan{}, tr("Trim cleared"));
}

void ReviewPanel::applyMarkers(const std::vector<std::int64_t>& markers) {
  markers_ns_ = markers;
  timeline_->setMarkers(markers_ns_);
}

void ReviewPanel::addMarkerAtPlayhead() {
  if (!episode_) return;
  if (std::find(markers_ns_.begin(), markers_ns_.end(), playhead_ns_) != markers_ns_.end()) return;
  std::vector<std::int64_t> next = markers_ns_;
  next.insert(std::upper_bound(next.begin(), next.end(), playhead_ns_), playhead_ns_);
  undo_->push(new MarkerCommand([this](const std::vector<std::int64_t>& m) { applyMarkers(m); },
                                markers_ns_, std::move(next),
                                tr("Marker at %1 s").arg(double(playhead_ns_) * 1e-9, 0, 'f', 3)));
}

void ReviewPanel::jumpToNextMarker() {
  const auto it = std::upper_bound(markers_ns_.begin(), markers_ns_.end(), playhead_ns_);
  if (it == markers_ns_.end()) return;
  pause();
  seek(*it);
}

void ReviewPanel::jumpToPreviousMarker() {
  const auto it = std::lower_bound(markers_ns_.begin(), markers_ns_.end(), playhead_ns_);
  if (it == markers_ns_.begin()) return;
  pause();
  seek(*std::prev(it));
}

}  // namespace seedumi
