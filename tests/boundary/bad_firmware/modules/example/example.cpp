// Fixture for firmware_boundary_catches_host_include: a firmware file that crosses the boundary.
#include "core/context.h"
#include "sim/vehicle.h"
#include "sitl/board.h"
