// The host's byte sink for the firmware ULog writer: a file.
#pragma once
#include <cstdio>
#include <string>

#include "modules/logger/ulog_writer.h"

namespace nnfc::ulog {

class FileSink final : public logger::ByteSink {
 public:
  explicit FileSink(const std::string& path);  // throws std::runtime_error if the file cannot be created
  ~FileSink();
  FileSink(const FileSink&) = delete;
  FileSink& operator=(const FileSink&) = delete;
  bool write(const uint8_t* data, size_t size) override;
  void close();  // flushes; throws if a write failed
  size_t bytes_written() const { return written_; }

 private:
  std::string path_;
  std::FILE* f_ = nullptr;
  size_t written_ = 0;
  bool failed_ = false;
};

}  // namespace nnfc::ulog
