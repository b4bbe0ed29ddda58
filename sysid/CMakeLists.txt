# sysid: system identification from flight logs (issue 15): a ULog -> uniform-grid flight data ->
# least-squares fits of the motor model, inertia, yaw torque and drag -> a robot config; the simulator
# replayed on the logged motor commands to show the fit.
add_library(nnfc_sysid STATIC filter.cpp flight_data.cpp identify.cpp replay.cpp robot_yaml.cpp)
target_include_directories(nnfc_sysid PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(nnfc_sysid PUBLIC nnfc_ulog nnfc_sim nnfc_plot Eigen3::Eigen)
