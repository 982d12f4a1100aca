# The front end every caller shares: typed requests (render, warp, reference, compare) that read
# their input once, run, and write outputs with provenance, AOVs and stats. The command line,
# `splat batch`, the Python module and the bench are adapters over it; the studies' requests are
# their own options (splat/studies/study.hpp).
splat_add_library(splat_jobs caller.cpp scene_request.cpp stats_file.cpp render_job.cpp warp_job.cpp
  reference_job.cpp compare_job.cpp tiled_render.cpp)
target_link_libraries(splat_jobs PUBLIC splat_render splat_reference splat_studies)
