// Controllers `nnfc fly --controller NAME` can fly the square with. Each one prepares a Sitl (adds and
// registers its firmware module and flight mode, loads its model) and names the flight mode to fly in.
// "classical" (the cascade, mode "offboard") is built in; the neural controller registers itself from its
// own file with a static RegisterController, without changes here or in cmd_fly.
#pragma once
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "sitl/sitl.h"

namespace nnfc::sitl {

struct ControllerOptions {
  std::string policy;  // --policy FILE ("" = the controller's default)
};

struct PreparedController {
  std::string flight_mode;          // mode the square is flown in
  std::shared_ptr<void> resources;  // whatever must live as long as the flight (modules, models)
};

struct Controller {
  std::string name, description;
  std::function<PreparedController(Sitl&, const ControllerOptions&)> prepare;  // throws on failure
};

std::vector<Controller>& controller_registry();
const Controller* find_controller(const std::string& name);

struct RegisterController {
  RegisterController(Controller c) { controller_registry().push_back(std::move(c)); }
};

}  // namespace nnfc::sitl

namespace CLI {
class App;
}

namespace nnfc::sitl {

struct SquareFlight;

// Extensions of `nnfc fly` that other parts add from their own files (e.g. --ulog FILE from the logger):
// add_options() adds options to the fly command; before_flight() attaches to the prepared Sitl (a logger
// module through sitl.context()); after_flight() writes outputs. Any may be empty.
struct FlyAddon {
  std::string name;
  std::function<void(CLI::App&)> add_options;
  std::function<void(Sitl&)> before_flight;
  std::function<void(Sitl&, const SquareFlight&)> after_flight;
};
std::vector<FlyAddon>& fly_addon_registry();
struct RegisterFlyAddon {
  RegisterFlyAddon(FlyAddon a) { fly_addon_registry().push_back(std::move(a)); }
};

}  // namespace nnfc::sitl
