// The flight image's input source for hardware in the loop (`nnfc fly --hitl`, sitl/hitl.h): MAVLink 2
// over the CMSDK UART (uart.h), spoken by the HIL module (modules/mavlink/hil.h). Each HIL_SENSOR is
// one lockstep step: the clock jumps to its time, the IMU sample and the pose received before it are
// published, the modules run, HIL_ACTUATOR_CONTROLS answers. COMMAND_LONG and PARAM_SET are applied at
// once and answered; MAV_CMD_PREFLIGHT_REBOOT_SHUTDOWN with param1 = 2 ends the run: the ULog is
// written to the host file named last on the semihosting command line (QEMU -append) and the counts
// are reported on the console. FILE_TRANSFER_PROTOCOL and MAV_CMD_USER_1 (31010) upload a policy into
// the image's RAM slot, verify it and switch the neural mode to it (hil.h serves them as the link module
// does: modules/mavlink/policy_upload.h); the firmware's upload target logs each switch (flight_firmware.h).
//
// Counts: CMSDK timer 0 (0x40000000) runs free at the board's 25 MHz; under QEMU's -icount shift=0
// (1 ns of virtual time per instruction) one tick is 40 guest instructions. Each control step's
// modules (the work queue's runs) and the step as a whole (clock, publishes, runs, outputs; not the
// UART's waiting or decoding) are measured in ticks; the host converts (sitl/hitl.cpp).
#include <stdint.h>

#include "console.h"
#include "flight/flight_firmware.h"
#include "flight/flight_input.h"
#include "modules/mavlink/hil.h"
#include "semihosting.h"
#include "uart.h"

namespace nnfc::m7_flight::input {
namespace {
namespace con = nnfc::m7::console;

struct Timer {
  static volatile uint32_t* reg(uint32_t offset) { return reinterpret_cast<volatile uint32_t*>(0x40000000u + offset); }
  static void start() {
    *reg(0x0) = 0;            // CTRL: off while loading
    *reg(0x8) = 0xFFFFFFFFu;  // RELOAD
    *reg(0x4) = 0xFFFFFFFFu;  // VALUE
    *reg(0x0) = 1;            // CTRL: enable, no interrupt
  }
  static uint32_t now() { return *reg(0x4); }  // counts down
};

struct Stat {
  uint64_t sum = 0;
  uint32_t min = 0xFFFFFFFFu, max = 0, n = 0;
  void add(uint32_t v) {
    sum += v, ++n;
    if (v < min) min = v;
    if (v > max) max = v;
  }
};

// Per-module ticks of the current step, from the work queue's runs.
struct ModuleCounter final : core::RunObserver {
  uint32_t start = 0;
  uint32_t ticks[kModuleCount + 1] = {};  // the last: runs of no listed module
  void before_run(const core::WorkItem&) override { start = Timer::now(); }
  void after_run(const core::WorkItem& item) override {
    const int m = module_of(item);
    ticks[m < 0 ? kModuleCount : m] += start - Timer::now();
  }
};

// The firmware's upload target, its switches timed (verification, interpreter init, the SHA-256s of the
// STATUSTEXT and the log line): the instructions an upload costs the image, reported at the end.
struct TimedPolicyTarget final : mavlink::PolicyTarget {
  mavlink::PolicyTarget* inner = nullptr;
  Stat ticks;
  mavlink::ftp::UploadSlot upload_slot() override { return inner->upload_slot(); }
  bool switch_policy(const uint8_t* data, size_t size, const char* name, char* why, size_t why_size) override {
    const uint32_t t0 = Timer::now();
    const bool ok = inner->switch_policy(data, size, name, why, why_size);
    ticks.add(t0 - Timer::now());
    return ok;
  }
};

m7::CmsdkUart g_uart;
TimedPolicyTarget g_policy_target;
mavlink::HilPort g_port{g_uart};
ModuleCounter g_counter;
Stat g_step, g_module[kModuleCount + 1];
uint64_t g_all_ticks = 0;  // every exchange's step, with or without a gyro sample
uint32_t g_exchanges = 0;
float g_motors[4] = {0, 0, 0, 0};
char g_cmdline[256];

void step(const mavlink::HilEvent& e) {
  for (auto& t : g_counter.ticks) t = 0;
  const uint32_t t0 = Timer::now();
  set_time(e.time_usec);
  if (e.imu) publish_imu(0, e.accel, e.gyro);
  if (e.odometry) {
    const uint64_t age = e.time_usec > e.odometry_time_usec ? e.time_usec - e.odometry_time_usec : 0;
    publish_odometry(static_cast<uint32_t>(age), e.position, e.velocity, e.q);
  }
  run_pending();
  Outputs out;
  read_outputs(&out);
  const uint32_t ticks = t0 - Timer::now();
  if (out.motors_published)
    for (int k = 0; k < 4; ++k) g_motors[k] = out.motors[k];
  g_port.send_actuators(e.time_usec, g_motors, 4, out.motors_published, out.armed, out.nav_state);
  ++g_exchanges;
  g_all_ticks += ticks;
  if (!e.imu) return;  // a control step is one with a gyro sample
  g_step.add(ticks);
  for (int m = 0; m <= kModuleCount; ++m) g_module[m].add(g_counter.ticks[m]);
}

void write_log() {
  // The log path: the last word of the command line (QEMU: the kernel, then -append's text).
  if (!m7::semihost_cmdline(g_cmdline, sizeof g_cmdline)) return;
  const char* path = nullptr;
  for (char* p = g_cmdline; *p; ++p)
    if (*p != ' ' && (p == g_cmdline || p[-1] == ' ')) path = p;
  if (!path || path == g_cmdline) return;  // only the kernel's name: no log wanted
  if (!m7::semihost_write_file(path, log_data(), static_cast<uint32_t>(log_bytes()))) {
    con::write("hitl: cannot write the log to ");
    con::write(path);
    con::write("\n");
  }
}

void report(const char* name, const Stat& s) {
  con::write("hitl: ticks ");
  con::write(name);
  con::write(" n=");
  con::write_uint(s.n);
  con::write(" sum=");
  con::write_uint(s.sum);
  con::write(" min=");
  con::write_uint(s.n ? s.min : 0);
  con::write(" max=");
  con::write_uint(s.max);
  con::write("\n");
}
}  // namespace

bool begin(const char** why) {
  *why = nullptr;
  g_uart.init();
  g_policy_target.inner = policy_target();  // nullptr without NNFC_M7_POLICY_UPLOAD_BYTES: no uploads
  g_port.set_policy_target(g_policy_target.inner ? &g_policy_target : nullptr);
  Timer::start();
  set_run_observer(&g_counter);
  return true;
}

bool next() {
  mavlink::HilEvent e;
  while (!g_port.poll(&e)) g_uart.wait();
  switch (e.kind) {
    case mavlink::HilEvent::kSensor:
      step(e);
      return true;
    case mavlink::HilEvent::kParamSet: {
      const bool ok = set_param(e.param_id, e.param_value);
      g_port.send_param(e.param_id, e.param_value, ok);
      return true;
    }
    case mavlink::HilEvent::kCommand:
      if (e.command == mavlink::kMavCmdRebootShutdown && e.param[0] == 2.f) {
        g_port.send_ack(e, 0);  // MAV_RESULT_ACCEPTED
        return false;
      } else {
        const int r = command(e.command, e.param[0], e.param[1], e.param[6]);
        g_port.send_ack(e, r < 0 ? 3 /* MAV_RESULT_UNSUPPORTED */ : static_cast<uint8_t>(r));
      }
      return true;
    case mavlink::HilEvent::kNone:
      return true;
  }
  return true;
}

int end() {
  write_log();
  con::write("hitl: exchanges=");
  con::write_uint(g_exchanges);
  con::write(" all_ticks=");
  con::write_uint(g_all_ticks);
  con::write(" log_bytes=");
  con::write_uint(log_bytes());
  con::write(" log_dropped=");
  con::write_uint(log_dropped());
  con::write(" crc_errors=");
  con::write_uint(g_port.parser_stats().crc_errors);
  con::write(" lost=");
  con::write_uint(g_port.parser_stats().lost);
  con::write("\n");
  report("step", g_step);
  report("policy_switch", g_policy_target.ticks);
  for (int m = 0; m <= kModuleCount; ++m) report(module_name(m), g_module[m]);
  return 0;
}

}  // namespace nnfc::m7_flight::input
