// Runs models in the real TensorFlow Lite interpreter through tests/oracles/tflite_run.js (Node).
#pragma once
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace nnfc::test {

// A fresh directory under the system temp dir, removed by the destructor.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string path(const std::string& name) const { return dir_ + "/" + name; }

 private:
  std::string dir_;
};

// Runs `model_path` once per row of `inputs` (values printed exactly) and returns one row of output
// values per input. Throws std::runtime_error with the tool's stderr if it fails.
std::vector<std::vector<double>> run_tflite_oracle(const std::string& model_path,
                                                   const std::vector<std::vector<double>>& inputs);
std::vector<std::vector<double>> run_tflite_oracle(std::span<const uint8_t> model,
                                                   const std::vector<std::vector<double>>& inputs);

// Runs a shell command, returns its exit status and stdout (stderr goes to `err` if given).
int run_command(const std::string& cmd, std::string* out, std::string* err = nullptr);

}  // namespace nnfc::test
