// The 3D hands panel on the offscreen platform (no OpenGL): it must take the
// software path, say so visibly, draw both hands and still name joints.
#include <QLabel>
#include <QTest>

#include "tests/widgets/exo/exo_test_util.hpp"
#include "widgets/exo/exo_interaction.hpp"

using namespace seedumi;
using namespace seedumi::test;

class TstExoPanel : public QObject {
  Q_OBJECT
 private slots:
  void offscreenHasNoOpenGl() {
    const OpenGlProbe probe = probe_opengl();
    QVERIFY(!probe.usable);
    QVERIFY(!probe.detail.isEmpty());
  }

  void degradesWithAVisibleNote() {
    FixedPoses poses;
    ExoPanel panel(source_tree_models(), &poses);
    QCOMPARE(panel.renderPath(), ExoRenderPath::Software);
    QCOMPARE(panel.noteText(), QStringLiteral("OpenGL unavailable: simplified view"));
    panel.resize(640, 480);
    panel.show();
    QVERIFY(QTest::qWaitForWindowExposed(&panel));
    auto* note = panel.findChild<QLabel*>(QStringLiteral("exo_software_note"));
    QVERIFY(note != nullptr);
    QVERIFY(note->isVisible());
    QVERIFY(note->height() > 10);
  }

  void sketchDrawsBothHandsInTheirColours() {
    FixedPoses poses;
    ExoPanel panel(source_tree_models(), &poses);
    panel.resize(640, 480);
    panel.show();
    QVERIFY(QTest::qWaitForWindowExposed(&panel));
    // Nothing yet: neither colour (the legend swatches aside, so look below them).
    panel.refresh();
    const QRect below_legend(0, 40, panel.view()->width(), panel.view()->height() - 80);
    QImage empty = panel.view()->grab().toImage().copy(below_legend);
    QCOMPARE(count_pixels(empty, orangeish), 0);

    poses.value.robot_rad = JointVector{};
    JointVector curled{};
    curled.fill(0.6);
    poses.value.human_rad = curled;
    panel.refresh();
    const QImage shot = panel.view()->grab().toImage().copy(below_legend);
    QVERIFY2(count_pixels(shot, orangeish) > 300, "robot hand (orange) not drawn");
    QVERIFY2(count_pixels(shot, bluish) > 300, "human hand (blue) not drawn");
  }

  void sketchDrawsTheTaskObjects() {
    FixedPoses poses;
    poses.value.robot_rad = JointVector{};
    ExoPanel panel(source_tree_models(), &poses);
    panel.resize(640, 480);
    panel.show();
    QVERIFY(QTest::qWaitForWindowExposed(&panel));
    panel.refresh();
    QCOMPARE(count_pixels(panel.view()->grab().toImage(), greenish), 0);
    poses.value.props.shapes = {green_box({0.0, 0.12, 0.0})};
    panel.refresh();
    QVERIFY2(count_pixels(panel.view()->grab().toImage(), greenish) > 50,
             "task object (green wireframe) not drawn");
  }

  // On a task scene both hands are drawn turned as the palm is in the world (the objects are
  // upright), and the camera frames the objects within reach with them.
  void handsAreTurnedByTheSceneAndFramedWithTheObjects() {
    FixedPoses poses;
    poses.value.robot_rad = JointVector{};
    ExoPanel panel(source_tree_models(), &poses);
    panel.resize(640, 480);
    panel.refresh();
    const model::RigidTransform palm_before =
        panel.scene().linkWorld(HandSide::Robot, HandLayer::Hand)[0];
    const float distance_before = panel.interaction().camera().distanceM();
    // 90 degrees about x: the palm's y becomes the view's z.
    poses.value.props.hands_pose.rotation = {1, 0, 0, 0, 0, -1, 0, 1, 0};
    poses.value.props.shapes = {green_box({0.0, 0.0, -0.25}, 0.05),
                                green_box({0.0, 0.0, -0.5}, 0.6)};  // a table: not framed
    panel.refresh();
    const model::RigidTransform palm_after =
        panel.scene().linkWorld(HandSide::Robot, HandLayer::Hand)[0];
    const model::Vec3 y = palm_after.rotate({0, 1, 0});
    QVERIFY(std::abs(y[2] - 1.0) < 1e-9);
    QVERIFY(palm_before.rotate({0, 1, 0})[1] > 0.99);
    const model::Aabb framed = panel.scene().frameBounds();
    QVERIFY(framed.min[2] < -0.29);  // the near box
    QVERIFY(framed.min[2] > -0.6);   // not the table
    QVERIFY(panel.interaction().camera().distanceM() > distance_before);
    // The objects go for a while (the review shows none) and come back: the camera stays.
    panel.interaction().camera().zoom(2.0);
    const float zoomed = panel.interaction().camera().distanceM();
    const SceneProps props = poses.value.props;
    poses.value.props = {};
    panel.refresh();
    poses.value.props = props;
    panel.refresh();
    QCOMPARE(panel.interaction().camera().distanceM(), zoomed);
  }

  void hoverNamesTheJointOnTheSoftwarePath() {
    FixedPoses poses;
    poses.value.robot_rad = JointVector{};
    ExoPanel panel(source_tree_models(), &poses);
    panel.resize(640, 480);
    panel.show();
    QVERIFY(QTest::qWaitForWindowExposed(&panel));
    panel.refresh();
    const QPointF at = link_centre_px(panel, HandSide::Robot, HandLayer::Hand, "little_middle");
    send_mouse(panel.view(), QEvent::MouseMove, at, Qt::NoButton, Qt::NoButton);
    QVERIFY2(panel.hoverText().startsWith(QStringLiteral("little_pip")),
             qPrintable(panel.hoverText()));
    QVERIFY(panel.hoverText().contains(QStringLiteral("robot")));
    // Away from the hand: nothing named.
    send_mouse(panel.view(), QEvent::MouseMove, QPointF(3, 470), Qt::NoButton, Qt::NoButton);
    QVERIFY(panel.hoverText().isEmpty());
  }

  void orbitAndZoomChangeTheView() {
    FixedPoses poses;
    poses.value.robot_rad = JointVector{};
    ExoPanel panel(source_tree_models(), &poses);
    panel.resize(640, 480);
    panel.show();
    QVERIFY(QTest::qWaitForWindowExposed(&panel));
    panel.refresh();
    const QImage before = panel.view()->grab().toImage();
    const float yaw = panel.interaction().camera().yawRad();
    drag(panel.view(), QPointF(300, 200), QPointF(380, 230), Qt::LeftButton);
    QVERIFY(panel.interaction().camera().yawRad() != yaw);
    const QImage after = panel.view()->grab().toImage();
    QVERIFY(differing_pixels(before, after) > 1000);

    const float distance = panel.interaction().camera().distanceM();
    QWheelEvent wheel(QPointF(300, 200), panel.view()->mapToGlobal(QPointF(300, 200)), QPoint(),
                      QPoint(0, 120), Qt::NoButton, Qt::NoModifier, Qt::NoScrollPhase, false);
    QCoreApplication::sendEvent(panel.view(), &wheel);
    QVERIFY(panel.interaction().camera().distanceM() < distance);
  }

  void homeAndDoubleClickResetTheCamera() {
    FixedPoses poses;
    poses.value.robot_rad = JointVector{};
    ExoPanel panel(source_tree_models(), &poses);
    panel.resize(640, 480);
    panel.show();
    QVERIFY(QTest::qWaitForWindowExposed(&panel));
    panel.refresh();
    const CameraState start(panel.interaction().camera());
    move_camera_away(panel);
    QVERIFY(!(CameraState(panel.interaction().camera()) == start));
    send_key(panel.inputTarget(), Qt::Key_Home);
    QVERIFY(CameraState(panel.interaction().camera()) == start);

    move_camera_away(panel);
    send_mouse(panel.inputTarget(), QEvent::MouseButtonDblClick, QPointF(200, 200), Qt::LeftButton,
               Qt::LeftButton);
    QVERIFY(CameraState(panel.interaction().camera()) == start);
    // Another key leaves the camera where it is.
    move_camera_away(panel);
    send_key(panel.inputTarget(), Qt::Key_End);
    QVERIFY(!(CameraState(panel.interaction().camera()) == start));
  }

  void cameraRayAndProjectionAgree() {
    OrbitCamera cam;
    const QSize vp(640, 480);
    const QPointF px(123, 321);
    const model::Ray r = cam.ray(px, vp);
    const QVector3D p(static_cast<float>(r.origin[0] + 0.5 * r.direction[0]),
                      static_cast<float>(r.origin[1] + 0.5 * r.direction[1]),
                      static_cast<float>(r.origin[2] + 0.5 * r.direction[2]));
    const auto back = cam.project(p, vp);
    QVERIFY(back.has_value());
    QVERIFY(std::abs(back->x() - px.x()) < 0.5);
    QVERIFY(std::abs(back->y() - px.y()) < 0.5);
  }

  void modelErrorIsShownNotThrown() {
    QString reason;
    try {
      (void)ExoModels::load("/nonexistent/hand");
    } catch (const std::exception& e) {
      reason = QString::fromUtf8(e.what());
    }
    QVERIFY(reason.contains(QStringLiteral("/nonexistent/hand/seedumi_hand.urdf")));
    std::unique_ptr<QWidget> w(make_exo_error_panel(reason));
    auto* label = qobject_cast<QLabel*>(w.get());
    QVERIFY(label != nullptr);
    QVERIFY(label->text().contains(reason));
  }
};

QTEST_MAIN(TstExoPanel)
#include "tst_exo_panel.moc"
