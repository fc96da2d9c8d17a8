// DDS Security file resolution (no DDS): conventional names in a directory, the
// participant's own certificate before "default", a file named on its own wins,
// and every missing or unreadable file is an error naming its key and path.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>

#include "components/common/dds/security.h"

namespace mqa::dds {
namespace {

namespace fs = std::filesystem;

void Touch(const fs::path& p) { std::ofstream(p) << "x\n"; }

fs::path MakeDir(const std::string& name, const std::vector<std::string>& identities) {
  const fs::path dir = fs::path(::testing::TempDir()) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const char* f :
       {"identity_ca.cert.pem", "permissions_ca.cert.pem", "governance.p7s", "permissions.p7s"}) {
    Touch(dir / f);
  }
  for (const std::string& id : identities) {
    Touch(dir / (id + ".cert.pem"));
    Touch(dir / (id + ".key.pem"));
  }
  return dir;
}

std::string ErrorOf(const SecurityOptions& o, const std::string& name = "sim") {
  try {
    ResolveSecurityFiles(o, name, "ORIGIN");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(SecurityFilesTest, DirectoryGivesTheParticipantsOwnCertificateElseDefault) {
  const fs::path dir = MakeDir("sec_own", {"sim", "default"});
  SecurityOptions o;
  o.dir = dir.string();
  const SecurityFiles sim = ResolveSecurityFiles(o, "sim", "o");
  EXPECT_EQ(sim.certificate, (dir / "sim.cert.pem").string());
  EXPECT_EQ(sim.private_key, (dir / "sim.key.pem").string());
  EXPECT_EQ(sim.identity_ca, (dir / "identity_ca.cert.pem").string());
  EXPECT_EQ(sim.permissions_ca, (dir / "permissions_ca.cert.pem").string());
  EXPECT_EQ(sim.governance, (dir / "governance.p7s").string());
  EXPECT_EQ(sim.permissions, (dir / "permissions.p7s").string());
  const SecurityFiles cli = ResolveSecurityFiles(o, "mqa-ask", "o");
  EXPECT_EQ(cli.certificate, (dir / "default.cert.pem").string());
  o.identity = "sim";
  EXPECT_EQ(ResolveSecurityFiles(o, "mqa-ask", "o").certificate, (dir / "sim.cert.pem").string());
}

TEST(SecurityFilesTest, AFileNamedOnItsOwnWinsOverTheDirectory) {
  const fs::path dir = MakeDir("sec_win", {"default"});
  const fs::path other = fs::path(::testing::TempDir()) / "other_governance.p7s";
  Touch(other);
  SecurityOptions o;
  o.dir = dir.string();
  o.governance = other.string();
  EXPECT_EQ(ResolveSecurityFiles(o, "x", "o").governance, other.string());
}

TEST(SecurityFilesTest, AMissingFileIsNamedWithItsKey) {
  const fs::path dir = MakeDir("sec_missing", {"default"});
  fs::remove(dir / "default.key.pem");
  SecurityOptions o;
  o.dir = dir.string();
  const std::string e = ErrorOf(o, "qa");
  EXPECT_NE(e.find("ORIGIN"), std::string::npos) << e;
  EXPECT_NE(e.find("dds.security.private_key"), std::string::npos) << e;
  EXPECT_NE(e.find((dir / "default.key.pem").string()), std::string::npos) << e;
  EXPECT_NE(e.find("No such file"), std::string::npos) << e;

  SecurityOptions files;
  files.identity_ca = (dir / "identity_ca.cert.pem").string();
  files.certificate = dir.string();  // a directory
  const std::string d = ErrorOf(files);
  EXPECT_NE(d.find("dds.security.certificate"), std::string::npos) << d;
  EXPECT_NE(d.find("is a directory"), std::string::npos) << d;

  files.certificate = (dir / "default.cert.pem").string();
  const std::string unset = ErrorOf(files);
  EXPECT_NE(unset.find("dds.security.private_key: not set"), std::string::npos) << unset;

  SecurityOptions bad_dir;
  bad_dir.dir = (dir / "nope").string();
  const std::string b = ErrorOf(bad_dir);
  EXPECT_NE(b.find("dds.security.dir"), std::string::npos) << b;
  EXPECT_NE(b.find("not a directory"), std::string::npos) << b;
}

TEST(SecurityFilesTest, PathsBecomeAbsoluteFileUris) {
  const fs::path cwd = fs::current_path();
  EXPECT_EQ(FileUri("/etc/mqa/ca.pem"), "file:///etc/mqa/ca.pem");
  EXPECT_EQ(FileUri("certs/./ca.pem"), "file://" + (cwd / "certs/ca.pem").string());
  const fs::path dir = MakeDir("sec_uri", {"default"});
  SecurityOptions o;
  o.dir = dir.string();
  std::map<std::string, std::string> props;
  for (const auto& [k, v] : SecurityProperties(ResolveSecurityFiles(o, "x", "o"))) props[k] = v;
  EXPECT_EQ(props.at("dds.sec.auth.plugin"), "builtin.PKI-DH");
  EXPECT_EQ(props.at("dds.sec.access.plugin"), "builtin.Access-Permissions");
  EXPECT_EQ(props.at("dds.sec.crypto.plugin"), "builtin.AES-GCM-GMAC");
  EXPECT_EQ(props.at("dds.sec.auth.builtin.PKI-DH.identity_certificate"),
            "file://" + (dir / "default.cert.pem").string());
  EXPECT_EQ(props.at("dds.sec.access.builtin.Access-Permissions.governance"),
            "file://" + (dir / "governance.p7s").string());
  for (const auto& [k, v] : props) {
    if (k.find("plugin") == std::string::npos) {
      EXPECT_EQ(v.rfind("file:///", 0), 0u) << k << v;
    }
  }
}

TEST(SecurityFilesTest, EmptyOptionsAreEmpty) {
  EXPECT_TRUE(SecurityOptions{}.empty());
  SecurityOptions o;
  o.identity = "x";
  EXPECT_FALSE(o.empty());
}

}  // namespace
}  // namespace mqa::dds
