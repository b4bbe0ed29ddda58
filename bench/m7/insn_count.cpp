#include "insn_count.h"

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace nnfc::bench::m7 {
namespace {

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

bool starts_with(std::string_view s, std::string_view p) { return s.substr(0, p.size()) == p; }

// A file for QEMU's stderr (the firmware's semihosting text), removed with this object.
struct TempFile {
  std::string path;
  TempFile() {
    const char* dir = std::getenv("TMPDIR");
    std::string templ = std::string(dir && *dir ? dir : "/tmp") + "/nnfc_m7_console_XXXXXX";
    const int fd = mkstemp(templ.data());
    if (fd < 0) throw std::runtime_error("cannot create a temporary file in " + templ);
    close(fd);
    path = templ;
  }
  ~TempFile() { std::remove(path.c_str()); }
  std::string read() const {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream os;
    os << in.rdbuf();
    return os.str();
  }
};

std::string qemu_command(const std::string& elf, const CountOptions& o, bool count, const std::string& console) {
  std::string cmd = "timeout " + std::to_string(o.timeout_s) + " " + quote(o.qemu) +
                    " -M mps2-an500 -display none -serial null -monitor none -no-reboot"
                    " -semihosting-config enable=on,target=native";
  // One instruction per block, no chaining: every executed instruction passes the logging point.
  if (count) cmd += " -singlestep -d exec,nochain -D /dev/stdout";
  cmd += " -kernel " + quote(elf);
  if (!o.extra_args.empty()) cmd += " " + o.extra_args;
  cmd += " 2>" + quote(console);
  if (!count) cmd += " >/dev/null";
  return cmd;
}

int exit_status_of(int wait_status) {
  if (wait_status == -1) return -1;
  if (WIFEXITED(wait_status)) return WEXITSTATUS(wait_status);
  return 128 + (WIFSIGNALED(wait_status) ? WTERMSIG(wait_status) : 0);
}

void check_exists(const std::string& elf) {
  std::ifstream f(elf);
  if (!f) throw std::runtime_error(elf + ": cannot open the image");
}

}  // namespace

bool parse_trace_line(std::string_view line, uint32_t* pc) {
  if (!starts_with(line, "Trace ")) return false;
  // The fields in brackets: cs_base/pc/flags/cflags (hexadecimal).
  const size_t open = line.find('[');
  if (open == std::string_view::npos) return false;
  const size_t slash = line.find('/', open);
  if (slash == std::string_view::npos) return false;
  uint64_t v = 0;
  size_t i = slash + 1, digits = 0;
  for (; i < line.size(); ++i, ++digits) {
    const char c = line[i];
    int d;
    if (c >= '0' && c <= '9')
      d = c - '0';
    else if (c >= 'a' && c <= 'f')
      d = c - 'a' + 10;
    else if (c >= 'A' && c <= 'F')
      d = c - 'A' + 10;
    else
      break;
    v = v * 16 + static_cast<uint64_t>(d);
  }
  if (digits == 0 || digits > 16 || i >= line.size() || line[i] != '/') return false;
  *pc = static_cast<uint32_t>(v);
  return true;
}

ExecLogCounter::ExecLogCounter(uint32_t begin, uint32_t end) : begin_(begin & ~1u), end_(end & ~1u) {}

void ExecLogCounter::commit() {
  if (!pending_) return;
  pending_ = false;
  // Regions: total_ is the number of instructions before this one.
  if (end_ && pending_pc_ == end_ && in_region_) {
    regions_.push_back(total_ - region_start_);
    in_region_ = false;
  }
  if (begin_ && pending_pc_ == begin_ && !in_region_) {
    in_region_ = true;
    region_start_ = total_;
  }
  ++total_;
}

void ExecLogCounter::line(std::string_view l) {
  uint32_t pc;
  if (parse_trace_line(l, &pc)) {
    commit();
    pending_ = true;
    pending_pc_ = pc;
  } else if (starts_with(l, "Stopped execution of TB chain") || starts_with(l, "cpu_io_recompile: rewound")) {
    // The block logged last was entered but its instruction did not complete (an interrupt or exit
    // request came first, or, with -icount, an I/O access made QEMU rewind it): it runs again, logged again.
    if (pending_) ++not_run_;
    pending_ = false;
  }
}

void ExecLogCounter::feed(std::string_view chunk) {
  while (!chunk.empty()) {
    const size_t nl = chunk.find('\n');
    if (nl == std::string_view::npos) {
      partial_.append(chunk);
      return;
    }
    if (partial_.empty()) {
      line(chunk.substr(0, nl));
    } else {
      partial_.append(chunk.substr(0, nl));
      line(partial_);
      partial_.clear();
    }
    chunk.remove_prefix(nl + 1);
  }
}

void ExecLogCounter::finish() {
  if (!partial_.empty()) {
    line(partial_);
    partial_.clear();
  }
  commit();
}

uint32_t symbol_address(const std::string& nm, const std::string& elf, const std::string& name) {
  check_exists(elf);
  const std::string cmd = quote(nm) + " " + quote(elf) + " 2>/dev/null";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) throw std::runtime_error("cannot run " + nm);
  std::string out;
  std::array<char, 4096> buf;
  for (size_t n; (n = fread(buf.data(), 1, buf.size(), p)) > 0;) out.append(buf.data(), n);
  const int status = pclose(p);
  if (exit_status_of(status) != 0)
    throw std::runtime_error(nm + " " + elf + " failed: is binutils-arm-none-eabi installed?");
  std::istringstream lines(out);
  for (std::string l; std::getline(lines, l);) {
    std::istringstream f(l);
    std::string addr, type, sym;
    if (f >> addr >> type >> sym && sym == name) return static_cast<uint32_t>(std::stoul(addr, nullptr, 16)) & ~1u;
  }
  return 0;
}

CountResult count_instructions(const std::string& elf, const CountOptions& o) {
  const uint32_t begin = symbol_address(o.nm, elf, o.begin);
  const uint32_t end = symbol_address(o.nm, elf, o.end);
  TempFile console;
  const std::string cmd = qemu_command(elf, o, true, console.path);
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) throw std::runtime_error("cannot run " + o.qemu);
  ExecLogCounter counter(begin, end);
  std::array<char, 1 << 16> buf;
  for (size_t n; (n = fread(buf.data(), 1, buf.size(), p)) > 0;) counter.feed(std::string_view(buf.data(), n));
  counter.finish();
  CountResult r;
  r.exit_status = exit_status_of(pclose(p));
  r.console = console.read();
  r.total = counter.total();
  r.regions = counter.regions();
  if (r.exit_status == 127)
    throw std::runtime_error(o.qemu + ": not found (install qemu-system-arm: scripts/setup.sh)");
  return r;
}

CountResult run_image(const std::string& elf, const CountOptions& o) {
  check_exists(elf);
  TempFile console;
  CountResult r;
  r.exit_status = exit_status_of(std::system(qemu_command(elf, o, false, console.path).c_str()));
  r.console = console.read();
  if (r.exit_status == 127)
    throw std::runtime_error(o.qemu + ": not found (install qemu-system-arm: scripts/setup.sh)");
  return r;
}

}  // namespace nnfc::bench::m7
