// The 3D hands panel on a real (Xvfb + Mesa llvmpipe) OpenGL context: it
// takes the OpenGL path, draws both hands in their colours, names exactly the
// link drawn under the mouse (ID buffer), orbiting changes the picture, Home
// resets the camera, and a grab of an ancestor gets the GL image painted in.
#include <QLabel>
#include <QPixmap>
#include <QTabWidget>
#include <QTest>
#include <QVBoxLayout>

#include "widgets/exo/exo_gl_window.hpp"
#include "widgets/exo/exo_palette.hpp"

#include "tests/widgets/exo/exo_test_util.hpp"
#include "widgets/exo/exo_interaction.hpp"

using namespace seedumi;
using namespace seedumi::test;

class TstExoGlView : public QObject {
  Q_OBJECT
 private:
  static QImage frame(ExoPanel& panel) { return panel.grabView(); }

 private slots:
  void xvfbHasOpenGl() {
    const OpenGlProbe probe = probe_opengl();
    QVERIFY2(probe.usable, qPrintable(probe.detail));
  }

  void drawsBothHandsInTheirColours() {
    FixedPoses poses;
    ExoPanel panel(source_tree_models(), &poses);
    QCOMPARE(panel.renderPath(), ExoRenderPath::OpenGL);
    QVERIFY(panel.noteText().isEmpty());
    QVERIFY(panel.glWindow() != nullptr);
    QCOMPARE(panel.inputTarget(), static_cast<QObject*>(panel.glWindow()));
    panel.resize(640, 480);
    panel.show();
    QVERIFY(QTest::qWaitForWindowExposed(&panel));
    panel.refresh();
    const QRect below_legend(0, 40, 640, 400);
    QCOMPARE(count_pixels(frame(panel).copy(below_legend), orangeish), 0);

    poses.value.robot_rad = JointVector{};
    JointVector curled{};
    curled.fill(0.6);
    poses.value.human_rad = curled;
    panel.refresh();
    const QImage shot = frame(panel).copy(below_legend);
    const int orange = count_pixels(shot, orangeish);
    const int blue = count_pixels(shot, bluish);
    QVERIFY2(orange > 2000, qPrintable(QStringLiteral("orange pixels: %1").arg(orange)));
    QVERIFY2(blue > 2000, qPrintable(QStringLiteral("blue pixels: %1").arg(blue)));
  }

  // The task scene's objects (SceneProps) are drawn in their colour where they are, move when
  // the source moves them, hide the hand link behind them from the hover line, and the camera
  // frames them with the hands when they appear.
  void drawsTheTaskObjectsWhereTheyAre() {
    FixedPoses poses;
    poses.value.robot_rad = JointVector{};
    ExoPanel panel(source_tree_models(), &poses);
    panel.resize(640, 480);
    panel.show();
    QVERIFY(QTest::qWaitForWindowExposed(&panel));
    panel.refresh();
    QCOMPARE(count_pixels(frame(panel), greenish), 0);

    const model::Vec3 first{0.0, 0.12, 0.0};
    poses.value.props.shapes = {green_box(first)};
    poses.value.props.caption = "objects: test";
    panel.refresh();
    QCOMPARE(panel.scene().props().shapes.size(), std::size_t{1});
    const QImage shot = frame(panel);
    QVERIFY2(count_pixels(shot, greenish) > 500,
             qPrintable(QStringLiteral("green pixels: %1").arg(count_pixels(shot, greenish))));
    const QPointF at = project_px(panel, first);
    QVERIFY(greenish(shot.pixel(at.toPoint())));

    // Moved by the source: drawn at the new place, gone from the old one.
    const model::Vec3 second{0.09, 0.12, 0.0};
    poses.value.props.shapes = {green_box(second)};
    panel.refresh();
    const QImage moved = frame(panel);
    QVERIFY(!greenish(moved.pixel(at.toPoint())));
    QVERIFY(greenish(moved.pixel(project_px(panel, second).toPoint())));
  }

  void aTaskObjectInFrontHidesTheLinkBehindIt() {
    FixedPoses poses;
    poses.value.robot_rad = JointVector{};
    poses.value.props.shapes = {green_box({0.0, 0.0, -0.1}, 0.01)};
    ExoPanel panel(source_tree_models(), &poses);
    panel.resize(640, 480);
    panel.show();
    QVERIFY(QTest::qWaitForWindowExposed(&panel));
    panel.refresh();
    const QPointF palm_px = link_centre_px(panel, HandSide::Robot, HandLayer::Hand, "palm");
    send_mouse(panel.inputTarget(), QEvent::MouseMove, palm_px, Qt::NoButton, Qt::NoButton);
    QVERIFY(panel.hoverText().contains(QStringLiteral("palm")));
    // The box moves between the camera and the palm: the pixel shows the box, no link is named.
    const model::HandModel& hand = panel.scene().model(HandLayer::Hand);
    const model::Vec3 palm = panel.scene().linkWorld(HandSide::Robot, HandLayer::Hand)[0].apply(
        hand.links()[0].bounds.centre());
    const QVector3D eye = panel.interaction().camera().eye();
    const model::Vec3 between{(eye.x() + palm[0]) / 2, (eye.y() + palm[1]) / 2,
                              (eye.z() + palm[2]) / 2};
    poses.value.props.shapes = {green_box(between, 0.02)};
    panel.refresh();
    QVERIFY(greenish(frame(panel).pixel(palm_px.toPoint())));
    QVERIFY2(panel.hoverText().isEmpty(), qPrintable(panel.hoverText()));
  }

  void hoverNamesTheJointUnderTheMouse() {
    FixedPoses poses;
    poses.value.robot_rad = JointVector{};
    ExoPanel panel(source_tree_models(), &poses);
    panel.resize(640, 480);
    panel.show();
    QVERIFY(QTest::qWaitForWindowExposed(&panel));
    panel.refresh();
    const QPointF at = link_centre_px(panel, HandSide::Robot, HandLayer::Hand, "little_proximal");
    send_mouse(panel.inputTarget(), QEvent::MouseMove, at, Qt::NoButton, Qt::NoButton);
    QVERIFY2(panel.hoverText().startsWith(QStringLiteral("little_mcp_flex")),
             qPrintable(panel.hoverText()));
    // The hover line is on screen (the overlay painted over the GL image).
    const QImage with_hover = frame(panel);
    send_mouse(panel.inputTarget(), QEvent::MouseMove, QPointF(3, 470), Qt::NoButton, Qt::NoButton);
    QVERIFY(panel.hoverText().isEmpty());
    QVERIFY(differing_pixels(with_hover, frame(panel)) > 200);
  }

  // The ID buffer names a link exactly where one is drawn: over a grid of
  // pixels, hover is set iff the picture there is not background. The link
  // boxes (the software path's ray cast) cover background too, which this
  // test would catch.
  void hoverIsExactOnTheDrawnPixels() {
    FixedPoses poses;
    poses.value.robot_rad = JointVector{};
    ExoPanel panel(source_tree_models(), &poses);
    panel.resize(640, 480);
    panel.show();
    QVERIFY(QTest::qWaitForWindowExposed(&panel));
    panel.refresh();
    const QImage picture = frame(panel);  // mouse outside: no hover line
    const QRgb background = exo_palette::background().rgb();
    const QSize viewport = panel.view()->size();
    int hits = 0;
    int box_only = 0;
    for (int y = 40; y < 440; y += 12) {
      for (int x = 4; x < 636; x += 12) {
        send_mouse(panel.inputTarget(), QEvent::MouseMove, QPointF(x, y), Qt::NoButton,
                   Qt::NoButton);
        const bool drawn = picture.pixel(x, y) != background;
        const bool hovered = panel.interaction().hovered().has_value();
        QVERIFY2(drawn == hovered, qPrintable(QStringLiteral("pixel (%1, %2): drawn %3, hover '%4'")
                                                  .arg(x)
                                                  .arg(y)
                                                  .arg(drawn)
                                                  .arg(panel.hoverText())));
        hits += hovered ? 1 : 0;
        const auto box =
            panel.scene().pick(panel.interaction().camera().ray(QPointF(x, y), viewport));
        box_only += (box && !drawn) ? 1 : 0;
      }
    }
    QVERIFY2(hits > 100, qPrintable(QStringLiteral("hits: %1").arg(hits)));
    QVERIFY2(box_only > 0, "the boxes should cover some background: the test would not tell");
  }

  void homeAndDoubleClickResetTheCamera() {
    FixedPoses poses;
    poses.value.robot_rad = JointVector{};
    ExoPanel panel(source_tree_models(), &poses);
    panel.resize(640, 480);
    panel.show();
    QVERIFY(QTest::qWaitForWindowExposed(&panel));
    panel.refresh();
    const QImage start_image = frame(panel);
    const CameraState start(panel.interaction().camera());
    move_camera_away(panel);
    QVERIFY(!(CameraState(panel.interaction().camera()) == start));
    QVERIFY(differing_pixels(start_image, frame(panel)) > 5000);
    send_key(panel.inputTarget(), Qt::Key_Home);
    QVERIFY(CameraState(panel.interaction().camera()) == start);
    QEvent leave(QEvent::Leave);  // no hover line: the start picture had none
    QCoreApplication::sendEvent(panel.inputTarget(), &leave);
    QCOMPARE(differing_pixels(start_image, frame(panel)), 0);

    move_camera_away(panel);
    send_mouse(panel.inputTarget(), QEvent::MouseButtonDblClick, QPointF(200, 200), Qt::LeftButton,
               Qt::LeftButton);
    QVERIFY(CameraState(panel.interaction().camera()) == start);

    // Through the window system: a click gives the embedded window the
    // keyboard, and Home typed then reaches it.
    move_camera_away(panel);
    QTest::mouseClick(panel.glWindow(), Qt::LeftButton, Qt::NoModifier, QPoint(200, 200));
    QTRY_VERIFY(QGuiApplication::focusWindow() == panel.glWindow());
    QTest::keyClick(QGuiApplication::focusWindow(), Qt::Key_Home);
    QVERIFY(CameraState(panel.interaction().camera()) == start);
  }

  // QWidget::grab() shows a window container blank; paintViewOnto puts the
  // GL picture where the view sits (the studio's screenshots do this).
  void grabOfAnAncestorGetsTheGlImage() {
    FixedPoses poses;
    poses.value.robot_rad = JointVector{};
    QWidget outer;
    auto* layout = new QVBoxLayout(&outer);
    layout->setContentsMargins(30, 20, 10, 10);
    auto* panel = new ExoPanel(source_tree_models(), &poses);
    layout->addWidget(panel);
    outer.resize(680, 520);
    outer.show();
    QVERIFY(QTest::qWaitForWindowExposed(&outer));
    panel->refresh();
    QPixmap shot = outer.grab();
    const QRect where(panel->view()->mapTo(&outer, QPoint(0, 0)), panel->view()->size());
    QCOMPARE(count_pixels(shot.toImage().copy(where), orangeish), 0);  // blank container
    panel->paintViewOnto(shot, outer);
    QVERIFY(count_pixels(shot.toImage().copy(where), orangeish) > 2000);
    QCOMPARE(differing_pixels(shot.toImage().copy(where), frame(*panel)), 0);
  }

  // Behind another tab the view is not on screen: a screenshot must not show it.
  void hiddenViewIsNotPaintedOnto() {
    FixedPoses poses;
    poses.value.robot_rad = JointVector{};
    QTabWidget tabs;
    tabs.addTab(new QLabel(QStringLiteral("fisheye stand-in")), QStringLiteral("front"));
    auto* panel = new ExoPanel(source_tree_models(), &poses);
    tabs.addTab(panel, QStringLiteral("3D"));
    tabs.resize(640, 480);
    tabs.show();
    QVERIFY(QTest::qWaitForWindowExposed(&tabs));
    panel->refresh();
    QPixmap shot = tabs.grab();
    const QImage before = shot.toImage();
    panel->paintViewOnto(shot, tabs);
    QCOMPARE(differing_pixels(before, shot.toImage()), 0);
    tabs.setCurrentIndex(1);
    QTest::qWait(50);
    shot = tabs.grab();
    panel->paintViewOnto(shot, tabs);
    QVERIFY(count_pixels(shot.toImage(), orangeish) > 2000);
  }

  void orbitChangesTheImage() {
    FixedPoses poses;
    poses.value.robot_rad = JointVector{};
    ExoPanel panel(source_tree_models(), &poses);
    panel.resize(640, 480);
    panel.show();
    QVERIFY(QTest::qWaitForWindowExposed(&panel));
    panel.refresh();
    const QImage before = frame(panel);
    drag(panel.inputTarget(), QPointF(300, 200), QPointF(420, 260), Qt::LeftButton);
    const QImage after = frame(panel);
    QVERIFY(differing_pixels(before, after) > 5000);
    // Still the robot hand, seen from elsewhere.
    QVERIFY(count_pixels(after, orangeish) > 2000);
  }

  void softwareCanBeRequestedWhereGlWorks() {
    FixedPoses poses;
    ExoPanel panel(source_tree_models(), &poses, ExoRenderRequest::Software);
    QCOMPARE(panel.renderPath(), ExoRenderPath::Software);
    QVERIFY(!panel.noteText().isEmpty());
  }
};

QTEST_MAIN(TstExoGlView)
#include "tst_exo_gl_view.moc"
