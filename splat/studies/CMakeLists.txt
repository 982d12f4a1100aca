# The studies: boundary artifacts, kernels' frequency response, Fig. 2, sweeps; their montages and
# gnuplot plots.
splat_add_library(splat_studies study_common.cpp study_boundary.cpp study_figure2.cpp study_kernels.cpp
  study_sweep.cpp study_zoom.cpp montage.cpp plot.cpp grating_measure.cpp summary_page.cpp)
target_link_libraries(splat_studies PUBLIC splat_render splat_reference)
