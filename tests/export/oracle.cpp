#include "oracle.h"

#include <sys/wait.h>
#include <unistd.h>

#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "export/tflite_reader.h"

namespace nnfc::test {

TempDir::TempDir() {
  std::string tmpl = (std::filesystem::temp_directory_path() / "nnfc_export_XXXXXX").string();
  if (!mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed for " + tmpl);
  dir_ = tmpl;
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(dir_, ec);
}

int run_command(const std::string& cmd, std::string* out, std::string* err) {
  TempDir d;
  const std::string full = cmd + " >" + d.path("stdout") + " 2>" + d.path("stderr");
  const int status = std::system(full.c_str());
  auto slurp = [](const std::string& p) {
    std::ifstream f(p);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
  };
  if (out) *out = slurp(d.path("stdout"));
  if (err) *err = slurp(d.path("stderr"));
  if (status == -1) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

std::vector<std::vector<double>> run_tflite_oracle(const std::string& model_path,
                                                   const std::vector<std::vector<double>>& inputs) {
  const std::string node = NNFC_NODE;
  if (node.empty()) throw std::runtime_error("node (Node.js) was not found at configure time: run scripts/setup.sh");
  const std::string script = std::string(NNFC_SOURCE_DIR) + "/tests/oracles/tflite_run.js";
  TempDir d;
  {
    std::ofstream f(d.path("inputs.txt"));
    for (const auto& row : inputs) {
      for (size_t i = 0; i < row.size(); ++i) {
        char buf[40];
        const auto r = std::to_chars(buf, buf + sizeof buf, row[i]);
        if (i) f << ',';
        f.write(buf, r.ptr - buf);
      }
      f << '\n';
    }
  }
  std::string out, err;
  const int rc = run_command(
      "'" + node + "' '" + script + "' '" + model_path + "' --inputs '" + d.path("inputs.txt") + "'", &out, &err);
  if (rc != 0) throw std::runtime_error("tflite_run.js failed (exit " + std::to_string(rc) + "): " + err);
  std::vector<std::vector<double>> rows;
  std::istringstream lines(out);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.empty()) continue;
    std::vector<double> row;
    std::istringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) row.push_back(std::stod(cell));
    rows.push_back(std::move(row));
  }
  if (rows.size() != inputs.size())
    throw std::runtime_error("tflite_run.js printed " + std::to_string(rows.size()) + " rows for " +
                             std::to_string(inputs.size()) + " inputs: " + out + err);
  return rows;
}

std::vector<std::vector<double>> run_tflite_oracle(std::span<const uint8_t> model,
                                                   const std::vector<std::vector<double>>& inputs) {
  TempDir d;
  exporter::write_file(d.path("model.tflite"), model);
  return run_tflite_oracle(d.path("model.tflite"), inputs);
}

}  // namespace nnfc::test
