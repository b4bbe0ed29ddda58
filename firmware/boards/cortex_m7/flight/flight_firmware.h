// The Cortex-M7 flight firmware, board-agnostic: the modules SITL runs (estimator, commander,
// mc_control, setpoint_square, neural_control with the compiled-in policy and its flight mode registered
// with the commander by name), the airframe generated at build time from the robot config
// (cmake/airframe_header.cmake: configs/robots/x500.yaml), and the logger writing ULog to a RAM buffer.
// Whatever drives the image (the replay test: a recorded SITL flight, tests/m7/flight) sets the time,
// publishes the sensor samples and commands through the functions below, and reads the outputs.
// The same source builds for the host (the replay's expected motor commands) and for the M7.
#pragma once
#include <stddef.h>
#include <stdint.h>

#include "core/work_queue.h"

namespace nnfc::mavlink {
class PolicyTarget;
}

namespace nnfc::m7_flight {

struct Outputs {
  bool motors_published = false;  // actuator_motors published since the last read_outputs()
  float motors[4] = {0, 0, 0, 0};
  uint8_t nav_state = 0;
  bool armed = false;
};

// Builds the firmware (once): starts the modules, binds the policy, registers the neural mode, starts
// the logger. False with *why set when one refuses.
bool init(const char** why);
// A parameter set by name (as a ground station would), after init(). False if the store refused it.
bool set_param(const char* name, float value);
// The board's clock (microseconds).
void set_time(uint64_t now_us);
// The IMU's sample (sensor_accel and sensor_gyro) and the external pose (vehicle_odometry), taken
// age_us before now; then run_pending() runs the modules they triggered.
void publish_imu(uint32_t age_us, const float accel[3], const float gyro[3]);
void publish_odometry(uint32_t age_us, const float position[3], const float velocity[3], const float q[4]);
void run_pending();
// A vehicle_command (NaN for the unused parameters 3..6), handled at once: the commander's
// vehicle_command_ack result, or -1 when nobody answered.
int command(uint32_t cmd, float p1, float p2, float p7);
// Motor commands published since the last call, and the current mode and arming state.
void read_outputs(Outputs* out);

// The modules in run order, for per-module counts: a board observes the work queue (set_run_observer)
// and asks which module a run belongs to (module_of: -1 for none of them).
enum Module { kEstimator, kCommander, kMcControl, kSquare, kNeural, kLogger, kModuleCount };
const char* module_name(int module);
void set_run_observer(core::RunObserver* observer);
int module_of(const core::WorkItem& item);

// Policy uploads (images built with NNFC_M7_POLICY_UPLOAD_BYTES, the HITL image): the neural module's
// upload target for the MAVLink side (modules/mavlink/link_policy.h: two RAM slots of that size, the
// uploaded file verified as load_model verifies, each switch and refusal in the ULog); nullptr in images
// without (the policy is prepared at build time and the module has no tables to open another).
mavlink::PolicyTarget* policy_target();

// For the report: the neural mode's id, the neural module's published steps, the log.
int neural_mode_id();
uint32_t neural_steps();
size_t log_bytes();
uint32_t log_dropped();  // messages the full log buffer refused
const uint8_t* log_data();
// Command c as a fraction of the motor's maximum thrust, through the firmware's own thrust curve and
// THR_MDL_FAC.
float thrust_fraction(float c);

}  // namespace nnfc::m7_flight
