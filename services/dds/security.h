#pragma once
// DDS Security (OMG DDS-Security 1.1, the plugins built into Debian's Fast
// DDS): the documents `magdot security` writes, and the participant
// properties a node sets from MAGDOT_SECURITY=DIR/NAME (docs/security.md).
#include <string>
#include <vector>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

namespace magdot::dds {

// The governance document of a MagDot domain: only authenticated
// participants join; discovery, liveliness, every RTPS message and every
// magdot/* topic's metadata and data are encrypted (AES-GCM), and reading
// and writing a magdot/* topic takes a permission.
std::string governance_xml();

// A participant's permissions: subject CN=NAME,O=MagDot, valid from
// `not_before` to `not_after` (ISO 8601, UTC), on every MagDot domain,
// allowed to publish and subscribe the topics named; everything else is
// denied.
std::string permissions_xml(const std::string& name, const std::vector<std::string>& publish,
                            const std::vector<std::string>& subscribe, const std::string& not_before,
                            const std::string& not_after);

// The files of one identity under DIR (made by `magdot security init DIR`
// and `add DIR NAME`).
struct SecurityFiles {
  std::string ca, governance, certificate, key, permissions;
};
SecurityFiles security_files(const std::string& dir, const std::string& name);

// `magdot security init DIR`: an EC P-256 certificate authority (ca.key,
// readable by its owner only; ca.pem) and the governance signed by it
// (governance.p7s), through the `openssl` program. Throws Error when DIR
// holds a CA already, or openssl fails (its last line).
void init_security(const std::string& dir);
// `magdot security add DIR NAME`: NAME's key and certificate (CN=NAME,
// O=MagDot, issued by DIR's CA) and its permissions signed by the CA, in
// DIR/NAME/. Throws Error when NAME is not an id or DIR has no CA.
void add_identity(const std::string& dir, const std::string& name, const std::vector<std::string>& publish,
                  const std::vector<std::string>& subscribe);

// Sets the authentication (PKI-DH), access control (signed governance and
// permissions) and cryptography (AES-GCM-GMAC) plugins for the identity
// `path` = DIR/NAME. Throws Error naming a file that is missing.
void apply_security(eprosima::fastdds::dds::DomainParticipantQos& qos, const std::string& path);

}  // namespace magdot::dds
