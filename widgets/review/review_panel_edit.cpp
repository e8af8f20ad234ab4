// ReviewPanel: trims, markers and keys (the editing half of the panel).
#include <algorithm>
#include <cstdlib>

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
    case Qt::Key_Delete:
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
      (event->modifiers() & Qt::ShiftModifier) ? removeMarkerAtPlayhead() : addMarkerAtPlayhead();
      break;
    case Qt::Key_Delete:
      removeMarkerAtPlayhead();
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

void ReviewPanel::updateMarkers() {
  markers_ns_ = recorded_marks_ns_;
  for (const EpisodeMarker& m : catalog_markers_) markers_ns_.push_back(m.t_ns);
  std::sort(markers_ns_.begin(), markers_ns_.end());
  timeline_->setMarkers(markers_ns_);
}

std::optional<std::int64_t> ReviewPanel::putCatalogMarker(std::int64_t t_ns,
                                                          const std::string& label) {
  if (!episode_) return std::nullopt;
  EpisodeMarker m;
  try {
    // Catalog first, as for trims: the screen shows what the catalog holds.
    m.id = catalog_->add_marker(episode_->uid(), t_ns, label);
  } catch (const Error& e) {
    showMessage(tr("Marker not saved: %1").arg(QString::fromStdString(e.what())), true);
    return std::nullopt;
  }
  m.episode_uid = episode_->uid();
  m.t_ns = t_ns;
  m.label = label;
  const std::int64_t id = m.id;
  // After any marker at the same time: the catalog's order (time, then id).
  const auto at =
      std::upper_bound(catalog_markers_.begin(), catalog_markers_.end(), t_ns,
                       [](std::int64_t t, const EpisodeMarker& other) { return t < other.t_ns; });
  catalog_markers_.insert(at, std::move(m));
  updateMarkers();
  return id;
}

bool ReviewPanel::takeCatalogMarker(std::int64_t marker_id) {
  if (!episode_) return false;
  try {
    catalog_->remove_marker(episode_->uid(), marker_id);
  } catch (const Error& e) {
    showMessage(tr("Marker not removed: %1").arg(QString::fromStdString(e.what())), true);
    return false;
  }
  std::erase_if(catalog_markers_,
                [marker_id](const EpisodeMarker& m) { return m.id == marker_id; });
  updateMarkers();
  return true;
}

MarkerOps ReviewPanel::markerOps() {
  return {[this](std::int64_t t, const std::string& label) { return putCatalogMarker(t, label); },
          [this](std::int64_t id) { return takeCatalogMarker(id); }};
}

void ReviewPanel::addMarkerAtPlayhead() {
  if (!episode_) return;
  if (std::find(markers_ns_.begin(), markers_ns_.end(), playhead_ns_) != markers_ns_.end()) {
    showMessage(tr("There is a marker at %1 s already").arg(double(playhead_ns_) * 1e-9, 0, 'f', 3),
                false);
    return;
  }
  // Written before the push: a refusal leaves the undo stack as it was.
  const auto id = putCatalogMarker(playhead_ns_, std::string());
  if (!id) return;
  EpisodeMarker m;
  m.id = *id;
  m.episode_uid = episode_->uid();
  m.t_ns = playhead_ns_;
  const QString text = tr("Marker at %1 s").arg(double(playhead_ns_) * 1e-9, 0, 'f', 3);
  undo_->push(new MarkerCommand(markerOps(), MarkerCommand::Action::Add, std::move(m), text,
                                MarkerCommand::Start::Applied));
  showMessage(text, false);
}

void ReviewPanel::removeMarkerAtPlayhead() {
  if (!episode_) return;
  const EpisodeMarker* nearest = nullptr;
  for (const EpisodeMarker& m : catalog_markers_) {
    const std::int64_t d = std::llabs(m.t_ns - playhead_ns_);
    if (d <= kMarkerPickNs && (nearest == nullptr || d < std::llabs(nearest->t_ns - playhead_ns_)))
      nearest = &m;
  }
  if (nearest == nullptr) {
    const bool recorded = std::any_of(
        recorded_marks_ns_.begin(), recorded_marks_ns_.end(),
        [this](std::int64_t t) { return std::llabs(t - playhead_ns_) <= kMarkerPickNs; });
    showMessage(recorded ? tr("The mark at the playhead was recorded with the episode and stays")
                         : tr("No marker at the playhead to remove"),
                false);
    return;
  }
  const EpisodeMarker removed = *nearest;  // takeCatalogMarker erases *nearest
  if (!takeCatalogMarker(removed.id)) return;
  const QString text = tr("Marker at %1 s removed").arg(double(removed.t_ns) * 1e-9, 0, 'f', 3);
  undo_->push(new MarkerCommand(markerOps(), MarkerCommand::Action::Remove, removed, text,
                                MarkerCommand::Start::Applied));
  showMessage(text, false);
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
