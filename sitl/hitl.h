// Hardware in the loop on the emulated Cortex-M7 (`nnfc fly --hitl`): the flight image
// (firmware/boards/cortex_m7, target nnfc_m7_hitl) runs under qemu-system-arm's mps2-an500 and flies
// the simulator over its UART: a QEMU socket chardev on a Unix socket this side listens on, carrying
// MAVLink 2 (modules/mavlink/hil.h). Lockstep: each SITL step with a sensor sample is one exchange
// (ODOMETRY when there is a pose, then HIL_SENSOR with the step's time, fields_updated naming the
// gyro/accel sample or none; the image answers HIL_ACTUATOR_CONTROLS, which the next step applies), so
// the run depends on neither host load nor QEMU's speed. The SITL board runs beside the image on the
// same inputs (sitl.h, RemoteFirmware): the flight logic reads its modes, every command goes to both
// and their answers must agree, and the motor commands of the two are compared step by step.
// With HitlOptions::policy (`nnfc fly --hitl --policy F`) the image first gets F over the same link
// (MAVLink FTP into its RAM slot, then MAV_CMD_USER_1: upload_policy()), so both fly F.
//
// QEMU runs with -icount shift=0 (one guest instruction = 1 ns of virtual time); the image counts
// with the board's 25 MHz timer, so one tick is 40 instructions (flight/hitl_input.cpp).
#pragma once
#include <sys/types.h>

#include <cstdint>
#include <string>
#include <vector>

#include "modules/mavlink/ftp.h"
#include "modules/mavlink/parser.h"
#include "sitl/sitl.h"

namespace nnfc::sitl {

struct HitlOptions {
  std::string image;  // nnfc_m7_hitl.elf
  std::string qemu = "qemu-system-arm";
  std::string log_file;  // where the image writes its ULog at the end ("" none)
  // A policy (.tflite) start() uploads and switches the image to (`nnfc fly --hitl --policy F`; the SITL
  // board beside it must fly the same file). "" : the image flies its compiled-in policy.
  std::string policy;
  double reply_timeout_s = 20;  // wall seconds the image may take to answer an exchange
  // Link faults injected on this side during [fault_begin_s, fault_end_s) of simulated time: every
  // ODOMETRY frame dropped, every `corrupt_every`-th HIL_SENSOR sent with one payload byte flipped.
  double fault_begin_s = -1, fault_end_s = -1;
  bool drop_odometry = false;
  int corrupt_every = 0;
};

// Instructions per control step (an exchange with a gyro sample) of one part.
struct InsnCount {
  std::string name;
  uint64_t n = 0;
  double mean = 0;
  uint64_t min = 0, max = 0;
};

struct HitlReport {
  uint64_t exchanges = 0, control_steps = 0;
  InsnCount step;                   // the whole step on the image: clock, publishes, modules, outputs
  std::vector<InsnCount> modules;   // estimator, commander, mc_control, setpoint_square, neural, logger, other
  double insn_per_gyro_period = 0;  // every exchange's instructions / control steps
  static constexpr uint32_t kInsnPerTick = 40;  // 25 MHz timer, -icount shift=0
  // The image's motor commands against the SITL board's, as fractions of maximum thrust.
  double max_thrust_diff = 0;
  uint64_t compared = 0;
  uint64_t publish_mismatches = 0, mode_mismatches = 0;  // steps where only one published / modes differ
  uint64_t frames_dropped = 0, frames_corrupted = 0;
  uint32_t image_crc_errors = 0;  // frames the image rejected
  size_t log_bytes = 0;
  uint64_t log_dropped = 0;  // messages the image's full log buffer refused
  double wall_s = 0;
  std::string console;        // the image's semihosting output
  std::string policy_switch;  // the image's STATUSTEXT for HitlOptions::policy ("" when none was uploaded)
  double policy_upload_wall_s = 0;
  InsnCount policy_switch_insn;  // the image's MAV_CMD_USER_1 runs (verify, switch, log), accepted or not
};

// What the image said to one policy upload (Hitl::upload_policy).
struct PolicyUploadResult {
  bool accepted = false;  // the image flies the file now
  int result = -1;  // MAV_CMD_USER_1's COMMAND_ACK result (0 accepted, 2 denied); -1: the FTP transfer was refused
  std::string ftp_error;  // the refused FTP request and its MAV_FTP_ERR ("" when the file got through)
  std::string text;       // the image's STATUSTEXTs meanwhile (the reason of a refusal), one a line
};

class Hitl final : public RemoteFirmware {
 public:
  // Attaches to `sitl` (its remote from now on). Nothing runs until start().
  Hitl(Sitl& sitl, HitlOptions options);
  ~Hitl() override;
  Hitl(const Hitl&) = delete;
  Hitl& operator=(const Hitl&) = delete;

  // Starts QEMU, waits for its connection, copies every parameter of the SITL board into the image.
  // Then uploads HitlOptions::policy (upload_policy) and fails unless the image accepted it.
  // Throws std::runtime_error naming the image or QEMU on failure.
  void start();
  // Uploads a policy file over the link as a ground station would (MAVLink FTP, modules/mavlink/ftp.h:
  // ResetSessions, CreateFile "/NAME", WriteFile chunks - the last one first, so that a file too big for
  // the image's slot is refused before the rest crosses the link - TerminateSession), then
  // MAV_CMD_USER_1 (31010): the image verifies the file and switches its neural mode to it. After
  // start(), before the flight (the switch is refused while the neural mode flies). A refusal is a
  // result, not an exception (those are for a broken link). `name` must end in .tflite.
  PolicyUploadResult upload_policy(const std::vector<uint8_t>& file, const std::string& name);
  // Ends the run (MAV_CMD_PREFLIGHT_REBOOT_SHUTDOWN): the image writes its log and counts, QEMU exits.
  HitlReport finish();

  void filter(StepInputs& in) override;
  void step(const StepInputs& in) override;
  bool take_motors(std::vector<float>* commands) override;
  int command(uint32_t command, float p1, float p2, float p7, uint64_t now_us) override;
  void set_log_file(const std::string& path) override { options_.log_file = path; }

 private:
  template <class M>
  void send(const M& m, bool corrupt = false);
  // Waits for a frame of type M (others are skipped); throws on timeout or QEMU's exit.
  template <class M>
  M receive(const char* waiting_for);
  void exchange(uint64_t time_us, const StepInputs* in);
  [[noreturn]] void fail(const std::string& why);
  // One FTP request and its answer (sequence numbers checked).
  mavlink::ftp::Packet ftp_request(uint8_t opcode, uint8_t session, uint32_t offset, const uint8_t* data, size_t size);
  bool in_fault_window() const;

  Sitl& sitl_;
  HitlOptions options_;
  std::string dir_, socket_path_, console_path_;
  int listen_fd_ = -1, fd_ = -1;
  pid_t qemu_ = -1;
  mavlink::Sender sender_{255, 190};  // a ground station's ids (MAV_COMP_ID_MISSIONPLANNER)
  mavlink::Parser parser_;
  std::vector<mavlink::Frame> inbox_;
  std::string statustext_;  // STATUSTEXTs received (receive() sets them aside), one a line
  uint16_t ftp_seq_ = 0;
  uint64_t last_time_us_ = 0;
  bool have_time_ = false;
  uint64_t sensors_sent_ = 0;
  std::vector<float> motors_;
  bool motors_new_ = false;
  uint32_t board_motors_seen_ = 0;
  HitlReport report_;
  double wall0_ = 0;
};

}  // namespace nnfc::sitl
