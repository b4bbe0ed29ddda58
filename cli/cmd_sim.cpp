// `nnfc sim --robot FILE [-o FILE.csv]`: open-loop demo of the simulator. The vehicle starts hovering
// at 1 m with every motor at hover thrust; at --step-time the collective command steps by --step, and
// the trajectory summary shows the climb that follows (no controller: it keeps climbing).
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>

#include "command.h"
#include "data_files.h"
#include "sim/motor_model.h"
#include "sim/vehicle.h"

namespace nnfc::cli {
namespace {

struct SimDemoOptions {
  std::string robot = data_file("configs/robots/x500.yaml");
  std::string csv;
  double duration = 3.0;
  double dt = 0.002;
  double step_time = 1.0;
  double step = 0.05;  // added to the normalized hover command
  std::string integrator = "rk4";
};

RegisterCommand reg{
    "sim", "Open-loop simulator demo: hover thrust, then a thrust step (trajectory summary, -o CSV)",
    [](CLI::App& sub) -> RunFn {
      auto o = std::make_shared<SimDemoOptions>();
      sub.add_option("--robot", o->robot, "Robot config YAML")->capture_default_str();
      sub.add_option("-o,--out", o->csv, "Write the whole trajectory (every step) to this CSV file");
      sub.add_option("--duration-s", o->duration, "time to simulate, s")
          ->check(CLI::Range(0.01, 600.0))
          ->capture_default_str();
      sub.add_option("--dt-s", o->dt, "Physics step, s")->check(CLI::Range(1e-5, 0.1))->capture_default_str();
      sub.add_option("--step-time-s", o->step_time, "When the command step happens, s")->capture_default_str();
      sub.add_option("--step", o->step, "Size of the step in normalized command")
          ->check(CLI::Range(-1.0, 1.0))
          ->capture_default_str();
      sub.add_option("--integrator", o->integrator, "rk4 or euler")
          ->check(CLI::IsMember({"rk4", "euler"}))
          ->capture_default_str();
      return [o]() {
        const sim::RobotConfig robot = sim::load_robot_config(o->robot);
        sim::SimOptions so;
        so.dt = o->dt;
        so.integrator = o->integrator == "rk4" ? sim::Integrator::kRk4 : sim::Integrator::kSemiImplicitEuler;
        so.disturbances = false;
        sim::VehicleD v(robot, so);
        const int m = v.motor_count();
        sim::VehicleD::State s;
        s.position = {0, 0, -1};
        std::vector<double> hover(static_cast<size_t>(m));
        for (int j = 0; j < m; ++j) {
          const sim::MotorConfig& mc = robot.motors[static_cast<size_t>(j)];
          hover[static_cast<size_t>(j)] = sim::hover_command(robot, so.gravity, j);
          s.rotor_speed[static_cast<size_t>(j)] =
              std::sqrt(sim::hover_thrust_per_motor(robot, so.gravity) / sim::thrust_coefficient(mc));
          v.set_command(j, hover[static_cast<size_t>(j)]);
        }
        v.reset(s);

        std::unique_ptr<std::ofstream> csv;
        if (!o->csv.empty()) {
          csv = std::make_unique<std::ofstream>(o->csv);
          if (!*csv) throw std::runtime_error("cannot write " + o->csv);
          *csv << "t,x,y,z,vx,vy,vz,qw,qx,qy,qz,wx,wy,wz,command";
          for (int j = 0; j < m; ++j) *csv << ",rotor" << j + 1;
          *csv << ",on_ground,crashed\n";
        }
        auto write_row = [&](double t, double cmd) {
          const auto x = v.state();
          *csv << t << ',' << x.position.x() << ',' << x.position.y() << ',' << x.position.z() << ',' << x.velocity.x()
               << ',' << x.velocity.y() << ',' << x.velocity.z() << ',' << x.attitude.w() << ',' << x.attitude.x()
               << ',' << x.attitude.y() << ',' << x.attitude.z() << ',' << x.angular_velocity.x() << ','
               << x.angular_velocity.y() << ',' << x.angular_velocity.z() << ',' << cmd;
          for (int j = 0; j < m; ++j) *csv << ',' << x.rotor_speed[static_cast<size_t>(j)];
          *csv << ',' << (v.on_ground() ? 1 : 0) << ',' << (v.crashed() ? 1 : 0) << '\n';
        };

        std::printf("nnfc sim: %s (%s, %d motors, %.3f kg), %s, dt %.4g s\n", robot.name.c_str(), o->robot.c_str(), m,
                    robot.mass, o->integrator.c_str(), o->dt);
        std::printf("hover command %.4f (%.3f N per motor); at t = %.2f s the command steps by %+.3f\n", hover[0],
                    sim::hover_thrust_per_motor(robot, so.gravity), o->step_time, o->step);
        std::printf("%7s %9s %9s %9s %8s %8s %8s %9s %6s\n", "t [s]", "x [m]", "y [m]", "alt [m]", "vx", "vy", "vz_up",
                    "rotor1", "ground");
        const int n = static_cast<int>(std::lround(o->duration / o->dt));
        const int every = std::max(1, static_cast<int>(std::lround(0.25 / o->dt)));
        double cmd = hover[0], max_hover_drift = 0;
        if (csv) write_row(0, cmd);
        for (int k = 1; k <= n; ++k) {
          const double t = k * o->dt;
          const bool stepped = t > o->step_time + 1e-12;
          for (int j = 0; j < m; ++j) v.set_command(j, hover[static_cast<size_t>(j)] + (stepped ? o->step : 0.0));
          cmd = hover[0] + (stepped ? o->step : 0.0);
          v.step();
          const auto x = v.state();
          if (!stepped) max_hover_drift = std::max(max_hover_drift, (x.position - s.position).norm());
          if (csv) write_row(t, cmd);
          if (k % every == 0 || k == n)
            std::printf("%7.3f %9.4f %9.4f %9.4f %8.4f %8.4f %8.4f %9.1f %6s\n", t, x.position.x(), x.position.y(),
                        -x.position.z(), x.velocity.x(), x.velocity.y(), -x.velocity.z(), x.rotor_speed[0],
                        v.on_ground() ? (v.crashed() ? "crash" : "yes") : "no");
        }
        const auto x = v.state();
        std::printf(
            "summary: hover drift before the step %.2e m; final altitude %.3f m, climb rate %.3f m/s, tilt %.2e "
            "rad%s\n",
            max_hover_drift, -x.position.z(), -x.velocity.z(),
            2 * std::asin(std::min(1.0, std::hypot(x.attitude.x(), x.attitude.y()))), v.crashed() ? ", CRASHED" : "");
        if (csv) std::printf("wrote %d rows to %s\n", n + 1, o->csv.c_str());
        return 0;
      };
    }};

}  // namespace
}  // namespace nnfc::cli
