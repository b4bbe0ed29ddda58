#include "sitl/controllers.h"

namespace nnfc::sitl {

std::vector<Controller>& controller_registry() {
  static std::vector<Controller> controllers{
      {"classical", "PX4-style cascade (mc_control) in offboard mode", [](Sitl&, const ControllerOptions&) {
         return PreparedController{"offboard", nullptr};
       }}};
  return controllers;
}

const Controller* find_controller(const std::string& name) {
  for (const auto& c : controller_registry())
    if (c.name == name) return &c;
  return nullptr;
}

}  // namespace nnfc::sitl

namespace nnfc::sitl {
std::vector<FlyAddon>& fly_addon_registry() {
  static std::vector<FlyAddon> addons;
  return addons;
}
}  // namespace nnfc::sitl
