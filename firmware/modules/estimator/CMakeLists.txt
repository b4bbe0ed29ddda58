# estimator module: sources of nnfc_fw_modules.
target_sources(nnfc_fw_modules PRIVATE estimator.cpp hover_thrust_estimator.cpp state_filter.cpp)
