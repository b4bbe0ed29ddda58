# plot: figures (learning curves, flights, robustness, sysid fits) drawn with Cairo: line plots, stacked
# axes, nice ticks, legends, shaded x intervals; PNG, SVG or PDF by the file's extension.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
add_library(nnfc_plot STATIC figure.cpp ticks.cpp flight_figure.cpp)
target_include_directories(nnfc_plot PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(nnfc_plot PUBLIC PkgConfig::CAIRO nnfc_ulog)
