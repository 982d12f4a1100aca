#include "splat/forward/surface_samples.hpp"

#include <algorithm>
#include <atomic>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string_view>
#include <tuple>

#include <tbb/parallel_for.h>
#include <tbb/task_group.h>

#include "core/base/error.hpp"
#include "core/base/parallel.hpp"
#include "core/base/progress.hpp"
#include "core/geometry/footprint.hpp"
#include "core/geometry/polygon.hpp"
#include "splat/forward/face_sampler.hpp"

namespace splat {

SurfaceSamples make_surface_samples(const std::vector<SceneObject>& objects, const Camera& camera,
                                    const SampleOptions& options, int threads) {
  SurfaceSamples r;
  stream_surface_samples(objects, camera, options, threads, r,
                         [&](std::span<const std::span<const Splat>> parts) {
                           for (const auto& part : parts)
                             r.splats.insert(r.splats.end(), part.begin(), part.end());
                         });
  return r;
}

namespace {

using namespace sampling;

// The area of triangle t that lies in the strip ya <= y <= yb: a band's samples are about this.
double strip_area(const Vec2 t[3], double ya, double yb) {
  ConvexPolygon<8> p;
  for (int c = 0; c < 3; ++c) p.push(t[c]);
  p = clip(p, [&](const Vec2& u) { return u.y() - ya; });
  p = clip(p, [&](const Vec2& u) { return yb - u.y(); });
  return area(p);
}

struct SamplingPlan {
  std::vector<int> object_levels;  ///< each object's levels above level 0 (0: level 0 only)
  std::vector<int> band_levels;    ///< each object's level whose rows its large faces are cut in
  std::vector<char> closed;        ///< per object: a closed mesh, whose faces turned away are culled
  std::vector<char> inside_out;    ///< per object: closed, and wound inwards (inward_wound)
  std::vector<char> turned;        ///< per face of every object: culled whole (turned_away)
  std::vector<int8_t> start;       ///< per face of every object: its start level (face_levels)
  std::vector<int8_t> finest;      ///< per face of every object: its finest level (face_levels)
  std::vector<uint8_t> open;       ///< per face of every object: open_edges
  std::vector<size_t> map_base;    ///< per object: its first face's index into the face maps
  size_t face_total = 0;
  std::vector<Job> jobs;
  std::vector<size_t> wave_start;  ///< waves of consecutive jobs: [wave_start[w], wave_start[w + 1])
  std::vector<size_t> expected;    ///< per job: its share of the wave's buffer, in samples
  size_t most = 0;                 ///< the largest wave's samples
};

// Faces turned away (on closed meshes) make no samples: known here, so they take no room in a
// wave (waves sized by all texels would hold a fraction of their samples, and each wave's
// splatting starts and drains its pipeline of batches). And each face's start level.
void survey_faces(const std::vector<SceneObject>& objects, const Camera& camera, const SampleOptions& options,
                  int threads, SamplingPlan& plan) {
  size_t total = 0;
  for (const SceneObject& o : objects) total += o.mesh.face_count();
  plan.turned.assign(total, 0);
  plan.start.assign(total, 0);
  plan.finest.assign(total, 0);
  size_t base = 0;
  for (size_t oi = 0; oi < objects.size(); ++oi) {
    const SceneObject& o = objects[oi];
    // The mesh's connectivity is made with the objects, once for every render of them.
    const bool closed = o.connectivity.closed, inside_out = o.connectivity.inside_out;
    plan.closed.push_back(closed);
    plan.inside_out.push_back(inside_out);
    if (o.connectivity.open.size() != o.mesh.face_count())
      throw std::logic_error("a mesh object without its connectivity (build_objects makes it)");
    if (options.pyramid)
      plan.open.insert(plan.open.end(), o.connectivity.open.begin(), o.connectivity.open.end());
    else
      plan.open.insert(plan.open.end(), o.mesh.face_count(), uint8_t{7});
    const int top = plan.object_levels[oi];
    in_arena(threads, [&] {
      tbb::parallel_for(tbb::blocked_range<size_t>(0, o.mesh.face_count(), 1024), [&](const auto& range) {
        for (size_t f = range.begin(); f != range.end(); ++f) {
          const Vec3 p[3] = {o.mesh.corner(f, 0), o.mesh.corner(f, 1), o.mesh.corner(f, 2)};
          plan.turned[base + f] = closed && turned_away(camera, p, inside_out) &&
                                  !(base + f < options.backs_seen.size() && options.backs_seen[base + f]);
          if (plan.turned[base + f]) continue;
          const LevelRange r = face_levels(camera, o, f, options, top);
          plan.start[base + f] = static_cast<int8_t>(r.start),
                            plan.finest[base + f] = static_cast<int8_t>(r.finest);
        }
      });
    });
    base += o.mesh.face_count();
  }
}

// Jobs in output order: runs of up to 256 small faces and 2^12 texels, or one band of rows of a
// large face (a plane of two triangles is otherwise one job on one thread). A run of 256 of
// bunny-text's faces is 19k texels, more than half a wave, and held up the wave's other thread.
// The pyramid cuts a large face in rows of level 4: its coarser levels' texels are few (a 4096^2
// texture has 22k above level 4), each looked at by one band.
constexpr int kBandLevel = 4;

void plan_jobs(const std::vector<SceneObject>& objects, const Camera& camera, SamplingPlan& plan) {
  constexpr size_t kFacesPerJob = 256;
  constexpr double kTexelsPerJob = 1 << 12;
  std::vector<Job>& jobs = plan.jobs;
  for (size_t o = 0; o < objects.size(); ++o) {
    plan.map_base.push_back(plan.face_total);
    const TriangleMesh& mesh = objects[o].mesh;
    const Texture& texture = objects[o].texture;
    // Bands of rows at the band level, of about 2^14 texels at level 0 (so a wave holds a few).
    const int band_level = std::min(plan.object_levels[o], kBandLevel);
    plan.band_levels.push_back(band_level);
    const int band = std::clamp((16384 / std::max(texture.width(), 1)) >> band_level, 1, 64);
    const double top = std::ldexp(1.0, band_level);
    const size_t n = mesh.face_count();
    size_t run_start = 0;
    double run_texels = 0, run_samples = 0, run_rows = 0, run_lod_samples = 0;
    bool run_lod = false;
    for (size_t f = 0; f <= n; ++f) {
      int r0 = 0, r1 = 0, face_band = band;
      double texels = 0, lo = 1e300, hi = -1e300;
      Vec2 t[3];
      if (f < n) {
        face_chart(objects[o], camera, f, t, nullptr);
        for (int c = 0; c < 3; ++c) lo = std::min(lo, t[c].y()), hi = std::max(hi, t[c].y());
        // A face whose finest level is coarser than the band level has 2^-(finest - band) of
        // its rows there: its bands are as many times taller, so each holds about as many samples.
        face_band = band << std::clamp(plan.finest[plan.face_total + f] - band_level, 0, 20);
        texels =
            0.5 * std::abs((t[1] - t[0]).x() * (t[2] - t[0]).y() - (t[1] - t[0]).y() * (t[2] - t[0]).x());
        // The band rows holding the level-0 rows the face's cells may take (level0_cells).
        r0 = static_cast<int>(std::floor((std::max(-1e9, std::floor(lo)) - 1) / top));
        r1 = static_cast<int>(std::floor(std::min(1e9, std::ceil(hi)) / top)) + 1;
      }
      const bool large = f < n && hi - lo > 2.0 * face_band * top;  // over two bands' rows
      const bool sampled = f < n && !plan.turned[plan.face_total + f];
      // Only a face at level 0 throughout has samples known ahead: its texels.
      const bool lod = sampled &&
                       (plan.start[plan.face_total + f] != 0 || plan.finest[plan.face_total + f] != 0),
                 level0 = sampled && !lod;
      // A face on coarser levels takes about its texels at its finest level (where the walk
      // ends) and a row of them more for its edges: an estimate, not a bound, for the waves.
      auto finest_samples = [&](double area, double rows) {
        const double scale = std::ldexp(1.0, -plan.finest[plan.face_total + f]);
        return area * scale * scale + (rows + 1) * scale;
      };
      if (f == n || large || f - run_start == kFacesPerJob || run_texels + texels > kTexelsPerJob) {
        if (f > run_start)
          jobs.push_back({o, run_start, f, INT_MIN, INT_MAX, true, true, run_samples, run_rows, run_lod,
                          run_lod_samples});
        run_start = f, run_texels = 0, run_samples = 0, run_rows = 0, run_lod = false, run_lod_samples = 0;
      }
      if (large) {
        for (int r = r0; r < r1; r += face_band) {
          const int rb = std::min(r1, r + face_band);
          const double area = strip_area(t, r * top, rb * top);
          jobs.push_back({o, f, f + 1, r, rb, r == r0, rb == r1, level0 ? area : 0,
                          level0 ? (rb - r) * top : 0, lod, lod ? finest_samples(area, (rb - r) * top) : 0});
        }
        run_start = f + 1;
      } else {
        run_texels += texels;
        if (level0) run_samples += texels, run_rows += (r1 - r0) * top;
        run_lod |= lod;
        if (lod) run_lod_samples += finest_samples(texels, hi - lo + 1);
      }
    }
    plan.face_total += n;
  }
}

constexpr size_t kWaveJobs = 64;

// Waves of consecutive jobs, at most kWaveSamples samples each unless one job alone has more
// (coarser levels' samples reckoned as below), so the samples in flight
// take a bounded memory; and each job's share of the wave's one buffer, sized up front to its
// samples, with a texel more per row for the edges (a vector per job, kept from wave to wave,
// would hold more than the wave in flight).
void plan_waves(SamplingPlan& plan) {
  constexpr double kWaveSamples = 1 << 15;
  const std::vector<Job>& jobs = plan.jobs;
  // A job on coarser levels counts, and has room, as its estimate, at most a quarter wave.
  auto lod_room = [](const Job& job) { return std::min(job.lod_samples, kWaveSamples / 4); };
  plan.wave_start = {0};
  double samples = 0;
  for (size_t ji = 0; ji < jobs.size(); ++ji) {
    // The samples of a job's faces on coarser levels are not known ahead, and their level-0
    // texels overstate them many times (ground-horizon: 16.8M texels, 0.86M samples): each such
    // job counts as its faces' texels at their finest levels, at most a quarter of a wave: with
    // two waves in flight, each holds its samples (docs/benchmarks.md has the measurement).
    // (A quarter wave for each would make bunny-text's waves 4 runs of minified faces of about
    // 250 samples each: too few jobs for two threads to share.)
    const double job_samples = jobs[ji].samples + lod_room(jobs[ji]);
    if (ji > plan.wave_start.back() &&
        (samples + job_samples > kWaveSamples || ji - plan.wave_start.back() == kWaveJobs))
      plan.wave_start.push_back(ji), samples = 0;
    samples += job_samples;
  }
  plan.wave_start.push_back(jobs.size());
  plan.expected.assign(jobs.size(), 0);
  for (size_t wave = 0; wave + 1 < plan.wave_start.size(); ++wave) {
    size_t total = 0;
    for (size_t ji = plan.wave_start[wave]; ji < plan.wave_start[wave + 1]; ++ji) {
      // A job on coarser levels has its estimate's room too: grown a sample at a time, its own
      // vector was copied at each growth.
      const double lod = lod_room(jobs[ji]);
      if (jobs[ji].samples > 0 || lod > 0)
        plan.expected[ji] = static_cast<size_t>(jobs[ji].samples * 1.02 + jobs[ji].rows + lod) + 64;
      total += plan.expected[ji];
    }
    plan.most = std::max(plan.most, total);
  }
}

// The samples of one job, into `out`, counted into `counts`; the first band of each face stores
// its map into `maps`. `made` counts every job's samples against the budget.
void sample_job(const Job& job, const SceneObject& object, const Camera& camera, const SampleOptions& options,
                const SamplingPlan& plan, JobSamples& out, SampleCounts& counts, std::vector<FaceMap>& maps,
                std::atomic<uint64_t>& made) {
  const int levels = plan.object_levels[job.object];
  counts.by_level.assign(levels + 1, 0);
  counts.below_level0.assign(-kFinestLevel, 0);
  // One sampler for the job's faces, set anew for each: so its per-level lattice keeps its
  // buffer (a fresh vector for every face was a malloc per face).
  FaceSampler s(camera, object, options, out, counts, plan.closed[job.object] != 0,
                plan.inside_out[job.object] != 0);
  for (size_t f = job.first_face; f < job.end_face; ++f) {
    const size_t before = counts.made;
    const size_t map_index = plan.map_base[job.object] + f;
    if (!s.start_face(f, levels, plan.start[map_index], plan.finest[map_index], plan.open[map_index]))
      continue;
    s.cull_back_faces =
        plan.closed[job.object] && !(map_index < options.backs_seen.size() && options.backs_seen[map_index]);
    FaceMap map;
    if (face_map(camera, s.p, s.u, map)) {
      // A window's render: a face none of whose splats can reach it is not sampled (exact: the
      // splatter cuts each of them to the face's grown box, so they add to no pixel of it).
      if (!face_reaches_window(map, options.face_reach, options.window)) {
        counts.skipped_outside_window += job.first_band;
        continue;
      }
      s.plane = static_cast<int32_t>(map_index);
      map.back = sees_back(camera, s.p, object.connectivity.flipped[f] != 0);
      if (job.first_band) maps[map_index] = map;
    }
    if (!plan.turned[map_index])
      s.run(plan.start[map_index], plan.band_levels[job.object], job);
    else if (levels == 0)
      s.count_turned_away(job.row0, job.row1);
    else if (job.first_band)  // the pyramid's quadtree is not walked: a face is counted once
      ++counts.skipped_back_facing;
    if ((made += counts.made - before) > options.budget)
      input_error(options.where,
                  "forward mapping would make more than {}M surface samples, the budget: lower the texture "
                  "size, the uv scale or the filter's max_footprint",
                  options.budget / 1'000'000);
  }
}

}  // namespace

bool serial_stages() {
  static const bool serial = [] {
    const char* v = std::getenv("SPLAT_STAGES");
    return v && std::string_view(v) == "serial";
  }();
  return serial;
}

void stream_surface_samples(const std::vector<SceneObject>& objects, const Camera& camera,
                            const SampleOptions& options, int threads, SurfaceSamples& r,
                            const SampleSink& sink) {
  SamplingPlan plan;
  for (const SceneObject& o : objects)
    plan.object_levels.push_back(options.pyramid && !o.is_points ? sample_levels(o.texture) : 0);
  survey_faces(objects, camera, options, threads, plan);
  plan_jobs(objects, camera, plan);
  plan_waves(plan);
  r.maps.assign(plan.face_total, FaceMap{});
  r.counts.assign(objects.size(), SampleCounts{});
  // Two waves in flight: while the sink takes wave w (the splatter, tile-parallel), wave w + 1 is
  // sampled into the other buffers, so neither stage's last, unbalanced tasks leave a thread idle.
  // The sink gets the waves in order, one at a time; a wave's maps are written before it is
  // sampled further (each face's by its first band), so the sink reads no map being written.
  struct Wave {
    SplatList buffer;                   // allocated once: a fresh buffer's first touch is slow here
    std::vector<JobSamples> sinks;      // the jobs' shares of the buffer
    std::vector<SplatList> job_splats;  // past a job's share, and the pyramid's
    std::vector<std::span<const Splat>> parts;
  };
  Wave waves[2];
  for (Wave& w : waves) w.buffer.resize(plan.most), w.sinks.resize(kWaveJobs), w.job_splats.resize(kWaveJobs);
  std::vector<size_t> share_start(kWaveJobs + 1);
  std::vector<SampleCounts> job_counts(kWaveJobs);
  std::atomic<uint64_t> made{0};
  const size_t wave_count = plan.wave_start.size() - 1;
  // The waves hold about as many samples each, so the waves splatted measure the render's work.
  Progress progress("render", wave_count, options.quiet);
  in_arena(threads, [&] {
    tbb::task_group sinking;  // the sink of the wave before the one being sampled
    for (size_t wave = 0; wave < wave_count; ++wave) {
      Wave& wv = waves[wave % 2];
      const size_t first = plan.wave_start[wave], end = plan.wave_start[wave + 1];
      for (size_t ji = first; ji < end; ++ji)
        share_start[ji - first + 1] = share_start[ji - first] + plan.expected[ji];
      tbb::parallel_for(first, end, [&](size_t ji) {
        const size_t slot = ji - first;
        // The job's counts are held here, on its own task, while it runs: held in the slots'
        // arrays, neighbouring jobs on two threads would write the same cache lines at every
        // sample (the counters, the vectors' ends): false sharing.
        SampleCounts counts;
        // The job's share of the wave's buffer holds its samples as planned (plan_waves); the
        // rest, of faces on coarser levels whose samples are not known ahead, grow in the
        // job's own vector.
        SplatList& overflow = wv.job_splats[slot];
        overflow.clear();
        if (!plan.jobs[ji].lod) SplatList().swap(overflow);
        JobSamples& out = wv.sinks[slot];
        out = {wv.buffer.data() + share_start[slot], share_start[slot + 1] - share_start[slot], 0, &overflow};
        sample_job(plan.jobs[ji], objects[plan.jobs[ji].object], camera, options, plan, out, counts, r.maps,
                   made);
        job_counts[slot] = std::move(counts);
      });
      sinking.wait();  // wave - 1 is splatted: its buffers are free, and the sink is in order
      wv.parts.clear();
      for (size_t ji = first; ji < end; ++ji) {
        // The job's samples in the order made: its share, then what passed it.
        const JobSamples& out = wv.sinks[ji - first];
        if (out.size > 0) wv.parts.emplace_back(out.share, out.size);
        if (!wv.job_splats[ji - first].empty())
          wv.parts.emplace_back(wv.job_splats[ji - first].data(), wv.job_splats[ji - first].size());
        r.counts[plan.jobs[ji].object].merge(job_counts[ji - first]);
      }
      // A slot this wave left idle lets its buffer go: kept, the idle slots held more samples
      // than the wave in flight.
      for (size_t q = end - first; q < wv.job_splats.size(); ++q) SplatList().swap(wv.job_splats[q]);
      if (serial_stages()) {
        sink(wv.parts);
        progress.tick();
      } else {
        sinking.run([&sink, &wv, &progress] {
          sink(wv.parts);
          progress.tick();
        });
      }
    }
    sinking.wait();
  });
}

}  // namespace splat
