# setpoint_square module: sources of nnfc_fw_modules.
target_sources(nnfc_fw_modules PRIVATE setpoint_square.cpp )
