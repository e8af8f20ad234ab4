// The task scene's objects for the 3D hands view (app/studio/task_scene_props): the geoms of
// each task scene reach the view as shapes around the palm, upright, sized like the scene, and move
// when the snapshot does (a mocap prop, not the free body beside it).
#include <QTest>

#include <cmath>

#include "app/studio/task_scene_props.hpp"
#include "drivers/sim/rig_engine.hpp"
#include "drivers/sim/tasks/task_spec.hpp"

using namespace seedumi;
using namespace seedumi::studio;

namespace {

const SceneShape* find(const SceneProps& props, const std::string& name) {
  for (const SceneShape& s : props.shapes)
    if (s.name == name) return &s;
  return nullptr;
}

std::string names(const SceneProps& props) {
  std::string out;
  for (const SceneShape& s : props.shapes) out += (out.empty() ? "" : ", ") + s.name;
  return out;
}

RigEngine task_engine(const char* task) {
  SimRigConfig c = load_sim_rig_config(default_task_file(task));
  c.seed = 3;
  return RigEngine(c);
}

}  // namespace

class TstStudioTaskProps : public QObject {
  Q_OBJECT
 private slots:
  void sprayCanAndButtonAreThereAroundThePalm() {
    RigEngine engine = task_engine("spray");
    for (int i = 0; i < 5; ++i) engine.tick();
    TaskSceneShapes shapes(engine.config().scene);
    const SceneProps props = shapes.shapes(engine.snapshot(EncoderSide::Human));
    const SceneShape* can = find(props, "spray_can");
    QVERIFY2(can != nullptr, names(props).c_str());
    QCOMPARE(can->kind, ShapeKind::Cylinder);
    QCOMPARE(can->half_extent_m[0], 0.03);
    QCOMPARE(can->half_extent_m[2], 0.085);
    const SceneShape* button = find(props, "spray_button");
    QVERIFY(button != nullptr);
    QCOMPARE(button->kind, ShapeKind::Box);
    QVERIFY(button->rgba[0] > 0.8f && button->rgba[1] < 0.2f);  // red
    QVERIFY(find(props, "table") != nullptr);
    // Upright: the table lies flat under the palm, whichever way the wrist is turned.
    const SceneShape& table = *find(props, "table");
    for (int k = 0; k < 9; ++k)
      QVERIFY(std::abs(table.pose.rotation[std::size_t(k)] - (k % 4 == 0 ? 1.0 : 0.0)) < 1e-6);
    QVERIFY(table.pose.translation[2] + table.half_extent_m[2] < 0.0);
    // The hands are turned as the palm is (a rotation, no translation).
    const model::RigidTransform& hands = props.hands_pose;
    QCOMPARE(hands.translation, (model::Vec3{0, 0, 0}));
    const model::Vec3 x = hands.rotate({1, 0, 0});
    QVERIFY(std::abs(std::hypot(x[0], x[1], x[2]) - 1.0) < 1e-9);
    // No geom of the hand (capsules, exoskeleton shells) is among them.
    QVERIFY(find(props, "palm") == nullptr);
    QVERIFY(find(props, "index_proximal") == nullptr);
    // The can stands beside the palm, within a hand's reach (the task's start).
    const double d =
        std::hypot(can->pose.translation[0], can->pose.translation[1], can->pose.translation[2]);
    QVERIFY2(d > 0.02 && d < 0.3, qPrintable(QString::number(d)));
  }

  void shapesMoveWhenTheSnapshotDoes() {
    RigEngine engine = task_engine("ball");
    engine.tick();
    TaskSceneShapes shapes(engine.config().scene);
    SceneSnapshot snap = engine.snapshot(EncoderSide::Robot);
    const SceneProps before = shapes.shapes(snap);
    QVERIFY(find(before, "ball") != nullptr);
    QVERIFY(find(before, "ball_tee_0") != nullptr);
    QVERIFY(before.shapes.size() >= 1 + 8 + 5 + 1);  // table, tee, basket, ball
    const model::Vec3 ball0 = find(before, "ball")->pose.translation;
    const model::Vec3 tee0 = find(before, "ball_tee_0")->pose.translation;
    // Move every mocap body (tee and basket) by +5 cm along the world x.
    for (std::size_t i = 0; i < snap.mocap_pos.size(); i += 3) snap.mocap_pos[i] += 0.05;
    const SceneProps moved = shapes.shapes(snap);
    const model::Vec3 tee1 = find(moved, "ball_tee_0")->pose.translation;
    const model::Vec3 ball1 = find(moved, "ball")->pose.translation;
    // The tee moved with its mocap; the ball (a free body) did not.
    const double tee_moved = std::hypot(tee1[0] - tee0[0], tee1[1] - tee0[1], tee1[2] - tee0[2]);
    QVERIFY2(std::abs(tee_moved - 0.05) < 1e-9, qPrintable(QString::number(tee_moved)));
    QVERIFY(std::hypot(ball1[0] - ball0[0], ball1[1] - ball0[1], ball1[2] - ball0[2]) < 1e-9);
  }

  void wipePadAndRegion() {
    RigEngine engine = task_engine("wipe");
    engine.tick();
    TaskSceneShapes shapes(engine.config().scene);
    const SceneProps props = shapes.shapes(engine.snapshot(EncoderSide::Human));
    QVERIFY2(find(props, "wipe_pad") != nullptr, names(props).c_str());
    const SceneShape* region = find(props, "wipe_region");
    QVERIFY(region != nullptr);
    QCOMPARE(region->half_extent_m[2], 0.0005);
  }

  void aSnapshotOfAnotherSceneGivesNoShapes() {
    RigEngine engine = task_engine("spray");
    engine.tick();
    TaskSceneShapes shapes(engine.config().scene);
    SceneSnapshot snap = engine.snapshot(EncoderSide::Human);
    snap.qpos.pop_back();  // not this model's state
    QVERIFY(shapes.shapes(snap).empty());
    QVERIFY(shapes.shapes(SceneSnapshot{}).empty());  // the calibration schedule carries none
  }
};

QTEST_GUILESS_MAIN(TstStudioTaskProps)
#include "tst_studio_task_props.moc"
