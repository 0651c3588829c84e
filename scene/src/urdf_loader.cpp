#include "contactfusion/scene/urdf_loader.hpp"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>

#include "contactfusion/common/error.hpp"
#include "contactfusion/common/file_reader.hpp"
#include "contactfusion/common/utf8.hpp"
#include "contactfusion/scene/mesh_loader.hpp"

namespace contactfusion::scene {
namespace {

// Collects console_bridge output (urdfdom's error channel) so a parse error reaches the
// LoadError message instead of stderr. urdfdom reports some errors and goes on: a collision
// or visual whose geometry it cannot read (radius="nan") is dropped from the link with an
// error logged and the model still returned — so any error it logs fails the load.
class CapturingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) messages += (messages.empty() ? "" : "; ") + text;
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) errors += (errors.empty() ? "" : "; ") + text;
  }
  std::string messages;
  std::string errors;
};

// urdfdom's XML parser recurses once per element level and overflows the stack on a few
// hundred thousand; no robot description nests more than a handful. Comments, CDATA,
// declarations and quoted attribute values are skipped so their '<' and '>' do not count.
constexpr int kMaxXmlDepth = 256;

void CheckXmlDepth(const std::string& xml, const std::string& name) {
  int depth = 0;
  std::size_t i = 0;
  const auto skip_past = [&](const char* end) {
    const std::size_t at = xml.find(end, i);
    i = at == std::string::npos ? xml.size() : at + std::char_traits<char>::length(end);
  };
  while ((i = xml.find('<', i)) != std::string::npos) {
    if (xml.compare(i, 4, "<!--") == 0) {
      skip_past("-->");
    } else if (xml.compare(i, 9, "<![CDATA[") == 0) {
      skip_past("]]>");
    } else if (xml.compare(i, 2, "<?") == 0) {
      skip_past("?>");
    } else if (xml.compare(i, 2, "<!") == 0) {
      skip_past(">");
    } else if (xml.compare(i, 2, "</") == 0) {
      --depth;
      skip_past(">");
    } else {
      char quote = 0;
      std::size_t k = i + 1;
      for (; k < xml.size(); ++k) {
        if (quote) {
          if (xml[k] == quote) quote = 0;
        } else if (xml[k] == '"' || xml[k] == '\'') {
          quote = xml[k];
        } else if (xml[k] == '>') {
          break;
        }
      }
      if (k < xml.size() && xml[k - 1] != '/') ++depth;
      CF_THROW_UNLESS(depth <= kMaxXmlDepth, name, ": XML elements nested deeper than ", kMaxXmlDepth,
                      " levels (a URDF needs a handful)");
      i = k;
    }
  }
}

void CheckName(const std::string& text, const std::string& where) {
  CF_THROW_UNLESS(IsValidUtf8(text), where, ": name is not valid UTF-8");
}

void CheckFinite(const urdf::Pose& pose, const std::string& where) {
  double x, y, z, w;
  pose.rotation.getQuaternion(x, y, z, w);
  const Eigen::Vector4d q(x, y, z, w);
  const Eigen::Vector3d p(pose.position.x, pose.position.y, pose.position.z);
  CF_THROW_UNLESS(q.allFinite() && p.allFinite() && q.norm() > 0.5, where, ": origin is not finite (xyz ",
                  p.transpose(), ", quaternion ", q.transpose(), ")");
}

// A size or radius of a primitive: finite and positive (a negative box would turn its
// distance field inside out).
void CheckSize(double value, const char* what, const std::string& where) {
  CF_THROW_UNLESS(std::isfinite(value) && value > 0, where, ": ", what, " ", value, ": expected a finite length > 0");
}

Eigen::Isometry3d ToIsometry(const urdf::Pose& pose) {
  double x, y, z, w;
  pose.rotation.getQuaternion(x, y, z, w);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return X;
}

class MeshCache {
 public:
  explicit MeshCache(int max_triangles) : max_triangles_(max_triangles) {}
  std::shared_ptr<const TriangleMesh> Get(const std::string& path, const Eigen::Vector3d& scale) {
    std::ostringstream key;
    key << path << '|' << scale.transpose();
    auto it = cache_.find(key.str());
    if (it != cache_.end()) return it->second;
    auto mesh = LoadMesh(path, scale, max_triangles_);
    cache_[key.str()] = mesh;
    return mesh;
  }

 private:
  int max_triangles_;
  std::map<std::string, std::shared_ptr<const TriangleMesh>> cache_;
};

Geometry ConvertGeometry(const urdf::GeometrySharedPtr& g, const std::string& where, const MeshSearch& search,
                         MeshCache* cache) {
  CF_THROW_UNLESS(g != nullptr, where, ": geometry is missing");
  switch (g->type) {
    case urdf::Geometry::BOX: {
      const auto& b = dynamic_cast<const urdf::Box&>(*g);
      CheckSize(b.dim.x, "box size x", where);
      CheckSize(b.dim.y, "box size y", where);
      CheckSize(b.dim.z, "box size z", where);
      return Geometry::Box({b.dim.x, b.dim.y, b.dim.z});
    }
    case urdf::Geometry::CYLINDER: {
      const auto& c = dynamic_cast<const urdf::Cylinder&>(*g);
      CheckSize(c.radius, "cylinder radius", where);
      CheckSize(c.length, "cylinder length", where);
      return Geometry::Cylinder(c.radius, c.length);
    }
    case urdf::Geometry::SPHERE: {
      const double radius = dynamic_cast<const urdf::Sphere&>(*g).radius;
      CheckSize(radius, "sphere radius", where);
      return Geometry::Sphere(radius);
    }
    case urdf::Geometry::MESH: {
      const auto& m = dynamic_cast<const urdf::Mesh&>(*g);
      std::string path;
      try {
        path = ResolveMeshUri(m.filename, search);
      } catch (const LoadError& e) {
        throw LoadError(where + ": " + e.what());
      }
      const Eigen::Vector3d scale(m.scale.x, m.scale.y, m.scale.z);
      Geometry out;
      try {
        out = Geometry::Mesh(cache->Get(path, scale), path);
      } catch (const LoadError& e) {
        throw LoadError(where + ": mesh '" + m.filename + "': " + e.what());
      }
      out.mesh_uri = m.filename;
      out.scale = scale;
      return out;
    }
  }
  CF_THROW_UNLESS(false, where, ": unsupported geometry type");
  return {};
}

}  // namespace

RobotModel ParseUrdf(const std::string& xml, const std::string& model_dir, const std::string& name,
                     const UrdfOptions& options) {
  CheckXmlDepth(xml, name);
  urdf::ModelInterfaceSharedPtr urdf;
  {
    static std::mutex mutex;  // console_bridge's handler is process-wide
    std::lock_guard<std::mutex> lock(mutex);
    CapturingHandler handler;
    console_bridge::useOutputHandler(&handler);
    urdf = urdf::parseURDF(xml);
    console_bridge::restorePreviousOutputHandler();
    CF_THROW_UNLESS(urdf != nullptr, name, ": malformed URDF",
                    handler.messages.empty() ? std::string() : ": " + handler.messages);
    CF_THROW_UNLESS(handler.errors.empty(), name, ": malformed URDF: ", handler.errors);
  }

  MeshSearch search;
  search.model_dir = model_dir;
  search.package_paths = options.package_paths;
  search.use_environment = options.use_environment;
  search.allowed_paths = options.allowed_paths;
  MeshCache cache(options.max_mesh_triangles);

  RobotModel model;
  CheckName(urdf->getName(), name + ": robot");
  model.SetName(urdf->getName());
  std::map<std::string, int> link_index;
  // Links in name order (urdfdom keeps a map), so indices do not depend on the XML order.
  for (const auto& [link_name, l] : urdf->links_) {
    Link link;
    link.name = link_name;
    const std::string where = name + ": link '" + link_name + "'";
    CheckName(link_name, where);
    for (const auto& c : l->collision_array)
      if (c) CheckFinite(c->origin, where + " collision");
    for (const auto& v : l->visual_array)
      if (v) CheckFinite(v->origin, where + " visual");
    for (const auto& c : l->collision_array)
      if (c) link.collisions.push_back({ConvertGeometry(c->geometry, where + " collision", search, &cache), ToIsometry(c->origin)});
    for (const auto& v : l->visual_array) {
      if (!v) continue;
      if (!options.load_visual_meshes && v->geometry && v->geometry->type == urdf::Geometry::MESH) continue;
      link.visuals.push_back({ConvertGeometry(v->geometry, where + " visual", search, &cache), ToIsometry(v->origin)});
    }
    if (l->inertial) {
      CheckFinite(l->inertial->origin, where + " inertial");
      CF_THROW_UNLESS(std::isfinite(l->inertial->mass) && l->inertial->mass >= 0, where, ": inertial mass ",
                      l->inertial->mass, ": expected a finite mass >= 0 kg");
      link.mass = l->inertial->mass;
      link.com_L = ToIsometry(l->inertial->origin).translation();
    }
    link_index[link_name] = model.AddLink(std::move(link));
  }
  for (const auto& [joint_name, j] : urdf->joints_) {
    const std::string where = name + ": joint '" + joint_name + "'";
    CheckName(joint_name, where);
    CheckFinite(j->parent_to_joint_origin_transform, where);
    Joint joint;
    joint.name = joint_name;
    switch (j->type) {
      case urdf::Joint::REVOLUTE: joint.type = JointType::kRevolute; break;
      case urdf::Joint::CONTINUOUS: joint.type = JointType::kContinuous; break;
      case urdf::Joint::PRISMATIC: joint.type = JointType::kPrismatic; break;
      case urdf::Joint::FIXED: joint.type = JointType::kFixed; break;
      case urdf::Joint::FLOATING:
      case urdf::Joint::PLANAR:
        CF_THROW_UNLESS(false, where, ": type ", j->type == urdf::Joint::FLOATING ? "floating" : "planar",
                        " is not supported (a floating base is the robot's base pose, set in the robot config)");
        break;
      default: CF_THROW_UNLESS(false, where, ": unknown joint type");
    }
    auto parent = link_index.find(j->parent_link_name);
    auto child = link_index.find(j->child_link_name);
    CF_THROW_UNLESS(parent != link_index.end(), where, ": parent link '", j->parent_link_name, "' not found");
    CF_THROW_UNLESS(child != link_index.end(), where, ": child link '", j->child_link_name, "' not found");
    joint.parent_link = parent->second;
    joint.child_link = child->second;
    joint.X_PJ = ToIsometry(j->parent_to_joint_origin_transform);
    if (joint.type != JointType::kFixed) {
      const Eigen::Vector3d axis(j->axis.x, j->axis.y, j->axis.z);
      CF_THROW_UNLESS(axis.allFinite() && axis.norm() > 1e-9, where, ": axis is zero or not finite");
      joint.axis = axis.normalized();
    }
    if (j->limits) {
      joint.velocity = j->limits->velocity;
      joint.effort = j->limits->effort;
      if (joint.type == JointType::kRevolute || joint.type == JointType::kPrismatic) {
        joint.limited = true;
        joint.lower = j->limits->lower;
        joint.upper = j->limits->upper;
        CF_THROW_UNLESS(std::isfinite(joint.lower) && std::isfinite(joint.upper), where, ": limits must be finite (lower ",
                        joint.lower, ", upper ", joint.upper, ")");
        CF_THROW_UNLESS(joint.lower <= joint.upper, where, ": limit lower ", joint.lower, " > upper ", joint.upper);
      }
    }
    const int index = model.AddJoint(joint);
    if (j->mimic) model.SetMimic(index, j->mimic->joint_name, j->mimic->multiplier, j->mimic->offset);
  }
  model.Finalize(name);
  return model;
}

RobotModel LoadUrdf(const std::string& path, const UrdfOptions& options) {
  const std::string xml = ReadWholeFile(path, "the URDF file");
  const std::string dir = std::filesystem::absolute(path).parent_path().string();
  return ParseUrdf(xml, dir, path, options);
}

}  // namespace contactfusion::scene
