#include "flight_replay.h"

#include "sensor_sequence.h"

namespace nnfc::m7_flight {
namespace {
m7_replay::SequenceReader g_reader{nullptr, 0};
}  // namespace

bool init(const uint8_t* sequence, size_t size, const char** why) {
  if (!init(why)) return false;
  g_reader = m7_replay::SequenceReader(sequence, size);
  if (!g_reader.ok()) return *why = g_reader.why(), false;
  // The parameters the recorded flight set (after every module added its own, as SITL loads them).
  for (uint16_t i = 0; i < g_reader.num_params(); ++i) {
    static char name[m7_replay::kParamNameBytes + 1];
    float value = 0;
    g_reader.param(i, name, &value);
    if (!set_param(name, value)) return *why = "a recorded parameter was refused", false;
  }
  return true;
}

uint32_t num_steps() { return g_reader.num_records(); }

bool step(StepResult* r, const char** why) {
  m7_replay::Record rec;
  if (!g_reader.next(&rec)) return *why = g_reader.ok() ? "no more records" : g_reader.why(), false;
  set_time(rec.time_us);
  if (rec.flags & m7_replay::kImu) publish_imu(rec.imu_age_us, rec.accel, rec.gyro);
  if (rec.flags & m7_replay::kOdometry) publish_odometry(rec.odometry_age_us, rec.position, rec.velocity, rec.q);
  if (rec.flags & (m7_replay::kImu | m7_replay::kOdometry)) run_pending();
  if (rec.flags & m7_replay::kCommand) command(rec.command, rec.param1, rec.param2, rec.param7);
  read_outputs(r);
  return true;
}

}  // namespace nnfc::m7_flight
