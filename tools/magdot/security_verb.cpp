// magdot security init DIR / add DIR NAME: a certificate authority and the
// domain's signed governance; then per participant a certificate, a key and
// signed permissions that follow the data flow (docs/security.md). The
// cryptography is OpenSSL's, through the `openssl` program.
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <sstream>

#include "common/atomic_file.h"
#include "common/error.h"
#include "common/rig.h"
#include "dds/security.h"
#include "magdot/client.h"
#include "verbs.h"

namespace magdot::cli {
namespace {

namespace fs = std::filesystem;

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

std::vector<std::string> topic_list(const std::vector<std::string>& given, const std::string& option) {
  std::vector<std::string> out;
  for (const auto& g : given) {
    std::stringstream ss(g);
    for (std::string t; std::getline(ss, t, ',');) {
      if (t.empty()) continue;
      if (t.rfind("magdot/", 0) != 0) fail("", 0, option, "'" + t + "' is not a magdot/ topic");
      out.push_back(t);
    }
  }
  return out;
}

constexpr int kValidDays = 3650;

void init(const std::string& dir) {
  fs::create_directories(dir);
  if (fs::exists(dir + "/ca.key")) fail(dir, 0, "", "holds a certificate authority already (ca.key); not replaced");
  ::umask(077);  // the CA's key is for its owner alone
  openssl({"ecparam", "-name", "prime256v1", "-genkey", "-noout", "-out", dir + "/ca.key"});
  openssl({"req", "-x509", "-new", "-key", dir + "/ca.key", "-sha256", "-days", std::to_string(kValidDays), "-subj",
           "/O=MagDot/CN=MagDot CA", "-out", dir + "/ca.pem"});
  write_text(dir + "/governance.xml", dds::governance_xml());
  sign(dir, dir + "/governance.xml", dir + "/governance.p7s");
  ::chmod((dir + "/ca.pem").c_str(), 0644);
  ::chmod((dir + "/governance.p7s").c_str(), 0644);
  std::printf("%s: certificate authority ca.pem (key ca.key, keep it private), governance.p7s for domains 0..%d\n",
              dir.c_str(), client::kMaxDomain);
}

void add(const std::string& dir, const std::string& name, const std::vector<std::string>& publish,
         const std::vector<std::string>& subscribe) {
  if (!valid_id(name)) fail("", 0, "NAME", "'" + name + "' is not an id ([A-Za-z0-9_.-], 1 to 32 characters)");
  if (!fs::exists(dir + "/ca.key")) fail(dir, 0, "", "no certificate authority here (magdot security init " + dir + ")");
  const std::string id = dir + "/" + name;
  fs::create_directories(id);
  ::umask(077);
  openssl({"ecparam", "-name", "prime256v1", "-genkey", "-noout", "-out", id + "/key.pem"});
  openssl({"req", "-new", "-key", id + "/key.pem", "-subj", "/O=MagDot/CN=" + name, "-out", id + "/cert.csr"});
  openssl({"x509", "-req", "-in", id + "/cert.csr", "-CA", dir + "/ca.pem", "-CAkey", dir + "/ca.key",
           "-CAcreateserial", "-days", std::to_string(kValidDays), "-sha256", "-out", id + "/cert.pem"});
  fs::remove(id + "/cert.csr");
  const auto now = std::chrono::system_clock::now();
  write_text(id + "/permissions.xml",
             dds::permissions_xml(name, publish, subscribe, iso_utc(now - std::chrono::hours(24)),
                                  iso_utc(now + std::chrono::hours(24 * kValidDays))));
  sign(dir, id + "/permissions.xml", id + "/permissions.p7s");
  std::printf("%s: certificate, key and permissions (publish %zu topics, subscribe %zu); use --security %s\n",
              id.c_str(), publish.size(), subscribe.size(), id.c_str());
}

}  // namespace

void add_security_verb(CLI::App& app) {
  auto* cmd = app.add_subcommand("security", "DDS Security: a certificate authority, governance and identities");
  cmd->require_subcommand(1);
  auto dir = std::make_shared<std::string>();
  auto* in = cmd->add_subcommand("init", "Make a certificate authority and the signed governance in DIR");
  in->add_option("DIR", *dir, "Directory of the domain's security files")->required();
  in->callback([dir] { init(*dir); });

  struct AddOpts {
    std::string dir, name;
    std::vector<std::string> publish, subscribe;
  };
  auto o = std::make_shared<AddOpts>();
  auto* ad = cmd->add_subcommand("add", "Issue a participant's certificate, key and signed permissions in DIR/NAME");
  ad->add_option("DIR", o->dir, "Directory made by `magdot security init`")->required();
  ad->add_option("NAME", o->name, "The participant's name (its certificate's CN)")->required();
  ad->add_option("--publish", o->publish, "Topics it may publish, comma-separated (e.g. magdot/raw,magdot/status)");
  ad->add_option("--subscribe", o->subscribe, "Topics it may subscribe to, comma-separated");
  ad->callback([o] {
    add(o->dir, o->name, topic_list(o->publish, "--publish"), topic_list(o->subscribe, "--subscribe"));
  });
}

}  // namespace magdot::cli
