#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "core/errors.hpp"
#include "core/model/hand_model.hpp"
#include "core/model/mesh_file.hpp"
#include "tests/core/temp_dir.hpp"

using namespace seedumi;
using namespace seedumi::model;

namespace {

const std::filesystem::path kHandDir =
    std::filesystem::path(SEEDUMI_SOURCE_DIR) / "resources" / "hand";

HandModel hand() {
  return HandModel::load_urdf(kHandDir / "seedumi_hand.urdf");
}

void write_file(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

// A three-link chain; `joint_b` is the second joint's name, the rest of the layout is fixed joints
// named after the layout so the file passes the "every layout joint present" check.
std::string chain_urdf(const std::string& joint_b, const std::string& extra_link_visual = "") {
  std::string s = "<?xml version=\"1.0\"?><robot name=\"chain\"><link name=\"base\"/>";
  s += "<link name=\"a\">" + extra_link_visual + "</link><link name=\"b\"/>";
  s += "<joint name=\"index_pip\" type=\"revolute\"><parent link=\"base\"/><child link=\"a\"/>"
       "<axis xyz=\"0 1 0\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>";
  s += "<joint name=\"" + joint_b +
       "\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/>"
       "<origin xyz=\"0.01 0 0\"/><axis xyz=\"0 1 0\"/>"
       "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>";
  s += "</robot>";
  return s;
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

double distance(const Vec3& a, const Vec3& b) {
  return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
}

}  // namespace

TEST(HandModel, LoadsTheHandTreeWithEveryLayoutJoint) {
  const HandModel m = hand();
  EXPECT_EQ(m.name(), "seedumi_hand");
  ASSERT_EQ(m.links().size(), 21u);  // palm + 5 fingers x 4 links
  EXPECT_EQ(m.joints().size(), 20u);
  EXPECT_EQ(m.links()[0].name, "palm");
  EXPECT_FALSE(m.links()[0].parent_joint.has_value());
  for (const ModelJoint& j : m.joints()) {
    ASSERT_TRUE(j.layout_index.has_value()) << j.name;
    EXPECT_EQ(HandLayout::wuji().joint(*j.layout_index).name, j.name);
    EXPECT_LT(j.parent_link, j.child_link) << "tree order broken at " << j.name;
  }
  // Every hand link has primitive visuals (box, spheres, cylinders).
  EXPECT_EQ(m.mesh_link_count(), 21u);
}

TEST(HandModel, LoadsTheExoMeshesWithAssimp) {
  const HandModel exo = HandModel::load_urdf(kHandDir / "seedumi_exo.urdf");
  EXPECT_EQ(exo.links().size(), 21u);
  // Knuckles and the thumb's CMC carry no shell: 16 meshes.
  EXPECT_EQ(exo.mesh_link_count(), 16u);
  const ModelLink& palm = exo.links()[*exo.link_index("palm")];
  EXPECT_EQ(palm.mesh.triangle_count(), 32u);
  const ModelLink& distal = exo.links()[*exo.link_index("index_distal")];
  EXPECT_EQ(distal.mesh.triangle_count(), 120u);
  EXPECT_EQ(distal.mesh.normals.size(), distal.mesh.positions.size());
  // The shell sits on the dorsal side (+z) of the finger.
  EXPECT_GT(distal.bounds.min[2], 0.005);
  EXPECT_NEAR(distal.bounds.max[0], 0.023, 1e-4);
}

TEST(HandModel, ZeroPoseMatchesTheUrdfOrigins) {
  const HandModel m = hand();
  const JointVector zero{};
  const auto world = m.forward_kinematics(zero);
  ASSERT_EQ(world.size(), m.links().size());
  auto at = [&](const char* link) { return world[*m.link_index(link)].translation; };
  EXPECT_LT(distance(at("palm"), {0, 0, 0}), 1e-12);
  EXPECT_LT(distance(at("index_knuckle"), {0.045, 0.027, 0}), 1e-12);
  EXPECT_LT(distance(at("index_proximal"), {0.053, 0.027, 0}), 1e-12);
  EXPECT_LT(distance(at("index_middle"), {0.097, 0.027, 0}), 1e-12);
  EXPECT_LT(distance(at("index_distal"), {0.1265, 0.027, 0}), 1e-12);
  EXPECT_LT(distance(at("thumb_cmc"), {-0.012, 0.034, -0.012}), 1e-12);
  // The thumb base is yawed and pitched (rpy 0 0.436 0.873): its x axis leaves the palm plane.
  const RigidTransform& cmc = world[*m.link_index("thumb_cmc")];
  const Vec3 x_axis = cmc.rotate({1, 0, 0});
  EXPECT_NEAR(x_axis[0], std::cos(0.436332) * std::cos(0.872665), 1e-6);
  EXPECT_NEAR(x_axis[1], std::cos(0.436332) * std::sin(0.872665), 1e-6);
  EXPECT_NEAR(x_axis[2], -std::sin(0.436332), 1e-6);
  // Thumb metacarpal (45 mm) ends where the proximal link starts.
  EXPECT_LT(distance(at("thumb_proximal"), cmc.apply({0.045, 0, 0})), 1e-12);
}

TEST(HandModel, AJointRotationMovesOnlyItsChildLinks) {
  const HandModel m = hand();
  const JointVector zero{};
  JointVector bent{};
  const std::size_t pip = *HandLayout::wuji().index_of("index_pip");
  bent[pip] = 0.5;
  const auto a = m.forward_kinematics(zero);
  const auto b = m.forward_kinematics(bent);
  const std::size_t middle = *m.link_index("index_middle");
  const std::size_t distal = *m.link_index("index_distal");
  for (std::size_t i = 0; i < a.size(); ++i) {
    const bool moved = distance(a[i].translation, b[i].translation) > 1e-12 ||
                       std::abs(a[i].rotation[2] - b[i].rotation[2]) > 1e-12;
    EXPECT_EQ(moved, i == middle || i == distal) << m.links()[i].name;
  }
  // The middle phalanx pivots in place; flexion (+y) curls the distal toward the palm (-z).
  EXPECT_LT(distance(b[middle].translation, {0.097, 0.027, 0}), 1e-12);
  EXPECT_LT(distance(b[distal].translation,
                     {0.097 + 0.0295 * std::cos(0.5), 0.027, -0.0295 * std::sin(0.5)}),
            1e-12);
}

TEST(HandModel, PickNamesTheLinkUnderARay) {
  const HandModel m = hand();
  const JointVector zero{};
  const auto world = m.forward_kinematics(zero);
  // Straight down onto the middle of the index distal phalanx.
  const auto hit = pick_link(m, world, Ray{{0.139, 0.027, 1.0}, {0, 0, -1}});
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(m.links()[hit->link].name, "index_distal");
  EXPECT_NEAR(hit->distance, 1.0 - 0.00765, 1e-9);
  // Beside the hand: nothing.
  EXPECT_FALSE(pick_link(m, world, Ray{{0.3, 0.3, 1.0}, {0, 0, -1}}).has_value());
  // Bent 90 degrees at the PIP, the distal is no longer at that spot.
  JointVector bent{};
  bent[*HandLayout::wuji().index_of("index_pip")] = 1.5707963;
  const auto world_bent = m.forward_kinematics(bent);
  const auto miss = pick_link(m, world_bent, Ray{{0.139, 0.027, 1.0}, {0, 0, -1}});
  EXPECT_FALSE(miss.has_value());
}

TEST(HandModel, JointCountMismatchIsAClearError) {
  const HandModel m = hand();
  std::vector<double> short_vector(19, 0.0);
  const std::string msg = message_of([&] { (void)m.forward_kinematics(short_vector); });
  EXPECT_NE(msg.find("got 19 joint values"), std::string::npos) << msg;
  EXPECT_NE(msg.find("20"), std::string::npos) << msg;
  std::vector<double> nan_vector(20, 0.0);
  nan_vector[6] = std::nan("");
  EXPECT_NE(message_of([&] { (void)m.forward_kinematics(nan_vector); }).find("index_pip"),
            std::string::npos);
}

TEST(HandModel, MissingFileNamesTheFile) {
  EXPECT_THROW((void)HandModel::load_urdf("/nonexistent/hand.urdf"), IoError);
  EXPECT_NE(message_of([] {
              (void)HandModel::load_urdf("/nonexistent/hand.urdf");
            }).find("/nonexistent/hand.urdf"),
            std::string::npos);
}

TEST(HandModel, NotAUrdfIsAFormatError) {
  test::TempDir dir;
  write_file(dir / "bad.urdf", "<robot name=\"x\"><link name=");
  EXPECT_THROW((void)HandModel::load_urdf(dir / "bad.urdf"), FormatError);
}

TEST(HandModel, UnknownJointIsNamed) {
  test::TempDir dir;
  write_file(dir / "chain.urdf", chain_urdf("sixth_finger_pip"));
  const std::string msg = message_of([&] { (void)HandModel::load_urdf(dir / "chain.urdf"); });
  EXPECT_NE(msg.find("'sixth_finger_pip' is not a joint of the hand layout"), std::string::npos)
      << msg;
  EXPECT_NE(msg.find("chain.urdf"), std::string::npos) << msg;
}

TEST(HandModel, MissingLayoutJointIsNamed) {
  test::TempDir dir;
  // Both joints known, but 18 layout joints absent: the first absent one is named.
  write_file(dir / "chain.urdf", chain_urdf("index_dip"));
  const std::string msg = message_of([&] { (void)HandModel::load_urdf(dir / "chain.urdf"); });
  EXPECT_NE(msg.find("hand layout joint 'thumb_cmc_flex' is missing"), std::string::npos) << msg;
}

TEST(HandModel, BrokenOrMissingMeshIsNamed) {
  test::TempDir dir;
  write_file(dir / "broken.stl", "solid nothing\nthis is not an STL file\n");
  write_file(dir / "broken.urdf",
             chain_urdf("index_dip",
                        "<visual><geometry><mesh filename=\"broken.stl\"/></geometry></visual>"));
  EXPECT_THROW((void)HandModel::load_urdf(dir / "broken.urdf"), FormatError);
  EXPECT_NE(message_of([&] { (void)HandModel::load_urdf(dir / "broken.urdf"); }).find("broken.stl"),
            std::string::npos);

  write_file(dir / "missing.urdf",
             chain_urdf("index_dip",
                        "<visual><geometry><mesh filename=\"gone.stl\"/></geometry></visual>"));
  EXPECT_THROW((void)HandModel::load_urdf(dir / "missing.urdf"), IoError);
  EXPECT_NE(message_of([&] { (void)HandModel::load_urdf(dir / "missing.urdf"); }).find("gone.stl"),
            std::string::npos);
}

TEST(MeshFile, LoadsBinaryStlWithScale) {
  const TriangleMesh full = load_mesh_file(kHandDir / "meshes" / "exo_palm.stl");
  const TriangleMesh half = load_mesh_file(kHandDir / "meshes" / "exo_palm.stl", {0.5, 0.5, 0.5});
  EXPECT_EQ(full.triangle_count(), 32u);
  EXPECT_NEAR(half.bounds().max[2], full.bounds().max[2] / 2, 1e-6);
}

TEST(Geometry, PrimitivesHaveOutwardNormalsAndRightBounds) {
  const TriangleMesh box = make_box({0.2, 0.1, 0.04});
  EXPECT_EQ(box.triangle_count(), 12u);
  EXPECT_NEAR(box.bounds().max[0], 0.1, 1e-7);
  EXPECT_NEAR(box.bounds().min[2], -0.02, 1e-7);
  const TriangleMesh cyl = make_cylinder(0.01, 0.05);
  EXPECT_NEAR(cyl.bounds().max[2], 0.025, 1e-7);
  EXPECT_NEAR(cyl.bounds().max[0], 0.01, 1e-7);
  for (const TriangleMesh* mesh : {&box, &cyl}) {
    // Every triangle winds counter-clockwise seen from outside (normal agrees with the face).
    for (std::size_t t = 0; t < mesh->triangle_count(); ++t) {
      const auto v = [&](std::size_t k) {
        const std::size_t i = mesh->indices[t * 3 + k] * 3;
        return Vec3{mesh->positions[i], mesh->positions[i + 1], mesh->positions[i + 2]};
      };
      const Vec3 a = v(0), b = v(1), c = v(2);
      const Vec3 e1{b[0] - a[0], b[1] - a[1], b[2] - a[2]};
      const Vec3 e2{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
      const Vec3 n{e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                   e1[0] * e2[1] - e1[1] * e2[0]};
      const std::size_t i0 = mesh->indices[t * 3] * 3;
      const double dot =
          n[0] * mesh->normals[i0] + n[1] * mesh->normals[i0 + 1] + n[2] * mesh->normals[i0 + 2];
      EXPECT_GT(dot, 0.0) << "triangle " << t;
    }
  }
  const TriangleMesh sphere = make_sphere(0.01);
  EXPECT_NEAR(sphere.bounds().max[1], 0.01, 1e-4);
}

TEST(Geometry, TransformInverseAndColumnMajorLayout) {
  RigidTransform t;
  t.rotation = {0, -1, 0, 1, 0, 0, 0, 0, 1};  // 90 deg about z
  t.translation = {1, 2, 3};
  const Vec3 p = t.apply({1, 0, 0});
  EXPECT_NEAR(p[0], 1, 1e-12);
  EXPECT_NEAR(p[1], 3, 1e-12);
  const Vec3 back = t.inverse().apply(p);
  EXPECT_LT(distance(back, {1, 0, 0}), 1e-12);
  const auto m = t.to_column_major_4x4();
  EXPECT_FLOAT_EQ(m[1], 1.0f);   // column 0, row 1: R(1,0)
  EXPECT_FLOAT_EQ(m[4], -1.0f);  // column 1, row 0: R(0,1)
  EXPECT_FLOAT_EQ(m[13], 2.0f);
}
