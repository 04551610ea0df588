#include "dds/peers.h"

#include <algorithm>
#include <sstream>

namespace magdot::dds {
namespace {

template <typename T>
std::string text_of(const T& id) {
  std::ostringstream s;
  s << id;
  return s.str();
}

}  // namespace

void Peers::on_participant_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                     eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) {
  using S = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
  std::lock_guard<std::mutex> lock(mutex_);
  Participant& p = participants_[text_of(info.info.m_guid.guidPrefix)];
  p.name = info.info.m_participantName.to_string();
  p.present = info.status == S::DISCOVERED_PARTICIPANT || info.status == S::CHANGED_QOS_PARTICIPANT;
}

#if HAVE_SECURITY
void Peers::onParticipantAuthentication(eprosima::fastdds::dds::DomainParticipant*,
                                        eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) {
  using S = eprosima::fastrtps::rtps::ParticipantAuthenticationInfo;
  std::lock_guard<std::mutex> lock(mutex_);
  participants_[text_of(info.guid.guidPrefix)].auth =
      info.status == S::AUTHORIZED_PARTICIPANT ? Auth::kAuthorized : Auth::kRefused;
}
#endif

void Peers::on_subscriber_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                    eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) {
  using S = eprosima::fastrtps::rtps::ReaderDiscoveryInfo;
  std::lock_guard<std::mutex> lock(mutex_);
  std::set<std::string>& readers = readers_[info.info.topicName().to_string()];
  const std::string guid = text_of(info.info.guid());
  if (info.status == S::REMOVED_READER)
    readers.erase(guid);
  else
    readers.insert(guid);
}

std::string Peers::name_of(const std::string& prefix, const Participant& p) {
  // An authentication failed before discovery reported it: no name known.
  return p.name.empty() ? "participant " + prefix : p.name;
}

std::vector<std::string> Peers::stalled_handshakes(std::chrono::steady_clock::time_point now,
                                                   std::chrono::steady_clock::duration after) const {
  std::vector<std::string> out;
  if (!secured_) return out;
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto& [prefix, p] : participants_)
    if (p.present && p.auth == Auth::kNone && !p.stall_told && now - p.seen >= after) {
      p.stall_told = true;
      out.push_back(name_of(prefix, p));
    }
  return out;
}

std::string Peers::report(const std::string& topic, int matched) const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::string seen;
  for (const auto& [prefix, p] : participants_) {
    std::string entry = name_of(prefix, p);
    if (!p.present)
      entry += " (gone)";
    else if (p.auth == Auth::kRefused)
      entry += " (not authenticated)";
    else if (secured_ && p.auth == Auth::kNone)
      entry += " (authentication pending)";
    seen += (seen.empty() ? "" : ", ") + entry;
  }
  if (seen.empty())
    return "no other participant seen on the domain (discovery: the network, multicast or the profile's initial "
           "peers, docs/services.md)";
  const auto r = readers_.find(topic);
  const size_t readers = r == readers_.end() ? 0 : r->second.size();
  return "participants seen: " + seen + "; readers of " + topic + " discovered: " + std::to_string(readers) +
         (readers > static_cast<size_t>(std::max(matched, 0))
              ? " (one discovered and not matched asks for incompatible QoS, or its permissions refuse it)"
              : "");
}

}  // namespace magdot::dds
