#pragma once
// Streaming reader and writer for the CSV files of SPEC §4: one header line,
// comma-separated, '#' lines ignored. Columns are found by name, so files
// that carry extra optional columns read the same.
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include "common/atomic_file.h"

namespace magdot {

class CsvReader {
 public:
  // Opens `path` and reads its header; throws Error if it cannot.
  explicit CsvReader(const std::string& path);

  // Index of a column, or throws Error naming the file and the column.
  size_t require(const std::string& column) const;
  // Index of a column, or -1 when the file has none.
  long optional(const std::string& column) const;

  // Reads the next data row; false at the end of the file. Throws Error on a
  // row whose field count differs from the header's.
  bool next();

  std::string_view field(size_t i) const { return fields_[i]; }
  bool empty(size_t i) const { return fields_[i].empty(); }
  // Parses a finite number or throws Error naming file, line and column.
  double number(size_t i) const;
  long integer(size_t i) const;

  const std::string& path() const { return path_; }
  long line() const { return line_; }
  long bytes_read() const { return bytes_; }
  const std::vector<std::string>& header() const { return header_; }
  [[noreturn]] void fail_row(const std::string& reason) const;
  [[noreturn]] void fail_field(size_t i, const std::string& reason) const;

 private:
  bool read_line();
  void split();

  std::string path_;
  std::ifstream in_;
  std::string buf_;
  std::vector<char> chunk_ = std::vector<char>(1 << 16);  // read ahead of the line
  size_t pos_ = 0, end_ = 0;
  long line_ = 0;
  long bytes_ = 0;
  std::vector<std::string> header_;
  std::vector<std::string_view> fields_;
};

// Writes rows with a fixed column set; numbers in a fixed, locale-free format
// so that the same data give the same bytes. The file appears at close()
// (AtomicFile): a writer destroyed before, on an error, leaves the old file.
// The path "-" is standard output, flushed at each row.
class CsvWriter {
 public:
  CsvWriter(const std::string& path, const std::vector<std::string>& header);
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  CsvWriter& str(std::string_view s);
  CsvWriter& num(double v, int decimals);
  CsvWriter& integer(long v);
  CsvWriter& blank();
  void end_row();
  void close();
  const std::string& path() const { return path_; }

 private:
  void sep();
  std::string path_;
  AtomicFile out_;
  size_t columns_;
  size_t col_ = 0;
  std::string row_;
};

// Shortest text for a double that reads back to the same value.
std::string format_double(double v);

}  // namespace magdot
