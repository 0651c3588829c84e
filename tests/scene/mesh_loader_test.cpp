#include "contactfusion/scene/mesh_loader.hpp"
#include "contactfusion/scene/object_config.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include <cmath>
#include <cstdint>
#include <fstream>

#include "contactfusion/common/error.hpp"
#include "test_utils.hpp"

namespace contactfusion::scene {
namespace {

const std::string kMeshes = std::string(CONTACTFUSION_SOURCE_DIR) + "/meshes/";

void ExpectBox(const Eigen::AlignedBox3d& b, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double tol) {
  EXPECT_TRUE(b.min().isApprox(lo, tol) || (b.min() - lo).norm() < tol) << b.min().transpose() << " vs " << lo.transpose();
  EXPECT_TRUE((b.max() - hi).norm() < tol) << b.max().transpose() << " vs " << hi.transpose();
}

TEST(MeshLoaderTest, BinaryStlObjAndAsciiStl) {
  ExpectBox(LoadMesh(kMeshes + "box.stl")->Bounds(), {-0.04, -0.06, 0}, {0.04, 0.06, 0.2}, 1e-7);
  const auto cylinder = LoadMesh(kMeshes + "cylinder.obj");
  ExpectBox(cylinder->Bounds(), {-0.04, -0.04, 0}, {0.04, 0.04, 0.18}, 1e-6);
  EXPECT_EQ(cylinder->triangles.size(), 4u * 64u);
  const auto sprayer = LoadMesh(kMeshes + "sprayer.stl");
  ExpectBox(sprayer->Bounds(), {-0.045, -0.045, 0}, {0.067, 0.045, 0.245}, 1e-6);
}

// The DAE is written in millimetres with Y up: loaded, it must match the metre z-up STL.
TEST(MeshLoaderTest, DaeInMillimetresWithYUpBecomesMetresZUp) {
  const auto dae = LoadMesh(kMeshes + "sprayer.dae");
  const auto stl = LoadMesh(kMeshes + "sprayer.stl");
  ExpectBox(dae->Bounds(), stl->Bounds().min(), stl->Bounds().max(), 1e-6);
  EXPECT_EQ(dae->triangles.size(), stl->triangles.size());
}

TEST(MeshLoaderTest, ScaleApplies) {
  const auto m = LoadMesh(kMeshes + "box.stl", Eigen::Vector3d(2, 1, 0.5));
  ExpectBox(m->Bounds(), {-0.08, -0.06, 0}, {0.08, 0.06, 0.1}, 1e-7);
}

TEST(MeshLoaderTest, ToleratesLineElementsAndMissingMaterials) {
  CF_ROBOT_MODEL(path, "franka_panda/meshes/collision/link6.obj");  // 19 `l` elements, missing .mtl
  const auto m = LoadMesh(path);
  EXPECT_GT(m->triangles.size(), 100u);
  for (const auto& t : m->triangles)
    for (int i = 0; i < 3; ++i) ASSERT_LT(t[i], static_cast<int>(m->vertices.size()));
}

TEST(MeshLoaderTest, BadFilesNameThePath) {
  EXPECT_THROWS_MESSAGE(LoadMesh("/nonexistent/x.stl"), LoadError, "/nonexistent/x.stl: mesh file not found");
  const std::string junk = ::testing::TempDir() + "junk.obj";
  std::ofstream(junk) << "this is not a mesh\n";
  EXPECT_THROWS_MESSAGE(LoadMesh(junk), LoadError, "junk.obj: (cannot read mesh|mesh has no triangles)");
}

TEST(MeshLoaderTest, ImpossibleMeshesAreRefused) {
  // A zero scale and NaN vertices were accepted.
  EXPECT_THROWS_MESSAGE(LoadMesh(kMeshes + "box.stl", Eigen::Vector3d(1, 0, 1)), LoadError,
                        "box.stl: mesh scale \\[1, 0, 1\\]: expected three factors > 0");
  // A binary STL triangle with a NaN corner: assimp's import leaves no NaN in the mesh (the
  // loader checks every vertex again); whatever it keeps is finite.
  const std::string nan_stl = ::testing::TempDir() + "nan.stl";
  {
    std::ofstream f(nan_stl, std::ios::binary);
    const std::string header(80, ' ');
    f.write(header.data(), 80);
    const std::uint32_t count = 2;
    f.write(reinterpret_cast<const char*>(&count), 4);
    const float values[2][12] = {{0, 0, 1, 0, 0, 0, 1, 0, 0, std::nanf(""), 1, 0}, {0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0}};
    const std::uint16_t attributes = 0;
    for (const auto& triangle : values) {
      f.write(reinterpret_cast<const char*>(triangle), sizeof(triangle));
      f.write(reinterpret_cast<const char*>(&attributes), 2);
    }
  }
  try {
    const auto mesh = LoadMesh(nan_stl);
    for (const Eigen::Vector3d& v : mesh->vertices) EXPECT_TRUE(v.allFinite());
  } catch (const LoadError& e) {
    EXPECT_NE(std::string(e.what()).find("nan.stl"), std::string::npos) << e.what();
  }
}

TEST(MeshLoaderTest, ObjectsWithImpossibleValuesAreRefused) {
  auto build = [](ObjectConfig c) {
    SceneObjectsConfig config;
    c.name = "thing";
    config.objects.push_back(c);
    return BuildObjects(config, kMeshes, "scene.yaml");
  };
  ObjectConfig box;
  box.box = {0.1, 0.1, 0.1};
  EXPECT_EQ(build(box).size(), 1u);
  ObjectConfig nan_pose = box;
  nan_pose.pose.xyz.x() = std::nan("");
  EXPECT_THROWS_MESSAGE(build(nan_pose), LoadError, "scene.yaml: objects\\[0\\] \\('thing'\\).pose: expected finite xyz and rpy");
  ObjectConfig infinite = box;
  infinite.box[1] = INFINITY;
  EXPECT_THROWS_MESSAGE(build(infinite), LoadError, "expected finite sizes");
  ObjectConfig negative = box;
  negative.box[2] = -0.1;
  EXPECT_THROWS_MESSAGE(build(negative), LoadError, ".box: expected three extents > 0");
  ObjectConfig flat;
  flat.mesh = "box.stl";
  flat.mesh_scale = Eigen::Vector3d(1, 1, 0);
  EXPECT_THROWS_MESSAGE(build(flat), LoadError, ".mesh: .*expected three factors > 0");
  ObjectConfig negative_sphere;
  negative_sphere.sphere = -0.05;  // was read as "no shape given"
  EXPECT_THROWS_MESSAGE(build(negative_sphere), LoadError, ".sphere: expected a radius > 0");
}

TEST(MeshLoaderTest, MoreTrianglesThanTheLimitAreRefused) {
  EXPECT_EQ(LoadMesh(kMeshes + "box.stl", Eigen::Vector3d::Ones(), 12)->triangles.size(), 12u);
  EXPECT_THROWS_MESSAGE(LoadMesh(kMeshes + "box.stl", Eigen::Vector3d::Ones(), 11), LoadError,
                        "box.stl: 12 triangles, more than max_mesh_triangles \\(11\\)");
}

TEST(MeshLoaderTest, ObjectMeshesStayInTheSceneFoldersAllowed) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "MeshLoaderTest.confined";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "scene");
  std::filesystem::create_directories(dir / "meshes");
  std::filesystem::copy_file(kMeshes + "box.stl", dir / "meshes" / "box.stl");
  SceneObjectsConfig config;
  ObjectConfig o;
  o.name = "thing";
  o.mesh = "/etc/passwd";  // was opened and read
  config.objects.push_back(o);
  const std::string scene = (dir / "scene").string();
  EXPECT_THROWS_MESSAGE(BuildObjects(config, scene, "scene.yaml"), LoadError,
                        "objects\\[0\\] \\('thing'\\).mesh: mesh '/etc/passwd' is /etc/passwd, outside the folders");
  config.objects[0].mesh = "../meshes/box.stl";
  EXPECT_THROWS_MESSAGE(BuildObjects(config, scene, "scene.yaml"), LoadError, "outside the folders meshes may come from");
  config.allowed_paths = {"../meshes"};
  EXPECT_EQ(BuildObjects(config, scene, "scene.yaml").size(), 1u);
}

// A name longer than the system takes (found by fuzzing the robot config): std::filesystem
// throws its own error from the lookup; it is "not found", naming the URI, like any other.
TEST(MeshLoaderTest, ANameTooLongForTheSystemIsNotFound) {
  MeshSearch s;
  s.model_dir = ::testing::TempDir();
  s.use_environment = false;
  const std::string uri = "package://" + std::string(5000, 'x') + "/m.stl";
  EXPECT_THROWS_MESSAGE(ResolveMeshUri(uri, s), LoadError, "not found; tried");
  EXPECT_THROWS_MESSAGE(LoadMesh(std::string(5000, 'y') + ".stl"), LoadError, "mesh file not found");
}

TEST(MeshLoaderTest, CandidatesFollowDesignOrder) {
  MeshSearch s;
  s.model_dir = "/robots/arm";
  s.package_paths = {"/ws/src", "/opt/pkg/arm_description"};
  s.use_environment = false;
  EXPECT_EQ(MeshCandidates("package://arm_description/meshes/l1.stl", s),
            (std::vector<std::string>{"/ws/src/arm_description/meshes/l1.stl",
                                      "/opt/pkg/arm_description/arm_description/meshes/l1.stl",
                                      "/opt/pkg/arm_description/meshes/l1.stl",
                                      "/robots/arm/arm_description/meshes/l1.stl", "/robots/arm/meshes/l1.stl"}));
  EXPECT_EQ(MeshCandidates("file:///abs/m.dae", s), (std::vector<std::string>{"/abs/m.dae"}));
  EXPECT_EQ(MeshCandidates("meshes/m.obj", s), (std::vector<std::string>{"/robots/arm/meshes/m.obj"}));
  setenv("ROS_PACKAGE_PATH", "/env/a:/env/b", 1);
  s.use_environment = true;
  const auto with_env = MeshCandidates("package://p/m.stl", s);
  EXPECT_NE(std::find(with_env.begin(), with_env.end(), "/env/b/p/m.stl"), with_env.end());
  unsetenv("ROS_PACKAGE_PATH");
}

}  // namespace
}  // namespace contactfusion::scene
