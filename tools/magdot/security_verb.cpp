// magdot security init DIR / add DIR NAME: a certificate authority and the
// domain's signed governance; then per participant a certificate, a key and
// signed permissions that follow the data flow (docs/security.md); the work
// is dds::init_security and dds::add_identity.
#include <cstdio>
#include <sstream>

#include "common/error.h"
#include "dds/security.h"
#include "magdot/client.h"
#include "verbs.h"

namespace magdot::cli {
namespace {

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

}  // namespace

void add_security_verb(CLI::App& app) {
  auto* cmd = app.add_subcommand("security", "DDS Security: a certificate authority, governance and identities");
  cmd->require_subcommand(1);
  auto dir = std::make_shared<std::string>();
  auto* in = cmd->add_subcommand("init", "Make a certificate authority and the signed governance in DIR");
  in->add_option("DIR", *dir, "Directory of the domain's security files")->required();
  in->callback([dir] {
    dds::init_security(*dir);
    std::printf("%s: certificate authority ca.pem (key ca.key, keep it private), governance.p7s for domains 0..%d\n",
                dir->c_str(), client::kMaxDomain);
  });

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
    const auto publish = topic_list(o->publish, "--publish"), subscribe = topic_list(o->subscribe, "--subscribe");
    dds::add_identity(o->dir, o->name, publish, subscribe);
    const std::string id = o->dir + "/" + o->name;
    std::printf("%s: certificate, key and permissions (publish %zu topics, subscribe %zu); use --security %s\n",
                id.c_str(), publish.size(), subscribe.size(), id.c_str());
  });
}

}  // namespace magdot::cli
