# commander module: sources of nnfc_fw_modules.
target_sources(nnfc_fw_modules PRIVATE builtin_modes.cpp commander.cpp external_mode.cpp)
