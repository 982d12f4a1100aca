# Scene files (JSON, typed, every value with its place) and the objects they describe, made
# ready to render; shading and what a render returns. The fuzzers link this alone.
splat_add_library(splat_scene scene.cpp json_reader.cpp scene_objects.cpp object_cache.cpp scene_boundary.cpp scene_points.cpp
  model_scene.cpp render_policies.cpp)
target_link_libraries(splat_scene PUBLIC splat_mesh)
