# mc_control module: sources of nnfc_fw_modules.
target_sources(nnfc_fw_modules PRIVATE attitude_control.cpp control_allocation.cpp mc_control.cpp position_control.cpp rate_control.cpp )
