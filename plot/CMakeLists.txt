# plot: PNG figures (learning curves, flights): line plots, stacked axes, tick labels in a built-in font,
# legends, shaded x intervals. libpng only.
find_package(PNG REQUIRED)
add_library(nnfc_plot STATIC image.cpp canvas.cpp font.cpp figure.cpp flight_figure.cpp)
target_include_directories(nnfc_plot PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(nnfc_plot PUBLIC PNG::PNG nnfc_ulog)
