// Reading a .tflite file for the firmware's nn engine on the host (cli/, SITL): the file's bytes in
// storage aligned to nn::kArenaAlign (the engine reads a model in place, as from flash on the target),
// and the model opened and verified over them. Errors throw std::runtime_error naming the file.
#pragma once
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "nn/model.h"

namespace nnfc::exporter {

// A file's bytes, 16-byte aligned. Moving keeps data() where it is; copying is not allowed.
class AlignedFile {
 public:
  AlignedFile() = default;
  AlignedFile(AlignedFile&&) = default;
  AlignedFile& operator=(AlignedFile&&) = default;
  AlignedFile(const AlignedFile&) = delete;
  AlignedFile& operator=(const AlignedFile&) = delete;

  const uint8_t* data() const { return data_; }
  size_t size() const { return size_; }
  std::span<const uint8_t> bytes() const { return {data_, size_}; }
  const std::string& path() const { return path_; }

 private:
  friend AlignedFile read_tflite(const std::string& path);
  std::vector<uint8_t> storage_;
  const uint8_t* data_ = nullptr;
  size_t size_ = 0;
  std::string path_;
};

// The file at `path`, aligned. Throws "<path>: cannot open: <reason>", "<path>: is a directory, not a
// file", "<path>: read error" or "<path>: empty file".
AlignedFile read_tflite(const std::string& path);

// A .tflite file and the model that reads it in place (both live as long as this does).
struct TfliteModel {
  AlignedFile file;
  std::unique_ptr<nn::Model> model;
};

// read_tflite() and nn::Model::open(); a model the engine refuses throws "<path>: <the engine's message>
// [<status>]".
TfliteModel open_tflite(const std::string& path);

}  // namespace nnfc::exporter
