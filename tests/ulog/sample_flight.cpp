#include "sample_flight.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>

#include "boards/sitl/sitl_board.h"
#include "modules/logger/logger.h"
#include "modules/logger/ulog_writer.h"
#include "msg/topics.h"

namespace nnfc::test {

namespace {

struct VectorSink final : logger::ByteSink {
  std::vector<uint8_t>& out;
  explicit VectorSink(std::vector<uint8_t>& o) : out(o) {}
  bool write(const uint8_t* d, size_t n) override {
    out.insert(out.end(), d, d + n);
    return true;
  }
};

void check(logger::WriteStatus s, const char* what) {
  if (s != logger::WriteStatus::Ok) throw std::runtime_error(std::string("sample flight: writer refused ") + what);
}

template <class T>
std::vector<uint8_t> bytes_of(const T& v) {
  std::vector<uint8_t> b(sizeof(T));
  std::memcpy(b.data(), &v, sizeof(T));
  return b;
}

void append_escaped(std::string& out, const std::string& s) {
  out += '"';
  for (unsigned char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += static_cast<char>(c);
    } else if (c < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out += static_cast<char>(c);
    }
  }
  out += '"';
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace

double field_value(const core::Field& fd, const uint8_t* msg, uint32_t index) {
  const uint8_t* p = msg + fd.offset + index * core::field_type_size(fd.type);
  auto ld = [p](auto v) {
    std::memcpy(&v, p, sizeof v);
    return static_cast<double>(v);
  };
  using core::FieldType;
  switch (fd.type) {
    case FieldType::Int8:
      return ld(int8_t{});
    case FieldType::UInt8:
      return ld(uint8_t{});
    case FieldType::Int16:
      return ld(int16_t{});
    case FieldType::UInt16:
      return ld(uint16_t{});
    case FieldType::Int32:
      return ld(int32_t{});
    case FieldType::UInt32:
      return ld(uint32_t{});
    case FieldType::Int64:
      return ld(int64_t{});
    case FieldType::UInt64:
      return ld(uint64_t{});
    case FieldType::Float:
      return ld(float{});
    case FieldType::Double:
      return ld(double{});
    case FieldType::Bool:
      return *p != 0 ? 1.0 : 0.0;
    case FieldType::Char:
      return *p;
  }
  return 0;
}

SampleFlight write_sample_flight(double seconds) {
  SampleFlight f;
  f.start_us = 1'000'000;
  VectorSink sink(f.bytes);
  logger::UlogWriter w(sink);
  check(w.header(f.start_us), "header");

  const core::MessageFormat* formats[] = {&core::format_of<msg::vehicle_angular_velocity_s>(),
                                          &core::format_of<msg::vehicle_attitude_s>(),
                                          &core::format_of<msg::vehicle_local_position_s>(),
                                          &core::format_of<msg::trajectory_setpoint_s>(),
                                          &core::format_of<msg::actuator_motors_s>(),
                                          &core::format_of<msg::vehicle_status_s>(),
                                          &core::format_of<msg::neural_control_s>()};
  for (const auto* fmt : formats) check(w.format(*fmt), fmt->name);

  f.info_strings = {{"sys_name", "nnfc"}, {"ver_hw", "SITL"}, {"sys_toolchain", "GNU GCC"}};
  for (const auto& [k, v] : f.info_strings) check(w.info(k.c_str(), v.c_str()), "info");
  check(w.info("ver_sw_release", static_cast<uint32_t>(0x01020304)), "info uint32");
  f.multi_pieces = {"nnfc sitl boot", "policy: px4_x500_e2e_15088.tflite verified"};
  for (size_t i = 0; i < f.multi_pieces.size(); ++i)
    check(w.info_multi("boot_console_output", f.multi_pieces[i].c_str(), i > 0), "info_multi");
  f.float_params = {{"MPC_XY_P", 0.95f}, {"MPC_Z_P", 1.0f}, {"NN_MAX_ATT", 0.7853982f}, {"NN_POS_ERR", 2.5f}};
  f.int_params = {{"NN_ENABLE", 0}, {"COM_ARM_CHK", 7}, {"NN_STALE_US", -1}};
  for (const auto& [k, v] : f.float_params) check(w.parameter(k.c_str(), v), "param float");
  for (const auto& [k, v] : f.int_params) check(w.parameter(k.c_str(), v), "param int");

  // Subscriptions: msg ids in the order above; a second actuator_motors instance (multi id 1) last.
  for (uint16_t i = 0; i < 7; ++i) {
    check(w.add_logged(*formats[i], i, 0), "add_logged");
    f.topics.push_back({formats[i], 0, i, {}});
  }
  check(w.add_logged(*formats[4], 7, 1), "add_logged multi");
  f.topics.push_back({formats[4], 1, 7, {}});

  auto log_data = [&](size_t topic, const auto& value) {
    check(w.data(f.topics[topic].msg_id, &value), "data");
    f.topics[topic].messages.push_back(bytes_of(value));
  };
  auto log_string = [&](logger::LogLevel lvl, uint64_t t, const char* text) {
    check(w.logged_string(lvl, t, text), "logged_string");
    f.strings.push_back({static_cast<uint8_t>(static_cast<uint8_t>(lvl) - '0'), t, text});
  };

  const uint64_t dt = 2500;  // 400 Hz control loop
  const uint64_t steps = static_cast<uint64_t>(seconds * 1e6) / dt;
  const uint64_t neural_on = steps / 3, neural_off = 2 * steps / 3;
  bool param_changed = false, dropout_done = false;
  for (uint64_t k = 0; k < steps; ++k) {
    const uint64_t t = f.start_us + 10'000 + k * dt;
    const double s = static_cast<double>(t - f.start_us) * 1e-6;
    const bool neural = k >= neural_on && k < neural_off;

    msg::vehicle_angular_velocity_s av{};
    av.timestamp = t;
    av.timestamp_sample = t - 120;
    for (int i = 0; i < 3; ++i) {
      av.xyz[i] = static_cast<float>(0.1 * std::sin(3.0 * s + i));
      av.xyz_derivative[i] = static_cast<float>(0.3 * std::cos(3.0 * s + i));
    }
    log_data(0, av);
    if (k % 2 == 0) {  // 200 Hz
      msg::vehicle_attitude_s att{};
      att.timestamp = t;
      att.timestamp_sample = t - 200;
      const double yaw = 0.2 * std::sin(0.5 * s);
      att.q[0] = static_cast<float>(std::cos(yaw / 2));
      att.q[3] = static_cast<float>(std::sin(yaw / 2));
      log_data(1, att);
    }
    if (k % 4 == 0) {  // 100 Hz
      msg::vehicle_local_position_s lp{};
      lp.timestamp = t;
      lp.timestamp_sample = t - 500;
      lp.x = static_cast<float>(0.7 * std::sin(0.4 * s));
      lp.y = static_cast<float>(0.7 * std::cos(0.4 * s));
      lp.z = static_cast<float>(-1.0 + 0.05 * std::sin(2.0 * s));
      lp.vx = static_cast<float>(0.28 * std::cos(0.4 * s));
      lp.vy = static_cast<float>(-0.28 * std::sin(0.4 * s));
      lp.vz = static_cast<float>(0.1 * std::cos(2.0 * s));
      lp.heading = static_cast<float>(0.2 * std::sin(0.5 * s));
      lp.xy_valid = lp.z_valid = lp.v_xy_valid = true;
      lp.v_z_valid = k % 8 == 0;
      log_data(2, lp);
    }
    if (k % 40 == 0) {  // 10 Hz
      msg::trajectory_setpoint_s sp{};
      sp.timestamp = t;
      const int corner = static_cast<int>(s / (seconds / 6.0));
      sp.position[0] = corner % 2 == 0 ? 0.7f : -0.7f;
      sp.position[1] = corner % 3 == 0 ? 0.7f : -0.7f;
      sp.position[2] = -1.0f;
      sp.velocity[0] = sp.velocity[1] = sp.velocity[2] = NAN;  // PX4's "not set"
      sp.yaw = 0;
      sp.yawspeed = NAN;
      log_data(3, sp);
    }
    msg::actuator_motors_s am{};
    am.timestamp = t;
    am.timestamp_sample = t - 120;
    for (int m = 0; m < 4; ++m) am.control[m] = static_cast<float>(0.45 + 0.05 * std::sin(5.0 * s + m));
    am.reversible_flags = 0;
    log_data(4, am);
    if (k % 80 == 0 || k == neural_on || k == neural_off) {  // 5 Hz and on each mode change
      msg::vehicle_status_s st{};
      st.timestamp = t;
      st.armed_time = f.start_us;
      st.arming_state = msg::vehicle_status_s::kArmingStateArmed;
      st.nav_state = neural ? 23 : 2;
      st.nav_state_timestamp = neural ? f.start_us + 10'000 + neural_on * dt : f.start_us;
      std::strncpy(st.nav_state_name, neural ? "neural" : "position", sizeof st.nav_state_name);
      st.pre_flight_checks_pass = true;
      log_data(5, st);
    }
    if (neural) {
      msg::neural_control_s nc{};
      nc.timestamp = t;
      for (int i = 0; i < 15; ++i)
        nc.observation[i] = static_cast<float>(0.01 * i + 0.001 * static_cast<double>(k % 100));
      for (int i = 0; i < 4; ++i) nc.network_output[i] = static_cast<float>(-0.1 + 0.05 * i);
      nc.controller_time = 130 + static_cast<int32_t>(k % 9);
      nc.inference_time = 90 + static_cast<int32_t>(k % 5);
      log_data(6, nc);
    }
    if (k % 8 == 0) {  // the second motor group at 50 Hz
      am.control[0] = 0.25f;
      log_data(7, am);
    }
    if (k == neural_on) log_string(logger::LogLevel::Info, t, "[commander] neural mode on");
    if (k == neural_off) log_string(logger::LogLevel::Warning, t, "[commander] failsafe: position error 2.6 m > 2.5 m");
    if (k == neural_on && !param_changed) {
      check(w.parameter(f.changed_param.c_str(), f.changed_value), "parameter change");
      param_changed = true;
    }
    if (k % 400 == 0) check(w.sync(), "sync");
    if (k == steps / 2 && !dropout_done) {
      check(w.dropout(15), "dropout");
      f.dropouts_ms.push_back(15);
      dropout_done = true;
    }
  }
  log_string(logger::LogLevel::Notice, f.start_us + 10'000 + steps * dt, "[logger] stop");
  return f;
}

SampleFlight run_logger_module(double seconds) {
  static constexpr core::ParamDef kParams[] = {
      {"MPC_XY_P", core::ParamType::Float, 0.95f, 0.f, 2.f, "1/s", "position gain"},
      {"NN_MAX_ATT", core::ParamType::Float, 0.7853982f, 0.f, 3.2f, "rad", "failsafe attitude"},
      {"NN_ENABLE", core::ParamType::Int32, 0.f, 0.f, 1.f, "", "neural mode allowed"},
  };
  using Board = boards::BareBoard;
  auto b = std::make_unique<Board>();
  if (b->params.add(kParams) != core::ParamResult::Ok) throw std::runtime_error("sample flight: params");
  SampleFlight f;
  f.start_us = 2'000'000;
  f.has_ver_sw_release = false;
  f.info_strings = {{"sys_name", "nnfc"}, {"ver_hw", "sitl"}};
  f.float_params = {{"MPC_XY_P", 0.95f}, {"NN_MAX_ATT", 0.7853982f}};
  f.int_params = {{"NN_ENABLE", 0}};
  b->clock.set_us(f.start_us);
  VectorSink sink(f.bytes);
  logger::Logger lg(b->ctx, sink, "sitl");
  if (!lg.init()) throw std::runtime_error(lg.error());
  uint16_t id = 0;
  for (const auto& t : logger::kDefaultTopics) f.topics.push_back({&b->topics.find(t.name)->format(), 0, id++, {}});
  auto pub = [&](auto& topic, const auto& v) {
    topic.publish(v);
    for (auto& lt : f.topics)
      if (lt.format == &topic.format()) lt.messages.push_back(bytes_of(v));
  };
  const uint64_t dt = 1538;  // 650 Hz, the paper's rate
  const uint64_t steps = static_cast<uint64_t>(seconds * 1e6) / dt;
  for (uint64_t k = 0; k < steps; ++k) {
    b->clock.advance_us(dt);
    const uint64_t t = b->clock.now_us();
    const double s = static_cast<double>(t - f.start_us) * 1e-6;
    const bool neural = k >= steps / 3 && k < 2 * steps / 3;
    msg::vehicle_angular_velocity_s av{};
    av.timestamp = t;
    av.xyz[0] = static_cast<float>(std::sin(s));
    pub(b->topics.vehicle_angular_velocity, av);
    if (k % 2 == 0) {
      msg::vehicle_attitude_s a{};
      a.timestamp = t;
      a.q[0] = static_cast<float>(std::cos(0.1 * s));
      a.q[3] = static_cast<float>(std::sin(0.1 * s));
      pub(b->topics.vehicle_attitude, a);
    }
    if (k % 6 == 0) {
      msg::vehicle_local_position_s p{};
      p.timestamp = t;
      p.x = static_cast<float>(0.5 * s);
      p.z = -1.0f;
      p.xy_valid = p.z_valid = true;
      pub(b->topics.vehicle_local_position, p);
    }
    if (k % 65 == 0) {
      msg::trajectory_setpoint_s sp{};
      sp.timestamp = t;
      sp.position[0] = 0.7f;
      sp.position[2] = -1.0f;
      sp.yawspeed = NAN;
      pub(b->topics.trajectory_setpoint, sp);
    }
    if (k == 0 || k == steps / 3 || k == 2 * steps / 3) {
      msg::vehicle_status_s st{};
      st.timestamp = t;
      st.arming_state = msg::vehicle_status_s::kArmingStateArmed;
      st.nav_state = neural ? 4 : 0;
      st.failsafe = k == 2 * steps / 3;
      std::strncpy(st.nav_state_name, neural ? "neural" : "position", sizeof st.nav_state_name - 1);
      if (st.failsafe) std::strncpy(st.failsafe_reason, "stale attitude", sizeof st.failsafe_reason - 1);
      pub(b->topics.vehicle_status, st);
      std::string text = std::string("[commander] mode: ") + st.nav_state_name;
      if (st.failsafe) text += " (failsafe: stale attitude)";
      f.strings.push_back({static_cast<uint8_t>(st.failsafe ? 4 : 6), t, text});
    }
    if (neural) {
      msg::neural_control_s nc{};
      nc.timestamp = t;
      nc.observation[0] = static_cast<float>(k);
      nc.inference_time = 93;
      nc.controller_time = 137;
      pub(b->topics.neural_control, nc);
    }
    if (k == steps / 2) {
      if (b->params.set("NN_ENABLE", 1.f) != core::ParamResult::Ok)
        throw std::runtime_error("sample flight: param set");
    }
    msg::actuator_motors_s m{};
    m.timestamp = t;
    for (int i = 0; i < 4; ++i) m.control[i] = static_cast<float>(0.5 + 0.01 * i);
    pub(b->topics.actuator_motors, m);
    b->queue.run_pending();
  }
  if (lg.lost() != 0 || lg.dropped() != 0) throw std::runtime_error("sample flight: the logger lost messages");
  return f;
}

std::string expectation_json(const SampleFlight& f, const std::string& ulg_path, size_t stride) {
  std::string j = "{\n\"file\": ";
  append_escaped(j, ulg_path);
  j += ",\n\"version\": 1,\n\"timestamp\": \"";
  j += std::to_string(f.start_us);
  j += "\",\n\"info\": {";
  bool first = true;
  for (const auto& [k, v] : f.info_strings) {
    j += first ? "" : ", ";
    first = false;
    append_escaped(j, k);
    j += ": ";
    append_escaped(j, v);
  }
  if (f.has_ver_sw_release) {
    j += ", \"ver_sw_release\": ";
    j += std::to_string(0x01020304);
  }
  j += "},\n\"info_multi\": {\"boot_console_output\": [";
  for (size_t i = 0; i < f.multi_pieces.size(); ++i) {
    j += i ? ", " : "";
    append_escaped(j, f.multi_pieces[i]);
  }
  j += "]},\n\"parameters\": {";
  first = true;
  for (const auto& [k, v] : f.float_params) {
    j += first ? "" : ", ";
    first = false;
    append_escaped(j, k);
    j += ": ";
    j += num(v);
  }
  for (const auto& [k, v] : f.int_params) {
    j += ", ";
    append_escaped(j, k);
    j += ": ";
    j += std::to_string(v);
  }
  j += "},\n\"parameter_changes\": ";
  j += std::to_string(f.parameter_changes);
  j += ",\n\"logs\": [";
  for (size_t i = 0; i < f.strings.size(); ++i) {
    j += i ? ",\n  " : "\n  ";
    j += "{\"level\": ";
    j += std::to_string(f.strings[i].level);
    j += ", \"timestamp\": \"";
    j += std::to_string(f.strings[i].timestamp);
    j += "\", \"text\": ";
    append_escaped(j, f.strings[i].text);
    j += "}";
  }
  j += "],\n\"dropouts\": [";
  for (size_t i = 0; i < f.dropouts_ms.size(); ++i) {
    if (i) j += ", ";
    j += std::to_string(f.dropouts_ms[i]);
  }
  j += "],\n\"topics\": [";
  for (size_t ti = 0; ti < f.topics.size(); ++ti) {
    const LoggedTopic& t = f.topics[ti];
    j += ti ? ",\n" : "\n";
    j += "{\"name\": ";
    append_escaped(j, t.format->name);
    j += ", \"multi_id\": ";
    j += std::to_string(t.multi_id);
    j += ", \"msg_id\": ";
    j += std::to_string(t.msg_id);
    j += ", \"count\": ";
    j += std::to_string(t.messages.size());
    j += ", \"fields\": [";
    for (uint16_t fi = 0; fi < t.format->field_count; ++fi) {
      j += fi ? ", " : "";
      append_escaped(j, t.format->fields[fi].name);
    }
    j += "], \"samples\": [";
    bool first_sample = true;
    for (size_t mi = 0; mi < t.messages.size(); ++mi) {
      if (mi % stride != 0 && mi + 1 != t.messages.size()) continue;
      const uint8_t* m = t.messages[mi].data();
      j += first_sample ? "\n  " : ",\n  ";
      first_sample = false;
      j += "{\"index\": ";
      j += std::to_string(mi);
      j += ", \"values\": {";
      for (uint16_t fi = 0; fi < t.format->field_count; ++fi) {
        const core::Field& fd = t.format->fields[fi];
        j += fi ? ", " : "";
        append_escaped(j, fd.name);
        j += ": ";
        auto one = [&](uint32_t e) {
          using core::FieldType;
          const double v = field_value(fd, m, e);
          if (fd.type == FieldType::UInt64 || fd.type == FieldType::Int64) {
            uint64_t u;
            std::memcpy(&u, m + fd.offset + e * 8, 8);
            j += '"';
            j += fd.type == FieldType::UInt64 ? std::to_string(u) : std::to_string(static_cast<int64_t>(u));
            j += '"';
          } else if (fd.type == FieldType::Bool) {
            j += v != 0 ? "true" : "false";
          } else if (std::isnan(v)) {
            j += "\"NaN\"";  // JSON has no NaN
          } else if (std::isinf(v)) {
            j += v > 0 ? "\"Infinity\"" : "\"-Infinity\"";
          } else {
            j += num(v);
          }
        };
        if (fd.type == core::FieldType::Char && fd.count > 1) {
          std::string s(reinterpret_cast<const char*>(m + fd.offset), fd.count);
          append_escaped(j, s);  // with its NULs, as foxglove returns it
        } else if (fd.count > 1) {
          j += "[";
          for (uint32_t e = 0; e < fd.count; ++e) {
            if (e) j += ", ";
            one(e);
          }
          j += "]";
        } else {
          one(0);
        }
      }
      j += "}}";
    }
    j += "]}";
  }
  j += "\n]\n}\n";
  return j;
}

}  // namespace nnfc::test
