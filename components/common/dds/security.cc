#include "components/common/dds/security.h"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <system_error>

namespace mqa::dds {

namespace fs = std::filesystem;

bool SecurityOptions::empty() const {
  return dir.empty() && identity.empty() && identity_ca.empty() && certificate.empty() &&
         private_key.empty() && permissions_ca.empty() && governance.empty() && permissions.empty();
}

SecurityOptions SecurityOptions::FromEnvironment() {
  SecurityOptions o;
  const char* dir = std::getenv("MQA_DDS_SECURITY_DIR");
  if (dir == nullptr || *dir == '\0') return o;
  o.dir = dir;
  const char* identity = std::getenv("MQA_DDS_SECURITY_IDENTITY");
  if (identity != nullptr) o.identity = identity;
  return o;
}

std::string WhyUnreadable(const std::string& path) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (ec) return ec.message();
  if (fs::is_directory(status)) return "is a directory";
  if (!fs::is_regular_file(status)) return "is not a regular file";
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::strerror(errno != 0 ? errno : EACCES);
  char c;
  if (!in.get(c)) return "is empty";
  return "";
}

std::string FileUri(const std::string& path) {
  std::error_code ec;
  fs::path abs = fs::absolute(fs::path(path), ec);
  if (ec) abs = fs::path(path);
  return "file://" + abs.lexically_normal().string();
}

namespace {

std::string Absolute(const std::string& path) {
  std::error_code ec;
  fs::path abs = fs::absolute(fs::path(path), ec);
  return (ec ? fs::path(path) : abs).lexically_normal().string();
}

}  // namespace

SecurityFiles ResolveSecurityFiles(const SecurityOptions& options,
                                   const std::string& participant_name, const std::string& origin) {
  const fs::path dir = options.dir.empty() ? fs::path() : fs::path(Absolute(options.dir));
  if (!options.dir.empty()) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) {
      throw std::invalid_argument(origin + ": " + std::string(kSecurityKeyPrefix) + "dir: '" +
                                  options.dir + "' is not a directory" +
                                  " (make one with deploy/security/make_certs.sh DIR)");
    }
  }
  // The identity: explicit, else the participant's own certificate, else "default".
  std::string identity = options.identity;
  if (identity.empty() && !dir.empty()) {
    std::error_code ec;
    identity =
        fs::exists(dir / (participant_name + ".cert.pem"), ec) ? participant_name : "default";
  }
  const auto pick = [&](const std::string& key, const std::string& given,
                        const std::string& conventional) {
    std::string path;
    if (!given.empty()) {
      path = Absolute(given);
    } else if (!dir.empty()) {
      path = (dir / conventional).string();
    } else {
      throw std::invalid_argument(origin + ": " + kSecurityKeyPrefix + key +
                                  ": not set (name the file, or set " + kSecurityKeyPrefix +
                                  "dir / MQA_DDS_SECURITY_DIR to a directory made by "
                                  "deploy/security/make_certs.sh)");
    }
    const std::string why = WhyUnreadable(path);
    if (!why.empty()) {
      throw std::invalid_argument(origin + ": " + kSecurityKeyPrefix + key + ": cannot read '" +
                                  path + "': " + why);
    }
    return path;
  };
  SecurityFiles f;
  f.identity_ca = pick("identity_ca", options.identity_ca, "identity_ca.cert.pem");
  f.certificate = pick("certificate", options.certificate, identity + ".cert.pem");
  f.private_key = pick("private_key", options.private_key, identity + ".key.pem");
  f.permissions_ca = pick("permissions_ca", options.permissions_ca, "permissions_ca.cert.pem");
  f.governance = pick("governance", options.governance, "governance.p7s");
  // DIR/<identity>.permissions.p7s (make_certs.sh writes one per identity: its grant
  // alone keeps the authentication handshake small) before the shared permissions.p7s.
  std::string permissions = "permissions.p7s";
  if (!dir.empty()) {
    std::error_code ec;
    if (fs::exists(dir / (identity + ".permissions.p7s"), ec)) {
      permissions = identity + ".permissions.p7s";
    }
  }
  f.permissions = pick("permissions", options.permissions, permissions);
  return f;
}

std::vector<std::pair<std::string, std::string>> SecurityProperties(const SecurityFiles& f) {
  const std::string auth = "dds.sec.auth.builtin.PKI-DH.";
  const std::string access = "dds.sec.access.builtin.Access-Permissions.";
  return {
      {"dds.sec.auth.plugin", "builtin.PKI-DH"},
      {auth + "identity_ca", FileUri(f.identity_ca)},
      {auth + "identity_certificate", FileUri(f.certificate)},
      {auth + "private_key", FileUri(f.private_key)},
      {"dds.sec.access.plugin", "builtin.Access-Permissions"},
      {access + "permissions_ca", FileUri(f.permissions_ca)},
      {access + "governance", FileUri(f.governance)},
      {access + "permissions", FileUri(f.permissions)},
      {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"},
  };
}

}  // namespace mqa::dds
