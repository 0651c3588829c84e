#include "contactfusion/server/hypothesis_sharing.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "contactfusion/dds/ros_names.hpp"

namespace contactfusion::server {

std::pair<std::string, Eigen::Isometry3d> ParseSharePeer(const std::string& spec) {
  const std::size_t eq = spec.find('=');
  const std::string ns = dds::NormalizeNamespace(spec.substr(0, eq));
  if (ns == "/") throw std::invalid_argument("--share-from '" + spec + "': name the other server's namespace");
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  if (eq != std::string::npos) {
    std::vector<double> v;
    std::stringstream in(spec.substr(eq + 1));
    std::string item;
    while (std::getline(in, item, ',')) {
      try {
        std::size_t used = 0;
        v.push_back(std::stod(item, &used));
        if (used != item.size()) throw std::invalid_argument(item);
      } catch (const std::exception&) {
        throw std::invalid_argument("--share-from '" + spec + "': '" + item + "' is not a number");
      }
    }
    if (v.size() != 6) throw std::invalid_argument("--share-from '" + spec + "': expected NS=x,y,z,roll,pitch,yaw (m, degrees)");
    for (double x : v)
      if (!std::isfinite(x)) throw std::invalid_argument("--share-from '" + spec + "': a non-finite number");
    const double d = M_PI / 180;
    X.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
    X.linear() = (Eigen::AngleAxisd(v[5] * d, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(v[4] * d, Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(v[3] * d, Eigen::Vector3d::UnitX())).toRotationMatrix();
  }
  return {ns, X};
}



}  // namespace contactfusion::server
