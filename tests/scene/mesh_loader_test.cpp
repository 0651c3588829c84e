#include "contactfusion/scene/mesh_loader.hpp"

#include <gtest/gtest.h>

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
