#include "mcap/mcap.h"

#include <zlib.h>

#include <cstring>
#include <fstream>

#include "common/error.h"

namespace magdot::mcap {
namespace {

constexpr char kMagic[] = "\x89MCAP0\r\n";
constexpr size_t kMagicSize = 8;

// The record opcodes of the specification.
enum Op : uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kStatistics = 0x0B,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

// Little-endian fields.
struct Fields {
  std::string b;
  template <typename T>
  Fields& uint(T v) {
    for (size_t i = 0; i < sizeof(T); ++i) b.push_back(static_cast<char>((static_cast<uint64_t>(v) >> (8 * i)) & 0xFF));
    return *this;
  }
  Fields& str(const std::string& s) {  // String and Bytes: uint32 length, then the bytes
    uint(static_cast<uint32_t>(s.size()));
    b += s;
    return *this;
  }
  Fields& map(const std::map<std::string, std::string>& m) {  // Map: uint32 byte length, then the pairs
    Fields pairs;
    for (const auto& [k, v] : m) pairs.str(k).str(v);
    return uint(static_cast<uint32_t>(pairs.b.size())).raw(pairs.b);
  }
  Fields& raw(const std::string& s) {
    b += s;
    return *this;
  }
};

uint32_t crc32_of(uint32_t crc, const std::string& bytes) {
  return static_cast<uint32_t>(
      ::crc32(crc, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uInt>(bytes.size())));
}

// Reads the fields of one record, each checked against its end.
class Cursor {
 public:
  Cursor(const std::string& b, const std::string& path, uint64_t offset) : b_(b), path_(path), offset_(offset) {}
  template <typename T>
  T uint(const char* field) {
    need(sizeof(T), field);
    uint64_t v = 0;
    for (size_t i = 0; i < sizeof(T); ++i) v |= static_cast<uint64_t>(static_cast<uint8_t>(b_[at_ + i])) << (8 * i);
    at_ += sizeof(T);
    return static_cast<T>(v);
  }
  std::string str(const char* field) {
    const uint32_t n = uint<uint32_t>(field);
    need(n, field);
    std::string s = b_.substr(at_, n);
    at_ += n;
    return s;
  }
  std::map<std::string, std::string> map(const char* field) {
    const uint32_t n = uint<uint32_t>(field);
    need(n, field);
    const size_t end = at_ + n;
    std::map<std::string, std::string> m;
    while (at_ < end) {
      std::string k = str(field);
      m[k] = str(field);
    }
    if (at_ != end) fail(path_, 0, field, "a map running past its length at byte " + std::to_string(offset_));
    return m;
  }
  std::string rest() {
    std::string s = b_.substr(at_);
    at_ = b_.size();
    return s;
  }

 private:
  void need(size_t n, const char* field) const {
    if (b_.size() - at_ < n)
      fail(path_, 0, field, "beyond the end of its record at byte " + std::to_string(offset_));
  }
  const std::string& b_;
  const std::string& path_;
  uint64_t offset_;
  size_t at_ = 0;
};

}  // namespace

bool is_mcap(const std::string& path) {
  char head[kMagicSize] = {};
  std::ifstream f(path, std::ios::binary);
  f.read(head, kMagicSize);
  return f.gcount() == static_cast<std::streamsize>(kMagicSize) && std::memcmp(head, kMagic, kMagicSize) == 0;
}

McapWriter::McapWriter(const std::string& path, const std::string& profile) : out_(path) {
  out_.write(std::string(kMagic, kMagicSize));
  offset_ = kMagicSize;
  data_crc_ = crc32_of(0, std::string(kMagic, kMagicSize));
  record(kHeader, Fields().str(profile).str("magdot").b);
}

void McapWriter::record(uint8_t opcode, const std::string& fields) {
  Fields r;
  r.uint(opcode).uint(static_cast<uint64_t>(fields.size())).raw(fields);
  out_.write(r.b);
  offset_ += r.b.size();
  data_crc_ = crc32_of(data_crc_, r.b);
}

uint16_t McapWriter::add_schema(const std::string& name, const std::string& encoding, const std::string& data) {
  Schema s{static_cast<uint16_t>(schemas_.size() + 1), name, encoding, data};  // id 0 is reserved
  record(kSchema, Fields().uint(s.id).str(s.name).str(s.encoding).str(s.data).b);
  schemas_.push_back(s);
  return s.id;
}

uint16_t McapWriter::add_channel(uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                                 const std::map<std::string, std::string>& metadata) {
  Channel c{static_cast<uint16_t>(channels_.size()), schema_id, topic, message_encoding, metadata};
  record(kChannel, Fields().uint(c.id).uint(c.schema_id).str(c.topic).str(c.message_encoding).map(c.metadata).b);
  channels_.push_back(c);
  return c.id;
}

void McapWriter::write(uint16_t channel_id, uint64_t log_time, uint64_t publish_time, const std::string& data) {
  const uint32_t seq = static_cast<uint32_t>(per_channel_[channel_id]++);
  record(kMessage, Fields().uint(channel_id).uint(seq).uint(log_time).uint(publish_time).raw(data).b);
  if (messages_ == 0 || log_time < first_) first_ = log_time;
  if (messages_ == 0 || log_time > last_) last_ = log_time;
  ++messages_;
}

void McapWriter::close() {
  if (closed_) return;
  closed_ = true;
  record(kDataEnd, Fields().uint(data_crc_).b);
  // The summary: the schemas, the channels, the statistics, each a group
  // its Summary Offset points at; the footer's CRC covers it all.
  std::string summary;
  const uint64_t summary_start = offset_;
  auto rec = [](uint8_t op, const std::string& fields) {
    return Fields().uint(op).uint(static_cast<uint64_t>(fields.size())).raw(fields).b;
  };
  struct Group {
    uint8_t op;
    uint64_t start, length;
  };
  std::vector<Group> groups;
  auto group = [&](uint8_t op, const std::string& bytes) {
    if (bytes.empty()) return;
    groups.push_back({op, summary_start + summary.size(), bytes.size()});
    summary += bytes;
  };
  std::string s, c;
  for (const auto& x : schemas_) s += rec(kSchema, Fields().uint(x.id).str(x.name).str(x.encoding).str(x.data).b);
  for (const auto& x : channels_)
    c += rec(kChannel, Fields().uint(x.id).uint(x.schema_id).str(x.topic).str(x.message_encoding).map(x.metadata).b);
  group(kSchema, s);
  group(kChannel, c);
  Fields counts;
  for (const auto& [id, n] : per_channel_) counts.uint(id).uint(n);
  group(kStatistics, rec(kStatistics, Fields()
                                          .uint(messages_)
                                          .uint(static_cast<uint16_t>(schemas_.size()))
                                          .uint(static_cast<uint32_t>(channels_.size()))
                                          .uint(uint32_t{0})  // attachments
                                          .uint(uint32_t{0})  // metadata
                                          .uint(uint32_t{0})  // chunks
                                          .uint(first_)
                                          .uint(last_)
                                          .uint(static_cast<uint32_t>(counts.b.size()))
                                          .raw(counts.b)
                                          .b));
  const uint64_t offsets_start = summary_start + summary.size();
  for (const auto& g : groups) summary += rec(kSummaryOffset, Fields().uint(g.op).uint(g.start).uint(g.length).b);
  // The footer's CRC runs up to and with its summary_offset_start field.
  const std::string footer_head = Fields().uint(kFooter).uint(uint64_t{20}).uint(summary_start).uint(offsets_start).b;
  const uint32_t crc = crc32_of(crc32_of(0, summary), footer_head);
  out_.write(summary);
  out_.write(footer_head + Fields().uint(crc).b);
  out_.write(std::string(kMagic, kMagicSize));
  out_.commit();
}

McapReader::McapReader(const std::string& path) : path_(path), f_(std::fopen(path.c_str(), "rb"), std::fclose) {
  if (!f_) fail(path, 0, "", std::string("cannot open: ") + std::strerror(errno));
  std::fseek(f_.get(), 0, SEEK_END);
  size_ = static_cast<uint64_t>(std::ftell(f_.get()));
  std::fseek(f_.get(), 0, SEEK_SET);
  char magic[kMagicSize];
  if (std::fread(magic, 1, kMagicSize, f_.get()) != kMagicSize || std::memcmp(magic, kMagic, kMagicSize) != 0)
    fail(path, 0, "", "not an MCAP file (no MCAP magic at its start)");
  pos_ = kMagicSize;
}

bool McapReader::read(const std::function<bool(const Schema&, const Channel&, const Message&)>& message) {
  std::string body;
  while (!done_) {
    const uint64_t at = pos_;
    unsigned char head[9];
    if (std::fread(head, 1, 9, f_.get()) != 9) fail(path_, 0, "", "ends at byte " + std::to_string(at) + " before its Footer");
    uint64_t len = 0;
    for (int i = 0; i < 8; ++i) len |= static_cast<uint64_t>(head[1 + i]) << (8 * i);
    if (len > size_ - at - 9) fail(path_, 0, "", "a record at byte " + std::to_string(at) + " runs past the end of the file");
    body.resize(len);
    if (len > 0 && std::fread(body.data(), 1, len, f_.get()) != len) fail(path_, 0, "", "cannot read the record at byte " + std::to_string(at));
    pos_ = at + 9 + len;
    Cursor c(body, path_, at);
    switch (head[0]) {
      case kHeader:
        profile_ = c.str("header.profile");
        break;
      case kSchema: {
        Schema s;
        s.id = c.uint<uint16_t>("schema.id");
        s.name = c.str("schema.name");
        s.encoding = c.str("schema.encoding");
        s.data = c.str("schema.data");
        if (s.id != 0) schemas_[s.id] = s;  // id 0 is no schema
        break;
      }
      case kChannel: {
        Channel ch;
        ch.id = c.uint<uint16_t>("channel.id");
        ch.schema_id = c.uint<uint16_t>("channel.schema_id");
        ch.topic = c.str("channel.topic");
        ch.message_encoding = c.str("channel.message_encoding");
        ch.metadata = c.map("channel.metadata");
        if (ch.schema_id != 0 && !schemas_.count(ch.schema_id))
          fail(path_, 0, "channel.schema_id", "channel '" + ch.topic + "' at byte " + std::to_string(at) + " names schema " +
                                                  std::to_string(ch.schema_id) + ", not defined before it");
        channels_[ch.id] = ch;
        break;
      }
      case kMessage: {
        Message m;
        m.channel_id = c.uint<uint16_t>("message.channel_id");
        m.sequence = c.uint<uint32_t>("message.sequence");
        m.log_time = c.uint<uint64_t>("message.log_time");
        m.publish_time = c.uint<uint64_t>("message.publish_time");
        m.data = c.rest();
        auto ch = channels_.find(m.channel_id);
        if (ch == channels_.end())
          fail(path_, 0, "message.channel_id", "a message at byte " + std::to_string(at) + " of channel " +
                                                   std::to_string(m.channel_id) + ", not defined before it");
        static const Schema kNone;
        auto s = schemas_.find(ch->second.schema_id);
        if (!message(s == schemas_.end() ? kNone : s->second, ch->second, m)) return false;
        break;
      }
      case kChunk:
        fail(path_, 0, "", "a Chunk record at byte " + std::to_string(at) + ": chunked MCAP files are not read here");
      case kFooter: {
        char magic[kMagicSize];
        if (std::fread(magic, 1, kMagicSize, f_.get()) != kMagicSize || std::memcmp(magic, kMagic, kMagicSize) != 0)
          fail(path_, 0, "", "no MCAP magic after the Footer at byte " + std::to_string(at) + " (a cut file?)");
        pos_ += kMagicSize;
        done_ = true;
        break;
      }
      default:
        break;  // records of no concern to the messages (indexes, attachments, metadata, summary)
    }
  }
  return true;
}

}  // namespace magdot::mcap
