#pragma once
// DDS Security for an mqa participant: the six files of the OMG DDS Security
// builtin plugins, mapped to Fast DDS `dds.sec.*` participant properties
// (PKI-DH authentication, Access-Permissions, AES-GCM-GMAC cryptography).
//
// Two ways to name the files (pure functions here, no DDS headers):
//  * each file on its own (config `dds.security.identity_ca`, ...), or
//  * a directory with the conventional names that deploy/security/make_certs.sh
//    writes (config `dds.security.dir` or env MQA_DDS_SECURITY_DIR):
//      identity_ca.cert.pem      CA that signed every identity certificate
//      permissions_ca.cert.pem   CA that signed governance and permissions
//      governance.p7s            signed governance document
//      permissions.p7s           signed permissions (one grant per identity)
//      <identity>.cert.pem       this participant's certificate
//      <identity>.key.pem        its private key
//    where <identity> is `identity` (config `dds.security.identity`, env
//    MQA_DDS_SECURITY_IDENTITY), else the participant name when that
//    certificate exists, else "default".
// A file named on its own wins over the directory's. Relative paths are made
// absolute against the working directory, and every path becomes a
// file:///abs URI (Fast DDS refuses `file:rel` and `file:/x` forms).

#include <string>
#include <utility>
#include <vector>

namespace mqa::dds {

struct SecurityOptions {
  std::string dir;
  std::string identity;
  std::string identity_ca;
  std::string certificate;
  std::string private_key;
  std::string permissions_ca;
  std::string governance;
  std::string permissions;

  // True when nothing is set (security off, unless the environment names a directory).
  bool empty() const;
  // The environment's choice: MQA_DDS_SECURITY_DIR and MQA_DDS_SECURITY_IDENTITY
  // (empty options when the directory is unset).
  static SecurityOptions FromEnvironment();
};

// The six files, absolute paths, each checked readable.
struct SecurityFiles {
  std::string identity_ca;
  std::string certificate;
  std::string private_key;
  std::string permissions_ca;
  std::string governance;
  std::string permissions;
};

// Config keys of the six files, as errors name them: "dds.security.identity_ca", ...
inline constexpr const char* kSecurityKeyPrefix = "dds.security.";

// Resolves and checks the files. `origin` says where the options came from in
// error messages (e.g. "dds.security" or "MQA_DDS_SECURITY_DIR=/etc/mqa/certs").
// Throws std::invalid_argument naming the key and the file for a file that is
// missing, a directory or unreadable, and for a key set to nothing at all.
SecurityFiles ResolveSecurityFiles(const SecurityOptions& options,
                                   const std::string& participant_name, const std::string& origin);

// "" when `path` is a readable regular file, else why not ("No such file or
// directory", "is a directory", ...).
std::string WhyUnreadable(const std::string& path);

// "file:///abs/path" (absolute against the working directory, normalised).
std::string FileUri(const std::string& path);

// The Fast DDS participant properties (name, value) for the files.
std::vector<std::pair<std::string, std::string>> SecurityProperties(const SecurityFiles& files);

}  // namespace mqa::dds
