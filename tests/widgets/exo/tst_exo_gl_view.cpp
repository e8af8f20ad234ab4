// The 3D hands panel on a real (Xvfb + Mesa llvmpipe) OpenGL context: it
// takes the OpenGL path, draws both hands in their colours, names the joint
// under the mouse, and orbiting changes the picture.
#include <QOpenGLWidget>
#include <QTest>

#include "tests/widgets/exo/exo_test_util.hpp"
#include "widgets/exo/exo_interaction.hpp"

using namespace seedumi;
using namespace seedumi::test;

class TstExoGlView : public QObject {
  Q_OBJECT
 private:
  static QImage frame(ExoPanel& panel) {
    auto* gl = qobject_cast<QOpenGLWidget*>(panel.view());
    return gl->grabFramebuffer();
  }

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
    QVERIFY(qobject_cast<QOpenGLWidget*>(panel.view()) != nullptr);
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

  void hoverNamesTheJointUnderTheMouse() {
    FixedPoses poses;
    poses.value.robot_rad = JointVector{};
    ExoPanel panel(source_tree_models(), &poses);
    panel.resize(640, 480);
    panel.show();
    QVERIFY(QTest::qWaitForWindowExposed(&panel));
    panel.refresh();
    const QPointF at = link_centre_px(panel, HandSide::Robot, HandLayer::Hand, "little_proximal");
    send_mouse(panel.view(), QEvent::MouseMove, at, Qt::NoButton, Qt::NoButton);
    QVERIFY2(panel.hoverText().startsWith(QStringLiteral("little_mcp_flex")),
             qPrintable(panel.hoverText()));
    // The hover line is on screen (the overlay above the GL image, as a grab shows it).
    const QImage with_hover = panel.grab().toImage();
    send_mouse(panel.view(), QEvent::MouseMove, QPointF(3, 470), Qt::NoButton, Qt::NoButton);
    QVERIFY(panel.hoverText().isEmpty());
    QVERIFY(differing_pixels(with_hover, panel.grab().toImage()) > 200);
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
    drag(panel.view(), QPointF(300, 200), QPointF(420, 260), Qt::LeftButton);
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
