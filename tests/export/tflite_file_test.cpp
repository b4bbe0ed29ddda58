// export/tflite_file.h: a .tflite read into 16-byte aligned storage and opened by the nn engine, with
// errors that name the file.
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "export/tflite_file.h"
#include "export/tflite_reader.h"

namespace fs = std::filesystem;
using namespace nnfc;

namespace {
const std::string kModel = std::string(NNFC_SOURCE_DIR) + "/models/x500_ppo.tflite";

std::string error_of(void (*f)(const std::string&), const std::string& path) {
  try {
    f(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(no error)";
}
void read(const std::string& p) { exporter::read_tflite(p); }
void open(const std::string& p) { exporter::open_tflite(p); }

std::string write_temp(const std::string& name, const std::string& bytes) {
  const fs::path p = fs::temp_directory_path() / name;
  std::ofstream(p, std::ios::binary) << bytes;
  return p.string();
}
}  // namespace

TEST(TfliteFile, ReadsTheWholeFileAligned) {
  const auto bytes = exporter::read_file(kModel);
  const exporter::AlignedFile f = exporter::read_tflite(kModel);
  ASSERT_EQ(f.size(), bytes.size());
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(f.data()) % nn::kArenaAlign, 0u);
  EXPECT_TRUE(std::equal(bytes.begin(), bytes.end(), f.data()));
  EXPECT_EQ(f.path(), kModel);
}

TEST(TfliteFile, MovingKeepsTheBytesInPlace) {
  exporter::AlignedFile a = exporter::read_tflite(kModel);
  const uint8_t* where = a.data();
  exporter::AlignedFile b = std::move(a);
  EXPECT_EQ(b.data(), where);
}

TEST(TfliteFile, OpensTheModelOverTheFile) {
  const exporter::TfliteModel m = exporter::open_tflite(kModel);
  ASSERT_TRUE(m.model->ok());
  EXPECT_EQ(m.model->input(0).num_elements, 15u);
  EXPECT_EQ(m.model->output(0).num_elements, 4u);
}

TEST(TfliteFile, ErrorsNameTheFile) {
  const std::string missing = (fs::temp_directory_path() / "nnfc_no_such_file.tflite").string();
  EXPECT_EQ(error_of(read, missing), missing + ": cannot open: No such file or directory");
  const std::string dir = fs::temp_directory_path().string();
  EXPECT_EQ(error_of(read, dir), dir + ": is a directory, not a file");
  const std::string empty = write_temp("nnfc_empty.tflite", "");
  EXPECT_EQ(error_of(read, empty), empty + ": empty file");
  EXPECT_EQ(error_of(open, empty), empty + ": empty file");
  const std::string text = write_temp("nnfc_not_a_model.tflite", "not a model at all, just some text");
  const std::string e = error_of(open, text);
  EXPECT_EQ(e.rfind(text + ": ", 0), 0u) << e;
  EXPECT_NE(e.find("[bad_identifier]"), std::string::npos) << e;
}
