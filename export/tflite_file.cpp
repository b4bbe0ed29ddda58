#include "export/tflite_file.h"

#include <algorithm>
#include <stdexcept>

#include "export/tflite_reader.h"
#include "nn/status.h"

namespace nnfc::exporter {

AlignedFile read_tflite(const std::string& path) {
  const std::vector<uint8_t> bytes = read_file(path);
  if (bytes.empty()) throw std::runtime_error(path + ": empty file");
  AlignedFile f;
  f.storage_.assign(bytes.size() + nn::kArenaAlign, 0);
  uint8_t* p = f.storage_.data();
  p += (nn::kArenaAlign - reinterpret_cast<uintptr_t>(p) % nn::kArenaAlign) % nn::kArenaAlign;
  std::copy(bytes.begin(), bytes.end(), p);
  f.data_ = p;
  f.size_ = bytes.size();
  f.path_ = path;
  return f;
}

TfliteModel open_tflite(const std::string& path) {
  TfliteModel m{read_tflite(path), std::make_unique<nn::Model>()};
  nn::Error err;
  if (m.model->open(m.file.data(), m.file.size(), &err) != nn::Status::kOk)
    throw std::runtime_error(path + ": " + err.message + " [" + nn::status_name(err.status) + "]");
  return m;
}

}  // namespace nnfc::exporter
