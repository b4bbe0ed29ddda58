# nnfc_metrics: actuation-quality figures (hold std, per-step change, CAPS spectral smoothness), shared by
# eval, fly, train and the robustness suite (host only).
add_library(nnfc_metrics actuation.cpp)
target_include_directories(nnfc_metrics PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(nnfc_metrics PUBLIC Eigen3::Eigen)
