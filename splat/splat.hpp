#pragma once
/// splat as a library: everything a program needs to load a scene, render it by either mapping,
/// warp images, make references and compare (docs/library.md). Link splat::splat.

#include "core/base/mapping.hpp"
#include "core/filters/filter_registry.hpp"
#include "core/filters/kernels.hpp"
#include "core/geometry/homography.hpp"
#include "core/image/image_io.hpp"
#include "core/measure/metrics.hpp"
#include "splat/backward/backward.hpp"
#include "splat/forward/forward_warp.hpp"
#include "splat/jobs/compare_job.hpp"
#include "splat/jobs/reference_job.hpp"
#include "splat/jobs/render_job.hpp"
#include "splat/jobs/warp_job.hpp"
#include "splat/reference/reference.hpp"
#include "splat/render/aov_images.hpp"
#include "splat/render/render_scene.hpp"
#include "splat/scene/scene.hpp"
#include "splat/version.hpp"
