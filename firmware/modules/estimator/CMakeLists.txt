# estimator module: sources of nnfc_fw_modules.
target_sources(nnfc_fw_modules PRIVATE estimator.cpp state_filter.cpp )
