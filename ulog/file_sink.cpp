#include "file_sink.h"

#include <stdexcept>

namespace nnfc::ulog {

FileSink::FileSink(const std::string& path) : path_(path), f_(std::fopen(path.c_str(), "wb")) {
  if (f_ == nullptr) throw std::runtime_error(path + ": cannot create");
}

FileSink::~FileSink() {
  if (f_ != nullptr) std::fclose(f_);
}

bool FileSink::write(const uint8_t* data, size_t size) {
  if (f_ == nullptr || failed_) return false;
  if (std::fwrite(data, 1, size, f_) != size) {
    failed_ = true;
    return false;
  }
  written_ += size;
  return true;
}

void FileSink::close() {
  if (f_ == nullptr) return;
  const bool ok = std::fclose(f_) == 0;
  f_ = nullptr;
  if (!ok || failed_) throw std::runtime_error(path_ + ": write failed");
}

}  // namespace nnfc::ulog
