#pragma once
// The MagDot subscriber SDK (docs/sdk.md): the topics of SPEC §6, the QoS
// the services read them with, and a typed subscription, over the IDL types
// of magdot::types (<magdot_idl/magdotPubSubTypes.h>). It needs Fast DDS and
// nothing else of MagDot: no Ceres, no yaml-cpp.
#include <chrono>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

namespace magdot::client {

// SPEC §6 topic names.
inline constexpr const char* kRawTopic = "magdot/raw";
inline constexpr const char* kCalibratedTopic = "magdot/calibrated";
inline constexpr const char* kMagnetPoseTopic = "magdot/magnet_pose";
inline constexpr const char* kJointAnglesTopic = "magdot/joint_angles";
inline constexpr const char* kSkeletonTopic = "magdot/skeleton";
inline constexpr const char* kCalibrationTopic = "magdot/calibration";
inline constexpr const char* kStatusTopic = "magdot/status";
inline constexpr const char* kStreamPositionTopic = "magdot/stream_position";

// Instances (units, joints, services) a topic holds at most.
inline constexpr int32_t kMaxInstances = 64;
// DDS domains map onto UDP ports: 0..232 is the usable range.
inline constexpr int kMaxDomain = 232;

// How a topic keeps its samples.
enum class Durability {
  kStream,   // reliable, keep all, volatile: every sample reaches every matched reader
  kLatched,  // reliable, keep last 1 per instance, transient-local: late joiners get the last
};

// The QoS the services read a topic of that durability with.
eprosima::fastdds::dds::DataReaderQos reader_qos(Durability d);
// MAGDOT_DOMAIN, or 0 when unset; throws std::invalid_argument when it is
// not a domain id in 0..kMaxDomain.
int domain_from_env();

// One topic's samples, taken one at a time: its own participant (from Fast
// DDS's default participant QoS, so an XML profile applies), a reader with
// reader_qos(d). Throws std::runtime_error when an entity cannot be made.
template <typename PubSub>
class Subscription {
 public:
  using Sample = typename PubSub::type;

  explicit Subscription(const std::string& topic, int domain = domain_from_env(), Durability d = Durability::kStream)
      : type_(new PubSub()) {
    namespace fdds = eprosima::fastdds::dds;
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    factory->load_profiles();
    participant_ = factory->create_participant(domain, factory->get_default_participant_qos());
    if (!participant_) throw std::runtime_error("cannot create a participant on domain " + std::to_string(domain));
    type_.register_type(participant_);
    topic_ = participant_->create_topic(topic, type_.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    if (topic_ && subscriber_) reader_ = subscriber_->create_datareader(topic_, reader_qos(d));
    if (!reader_) {
      participant_->delete_contained_entities();
      factory->delete_participant(participant_);
      throw std::runtime_error("cannot read " + topic);
    }
  }
  ~Subscription() {
    participant_->delete_contained_entities();
    eprosima::fastdds::dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  Subscription(const Subscription&) = delete;
  Subscription& operator=(const Subscription&) = delete;

  // The next sample, waiting up to `timeout`; nullopt when none came.
  std::optional<Sample> take(std::chrono::milliseconds timeout) {
    const eprosima::fastrtps::Duration_t wait(static_cast<double>(timeout.count()) / 1000.0);
    Sample s;
    eprosima::fastdds::dds::SampleInfo info;
    if (reader_->get_unread_count() == 0 && !reader_->wait_for_unread_message(wait)) return std::nullopt;
    while (reader_->take_next_sample(&s, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
      if (info.valid_data) return s;
    return std::nullopt;
  }
  // Writers of the topic this reader has matched.
  int matched() const {
    eprosima::fastdds::dds::SubscriptionMatchedStatus st;
    reader_->get_subscription_matched_status(st);
    return st.current_count;
  }

 private:
  eprosima::fastdds::dds::TypeSupport type_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Topic* topic_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
};

}  // namespace magdot::client
