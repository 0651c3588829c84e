#include "contactfusion/dds/security.hpp"

#include <filesystem>

#include "contactfusion/dds/entity.hpp"

namespace contactfusion::dds {
namespace {

namespace fs = std::filesystem;

// Where Cyclone's security plugins are: found by CMake (Debian puts them in a folder of the
// library package's own, off the loader's path, so they are named by full path).
std::string Plugin(const char* name) {
  return (fs::path(CONTACTFUSION_DDS_SECURITY_PLUGIN_DIR) / (std::string("lib") + name + ".so")).string();
}

std::string Uri(const fs::path& file) { return "file:" + fs::absolute(file).string(); }

}  // namespace

const std::vector<std::string>& SecurityFileNames() {
  static const std::vector<std::string> names = {"identity_ca.pem", "cert.pem", "key.pem",
                                                 "permissions_ca.pem", "governance.p7s", "permissions.p7s"};
  return names;
}

dds_qos_t* CreateSecurityQos(const std::string& dir) {
  if (std::string(CONTACTFUSION_DDS_SECURITY_PLUGIN_DIR).empty() || !fs::exists(Plugin("dds_security_auth")))
    throw DdsError("--security " + dir + ": this Cyclone DDS has no security plugins (libdds_security_auth.so not found" +
                   (std::string(CONTACTFUSION_DDS_SECURITY_PLUGIN_DIR).empty()
                        ? std::string(" when the project was built)")
                        : " in " + std::string(CONTACTFUSION_DDS_SECURITY_PLUGIN_DIR) + ")"));
  const fs::path folder(dir);
  std::error_code ec;  // a name too long for the system is "not a folder", not a filesystem_error
  if (!fs::is_directory(folder, ec)) throw DdsError("--security " + dir + ": not a folder");
  for (const std::string& name : SecurityFileNames())
    if (!fs::is_regular_file(folder / name, ec))
      throw DdsError("--security " + dir + ": " + name + " is missing (a security folder holds identity_ca.pem, cert.pem, " +
                     "key.pem, permissions_ca.pem, governance.p7s, permissions.p7s; scripts/make_security.sh makes them)");
  dds_qos_t* q = dds_create_qos();
  const auto set = [q](const char* key, const std::string& value) { dds_qset_prop(q, key, value.c_str()); };
  set("dds.sec.auth.library.path", Plugin("dds_security_auth"));
  set("dds.sec.auth.library.init", "init_authentication");
  set("dds.sec.auth.library.finalize", "finalize_authentication");
  set("dds.sec.crypto.library.path", Plugin("dds_security_crypto"));
  set("dds.sec.crypto.library.init", "init_crypto");
  set("dds.sec.crypto.library.finalize", "finalize_crypto");
  set("dds.sec.access.library.path", Plugin("dds_security_ac"));
  set("dds.sec.access.library.init", "init_access_control");
  set("dds.sec.access.library.finalize", "finalize_access_control");
  set("dds.sec.auth.identity_ca", Uri(folder / "identity_ca.pem"));
  set("dds.sec.auth.identity_certificate", Uri(folder / "cert.pem"));
  set("dds.sec.auth.private_key", Uri(folder / "key.pem"));
  set("dds.sec.access.permissions_ca", Uri(folder / "permissions_ca.pem"));
  set("dds.sec.access.governance", Uri(folder / "governance.p7s"));
  set("dds.sec.access.permissions", Uri(folder / "permissions.p7s"));
  return q;
}

}  // namespace contactfusion::dds
