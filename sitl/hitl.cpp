#include "sitl/hitl.h"

#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "core/thrust_curve.h"
#include "modules/mavlink/hil.h"
#include "modules/mavlink/policy_upload.h"

namespace nnfc::sitl {
namespace {
namespace mav = nnfc::mavlink;

double wall_now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

// "hitl: ticks NAME n=.. sum=.. min=.. max=.." -> instructions.
bool parse_ticks(const std::string& line, InsnCount* c) {
  char name[32];
  unsigned long long n, sum, mn, mx;
  if (std::sscanf(line.c_str(), "hitl: ticks %31s n=%llu sum=%llu min=%llu max=%llu", name, &n, &sum, &mn, &mx) != 5)
    return false;
  const uint64_t k = HitlReport::kInsnPerTick;
  c->name = name;
  c->n = n;
  c->mean = n ? double(sum) * k / double(n) : 0;
  c->min = mn * k;
  c->max = mx * k;
  return true;
}

uint64_t field(const std::string& text, const std::string& key) {
  const size_t at = text.find(key + "=");
  return at == std::string::npos ? 0 : std::strtoull(text.c_str() + at + key.size() + 1, nullptr, 10);
}
}  // namespace

Hitl::Hitl(Sitl& sitl, HitlOptions options) : sitl_(sitl), options_(std::move(options)) {
  motors_.assign(sitl_.applied_commands().size(), 0.f);
  sitl_.set_remote(this);
}

Hitl::~Hitl() {
  sitl_.set_remote(nullptr);
  if (fd_ >= 0) close(fd_);
  if (listen_fd_ >= 0) close(listen_fd_);
  if (qemu_ > 0) {
    kill(qemu_, SIGKILL);
    waitpid(qemu_, nullptr, 0);
  }
  if (!dir_.empty()) {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
}

void Hitl::fail(const std::string& why) {
  std::string msg = "hardware in the loop (" + options_.image + "): " + why;
  if (qemu_ > 0) {
    int status = 0;
    if (waitpid(qemu_, &status, WNOHANG) == qemu_) {
      qemu_ = -1;
      msg += WIFEXITED(status) ? "; QEMU exited with status " + std::to_string(WEXITSTATUS(status))
                               : std::string("; QEMU was killed");
    }
  }
  if (!console_path_.empty()) {
    std::string c = read_text(console_path_);
    if (c.size() > 2000) c = "..." + c.substr(c.size() - 2000);
    if (!c.empty()) msg += "; the image's console: " + c;
  }
  throw std::runtime_error(msg);
}

void Hitl::start() {
  if (!std::filesystem::is_regular_file(options_.image))
    throw std::runtime_error(options_.image +
                             ": no HITL image (build it: cmake --preset m7 && "
                             "cmake --build --preset m7 --target nnfc_m7_hitl)");
  const char* tmp = std::getenv("TMPDIR");
  std::string templ = std::string(tmp && *tmp ? tmp : "/tmp") + "/nnfc_hitl_XXXXXX";
  if (!mkdtemp(templ.data())) throw std::runtime_error("cannot create a temporary folder " + templ);
  dir_ = templ;
  socket_path_ = dir_ + "/uart.sock";
  console_path_ = dir_ + "/console.txt";
  listen_fd_ = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  if (socket_path_.size() >= sizeof addr.sun_path) throw std::runtime_error(socket_path_ + ": socket path too long");
  std::strcpy(addr.sun_path, socket_path_.c_str());
  if (listen_fd_ < 0 || bind(listen_fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 ||
      listen(listen_fd_, 1) != 0)
    throw std::runtime_error(socket_path_ + ": cannot listen: " + std::strerror(errno));

  std::vector<std::string> args = {options_.qemu,
                                   "-M",
                                   "mps2-an500",
                                   "-display",
                                   "none",
                                   "-monitor",
                                   "none",
                                   "-no-reboot",
                                   "-semihosting-config",
                                   "enable=on,target=native",
                                   "-icount",
                                   "shift=0",
                                   "-chardev",
                                   "socket,id=hil,path=" + socket_path_,
                                   "-serial",
                                   "chardev:hil",
                                   "-kernel",
                                   options_.image};
  if (!options_.log_file.empty()) {
    // The image takes the last word of its command line: an absolute path without spaces.
    const std::string log = std::filesystem::absolute(options_.log_file).string();
    if (log.find(' ') != std::string::npos)
      throw std::runtime_error(log + ": the HITL image's log path may not hold spaces");
    args.insert(args.end(), {"-append", log});
  }
  qemu_ = fork();
  if (qemu_ < 0) throw std::runtime_error("cannot fork for " + options_.qemu);
  if (qemu_ == 0) {
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    std::FILE* in = std::freopen("/dev/null", "r", stdin);
    std::FILE* out = std::freopen("/dev/null", "w", stdout);
    std::FILE* err = std::freopen(console_path_.c_str(), "w", stderr);
    if (in && out && err) execvp(argv[0], argv.data());
    _exit(127);
  }
  wall0_ = wall_now();
  const double deadline = wall0_ + options_.reply_timeout_s;
  while (fd_ < 0) {
    pollfd p{listen_fd_, POLLIN, 0};
    if (poll(&p, 1, 100) == 1) fd_ = accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC);
    int status;
    if (fd_ < 0 && waitpid(qemu_, &status, WNOHANG) == qemu_) {
      qemu_ = -1;
      fail(options_.qemu + " did not start (status " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) +
           ")");
    }
    if (fd_ < 0 && wall_now() > deadline) fail("QEMU did not connect to " + socket_path_);
  }
  // The SITL board's parameters (robot, parameter and mission files, --param) into the image.
  core::Params& params = sitl_.params();
  std::string refused;
  for (int i = 0; i < params.count(); ++i) {
    mav::msg::ParamSet s;
    const char* name = params.def(i).name;
    for (size_t k = 0; k < sizeof s.param_id && name[k]; ++k) s.param_id[k] = name[k];  // 16 chars, no NUL needed
    s.param_value = params.get(i);
    s.target_system = 1, s.target_component = 1;
    s.param_type = 9;  // MAV_PARAM_TYPE_REAL32: nnfc's store holds floats
    send(s);
    const auto v = receive<mav::msg::ParamValue>("PARAM_VALUE");
    if (v.param_index == 0xFFFF && !params.is_default(i)) refused += std::string(refused.empty() ? "" : ", ") + name;
  }
  if (!refused.empty()) fail("the image has no parameter " + refused + " (set away from its default here)");
  if (!options_.policy.empty()) {
    std::ifstream in(options_.policy, std::ios::binary);
    if (!in) throw std::runtime_error(options_.policy + ": cannot read the policy to upload");
    const std::vector<uint8_t> file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    // The image takes "/NAME.tflite" (NAME without '/', shorter than FTP's name limit).
    std::string name = std::filesystem::path(options_.policy).filename().string();
    const std::string ext = ".tflite";
    if (name.size() <= ext.size() || name.size() >= mav::ftp::kMaxName ||
        name.compare(name.size() - ext.size(), ext.size(), ext) != 0)
      name = "policy.tflite";
    const double t0 = wall_now();
    const PolicyUploadResult r = upload_policy(file, name);
    report_.policy_upload_wall_s = wall_now() - t0;
    if (!r.accepted)
      fail(options_.policy + ": the image refused the policy (" + (r.ftp_error.empty() ? "" : r.ftp_error + "; ") +
           (r.text.empty() ? "no reason given" : r.text) + "); it would fly its compiled-in one");
    report_.policy_switch = r.text;
  }
}

mav::ftp::Packet Hitl::ftp_request(uint8_t opcode, uint8_t session, uint32_t offset, const uint8_t* data, size_t size) {
  mav::ftp::Packet q;
  q.seq = ftp_seq_++;
  q.session = session;
  q.opcode = opcode;
  q.offset = offset;
  q.size = static_cast<uint8_t>(std::min(size, mav::ftp::kMaxData));
  if (data) std::memcpy(q.data, data, q.size);
  mav::msg::FileTransferProtocol m;
  m.target_network = 0, m.target_system = 1, m.target_component = 1;
  q.encode(m.payload);
  send(m);
  const auto r = receive<mav::msg::FileTransferProtocol>("FILE_TRANSFER_PROTOCOL");
  const mav::ftp::Packet a = mav::ftp::Packet::decode(r.payload);
  if (a.seq != static_cast<uint16_t>(q.seq + 1) || a.req_opcode != opcode)
    fail("FTP answer seq " + std::to_string(a.seq) + " to opcode " + std::to_string(a.req_opcode) +
         " for request seq " + std::to_string(q.seq) + " opcode " + std::to_string(opcode));
  return a;
}

PolicyUploadResult Hitl::upload_policy(const std::vector<uint8_t>& file, const std::string& name) {
  PolicyUploadResult res;
  statustext_.clear();
  auto nak = [&](const char* what, const mav::ftp::Packet& a) {
    res.ftp_error = std::string("FTP ") + what + ": NAK error " + std::to_string(a.size ? a.data[0] : 0);
    if (a.size >= 2 && a.data[0] == mav::ftp::kErrFailErrno) res.ftp_error += " errno " + std::to_string(a.data[1]);
  };
  ftp_request(mav::ftp::kOpResetSessions, 0, 0, nullptr, 0);
  const std::string path = "/" + name;
  const auto created =
      ftp_request(mav::ftp::kOpCreateFile, 0, 0, reinterpret_cast<const uint8_t*>(path.data()), path.size());
  if (created.opcode != mav::ftp::kOpAck) {
    nak("CreateFile", created);
  } else {
    const uint8_t session = created.session;
    const size_t chunk = mav::ftp::kMaxData;
    const size_t chunks = (file.size() + chunk - 1) / chunk;
    for (size_t n = 0; n < chunks && res.ftp_error.empty(); ++n) {
      const size_t k = n == 0 ? chunks - 1 : n - 1;  // the last chunk first (a file too big fails at once)
      const size_t off = k * chunk;
      const auto a = ftp_request(mav::ftp::kOpWriteFile, session, static_cast<uint32_t>(off), file.data() + off,
                                 std::min(chunk, file.size() - off));
      if (a.opcode != mav::ftp::kOpAck) nak("WriteFile", a);
    }
    const auto t = ftp_request(mav::ftp::kOpTerminateSession, session, 0, nullptr, 0);
    if (res.ftp_error.empty() && t.opcode != mav::ftp::kOpAck) nak("TerminateSession", t);
  }
  if (res.ftp_error.empty()) {
    mav::msg::CommandLong c;
    c.command = mav::kCmdSwitchPolicy;
    c.target_system = 1, c.target_component = 1;
    send(c);
    const auto a = receive<mav::msg::CommandAck>("COMMAND_ACK (policy switch)");
    if (a.command != mav::kCmdSwitchPolicy)
      fail("COMMAND_ACK for command " + std::to_string(a.command) + " answered the policy switch");
    res.result = a.result;
    res.accepted = a.result == mav::kMavResultAccepted;
  }
  res.text = statustext_;
  if (!res.text.empty() && res.text.back() == '\n') res.text.pop_back();
  return res;
}

template <class M>
void Hitl::send(const M& m, bool corrupt) {
  uint8_t buf[mav::kMaxFrameLength];
  const size_t n = sender_.send(m, buf, sizeof buf);
  if (corrupt) buf[mav::kHeaderLength + 2] ^= 0x5A;  // a payload byte: the CRC no longer matches
  size_t off = 0;
  while (off < n) {
    const ssize_t w = ::send(fd_, buf + off, n - off, MSG_NOSIGNAL);
    if (w <= 0) fail(std::string("cannot write to the image's UART: ") + std::strerror(errno));
    off += static_cast<size_t>(w);
  }
}

template <class M>
M Hitl::receive(const char* waiting_for) {
  const double deadline = wall_now() + options_.reply_timeout_s;
  for (;;) {
    if (!inbox_.empty()) {
      const mav::Frame f = inbox_.front();
      inbox_.erase(inbox_.begin());
      if (f.is<M>()) return f.as<M>();
      if (f.is<mav::msg::Statustext>()) {  // set aside (the reasons of policy uploads' refusals)
        const auto t = f.as<mav::msg::Statustext>();
        if (t.chunk_seq == 0 && !statustext_.empty() && statustext_.back() != '\n') statustext_ += '\n';
        const size_t n = strnlen(t.text, sizeof t.text);
        statustext_.append(t.text, n);
        if (n < sizeof t.text || t.id == 0) statustext_ += '\n';  // the message's last chunk
        continue;
      }
      fail("message " + std::to_string(f.msgid) + " while waiting for " + waiting_for +
           " (the image answered a frame it should have dropped?)");
    }
    const double left = deadline - wall_now();
    if (left <= 0)
      fail("no " + std::string(waiting_for) + " within " + std::to_string(int(options_.reply_timeout_s)) +
           " s (wall clock): the image stopped answering");
    pollfd p{fd_, POLLIN, 0};
    if (poll(&p, 1, static_cast<int>(std::min(left, 0.2) * 1000) + 1) != 1) {
      int status;
      if (qemu_ > 0 && waitpid(qemu_, &status, WNOHANG) == qemu_) {
        qemu_ = -1;
        fail(std::string("QEMU exited while waiting for ") + waiting_for + " (status " +
             std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")");
      }
      continue;
    }
    uint8_t buf[4096];
    const ssize_t r = recv(fd_, buf, sizeof buf, 0);
    if (r <= 0) fail(std::string("the image's UART closed while waiting for ") + waiting_for);
    for (ssize_t k = 0; k < r; ++k) parser_.push(buf[k], [&](const mav::Frame& f) { inbox_.push_back(f); });
  }
}

bool Hitl::in_fault_window() const {
  const double t = sitl_.time();
  return options_.fault_begin_s >= 0 && t >= options_.fault_begin_s && t < options_.fault_end_s;
}

void Hitl::filter(StepInputs& in) {
  if (!in_fault_window() || (!in.imu && !in.odometry)) return;
  if (options_.drop_odometry && in.odometry) {
    in.odometry = false;
    ++report_.frames_dropped;
  }
  if (options_.corrupt_every > 0 && in.imu && ++sensors_sent_ % options_.corrupt_every == 0) {
    // The step's HIL_SENSOR arrives corrupted: the image drops it (and the pose waiting for it), so
    // the SITL board gets neither.
    mav::msg::HilSensor s;
    s.time_usec = in.now_us;
    s.fields_updated = mav::kHilFieldsAccel | mav::kHilFieldsGyro;
    s.xgyro = in.gyro.x;
    if (in.odometry) ++report_.frames_dropped;
    send(s, true);
    ++report_.frames_corrupted;
    in.imu = in.odometry = false;
  }
}

void Hitl::exchange(uint64_t time_us, const StepInputs* in) {
  if (in && in->odometry) {
    const auto& o = in->odometry_msg;
    mav::msg::Odometry m;
    m.time_usec = o.timestamp_sample;
    m.x = o.position[0], m.y = o.position[1], m.z = o.position[2];
    m.vx = o.velocity[0], m.vy = o.velocity[1], m.vz = o.velocity[2];
    for (int k = 0; k < 4; ++k) m.q[k] = o.q[k];
    m.rollspeed = m.pitchspeed = m.yawspeed = NAN;
    m.pose_covariance[0] = m.velocity_covariance[0] = NAN;  // unknown
    m.frame_id = 1;                                         // MAV_FRAME_LOCAL_NED
    m.child_frame_id = 12;                                  // MAV_FRAME_BODY_FRD
    send(m);
  }
  mav::msg::HilSensor s;
  s.time_usec = time_us;
  if (in && in->imu) {
    s.fields_updated = mav::kHilFieldsAccel | mav::kHilFieldsGyro;
    s.xacc = in->accel.x, s.yacc = in->accel.y, s.zacc = in->accel.z;
    s.xgyro = in->gyro.x, s.ygyro = in->gyro.y, s.zgyro = in->gyro.z;
  }
  send(s);
  const auto a = receive<mav::msg::HilActuatorControls>("HIL_ACTUATOR_CONTROLS");
  if (a.time_usec != time_us)
    fail("HIL_ACTUATOR_CONTROLS for t=" + std::to_string(a.time_usec) +
         " us answered the step at t=" + std::to_string(time_us) + " us");
  ++report_.exchanges;
  if (in && in->imu) ++report_.control_steps;
  last_time_us_ = time_us;
  have_time_ = true;
  const bool published = (a.flags & mav::kHilFlagMotorsPublished) != 0;
  if (published) {
    for (size_t j = 0; j < motors_.size() && j < 16; ++j) motors_[j] = a.controls[j];
    motors_new_ = true;
  }
  // The SITL board beside it, on the same inputs.
  const auto& board = sitl_.topics().actuator_motors;
  const bool board_published = board.generation() != board_motors_seen_;
  board_motors_seen_ = board.generation();
  if (published != board_published) {
    ++report_.publish_mismatches;
  } else if (published) {
    const int fac = sitl_.params().find("THR_MDL_FAC");
    const float f = fac >= 0 ? sitl_.params().get(fac) : 1.f;
    for (size_t j = 0; j < motors_.size(); ++j) {
      auto thrust = [f](float c) {
        return core::command_to_thrust_fraction(std::isfinite(c) ? std::clamp(c, 0.f, 1.f) : 0.f, f);
      };
      report_.max_thrust_diff =
          std::max(report_.max_thrust_diff, double(std::fabs(thrust(motors_[j]) - thrust(board.latest().control[j]))));
    }
    ++report_.compared;
  }
  const auto& st = sitl_.topics().vehicle_status.latest();
  const bool armed = (a.mode & mav::kMavModeFlagSafetyArmed) != 0;
  const int nav = static_cast<int>((a.flags >> mav::kHilNavStateShift) & 0xFF);
  if (nav != st.nav_state || armed != (st.arming_state == msg::vehicle_status_s::kArmingStateArmed))
    ++report_.mode_mismatches;
}

void Hitl::step(const StepInputs& in) {
  if (in.imu || in.odometry) exchange(in.now_us, &in);
}

bool Hitl::take_motors(std::vector<float>* commands) {
  if (!motors_new_) return false;
  *commands = motors_;
  motors_new_ = false;
  return true;
}

int Hitl::command(uint32_t command, float p1, float p2, float p7, uint64_t now_us) {
  // The image's clock to the board's first (a step without a sample: nothing runs).
  if (!have_time_ || last_time_us_ != now_us) exchange(now_us, nullptr);
  mav::msg::CommandLong c;
  c.command = static_cast<uint16_t>(command);
  c.param1 = p1, c.param2 = p2, c.param7 = p7;
  c.param3 = c.param4 = c.param5 = c.param6 = NAN;
  c.target_system = 1, c.target_component = 1;
  send(c);
  const auto a = receive<mav::msg::CommandAck>("COMMAND_ACK");
  if (a.command != command)
    fail("COMMAND_ACK for command " + std::to_string(a.command) + " answered " + std::to_string(command));
  return a.result;
}

HitlReport Hitl::finish() {
  mav::msg::CommandLong c;
  c.command = mav::kMavCmdRebootShutdown;
  c.param1 = 2;  // shut down
  c.target_system = 1, c.target_component = 1;
  send(c);
  receive<mav::msg::CommandAck>("COMMAND_ACK (shutdown)");
  const double deadline = wall_now() + options_.reply_timeout_s;
  int status = 0;
  while (waitpid(qemu_, &status, WNOHANG) != qemu_) {
    if (wall_now() > deadline) fail("QEMU did not exit after the shutdown command");
    usleep(10000);
  }
  qemu_ = -1;
  report_.console = read_text(console_path_);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    fail("the image ended with status " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1));
  std::istringstream lines(report_.console);
  std::string line;
  while (std::getline(lines, line)) {
    InsnCount ic;
    if (!parse_ticks(line, &ic)) continue;
    if (ic.name == "step")
      report_.step = ic;
    else if (ic.name == "policy_switch")
      report_.policy_switch_insn = ic;
    else
      report_.modules.push_back(ic);
  }
  if (report_.step.n == 0 && report_.control_steps > 0) fail("the image reported no counts");
  const uint64_t all = field(report_.console, "all_ticks") * HitlReport::kInsnPerTick;
  report_.insn_per_gyro_period = report_.step.n ? double(all) / double(report_.step.n) : 0;
  report_.image_crc_errors = static_cast<uint32_t>(field(report_.console, "crc_errors"));
  report_.log_bytes = field(report_.console, "log_bytes");
  report_.log_dropped = field(report_.console, "log_dropped");
  report_.wall_s = wall_now() - wall0_;
  return report_;
}

}  // namespace nnfc::sitl
