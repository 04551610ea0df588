#pragma once
// What a participant has seen of the others on its domain, so that a wait
// for readers that failed can say why: no participant seen (discovery: the
// network, multicast, the profile's peers), a participant that did not
// authenticate (DDS Security: another CA, or none), or a reader discovered
// but not matched (incompatible QoS, or refused by its permissions).
#include <chrono>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include <fastdds/dds/domain/DomainParticipantListener.hpp>

namespace magdot::dds {

class Peers : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  // `secured`: this participant runs DDS Security, so every other one must
  // authenticate before its endpoints can match.
  explicit Peers(bool secured) : secured_(secured) {}
  // One line: the participants seen (by name, with their authentication
  // where it failed or is pending) and the readers of `topic` discovered,
  // of which `matched` matched a writer of this participant.
  std::string report(const std::string& topic, int matched) const;
  // The names of the participants, present and not yet authenticated, seen
  // `after` or longer before `now`: each once (a handshake that does not
  // finish, docs/security.md).
  std::vector<std::string> stalled_handshakes(std::chrono::steady_clock::time_point now,
                                              std::chrono::steady_clock::duration after) const;

  void on_participant_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;
#if HAVE_SECURITY
  void onParticipantAuthentication(eprosima::fastdds::dds::DomainParticipant*,
                                   eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override;
#endif
  void on_subscriber_discovery(eprosima::fastdds::dds::DomainParticipant*,
                               eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override;

 private:
  enum class Auth { kNone, kAuthorized, kRefused };
  struct Participant {
    std::string name;
    bool present = true;
    Auth auth = Auth::kNone;
    std::chrono::steady_clock::time_point seen = std::chrono::steady_clock::now();
    bool stall_told = false;
  };
  // Its name, or its GUID prefix when none is known.
  static std::string name_of(const std::string& prefix, const Participant& p);
  const bool secured_;
  mutable std::mutex mutex_;
  mutable std::map<std::string, Participant> participants_;  // by GUID prefix
  std::map<std::string, std::set<std::string>> readers_;     // topic -> reader GUIDs
};

}  // namespace magdot::dds
