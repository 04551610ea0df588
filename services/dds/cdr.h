#pragma once
// A sample as CDR bytes and back, by its type's Fast DDS type support: the
// bytes a DataWriter puts on the wire (the 4-byte encapsulation header, then
// XCDR1), which is what MCAP's `cdr` message encoding and rosbag2 store.
#include <cstring>
#include <optional>
#include <string>

#include <fastcdr/exceptions/Exception.h>
#include <fastdds/rtps/common/SerializedPayload.h>

namespace magdot::dds {

template <typename PubSub>
std::string to_cdr(const typename PubSub::type& sample) {
  PubSub t;
  auto* s = const_cast<typename PubSub::type*>(&sample);  // the type support takes void*
  eprosima::fastrtps::rtps::SerializedPayload_t p(t.getSerializedSizeProvider(s)());
  if (!t.serialize(s, &p)) throw std::runtime_error("cannot serialize a " + std::string(t.getName()));
  return std::string(reinterpret_cast<const char*>(p.data), p.length);
}

// nullopt when the bytes are no such sample: too short, a bad header, or a
// value its type cannot hold (a bool of 2: fastcdr throws for that, and the
// generated code catches only a short buffer).
template <typename PubSub>
std::optional<typename PubSub::type> from_cdr(const std::string& bytes) {
  PubSub t;
  eprosima::fastrtps::rtps::SerializedPayload_t p(static_cast<uint32_t>(bytes.size()));
  std::memcpy(p.data, bytes.data(), bytes.size());
  p.length = static_cast<uint32_t>(bytes.size());
  typename PubSub::type sample;
  try {
    if (!t.deserialize(&p, &sample)) return std::nullopt;
  } catch (const eprosima::fastcdr::exception::Exception&) {
    return std::nullopt;
  }
  return sample;
}

}  // namespace magdot::dds
