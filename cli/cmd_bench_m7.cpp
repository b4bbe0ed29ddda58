// `nnfc bench m7 [--json]`: the Cortex-M7 figures from the m7 preset's build (build/m7): instructions
// per X500 policy inference on the emulated M7 (counted by bench/m7/insn_count.h from QEMU's execution
// log; the empty bench pair subtracted), with the M7 kernel and the portable one, the layer shapes alone against a
// plain loop, one whole neural control step (module + default policy), the X500 policy quantized to int8 by export/
// (loaded by the M7 image at run time through semihosting), and flash/RAM per part from the STM32H743 images' map files
// (inference alone, neural step, the whole flight firmware), with the bars.
#include <array>
#include <cstdint>
#include <random>
#include <initializer_list>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

#include "../bench/m7/insn_count.h"
#include "../bench/m7/map_sizes.h"
#include "command.h"
#include "data_files.h"
#include "json_out.h"
#include "export/quantize.h"
#include "export/tflite_reader.h"
#include "export/tflite_writer.h"

namespace nnfc::cli {
namespace {
namespace fs = std::filesystem;
namespace m7 = nnfc::bench::m7;

constexpr uint64_t kBarInstructions = 5000;      // issue: X500 inference on the emulated M7
constexpr uint64_t kBarStepInstructions = 7000;  // issue: whole neural control step
constexpr uint64_t kBarNeuralRam = 2048;         // issue: neural module RAM (arena and state), at most
constexpr uint64_t kBarNeuralFlash = 32768;      // issue: engine + module + weights, under
constexpr uint64_t kH743Flash = 2097152, kH743Dtcm = 131072, kH743AxiSram = 524288;

struct Run {
  std::vector<uint64_t> regions;              // the counter's region0..N (bench_begin .. bench_end passes)
  std::map<std::string, std::string> values;  // the firmware's "bench: key=value" lines
};

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// The m7 preset's images and map files this command reads, relative to its build directory.
constexpr const char* kM7Files[] = {
    "bench/m7/m7_policy_bench_m7.elf",   "bench/m7/m7_policy_bench_portable.elf",
    "bench/m7/m7_fc_layers_bench.elf",   "bench/m7/m7_neural_step_bench_qemu.elf",
    "bench/m7/m7_model_file_bench.elf",  "tests/m7/m7_flight_replay.elf",
    "bench/m7/m7_policy_bench_h743.map", "bench/m7/m7_neural_step_bench_stm32h743.map",
    "tests/m7/m7_flight_image_h743.map",
};

// Before any run: every file above under `build`, else one error naming the folder, what is missing there
// and how to make it.
void check_m7_build(const fs::path& build) {
  std::string missing;
  int n = 0;
  for (const char* f : kM7Files)
    if (!fs::exists(build / f)) missing += std::string(n++ ? ", " : "") + f;
  if (!n) return;
  const std::string what = fs::is_directory(build)
                               ? "is missing " + std::to_string(n) + " of the " + std::to_string(std::size(kM7Files)) +
                                     " files it needs (" + missing + ")"
                               : "does not exist";
  throw std::runtime_error("bench m7: the Cortex-M7 build " + build.string() + " " + what +
                           ": build the m7 preset in the source tree (cmake --preset m7 && cmake --build --preset "
                           "m7, in " NNFC_SOURCE_DIR ") or give its folder with --build-dir");
}

// Runs the image under QEMU; `count`: with the instruction counter (slow: every instruction is logged),
// else plain (for the firmware's own "bench:" lines only).
Run run_m7(const m7::CountOptions& base, const fs::path& elf, const std::string& qemu_args = "", bool count = true) {
  m7::CountOptions o = base;
  o.extra_args = qemu_args;
  const m7::CountResult c = count ? m7::count_instructions(elf.string(), o) : m7::run_image(elf.string(), o);
  const std::string& out = c.console;
  if (c.exit_status != 0)
    throw std::runtime_error(elf.string() + " failed under " + o.qemu + " (status " + std::to_string(c.exit_status) +
                             (c.exit_status == 124 ? ": timed out" : "") + "):\n" + out);
  Run r;
  r.regions = c.regions;
  for (size_t pos = 0; (pos = out.find("bench: ", pos)) != std::string::npos;) {
    const size_t end = out.find('\n', pos);
    const std::string kv = out.substr(pos + 7, end - pos - 7);
    const size_t eq = kv.find('=');
    if (eq != std::string::npos) r.values[kv.substr(0, eq)] = kv.substr(eq + 1);
    pos = end;
  }
  return r;
}

// Instructions per measured pass: each region minus the empty pair (region 0); all passes must agree
// to within a few instructions (data-dependent branches only), the largest is reported.
uint64_t per_pass(const Run& r, const fs::path& elf) {
  if (r.regions.size() < 2)
    throw std::runtime_error(elf.string() + ": expected an empty pair and at least one measured pass");
  uint64_t worst = 0;
  for (size_t i = 1; i < r.regions.size(); ++i) worst = std::max(worst, r.regions[i] - r.regions[0]);
  return worst;
}

std::string part_of(const m7::InputSection& s) {
  const std::string& f = s.file;
  if (s.name == ".bss.nnfc_policy_arena") return "arena";
  if (s.name == ".bss.nnfc_policy_model" || s.name == ".data.nnfc_policy_model" ||
      s.name == ".bss.nnfc_policy_interpreter" || s.name == ".data.nnfc_policy_interpreter")
    return "engine_state";
  if (s.name == ".bss.nnfc_neural_module") return "neural_module_state";
  if (s.name == ".bss.big.flight_log") return "log_buffer";
  if (f.find("flight_expected.cpp") != std::string::npos) return "replay_expected_data";
  if (f.find("sitl_sequence") != std::string::npos) return "replay_input_data";  // the recorded SITL flight
  if (s.name == ".bss.nnfc_topics") return "topics";
  if (s.output == ".stack") return "stack";
  if (f.find("/embedded/") != std::string::npos) return "weights";
  // A model prepared at build time (nn/prepare): the file's bytes, and the plan's constant tables.
  if (f.find("/prepared/") != std::string::npos)
    return s.name.find("kBytes") != std::string::npos ? "weights" : "model_plan";
  if (f.find("libnnfc_nn") != std::string::npos) return "engine";
  if (f.find("libnnfc_fw_neural_default_policy") != std::string::npos) return "weights";
  if (f.find("libnnfc_fw_neural_control") != std::string::npos) return "neural_module";
  if (f.find("libnnfc_fw_core") != std::string::npos || f.find("libnnfc_fw_msg") != std::string::npos) return "core";
  if (f.find("libnnfc_fw_modules") != std::string::npos) return "flight_modules";
  if (f.find("libnnfc_fw_logger") != std::string::npos) return "logger";
  // The board's flight firmware (firmware/boards/cortex_m7/flight) and the replay's feeding of it.
  if (f.find("flight_firmware.cpp") != std::string::npos || f.find("flight_replay.cpp") != std::string::npos)
    return "flight_board_glue";
  if (f.find("nnfc_m7_board") != std::string::npos) return "board";
  if (f.find("/arm-none-eabi/") != std::string::npos) return "libc_libgcc";
  return "main";
}

struct Sizes {
  fs::path map;
  std::map<std::string, m7::PartSize> parts;
  m7::PartSize total;
};

Sizes sizes_of(const fs::path& map) {
  Sizes s;
  s.map = map;
  s.parts = m7::sizes_by_part(m7::parse_map_file(map.string()), part_of);
  for (const auto& [name, p] : s.parts) {
    s.total.flash += p.flash;
    s.total.ram += p.ram;
  }
  return s;
}

uint64_t flash_of(const Sizes& s, std::initializer_list<const char*> parts) {
  uint64_t n = 0;
  for (const char* p : parts)
    if (s.parts.count(p)) n += s.parts.at(p).flash;
  return n;
}

// The X500 policy quantized to int8 by export/ (TFLite's post-training scheme, per-channel weights,
// float input and output; `hybrid`: `nnfc export --int8`'s default, the first layer in float), calibrated
// on observations in a flight's ranges; written to `out`.
void write_int8_x500(const fs::path& x500, const fs::path& out, bool hybrid = false) {
  const auto net = nnfc::exporter::network_from_tflite(nnfc::exporter::read_file(x500.string()), x500.string());
  std::mt19937 rng(7);
  std::vector<std::vector<float>> calibration(1000, std::vector<float>(15));
  for (auto& obs : calibration)
    for (int i = 0; i < 15; ++i) {
      const float r = i < 3 ? 2.f : i < 9 ? 1.f : i < 12 ? 3.f : 4.f;  // pos err, rotation, vel, rates
      obs[i] = std::uniform_real_distribution<float>(-r, r)(rng);
    }
  const auto q = nnfc::exporter::quantize(
      net, calibration, hybrid ? nnfc::exporter::QuantizeOptions::flight_quality() : nnfc::exporter::QuantizeOptions{});
  nnfc::exporter::WriteOptions options;
  options.description = "X500 policy, int8 (nnfc bench m7)";
  nnfc::exporter::write_file(out.string(), nnfc::exporter::write_tflite(q, options));
}

struct Report {
  uint64_t m7 = 0, portable = 0, layers_m7 = 0, layers_plain = 0, step = 0, int8 = 0, int8_hybrid = 0, float_file = 0;
  uint64_t layers_i8_portable = 0, layers_i8_m7 = 0;
  std::map<std::string, std::string> values;
  Sizes inference, neural, flight;
};

Json sizes_json(const Sizes& s) {
  Json parts = Json::object();
  for (const auto& [name, p] : s.parts) parts[name] = {{"flash", p.flash}, {"ram", p.ram}};
  return {
      {"map", s.map.string()},
      {"parts", parts},
      {"neural_flash_engine_module_weights_plan", flash_of(s, {"engine", "neural_module", "weights", "model_plan"})},
      {"total", {{"flash", s.total.flash}, {"ram", s.total.ram}}},
      {"capacity", {{"flash", 2097152}, {"dtcm", 131072}, {"axi_sram", 524288}}}};
}

void print_sizes_text(const char* title, const Sizes& s) {
  std::printf("%s (%s), bytes:\n  %-20s %8s %8s\n", title, s.map.string().c_str(), "part", "flash", "ram");
  for (const auto& [name, p] : s.parts)
    std::printf("  %-20s %8llu %8llu\n", name.c_str(), (unsigned long long)p.flash, (unsigned long long)p.ram);
  std::printf("  %-20s %8llu %8llu\n", "total", (unsigned long long)s.total.flash, (unsigned long long)s.total.ram);
  std::printf("  neural flash (engine + module + weights + prepared plan): %llu\n",
              (unsigned long long)flash_of(s, {"engine", "neural_module", "weights", "model_plan"}));
}

// The size bars: the neural module's RAM from the neural step image (its object, arena inside, is
// the named section .bss.nnfc_neural_module), the neural flash and the fit from the whole flight image.
struct SizeBars {
  uint64_t neural_ram = 0, neural_flash = 0;
  bool fits = false;
};
SizeBars size_bars(const Report& r) {
  SizeBars b;
  if (r.neural.parts.count("neural_module_state")) b.neural_ram = r.neural.parts.at("neural_module_state").ram;
  b.neural_flash = flash_of(r.flight, {"engine", "neural_module", "weights", "model_plan"});
  const uint64_t big = r.flight.parts.count("log_buffer") ? r.flight.parts.at("log_buffer").ram : 0;  // AXI SRAM
  b.fits = r.flight.total.flash <= kH743Flash && r.flight.total.ram - big <= kH743Dtcm && big <= kH743AxiSram;
  return b;
}

void print_json(const Report& r) {
  const SizeBars b = size_bars(r);
  Json j;
  j["device"] = "QEMU mps2-an500 (Cortex-M7 r1p2, FPv5-D16), instructions counted from QEMU's execution log";
  j["x500_inference_instructions"] = {{"m7_kernel", r.m7},
                                      {"portable_kernel", r.portable},
                                      {"speedup", r.m7 ? json_num(double(r.portable) / double(r.m7), 2) : Json()}};
  j["x500_layers_only_instructions"] = {{"m7_kernel", r.layers_m7},
                                        {"plain_loop", r.layers_plain},
                                        {"int8_reference_loop", r.layers_i8_portable},
                                        {"int8_m7_kernel", r.layers_i8_m7}};
  j["neural_step_instructions"] = r.step;
  j["x500_int8_inference_instructions"] = r.int8;
  j["x500_int8_hybrid_inference_instructions"] = r.int8_hybrid;
  j["x500_float_from_file_instructions"] = r.float_file;
  j["bars"] = {{"inference", kBarInstructions},
               {"inference_met", r.m7 <= kBarInstructions},
               {"step", kBarStepInstructions},
               {"step_met", r.step <= kBarStepInstructions},
               {"neural_ram_bytes", b.neural_ram},
               {"neural_ram_max", kBarNeuralRam},
               {"neural_ram_met", b.neural_ram > 0 && b.neural_ram <= kBarNeuralRam},
               {"neural_flash_bytes", b.neural_flash},
               {"neural_flash_below", kBarNeuralFlash},
               {"neural_flash_met", b.neural_flash < kBarNeuralFlash},
               {"flight_image_fits_stm32h743", b.fits}};
  j["issue_reference_instructions"] = {{"tflm_invoke_O2", 20986}, {"plain_triple_loop_O2", 16988}};
  // The images' own key=value reports: numbers where they are numbers, else their text.
  for (const auto& [k, v] : r.values) {
    Json parsed = Json::parse(v, nullptr, false);
    j[k] = parsed.is_discarded() ? Json(v) : parsed;
  }
  j["stm32h743_inference_image"] = sizes_json(r.inference);
  j["stm32h743_neural_step_image"] = sizes_json(r.neural);
  j["stm32h743_flight_image"] = sizes_json(r.flight);
  std::printf("%s\n", j.dump(2).c_str());
}

void print_text(const Report& r) {
  std::printf("Cortex-M7 (QEMU mps2-an500, executed instructions)\n");
  std::printf("  X500 policy inference: %llu (M7 kernel), %llu (portable kernel), %.2fx; bar %llu: %s\n",
              (unsigned long long)r.m7, (unsigned long long)r.portable, double(r.portable) / double(r.m7),
              (unsigned long long)kBarInstructions, r.m7 <= kBarInstructions ? "met" : "NOT met");
  std::printf(
      "  X500 policy int8 (export/ PTQ, float I/O): %llu; hybrid (nnfc export --int8, first layer float in the "
      "portable order): %llu; float, same file-loading image: %llu\n",
      (unsigned long long)r.int8, (unsigned long long)r.int8_hybrid, (unsigned long long)r.float_file);
  std::printf("  whole neural control step: %llu; bar %llu: %s\n", (unsigned long long)r.step,
              (unsigned long long)kBarStepInstructions, r.step <= kBarStepInstructions ? "met" : "NOT met");
  std::printf(
      "  15-64-32-4 layers alone: %llu (M7 kernel), %llu (plain loop); int8: %llu (reference loop), %llu (M7 DSP "
      "kernel)\n",
      (unsigned long long)r.layers_m7, (unsigned long long)r.layers_plain, (unsigned long long)r.layers_i8_portable,
      (unsigned long long)r.layers_i8_m7);
  const SizeBars b = size_bars(r);
  std::printf("  neural module RAM (arena and state): %llu bytes; bar %llu: %s\n", (unsigned long long)b.neural_ram,
              (unsigned long long)kBarNeuralRam, b.neural_ram > 0 && b.neural_ram <= kBarNeuralRam ? "met" : "NOT met");
  std::printf("  neural flash in the flight image (engine + module + weights + plan): %llu bytes; bar < %llu: %s\n",
              (unsigned long long)b.neural_flash, (unsigned long long)kBarNeuralFlash,
              b.neural_flash < kBarNeuralFlash ? "met" : "NOT met");
  std::printf("  whole flight image fits the STM32H743: %s\n", b.fits ? "yes" : "NO");
  for (const auto& [k, v] : r.values) std::printf("  %s: %s\n", k.c_str(), v.c_str());
  print_sizes_text("STM32H743 inference image", r.inference);
  print_sizes_text("STM32H743 neural step image", r.neural);
  print_sizes_text("STM32H743 whole flight image (with the replay test's expected data)", r.flight);
}

RegisterBench reg{
    "m7", "Cortex-M7: X500 inference instructions (QEMU) and STM32H743 sizes", [](CLI::App& sub) -> RunFn {
      auto json = std::make_shared<bool>(false);
      // The images come from the m7 preset's build of the source tree (an installed nnfc has none); the X500
      // policy from the data folder, as every command finds its default files (data_files.h).
      auto build = std::make_shared<std::string>(std::string(NNFC_SOURCE_DIR) + "/build/m7");
      auto x500_policy = std::make_shared<std::string>(data_file("models/x500_ppo.tflite"));
      auto qemu = std::make_shared<m7::CountOptions>();
      sub.add_flag("--json", *json, "Print JSON");
      sub.add_option("--build-dir", *build, "The m7 preset's build directory")->capture_default_str();
      sub.add_option("--policy", *x500_policy, "the X500 policy (.tflite) quantized to int8 and loaded from file")
          ->capture_default_str()
          ->check(CLI::ExistingFile);
      sub.add_option("--qemu", qemu->qemu, "QEMU for Arm (Debian's qemu-system-arm)")->capture_default_str();
      sub.add_option("--nm", qemu->nm, "nm for the images' symbols (binutils-arm-none-eabi)")->capture_default_str();
      return [=]() {
        const m7::CountOptions& q = *qemu;
        check_m7_build(*build);
        const fs::path dir = fs::path(*build) / "bench" / "m7";
        Report r;
        const Run fast = run_m7(q, dir / "m7_policy_bench_m7.elf");
        const Run port = run_m7(q, dir / "m7_policy_bench_portable.elf");
        const Run layers = run_m7(q, dir / "m7_fc_layers_bench.elf");
        r.m7 = per_pass(fast, dir / "m7_policy_bench_m7.elf");
        r.portable = per_pass(port, dir / "m7_policy_bench_portable.elf");
        if (layers.regions.size() < 5) throw std::runtime_error("m7_fc_layers_bench: expected 5 regions");
        r.layers_m7 = layers.regions[1] - layers.regions[0];
        r.layers_plain = layers.regions[2] - layers.regions[0];
        r.layers_i8_portable = layers.regions[3] - layers.regions[0];
        r.layers_i8_m7 = layers.regions[4] - layers.regions[0];
        r.values = fast.values;
        r.values.erase("last_output");
        const Run step = run_m7(q, dir / "m7_neural_step_bench_qemu.elf");
        r.step = per_pass(step, dir / "m7_neural_step_bench_qemu.elf");
        for (const auto& [k, v] : step.values) r.values[k] = v;
        // nnfc's X500 policy in int8, made here by export/, read by the M7 image at run time (semihosting).
        const fs::path x500 = *x500_policy;
        const fs::path int8_file =
            fs::temp_directory_path() / ("nnfc_bench_m7_x500_int8_" + std::to_string(getpid()) + ".tflite");
        write_int8_x500(x500, int8_file);
        const fs::path file_elf = dir / "m7_model_file_bench.elf";
        const Run int8_run = run_m7(q, file_elf, "-append " + shell_quote(int8_file.string()));
        r.int8 = per_pass(int8_run, file_elf);
        write_int8_x500(x500, int8_file, true);
        r.int8_hybrid = per_pass(run_m7(q, file_elf, "-append " + shell_quote(int8_file.string())), file_elf);
        fs::remove(int8_file);
        r.values["x500_int8_file_bytes"] =
            int8_run.values.count("file_model_bytes") ? int8_run.values.at("file_model_bytes") : "0";
        r.values["x500_int8_arena_bytes"] =
            int8_run.values.count("file_model_arena_bytes") ? int8_run.values.at("file_model_arena_bytes") : "0";
        r.float_file = per_pass(run_m7(q, file_elf, "-append " + shell_quote(x500.string())), file_elf);
        // The whole flight firmware's deepest stack use (painted stack, the replay test's flight): no counting.
        const Run flight = run_m7(q, fs::path(*build) / "tests" / "m7" / "m7_flight_replay.elf", "", false);
        for (const auto& [k, v] : flight.values) r.values[k] = v;
        r.inference = sizes_of(dir / "m7_policy_bench_h743.map");
        r.neural = sizes_of(dir / "m7_neural_step_bench_stm32h743.map");
        r.flight = sizes_of(fs::path(*build) / "tests" / "m7" / "m7_flight_image_h743.map");
        if (*json)
          print_json(r);
        else
          print_text(r);
        return 0;
      };
    }};
}  // namespace
}  // namespace nnfc::cli
