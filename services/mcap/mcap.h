#pragma once
// MCAP, the container of Foxglove and rosbag2 (https://mcap.dev/spec),
// written from its specification: the records of an unchunked file, each
// an opcode, a uint64 length and its fields in little-endian order.
// McapWriter writes Header, Schemas, Channels and Messages as they come,
// then Data End (with the data section's CRC-32), a summary (the schemas,
// channels and Statistics), its Summary Offsets, the Footer (with the
// summary's CRC-32) and the closing magic. McapReader reads such a file, or
// any unchunked one, record by record.
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "common/atomic_file.h"

namespace magdot::mcap {

struct Schema {
  uint16_t id = 0;
  std::string name, encoding, data;
};

struct Channel {
  uint16_t id = 0, schema_id = 0;
  std::string topic, message_encoding;
  std::map<std::string, std::string> metadata;
};

struct Message {
  uint16_t channel_id = 0;
  uint32_t sequence = 0;
  uint64_t log_time = 0, publish_time = 0;  // ns
  std::string data;
};

class McapWriter {
 public:
  // The file appears whole at close() (AtomicFile). `profile`: "ros2".
  McapWriter(const std::string& path, const std::string& profile);
  uint16_t add_schema(const std::string& name, const std::string& encoding, const std::string& data);
  uint16_t add_channel(uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                       const std::map<std::string, std::string>& metadata = {});
  // Each channel's messages are numbered from 0.
  void write(uint16_t channel_id, uint64_t log_time, uint64_t publish_time, const std::string& data);
  void close();
  uint64_t messages() const { return messages_; }

 private:
  void record(uint8_t opcode, const std::string& fields);

  AtomicFile out_;
  uint64_t offset_ = 0;
  uint32_t data_crc_ = 0;
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  std::map<uint16_t, uint64_t> per_channel_;
  uint64_t messages_ = 0, first_ = 0, last_ = 0;
  bool closed_ = false;
};

// Whether the file starts with MCAP's magic (else, to MagDot, a CSV).
bool is_mcap(const std::string& path);

// Reads an MCAP file: every Schema, Channel and Message in file order to
// the callbacks (a message after its channel, a channel after its schema).
// Throws Error naming the file and byte offset of what breaks the
// specification: bad magic, a record beyond the end, a field beyond its
// record, a message of an unknown channel, a wrong CRC, chunks (not read
// here: MagDot writes none, and a chunked file's messages are refused with
// that reason rather than skipped).
class McapReader {
 public:
  explicit McapReader(const std::string& path);
  std::string profile() const { return profile_; }
  // Reads on up to the Footer; false when the callback of a message
  // returned false (a next call goes on after that message). After the
  // Footer, true at once.
  bool read(const std::function<bool(const Schema&, const Channel&, const Message&)>& message);
  const std::map<uint16_t, Schema>& schemas() const { return schemas_; }
  const std::map<uint16_t, Channel>& channels() const { return channels_; }
  uint64_t bytes_read() const { return pos_; }
  uint64_t size() const { return size_; }

 private:
  std::string path_, profile_;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f_;
  uint64_t pos_ = 0, size_ = 0;
  bool done_ = false;
  std::map<uint16_t, Schema> schemas_;
  std::map<uint16_t, Channel> channels_;
};

}  // namespace magdot::mcap
