#include "dds/security.h"

#include <filesystem>

#include "common/error.h"
#include "magdot/client.h"

namespace magdot::dds {
namespace {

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

}  // namespace

std::string governance_xml() {
  return header("governance") +
         "  <domain_access_rules>\n"
         "    <domain_rule>\n"
         "      " + domains() + "\n"
         "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
         "      <enable_join_access_control>true</enable_join_access_control>\n"
         "      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>\n"
         "      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>\n"
         "      <rtps_protection_kind>ENCRYPT</rtps_protection_kind>\n"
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

}  // namespace magdot::dds
