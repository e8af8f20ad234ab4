#include "widgets/exo/exo_sketch_view.hpp"

#include <QKeyEvent>
#include <QMouseEvent>
#include <QPainter>
#include <QWheelEvent>

#include "widgets/exo/exo_palette.hpp"

namespace seedumi {
namespace {

QVector3D to_qt(const model::Vec3& v) {
  return QVector3D(static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2]));
}

// The 12 edges of a box, by corner index (bit 0: x, bit 1: y, bit 2: z).
constexpr int kBoxEdges[12][2] = {{0, 1}, {2, 3}, {4, 5}, {6, 7}, {0, 2}, {1, 3},
                                  {4, 6}, {5, 7}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};

}  // namespace

ExoSketchView::ExoSketchView(const ExoScene& scene, QWidget* parent)
    : QWidget(parent), scene_(scene), interaction_(scene) {
  setMouseTracking(true);
  setFocusPolicy(Qt::ClickFocus);  // Home resets the camera once the view was clicked
  setAttribute(Qt::WA_OpaquePaintEvent);
}

void ExoSketchView::sceneChanged() {
  interaction_.repick(size());
  update();
}

void ExoSketchView::paintHand(QPainter& painter, HandSide side) const {
  const OrbitCamera& cam = interaction_.camera();
  const QSize vp = size();
  auto px = [&](const model::Vec3& world) { return cam.project(to_qt(world), vp); };
  const bool human = side == HandSide::Human;

  // Exoskeleton shells: wireframe boxes in the darker shade.
  {
    const model::HandModel& exo = scene_.model(HandLayer::Exo);
    const auto& world = scene_.linkWorld(side, HandLayer::Exo);
    QColor c = exo_palette::side(side, HandLayer::Exo);
    if (human) c.setAlphaF(exo_palette::kHumanExoAlpha);
    painter.setPen(QPen(c, 1.2));
    for (std::size_t i = 0; i < exo.links().size(); ++i) {
      const model::Aabb& b = exo.links()[i].bounds;
      if (b.empty()) continue;
      const auto corners = b.corners();
      for (const auto& e : kBoxEdges) {
        const auto a = px(world[i].apply(corners[e[0]]));
        const auto z = px(world[i].apply(corners[e[1]]));
        if (a && z) painter.drawLine(*a, *z);
      }
    }
  }
  // Hand: bones from each link's origin to its child's, and to the fingertip
  // (the far end of a leaf link's box along its x axis).
  const model::HandModel& hand = scene_.model(HandLayer::Hand);
  const auto& world = scene_.linkWorld(side, HandLayer::Hand);
  QColor c = exo_palette::side(side, HandLayer::Hand);
  if (human) c.setAlphaF(0.8f);
  painter.setPen(QPen(c, human ? 5.0 : 6.5, Qt::SolidLine, Qt::RoundCap));
  std::vector<bool> has_child(hand.links().size(), false);
  for (const model::ModelJoint& j : hand.joints()) {
    has_child[j.parent_link] = true;
    if (j.parent_link == 0) continue;  // the palm is drawn as its outline below
    const auto a = px(world[j.parent_link].translation);
    const auto b = px(world[j.child_link].translation);
    if (a && b) painter.drawLine(*a, *b);
  }
  for (std::size_t i = 1; i < hand.links().size(); ++i) {
    const model::Aabb& b = hand.links()[i].bounds;
    if (has_child[i] || b.empty()) continue;
    const auto a = px(world[i].translation);
    const auto tip = px(world[i].apply({b.max[0], 0, 0}));
    if (a && tip) painter.drawLine(*a, *tip);
  }
  // Palm: its box outline, filled faintly so the hand reads as a hand.
  const model::Aabb& palm = hand.links()[0].bounds;
  if (!palm.empty()) {
    painter.setPen(QPen(c, 2.0));
    const auto corners = palm.corners();
    for (const auto& e : kBoxEdges) {
      const auto a = px(world[0].apply(corners[e[0]]));
      const auto z = px(world[0].apply(corners[e[1]]));
      if (a && z) painter.drawLine(*a, *z);
    }
  }
  // Joints as dots.
  painter.setPen(Qt::NoPen);
  painter.setBrush(c.darker(130));
  for (std::size_t i = 1; i < world.size(); ++i) {
    if (const auto p = px(world[i].translation)) painter.drawEllipse(*p, 3.0, 3.0);
  }
  painter.setBrush(Qt::NoBrush);
}

void ExoSketchView::paintProps(QPainter& painter) const {
  const OrbitCamera& cam = interaction_.camera();
  const QSize vp = size();
  for (const SceneShape& shape : scene_.props().shapes) {
    painter.setPen(QPen(QColor::fromRgbF(shape.rgba[0], shape.rgba[1], shape.rgba[2]), 1.5));
    const auto corners = shape_corners(shape);
    for (const auto& e : kBoxEdges) {
      const auto a = cam.project(to_qt(corners[std::size_t(e[0])]), vp);
      const auto z = cam.project(to_qt(corners[std::size_t(e[1])]), vp);
      if (a && z) painter.drawLine(*a, *z);
    }
  }
}

void ExoSketchView::paintEvent(QPaintEvent*) {
  QPainter painter(this);
  painter.fillRect(rect(), exo_palette::background());
  painter.setRenderHint(QPainter::Antialiasing);
  paintProps(painter);  // behind the hands: the wireframes do not hide them
  if (scene_.visible(HandSide::Robot)) paintHand(painter, HandSide::Robot);
  if (scene_.visible(HandSide::Human)) paintHand(painter, HandSide::Human);
  interaction_.paintOverlay(painter, size());
}

void ExoSketchView::mousePressEvent(QMouseEvent* event) {
  if (interaction_.mousePress(*event)) update();
}

void ExoSketchView::mouseDoubleClickEvent(QMouseEvent* event) {
  if (interaction_.mouseDoubleClick(*event, size())) update();
}

void ExoSketchView::keyPressEvent(QKeyEvent* event) {
  if (interaction_.keyPress(*event, size())) {
    update();
    return;
  }
  QWidget::keyPressEvent(event);
}

void ExoSketchView::mouseMoveEvent(QMouseEvent* event) {
  if (interaction_.mouseMove(*event, size())) update();
}

void ExoSketchView::mouseReleaseEvent(QMouseEvent* event) {
  if (interaction_.mouseRelease(*event)) update();
}

void ExoSketchView::wheelEvent(QWheelEvent* event) {
  if (interaction_.wheel(*event)) {
    interaction_.repick(size());
    update();
  }
  event->accept();
}

void ExoSketchView::leaveEvent(QEvent* event) {
  if (interaction_.leave()) update();
  QWidget::leaveEvent(event);
}

}  // namespace seedumi
