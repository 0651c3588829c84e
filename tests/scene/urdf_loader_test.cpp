#include "contactfusion/scene/urdf_loader.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>

#include "contactfusion/common/error.hpp"
#include "test_utils.hpp"

namespace contactfusion::scene {
namespace {

// `<mesh` elements in the file: every one must be loaded.
int MeshElements(const std::string& path) {
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text = std::regex_replace(text, std::regex("<!--[\\s\\S]*?-->"), "");  // a commented-out mesh is no mesh
  int n = 0;
  for (std::size_t at = text.find("<mesh"); at != std::string::npos; at = text.find("<mesh", at + 1)) ++n;
  return n;
}

int CountMeshes(const RobotModel& m) {
  int n = 0;
  for (const Link& l : m.links())
    for (const auto* shapes : {&l.collisions, &l.visuals})
      for (const auto& s : *shapes) n += s.geometry.kind == Geometry::Kind::kMesh;
  return n;
}

TEST(UrdfLoaderTest, PandaLoadsWithEveryMeshAndMimic) {
  CF_ROBOT_MODEL(path, "franka_panda/panda.urdf");
  const RobotModel panda = LoadUrdf(path, UrdfOptions{{}, false, true, {}});
  EXPECT_EQ(panda.name(), "panda");
  EXPECT_EQ(panda.links().size(), 13u);
  EXPECT_EQ(panda.joints().size(), 12u);
  EXPECT_EQ(panda.links()[panda.root_link()].name, "panda_link0");
  EXPECT_EQ(panda.num_positions(), 8);  // 7 arm joints + 1 finger (the other mimics it)
  const Joint& finger2 = panda.joints()[*panda.FindJoint("panda_finger_joint2")];
  ASSERT_TRUE(finger2.mimic);
  EXPECT_EQ(panda.joints()[finger2.mimic->master].name, "panda_finger_joint1");
  EXPECT_EQ(finger2.q_index, -1);
  const Joint& j1 = panda.joints()[*panda.FindJoint("panda_joint1")];
  EXPECT_EQ(j1.type, JointType::kRevolute);
  EXPECT_TRUE(j1.limited);
  EXPECT_DOUBLE_EQ(j1.upper, 2.9671);
  EXPECT_EQ(panda.joints()[*panda.FindJoint("panda_finger_joint1")].type, JointType::kPrismatic);
  // Every collision and visual mesh loaded (OBJ with line elements and missing .mtl files).
  EXPECT_EQ(CountMeshes(panda), MeshElements(path));
  for (const Link& l : panda.links())
    for (const auto& s : l.collisions)
      if (s.geometry.kind == Geometry::Kind::kMesh) {
        EXPECT_GT(s.geometry.mesh->triangles.size(), 10u) << l.name;
        EXPECT_TRUE(std::filesystem::exists(s.geometry.mesh_path));
      }
}

TEST(UrdfLoaderTest, KukaIiwaLoadsRelativeMeshUris) {
  CF_ROBOT_MODEL(path, "kuka_iiwa/model.urdf");
  const RobotModel iiwa = LoadUrdf(path);
  EXPECT_EQ(iiwa.num_positions(), 7);
  EXPECT_EQ(iiwa.links().size(), 8u);
  EXPECT_EQ(CountMeshes(iiwa), MeshElements(path));  // visual OBJ + collision STL
}

TEST(UrdfLoaderTest, AllegroHandsLoadPackageUrisFromModelDir) {
  for (const char* file : {"allegro_hand/allegro_hand_description_right.urdf", "allegro_hand/allegro_hand_description_left.urdf"}) {
    CF_ROBOT_MODEL(path, file);
    const RobotModel hand = LoadUrdf(path, UrdfOptions{{}, false, true, {}});
    EXPECT_EQ(hand.num_positions(), 16) << file;
    EXPECT_EQ(hand.links().size(), 21u) << file;
    EXPECT_EQ(CountMeshes(hand), MeshElements(path)) << file;  // visual STLs
    for (const Link& l : hand.links())  // collisions are primitives: boxes, spheres at the tips
      for (const auto& s : l.collisions) EXPECT_NE(s.geometry.kind, Geometry::Kind::kMesh) << l.name;
  }
}

TEST(UrdfLoaderTest, ConfiguredPackagePathIsTriedFirst) {
  CF_ROBOT_MODEL(path, "allegro_hand/allegro_hand_description_right.urdf");
  // A package folder named after the package: P/NAME/rest.
  const std::filesystem::path root = std::filesystem::path(::testing::TempDir()) / "pkgs";
  std::filesystem::create_directories(root);
  std::filesystem::remove(root / "allegro_hand_description");
  std::filesystem::create_directory_symlink(std::filesystem::path(path).parent_path(), root / "allegro_hand_description");
  const RobotModel hand = LoadUrdf(path, UrdfOptions{{root.string()}, false, true, {}});
  const auto& s = hand.links()[*hand.FindLink("base_link")].visuals.at(0).geometry;
  EXPECT_EQ(s.mesh_path, (root / "allegro_hand_description" / "meshes" / "base_link.STL").string());
}

TEST(UrdfLoaderTest, MissingMeshNamesLinkUriAndEveryPathTried) {
  const std::string path = test::WriteTempFile("missing_mesh.urdf", R"(<robot name="r"><link name="base">
    <collision><geometry><mesh filename="package://pkg/meshes/gone.stl"/></geometry></collision></link></robot>)");
  EXPECT_THROWS_MESSAGE(LoadUrdf(path, UrdfOptions{{"/opt/else"}, false, true, {}}), LoadError,
                        "missing_mesh.urdf: link 'base' collision: mesh 'package://pkg/meshes/gone.stl' not found; "
                        "tried:\n    /opt/else/pkg/meshes/gone.stl\n    .*/pkg/meshes/gone.stl\n    .*/meshes/gone.stl");
}

TEST(UrdfLoaderTest, BadInputGivesClearErrors) {
  EXPECT_THROWS_MESSAGE(LoadUrdf("/nonexistent.urdf"), LoadError, "/nonexistent.urdf: cannot open");
  EXPECT_THROWS_MESSAGE(LoadUrdf(test::WriteTempFile("bad.urdf", "<robot name='r'><link name='a'>")), LoadError,
                        "bad.urdf: malformed URDF");
  EXPECT_THROWS_MESSAGE(
      LoadUrdf(test::WriteTempFile("floating.urdf", R"(<robot name="r"><link name="a"/><link name="b"/>
        <joint name="free" type="floating"><parent link="a"/><child link="b"/></joint></robot>)")),
      LoadError, "floating.urdf: joint 'free': type floating is not supported");
  EXPECT_THROWS_MESSAGE(
      LoadUrdf(test::WriteTempFile("planar.urdf", R"(<robot name="r"><link name="a"/><link name="b"/>
        <joint name="p" type="planar"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint></robot>)")),
      LoadError, "joint 'p': type planar is not supported");
  EXPECT_THROWS_MESSAGE(
      LoadUrdf(test::WriteTempFile("mimic.urdf", R"(<robot name="r"><link name="a"/><link name="b"/>
        <joint name="m" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
        <limit lower="0" upper="1" effort="1" velocity="1"/><mimic joint="nope"/></joint></robot>)")),
      LoadError, "joint 'm' mimics unknown joint 'nope'");
  EXPECT_THROWS_MESSAGE(
      LoadUrdf(test::WriteTempFile("badmesh.urdf", R"(<robot name="r"><link name="a"><visual><geometry>
        <mesh filename="notamesh.stl"/></geometry></visual></link></robot>)")),
      LoadError, "link 'a' visual: mesh 'notamesh.stl' not found");
}

TEST(UrdfLoaderTest, PrimitivesAndScaledMeshes) {
  CF_ROBOT_MODEL(stl, "kuka_iiwa/meshes/link_1.stl");
  const std::string path = test::WriteTempFile("prims.urdf", std::string(R"(<robot name="r"><link name="a">
      <collision><origin xyz="0 0 0.1"/><geometry><box size="0.1 0.2 0.3"/></geometry></collision>
      <collision><geometry><cylinder radius="0.05" length="0.4"/></geometry></collision>
      <collision><geometry><sphere radius="0.07"/></geometry></collision>
      <collision><geometry><mesh filename="file://)") + stl + R"(" scale="2 2 2"/></geometry></collision>
      </link></robot>)");
  const UrdfOptions allow_robots{{}, false, true, {CONTACTFUSION_ROBOTS_DIR}};  // the mesh lies outside /tmp
  const RobotModel m = LoadUrdf(path, allow_robots);
  const auto& c = m.links()[0].collisions;
  ASSERT_EQ(c.size(), 4u);
  EXPECT_EQ(c[0].geometry.size, Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_DOUBLE_EQ(c[0].X_BS.translation().z(), 0.1);
  EXPECT_DOUBLE_EQ(c[1].geometry.length, 0.4);
  EXPECT_DOUBLE_EQ(c[2].geometry.radius, 0.07);
  ASSERT_EQ(c[3].geometry.kind, Geometry::Kind::kMesh);
  const RobotModel unscaled = LoadUrdf(test::WriteTempFile("unscaled.urdf", std::string(R"(<robot name="r"><link name="a">
      <collision><geometry><mesh filename=")") + stl + R"("/></geometry></collision></link></robot>)"), allow_robots);
  const auto a = c[3].geometry.Bounds(), b = unscaled.links()[0].collisions[0].geometry.Bounds();
  EXPECT_TRUE(a.sizes().isApprox(2 * b.sizes(), 1e-12));
}

// Hostile descriptions: each was accepted silently or crashed before.

std::string OneLink(const std::string& inside) {
  return "<robot name=\"r\"><link name=\"a\">" + inside + "</link></robot>";
}

TEST(UrdfLoaderTest, SizesMustBeFiniteAndPositive) {
  EXPECT_THROWS_MESSAGE(ParseUrdf(OneLink("<collision><geometry><box size=\"-1 1 1\"/></geometry></collision>"), "/tmp", "neg.urdf"),
                        LoadError, "neg.urdf: link 'a' collision: box size x -1: expected a finite length > 0");
  EXPECT_THROWS_MESSAGE(ParseUrdf(OneLink("<visual><geometry><sphere radius=\"0\"/></geometry></visual>"), "/tmp", "zero.urdf"),
                        LoadError, "link 'a' visual: sphere radius 0");
  EXPECT_THROWS_MESSAGE(ParseUrdf(OneLink("<collision><geometry><cylinder radius=\"nan\" length=\"1\"/></geometry></collision>"),
                                  "/tmp", "nan.urdf"),
                        LoadError, "nan.urdf: malformed URDF: radius \\[nan\\] is not a valid float");  // urdfdom dropped it silently
}

TEST(UrdfLoaderTest, OriginsAndMassesMustBeFinite) {
  EXPECT_THROWS_MESSAGE(ParseUrdf(OneLink("<collision><origin xyz=\"0 nan 0\"/><geometry><box size=\"1 1 1\"/></geometry></collision>"),
                                  "/tmp", "o.urdf"),
                        LoadError, "o.urdf: malformed URDF: .*Could not parse collision element for Link \\[a\\]");
  EXPECT_THROWS_MESSAGE(ParseUrdf(OneLink("<inertial><mass value=\"-2\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial>"),
                                  "/tmp", "m.urdf"),
                        LoadError, "link 'a': inertial mass -2");
}

TEST(UrdfLoaderTest, DeeplyNestedXmlIsAnErrorNotAStackOverflow) {
  std::string deep = "<robot name=\"r\"><link name=\"a\"/>";
  for (int i = 0; i < 200000; ++i) deep += "<x>";
  for (int i = 0; i < 200000; ++i) deep += "</x>";
  deep += "</robot>";
  EXPECT_THROWS_MESSAGE(ParseUrdf(deep, "/tmp", "deep.urdf"), LoadError, "deep.urdf: XML elements nested deeper than 256");
  // Comments, self-closed elements and '>' inside attribute values do not count as levels.
  std::string flat = "<robot name=\"r\"><!-- <a><a><a> --><link name=\"a\"/>";
  for (int i = 0; i < 1000; ++i) flat += "<x note=\"a>b\"/>";
  EXPECT_NO_THROW(ParseUrdf(flat + "</robot>", "/tmp", "flat.urdf"));
}

TEST(UrdfLoaderTest, AMeshOutsideTheAllowedFoldersIsNotOpened) {
  // /etc/passwd was opened and read (it failed only as it is no mesh).
  EXPECT_THROWS_MESSAGE(
      ParseUrdf(OneLink("<visual><geometry><mesh filename=\"file:///etc/passwd\"/></geometry></visual>"), "/tmp/model", "p.urdf",
                UrdfOptions{{}, false, true, {}}),
      LoadError, "mesh 'file:///etc/passwd' is /etc/passwd, outside the folders meshes may come from:\n    /tmp/model");
  // A relative path that climbs out, and a symbolic link inside that points out, are refused too.
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "UrdfLoaderTest.confined";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "model");
  const std::filesystem::path outside = dir / "outside.stl";
  std::ofstream(outside) << "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n";
  std::filesystem::create_symlink(outside, dir / "model" / "link.stl");
  const std::string model = (dir / "model").string();
  EXPECT_THROWS_MESSAGE(ParseUrdf(OneLink("<visual><geometry><mesh filename=\"../outside.stl\"/></geometry></visual>"), model, "u.urdf",
                                  UrdfOptions{{}, false, true, {}}),
                        LoadError, "outside the folders meshes may come from");
  EXPECT_THROWS_MESSAGE(ParseUrdf(OneLink("<visual><geometry><mesh filename=\"link.stl\"/></geometry></visual>"), model, "l.urdf",
                                  UrdfOptions{{}, false, true, {}}),
                        LoadError, "outside the folders meshes may come from");
  // Allowed when the user names the folder.
  const RobotModel ok = ParseUrdf(OneLink("<visual><geometry><mesh filename=\"../outside.stl\"/></geometry></visual>"), model,
                                  "u.urdf", UrdfOptions{{}, false, true, {dir.string()}});
  EXPECT_EQ(ok.links()[0].visuals.size(), 1u);
}

}  // namespace
}  // namespace contactfusion::scene
