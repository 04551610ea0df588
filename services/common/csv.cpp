#include "common/csv.h"

#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>

#include "common/error.h"
#include "common/limits.h"

namespace magdot {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

}  // namespace

CsvReader::CsvReader(const std::string& path) : path_(path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) fail(path_, 0, "", "is a directory, not a file");
  in_.open(path, std::ios::binary);
  if (!in_) fail(path_, 0, "", std::string("cannot open: ") + std::strerror(errno));
  if (!read_line()) fail(path_, 0, "", "empty file: no header line");
  split();
  for (auto f : fields_) header_.emplace_back(f);
}

bool CsvReader::read_line() {
  // A chunk at a time from the file, each line found with memchr, so that
  // no line holds more than limits::kMaxCsvLineBytes in memory.
  for (;;) {
    buf_.clear();
    bool got = false;  // a character or the newline
    for (;;) {
      if (pos_ == end_) {
        pos_ = 0;
        end_ = static_cast<size_t>(in_.rdbuf()->sgetn(chunk_.data(), static_cast<std::streamsize>(chunk_.size())));
        if (end_ == 0) break;
      }
      const char* start = chunk_.data() + pos_;
      const char* nl = static_cast<const char*>(std::memchr(start, '\n', end_ - pos_));
      const size_t len = nl ? static_cast<size_t>(nl - start) : end_ - pos_;
      if (static_cast<long>(buf_.size() + len) > limits::kMaxCsvLineBytes)
        fail(path_, line_ + 1, "", "line longer than " + std::to_string(limits::kMaxCsvLineBytes >> 20) + " MB");
      buf_.append(start, len);
      pos_ += len;
      got = true;
      if (nl) {
        ++pos_;
        break;
      }
    }
    if (!got) return false;
    ++line_;
    bytes_ += static_cast<long>(buf_.size()) + 1;
    std::string_view v = trim(buf_);
    if (v.empty() || v.front() == '#') continue;
    return true;
  }
}

void CsvReader::split() {
  fields_.clear();
  std::string_view v(buf_);
  while (!v.empty() && (v.back() == '\r')) v.remove_suffix(1);
  size_t start = 0;
  for (;;) {
    size_t comma = v.find(',', start);
    fields_.push_back(trim(v.substr(start, comma == std::string_view::npos ? comma : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
}

size_t CsvReader::require(const std::string& column) const {
  long i = optional(column);
  if (i < 0) fail(path_, 1, "", "header has no column '" + column + "'");
  return static_cast<size_t>(i);
}

long CsvReader::optional(const std::string& column) const {
  for (size_t i = 0; i < header_.size(); ++i)
    if (header_[i] == column) return static_cast<long>(i);
  return -1;
}

bool CsvReader::next() {
  if (!read_line()) return false;
  split();
  if (fields_.size() != header_.size())
    fail_row("expected " + std::to_string(header_.size()) + " fields, found " +
             std::to_string(fields_.size()));
  return true;
}

void CsvReader::fail_row(const std::string& reason) const { fail(path_, line_, "", reason); }

void CsvReader::fail_field(size_t i, const std::string& reason) const {
  fail(path_, line_, header_[i], reason);
}

double CsvReader::number(size_t i) const {
  std::string_view s = fields_[i];
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  double v = 0;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || p != s.data() + s.size())
    fail_field(i, "not a number: '" + std::string(fields_[i]) + "'");
  if (!std::isfinite(v)) fail_field(i, "not a finite number: '" + std::string(fields_[i]) + "'");
  return v;
}

long CsvReader::integer(size_t i) const {
  std::string_view s = fields_[i];
  long v = 0;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || p != s.data() + s.size())
    fail_field(i, "not an integer: '" + std::string(s) + "'");
  return v;
}

CsvWriter::CsvWriter(const std::string& path, const std::vector<std::string>& header)
    : path_(path), out_(path), columns_(header.size()) {
  for (const auto& h : header) str(h);
  end_row();
}

void CsvWriter::sep() {
  if (col_++ > 0) row_.push_back(',');
}

CsvWriter& CsvWriter::str(std::string_view s) {
  sep();
  row_.append(s);
  return *this;
}

CsvWriter& CsvWriter::num(double v, int decimals) {
  sep();
  char buf[64];
  auto [p, ec] = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals);
  if (ec != std::errc()) fail(path_, 0, "", "number too large to write");
  row_.append(buf, p);
  return *this;
}

CsvWriter& CsvWriter::integer(long v) {
  sep();
  char buf[32];
  auto [p, ec] = std::to_chars(buf, buf + sizeof buf, v);
  row_.append(buf, p);
  return *this;
}

CsvWriter& CsvWriter::blank() {
  sep();
  return *this;
}

void CsvWriter::end_row() {
  if (col_ != columns_)
    fail(path_, 0, "", "internal: row has " + std::to_string(col_) + " fields, header " +
                           std::to_string(columns_));
  row_.push_back('\n');
  out_.write(row_);
  row_.clear();
  col_ = 0;
}

void CsvWriter::close() { out_.commit(); }

std::string format_double(double v) {
  char buf[64];
  auto [p, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, p);
}

}  // namespace magdot
