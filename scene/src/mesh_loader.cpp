#include "contactfusion/scene/mesh_loader.hpp"

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "contactfusion/common/error.hpp"
#include "contactfusion/common/file_reader.hpp"

namespace contactfusion::scene {
namespace {

namespace fs = std::filesystem;

bool EndsWithNoCase(const std::string& s, const std::string& suffix) {
  if (s.size() < suffix.size()) return false;
  for (std::size_t i = 0; i < suffix.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(s[s.size() - suffix.size() + i])) != suffix[i]) return false;
  return true;
}

// A DAE's <unit meter="…"> and <up_axis>, read from the file's asset block.
struct DaeAsset {
  double meter = 1.0;
  char up = 'Y';  // COLLADA's default
};

DaeAsset ReadDaeAsset(const std::string& path) {
  std::ifstream in(path);
  std::string head(8192, '\0');
  in.read(&head[0], static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  DaeAsset a;
  std::smatch m;
  if (std::regex_search(head, m, std::regex(R"(<unit[^>]*meter\s*=\s*"([^"]+)\")"))) a.meter = std::atof(m[1].str().c_str());
  if (std::regex_search(head, m, std::regex(R"(<up_axis>\s*([XYZ])_UP\s*</up_axis>)"))) a.up = m[1].str()[0];
  if (!(a.meter > 0)) a.meter = 1.0;
  return a;
}

Eigen::Matrix4d ToEigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d e;
  e << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2, m.d3, m.d4;
  return e;
}

void Collect(const aiScene* scene, const aiNode* node, const Eigen::Matrix4d& parent, bool is_root, TriangleMesh* out) {
  // The root's transform is assimp's own (unit and axis conversions): replaced by ours.
  const Eigen::Matrix4d X = is_root ? parent : Eigen::Matrix4d(parent * ToEigen(node->mTransformation));
  for (unsigned i = 0; i < node->mNumMeshes; ++i) {
    const aiMesh* mesh = scene->mMeshes[node->mMeshes[i]];
    const int base = static_cast<int>(out->vertices.size());
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D& p = mesh->mVertices[v];
      out->vertices.push_back((X * Eigen::Vector4d(p.x, p.y, p.z, 1.0)).head<3>());
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;  // lines and points of real OBJ files
      out->triangles.emplace_back(base + static_cast<int>(face.mIndices[0]), base + static_cast<int>(face.mIndices[1]),
                                  base + static_cast<int>(face.mIndices[2]));
    }
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c) Collect(scene, node->mChildren[c], X, false, out);
}

std::vector<std::string> SplitPathList(const char* value) {
  std::vector<std::string> out;
  if (value == nullptr) return out;
  std::stringstream ss(value);
  std::string item;
  while (std::getline(ss, item, ':'))
    if (!item.empty()) out.push_back(item);
  return out;
}

std::vector<std::string> SearchPaths(const MeshSearch& search) {
  std::vector<std::string> paths = search.package_paths;
  if (search.use_environment) {
    for (const char* var : {"CONTACTFUSION_PACKAGE_PATH", "ROS_PACKAGE_PATH"})
      for (auto& p : SplitPathList(std::getenv(var))) paths.push_back(p);
  }
  return paths;
}

}  // namespace

std::shared_ptr<const TriangleMesh> LoadMesh(const std::string& path, const Eigen::Vector3d& scale, int max_triangles) {
  std::error_code not_there;  // a name too long for the system is "not found" too, not a throw
  CF_THROW_UNLESS(fs::is_regular_file(path, not_there), path, ": mesh file not found");
  // An ASCII STL spends about 250 bytes per triangle, a binary one 50, OBJ and DAE less:
  // a file beyond 200 bytes per allowed triangle (and 1 MB) would exceed the limit anyway,
  // and is refused before assimp reads it into memory.
  std::error_code size_error;
  const std::uintmax_t bytes = fs::file_size(path, size_error);
  const std::uintmax_t max_bytes = std::max<std::uintmax_t>(std::uintmax_t{1} << 20, std::uintmax_t{200} * std::max(max_triangles, 0));
  CF_THROW_UNLESS(size_error || bytes <= max_bytes, path, ": ", bytes, " bytes, more than a mesh of max_mesh_triangles (",
                  max_triangles, ") can need");
  Assimp::Importer importer;
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
  CF_THROW_UNLESS(scene != nullptr && scene->mRootNode != nullptr, path, ": cannot read mesh: ", importer.GetErrorString());
  Eigen::Matrix4d root = Eigen::Matrix4d::Identity();
  if (EndsWithNoCase(path, ".dae")) {
    const DaeAsset asset = ReadDaeAsset(path);
    Eigen::Matrix3d to_z_up = Eigen::Matrix3d::Identity();
    if (asset.up == 'Y') to_z_up << 1, 0, 0, 0, 0, -1, 0, 1, 0;   // (x, y, z) → (x, −z, y)
    if (asset.up == 'X') to_z_up << 0, -1, 0, 1, 0, 0, 0, 0, 1;   // X up → Z up
    root.topLeftCorner<3, 3>() = asset.meter * to_z_up;
  } else {
    // STL and OBJ carry no unit: metres by convention. Keep assimp's root transform.
    root = ToEigen(scene->mRootNode->mTransformation);
  }
  auto mesh = std::make_shared<TriangleMesh>();
  Collect(scene, scene->mRootNode, root, true, mesh.get());
  CF_THROW_UNLESS(!mesh->triangles.empty(), path, ": mesh has no triangles");
  CF_THROW_UNLESS(mesh->triangles.size() <= static_cast<std::size_t>(std::max(max_triangles, 0)), path, ": ",
                  mesh->triangles.size(), " triangles, more than max_mesh_triangles (", max_triangles, ")");
  CF_THROW_UNLESS(scale.allFinite() && (scale.array() > 0).all(), path, ": mesh scale [", scale.x(), ", ", scale.y(), ", ",
                  scale.z(), "]: expected three factors > 0");
  for (std::size_t i = 0; i < mesh->vertices.size(); ++i)
    CF_THROW_UNLESS(mesh->vertices[i].allFinite(), path, ": vertex ", i, " is not finite (NaN or infinite coordinates)");
  for (auto& v : mesh->vertices) v = v.cwiseProduct(scale);
  return mesh;
}

std::vector<std::string> MeshCandidates(const std::string& uri, const MeshSearch& search) {
  std::vector<std::string> out;
  const fs::path dir(search.model_dir);
  const std::string package = "package://";
  const std::string file = "file://";
  if (uri.compare(0, package.size(), package) == 0) {
    const std::string rest_all = uri.substr(package.size());
    const auto slash = rest_all.find('/');
    const std::string name = rest_all.substr(0, slash);
    const std::string rest = slash == std::string::npos ? std::string() : rest_all.substr(slash + 1);
    for (const auto& p : SearchPaths(search)) {
      out.push_back((fs::path(p) / name / rest).string());
      if (fs::path(p).filename() == name) out.push_back((fs::path(p) / rest).string());
    }
    out.push_back((dir / name / rest).string());
    out.push_back((dir / rest).string());
  } else if (uri.compare(0, file.size(), file) == 0) {
    const fs::path p(uri.substr(file.size()));
    out.push_back(p.is_absolute() ? p.string() : (dir / p).string());
  } else {
    const fs::path p(uri);
    out.push_back(p.is_absolute() ? p.string() : (dir / p).string());
  }
  return out;
}

namespace {

// The file, symbolic links and ".." resolved, must lie under a folder the user gave.
void CheckAllowed(const std::string& uri, const std::string& file, const MeshSearch& search) {
  std::error_code ec;
  const fs::path real = fs::canonical(file, ec);
  std::vector<std::string> roots = SearchPaths(search);
  roots.push_back(search.model_dir);
  roots.insert(roots.end(), search.allowed_paths.begin(), search.allowed_paths.end());
  std::string listed;
  for (const auto& root : roots) {
    if (root.empty()) continue;
    const fs::path folder = fs::weakly_canonical(fs::absolute(root), ec);
    if (!ec && !real.empty() && IsInsideFolder(real, folder)) return;
    listed += "\n    " + root;
  }
  throw LoadError("mesh '" + uri + "' is " + (real.empty() ? file : real.string()) +
                  ", outside the folders meshes may come from:" + listed +
                  "\n  (add its folder to allowed_paths in the robot config or scene file, or pass inspect --allow-path)");
}

}  // namespace

std::string ResolveMeshUri(const std::string& uri, const MeshSearch& search) {
  const std::vector<std::string> candidates = MeshCandidates(uri, search);
  for (const auto& c : candidates) {
    std::error_code ec;  // a name too long for the system is not a candidate (and no throw)
    if (!fs::is_regular_file(c, ec)) continue;
    CheckAllowed(uri, c, search);
    return c;
  }
  std::string tried;
  for (const auto& c : candidates) tried += "\n    " + c;
  throw LoadError("mesh '" + uri + "' not found; tried:" + tried);
}

}  // namespace contactfusion::scene
