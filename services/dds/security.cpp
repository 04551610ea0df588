#include "dds/security.h"

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>

#include "common/atomic_file.h"
#include "common/error.h"
#include "common/rig.h"
#include "magdot/client.h"

namespace magdot::dds {
namespace {

namespace fs = std::filesystem;

const char* kHeader =
    "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\"\n"
    "     xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_%s.xsd\">\n";

std::string header(const std::string& kind) {
  std::string h = kHeader;
  h.replace(h.find("%s"), 2, kind);
  return h;
}

std::string domains() {
  return "<domains><id_range><min>0</min><max>" + std::to_string(client::kMaxDomain) + "</max></id_range></domains>";
}

std::string topics(const std::vector<std::string>& names) {
  std::string s = "<topics>";
  for (const auto& t : names) s += "<topic>" + t + "</topic>";
  return s + "</topics>";
}

// Runs openssl with `args`; throws Error with its last line of output when it fails.
void openssl(const std::vector<std::string>& args) {
  std::string log = (fs::temp_directory_path() / ("magdot_openssl_" + std::to_string(::getpid()))).string();
  const pid_t pid = ::fork();
  if (pid < 0) fail("openssl", 0, "", "cannot start it");
  if (pid == 0) {
    std::vector<char*> argv{const_cast<char*>("openssl")};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    if (!std::freopen(log.c_str(), "w", stdout) || !std::freopen(log.c_str(), "a", stderr)) ::_exit(126);
    ::execvp("openssl", argv.data());
    ::_exit(127);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  std::string last;
  if (std::FILE* f = std::fopen(log.c_str(), "r")) {
    char line[512];
    while (std::fgets(line, sizeof line, f))
      if (line[0] != '\n') last = line;
    std::fclose(f);
  }
  std::remove(log.c_str());
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    if (!last.empty() && last.back() == '\n') last.pop_back();
    fail("openssl", 0, args.empty() ? "" : args[0],
         WIFEXITED(status) && WEXITSTATUS(status) == 127 ? "not found (apt-get install openssl)" : last);
  }
}

void write_text(const std::string& path, const std::string& text) {
  AtomicFile f(path);
  f.write(text);
  f.commit();
}

// An S/MIME signature of `in` by the CA, as DDS Security reads documents.
void sign(const std::string& dir, const std::string& in, const std::string& out) {
  openssl({"smime", "-sign", "-text", "-in", in, "-out", out, "-signer", dir + "/ca.pem", "-inkey", dir + "/ca.key"});
}

std::string iso_utc(std::chrono::system_clock::time_point t) {
  const std::time_t tt = std::chrono::system_clock::to_time_t(t);
  std::tm tm{};
  ::gmtime_r(&tt, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

}  // namespace

// Every magdot/* submessage and payload is encrypted, and discovery and
// liveliness; the RTPS message as a whole is not (rtps_protection_kind
// NONE): Fast DDS 2.9 leaves no room for the whole-message encoding in a
// full message ("TODO Control message size if it will be encrypted" in its
// RTPSMessageGroup::send), and its Debian build aborts on an assertion when
// a burst of samples fills one (docs/security.md).
std::string governance_xml() {
  return header("governance") +
         "  <domain_access_rules>\n"
         "    <domain_rule>\n"
         "      " + domains() + "\n"
         "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
         "      <enable_join_access_control>true</enable_join_access_control>\n"
         "      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>\n"
         "      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>\n"
         "      <rtps_protection_kind>NONE</rtps_protection_kind>\n"
         "      <topic_access_rules>\n"
         "        <topic_rule>\n"
         "          <topic_expression>magdot/*</topic_expression>\n"
         "          <enable_discovery_protection>true</enable_discovery_protection>\n"
         "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
         "          <enable_read_access_control>true</enable_read_access_control>\n"
         "          <enable_write_access_control>true</enable_write_access_control>\n"
         "          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>\n"
         "          <data_protection_kind>ENCRYPT</data_protection_kind>\n"
         "        </topic_rule>\n"
         "      </topic_access_rules>\n"
         "    </domain_rule>\n"
         "  </domain_access_rules>\n"
         "</dds>\n";
}

std::string permissions_xml(const std::string& name, const std::vector<std::string>& publish,
                            const std::vector<std::string>& subscribe, const std::string& not_before,
                            const std::string& not_after) {
  std::string rule = "      <allow_rule>\n        " + domains() + "\n";
  if (!publish.empty()) rule += "        <publish>" + topics(publish) + "</publish>\n";
  if (!subscribe.empty()) rule += "        <subscribe>" + topics(subscribe) + "</subscribe>\n";
  rule += "      </allow_rule>\n";
  return header("permissions") +
         "  <permissions>\n"
         "    <grant name=\"" + name + "\">\n"
         "      <subject_name>CN=" + name + ",O=MagDot</subject_name>\n"
         "      <validity><not_before>" + not_before + "</not_before><not_after>" + not_after +
         "</not_after></validity>\n" +
         rule +
         "      <default>DENY</default>\n"
         "    </grant>\n"
         "  </permissions>\n"
         "</dds>\n";
}

SecurityFiles security_files(const std::string& dir, const std::string& name) {
  const std::string id = dir + "/" + name;
  return {dir + "/ca.pem", dir + "/governance.p7s", id + "/cert.pem", id + "/key.pem", id + "/permissions.p7s"};
}

void apply_security(eprosima::fastdds::dds::DomainParticipantQos& qos, const std::string& path) {
  const std::filesystem::path p(path);
  const SecurityFiles f = security_files(p.parent_path().string(), p.filename().string());
  for (const auto* file : {&f.ca, &f.governance, &f.certificate, &f.key, &f.permissions})
    if (!std::filesystem::is_regular_file(*file))
      fail("MAGDOT_SECURITY", 0, "", "no " + *file + " (make it with magdot security init/add)");
  auto& props = qos.properties().properties();
  auto uri = [](const std::string& file) { return "file://" + std::filesystem::absolute(file).string(); };
  props.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  props.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", uri(f.ca));
  props.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate", uri(f.certificate));
  props.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", uri(f.key));
  props.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  props.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca", uri(f.ca));
  props.emplace_back("dds.sec.access.builtin.Access-Permissions.governance", uri(f.governance));
  props.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions", uri(f.permissions));
  props.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

namespace {

constexpr int kValidDays = 3650;

// Keys are for their owner alone: the files made while it stands are 0600.
struct PrivateFiles {
  PrivateFiles() : old(::umask(077)) {}
  ~PrivateFiles() { ::umask(old); }
  mode_t old;
};

}  // namespace

void init_security(const std::string& dir) {
  fs::create_directories(dir);
  if (fs::exists(dir + "/ca.key")) fail(dir, 0, "", "holds a certificate authority already (ca.key); not replaced");
  const PrivateFiles private_files;
  openssl({"ecparam", "-name", "prime256v1", "-genkey", "-noout", "-out", dir + "/ca.key"});
  openssl({"req", "-x509", "-new", "-key", dir + "/ca.key", "-sha256", "-days", std::to_string(kValidDays), "-subj",
           "/O=MagDot/CN=MagDot CA", "-out", dir + "/ca.pem"});
  write_text(dir + "/governance.xml", governance_xml());
  sign(dir, dir + "/governance.xml", dir + "/governance.p7s");
  ::chmod((dir + "/ca.pem").c_str(), 0644);
  ::chmod((dir + "/governance.p7s").c_str(), 0644);
}

void add_identity(const std::string& dir, const std::string& name, const std::vector<std::string>& publish,
                  const std::vector<std::string>& subscribe) {
  if (!valid_id(name)) fail("", 0, "NAME", "'" + name + "' is not an id ([A-Za-z0-9_.-], 1 to 32 characters)");
  if (!fs::exists(dir + "/ca.key")) fail(dir, 0, "", "no certificate authority here (magdot security init " + dir + ")");
  const std::string id = dir + "/" + name;
  fs::create_directories(id);
  const PrivateFiles private_files;
  openssl({"ecparam", "-name", "prime256v1", "-genkey", "-noout", "-out", id + "/key.pem"});
  openssl({"req", "-new", "-key", id + "/key.pem", "-subj", "/O=MagDot/CN=" + name, "-out", id + "/cert.csr"});
  openssl({"x509", "-req", "-in", id + "/cert.csr", "-CA", dir + "/ca.pem", "-CAkey", dir + "/ca.key",
           "-CAcreateserial", "-days", std::to_string(kValidDays), "-sha256", "-out", id + "/cert.pem"});
  fs::remove(id + "/cert.csr");
  const auto now = std::chrono::system_clock::now();
  write_text(id + "/permissions.xml",
             permissions_xml(name, publish, subscribe, iso_utc(now - std::chrono::hours(24)),
                             iso_utc(now + std::chrono::hours(24 * kValidDays))));
  sign(dir, id + "/permissions.xml", id + "/permissions.p7s");
}

}  // namespace magdot::dds
