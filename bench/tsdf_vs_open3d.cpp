// TSDF integration benchmark: HOBOS's projective integrator against Open3D's legacy
// ScalableTSDFVolume on real RGB-D frames (7-Scenes or TUM layout): time per frame, map size,
// peak memory, mesh extraction, and whether the two meshes agree.
//
//   tsdf_vs_open3d --dataset DIR [--first 0] [--frames 300] [--threads 1,2]
//                  [--voxel V --truncation T] [--repeats R] [--only hobos|open3d]
//                  [--no-fork] [--no-compare] [--json out.json]
//
// Without --voxel/--truncation it runs the two standard settings, 5 cm / 0.5 m (paper 000's
// values) and 2 cm / 0.1 m. All frames are decoded before anything is timed. Each run (one
// library, setting, thread count and pass) is a child process forked after loading, so that
// peak RSS is measured per library and one library's freed heap cannot hide the other's
// growth. Built without Open3D, the same program runs the HOBOS half only.

#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <numeric>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <unordered_map>
#include <vector>

#include "hobos/core/error.h"
#include "hobos/tsdf/integrator.h"
#include "hobos/tsdf/marching_cubes.h"
#include "hobos/tsdf/tsdf_layer.h"
#include "tsdf_bench.h"

namespace hobos::bench {

NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(RunResult, library, threads_requested, threads_observed,
                                   frame_ms, mesh_ms, mesh_plain_ms, mesh_triangles, mesh_vertices,
                                   blocks, voxels_per_block, voxel_bytes, observed_voxels,
                                   in_band_voxels, structure_bytes, candidate_blocks,
                                   updated_blocks, updated_voxels, rss_integration_bytes,
                                   rss_total_bytes)

namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::json;

constexpr double kMiB = 1024.0 * 1024.0;

double millisecondsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// ---------------------------------------------------------------------------------------
// /proc/self/status

// The value of a "Name:   1234 kB" line of /proc/self/status in bytes; -1 if absent.
std::int64_t procStatusBytes(const std::string& name) {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.compare(0, name.size(), name) != 0 || line.size() <= name.size() ||
        line[name.size()] != ':')
      continue;
    std::istringstream fields(line.substr(name.size() + 1));
    std::int64_t kib = -1;
    fields >> kib;
    return kib < 0 ? -1 : kib * 1024;
  }
  return -1;
}

}  // namespace

void PeakRssProbe::start() {
  // "5" resets the peak RSS (VmHWM) to the current RSS (proc(5), /proc/pid/clear_refs).
  std::ofstream clear_refs("/proc/self/clear_refs");
  clear_refs << "5";
  clear_refs.close();
  const std::int64_t rss = procStatusBytes("VmRSS");
  const std::int64_t hwm = procStatusBytes("VmHWM");
  // After a reset the peak is the current RSS, up to the kernel's lag in updating its RSS
  // counters (a few hundred KiB); a peak far above means the reset did not happen.
  valid_ = clear_refs.good() && rss >= 0 && hwm >= 0 && hwm <= rss + 4 * 1024 * 1024;
  baseline_bytes_ = hwm;
}

std::int64_t PeakRssProbe::growthBytes() const {
  if (!valid_) return -1;
  const std::int64_t hwm = procStatusBytes("VmHWM");
  return hwm < 0 ? -1 : std::max<std::int64_t>(0, hwm - baseline_bytes_);
}

double touchFrames(const std::vector<io::RgbdFrame>& frames) {
  double sum = 0.0;
  for (const io::RgbdFrame& frame : frames)
    for (const float z : frame.depth.depth_m) sum += z;
  return sum;
}

// ---------------------------------------------------------------------------------------
// HOBOS

RunResult runHobosTsdf(const std::vector<io::RgbdFrame>& frames,
                       const PinholeIntrinsics& intrinsics, const RunRequest& request) {
  RunResult result;
  result.library = "hobos";
  result.threads_requested = request.threads;

  tsdf::IntegratorConfig config;  // defaults otherwise (weights, incidence limit, no carving)
  config.truncation_m = request.setting.truncation_m;
  config.min_range_m = request.min_range_m;
  config.max_range_m = request.max_range_m;
  config.num_threads = request.threads;
  std::string error;
  if (!config.isValid(&error)) throw InputError("integrator configuration: " + error);
  const tsdf::TsdfIntegrator integrator(config);

  volatile double sink = touchFrames(frames);
  (void)sink;
  PeakRssProbe probe;
  probe.start();
  tsdf::TsdfLayer layer(request.setting.voxel_size_m);
  result.frame_ms.reserve(frames.size());
  for (const io::RgbdFrame& frame : frames) {
    const Clock::time_point start = Clock::now();
    const tsdf::IntegrationStats stats =
        integrator.integrateDepth(layer, frame.depth, intrinsics, frame.T_world_camera);
    result.frame_ms.push_back(millisecondsSince(start));
    result.candidate_blocks += stats.candidate_blocks;
    result.updated_blocks += stats.updated_blocks;
    result.updated_voxels += stats.updated_voxels;
  }
  result.rss_integration_bytes = probe.growthBytes();

  result.blocks = layer.numBlocks();
  result.voxels_per_block = tsdf::kVoxelsPerBlock;
  result.voxel_bytes = sizeof(tsdf::Voxel);
  result.observed_voxels = layer.numObservedVoxels();
  for (const auto& [index, block] : layer.blocks())
    for (const tsdf::Voxel& voxel : block->voxels)
      if (voxel.weight > 0.0f && std::abs(voxel.distance_m) < config.truncation_m)
        ++result.in_band_voxels;
  result.structure_bytes = layer.memoryBytes();

  // Meshing with the run's thread count (Open3D's ScalableTSDFVolume meshes on one thread).
  tsdf::MeshingConfig meshing;
  meshing.num_threads = request.threads;
  TriangleMesh mesh;
  for (int i = 0; i < request.mesh_repeats; ++i) {
    mesh = TriangleMesh{};
    const Clock::time_point start = Clock::now();
    mesh = tsdf::extractMesh(layer, meshing);
    result.mesh_ms.push_back(millisecondsSince(start));
  }
  tsdf::MeshingConfig plain = meshing;
  plain.compute_normals = false;  // Open3D's ExtractTriangleMesh computes no normals either
  for (int i = 0; i < request.mesh_repeats; ++i) {
    const Clock::time_point start = Clock::now();
    const TriangleMesh plain_mesh = tsdf::extractMesh(layer, plain);
    result.mesh_plain_ms.push_back(millisecondsSince(start));
  }
  result.rss_total_bytes = probe.growthBytes();
  result.mesh_triangles = mesh.triangles.size();
  result.mesh_vertices = mesh.vertices.size();
  if (request.keep_vertices) {
    result.vertices.reserve(3 * mesh.vertices.size());
    for (const Vec3f& v : mesh.vertices)
      result.vertices.insert(result.vertices.end(), {v.x(), v.y(), v.z()});
  }
  return result;
}

namespace {

// ---------------------------------------------------------------------------------------
// Statistics and formatting

double median(std::vector<double> values) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  const std::size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + mid, values.end());
  const double upper = values[mid];
  if (values.size() % 2 == 1) return upper;
  return 0.5 * (upper + *std::max_element(values.begin(), values.begin() + mid));
}

double percentile(std::vector<double> values, double fraction) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const std::size_t i = std::min(values.size() - 1, std::size_t(fraction * double(values.size())));
  return values[i];
}

double mean(const std::vector<double>& values) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  return std::accumulate(values.begin(), values.end(), 0.0) / double(values.size());
}

std::string fixed(double value, int decimals) {
  if (!std::isfinite(value)) return "-";
  char text[64];
  std::snprintf(text, sizeof(text), "%.*f", decimals, value);
  return text;
}

std::string ratio(double hobos, double open3d, int decimals = 3) {
  if (!std::isfinite(hobos) || !std::isfinite(open3d) || open3d == 0.0) return "-";
  return fixed(hobos / open3d, decimals);
}

double mib(std::int64_t bytes) {
  return bytes < 0 ? std::numeric_limits<double>::quiet_NaN() : double(bytes) / kMiB;
}

// ---------------------------------------------------------------------------------------
// One library's runs of one setting and thread count, pooled over passes.

struct RunSummary {
  std::vector<RunResult> passes;
  std::vector<double> pass_median_ms;
  double median_ms = 0, mean_ms = 0, p90_ms = 0, max_ms = 0, total_s = 0;
  double mesh_ms = 0, mesh_plain_ms = 0;
  double rss_integration_mib = 0, rss_total_mib = 0;

  void summarize() {
    std::vector<double> pooled, mesh, plain, totals, rss_integration, rss_total;
    pass_median_ms.clear();
    for (const RunResult& pass : passes) {
      pooled.insert(pooled.end(), pass.frame_ms.begin(), pass.frame_ms.end());
      mesh.insert(mesh.end(), pass.mesh_ms.begin(), pass.mesh_ms.end());
      plain.insert(plain.end(), pass.mesh_plain_ms.begin(), pass.mesh_plain_ms.end());
      totals.push_back(std::accumulate(pass.frame_ms.begin(), pass.frame_ms.end(), 0.0) / 1e3);
      pass_median_ms.push_back(median(pass.frame_ms));
      rss_integration.push_back(mib(pass.rss_integration_bytes));
      rss_total.push_back(mib(pass.rss_total_bytes));
    }
    median_ms = median(pooled);
    mean_ms = mean(pooled);
    p90_ms = percentile(pooled, 0.9);
    max_ms = pooled.empty() ? 0.0 : *std::max_element(pooled.begin(), pooled.end());
    total_s = mean(totals);
    mesh_ms = median(mesh);
    mesh_plain_ms = median(plain);
    rss_integration_mib = median(rss_integration);
    rss_total_mib = median(rss_total);
  }

  [[nodiscard]] const RunResult& first() const { return passes.front(); }

  [[nodiscard]] json toJson() const {
    json out = {{"median_ms_per_frame", median_ms},
                {"mean_ms_per_frame", mean_ms},
                {"p90_ms_per_frame", p90_ms},
                {"max_ms_per_frame", max_ms},
                {"total_s", total_s},
                {"pass_median_ms_per_frame", pass_median_ms},
                {"mesh_extraction_ms_median", mesh_ms},
                {"peak_rss_growth_integration_mib", rss_integration_mib},
                {"peak_rss_growth_with_mesh_mib", rss_total_mib}};
    if (!std::isnan(mesh_plain_ms)) out["mesh_extraction_no_normals_ms_median"] = mesh_plain_ms;
    const RunResult& r = first();
    const double allocated = double(r.blocks) * double(r.voxels_per_block);
    out["bytes_per_allocated_voxel"] = allocated > 0 ? double(r.structure_bytes) / allocated : 0.0;
    out["bytes_per_observed_voxel"] =
        r.observed_voxels > 0 ? double(r.structure_bytes) / double(r.observed_voxels) : 0.0;
    out["passes"] = passes;
    return out;
  }
};

// ---------------------------------------------------------------------------------------
// Mesh agreement: for vertices of one mesh, the distance to the nearest vertex of the other,
// searched in the 27 cells (of one voxel) around it, so distances beyond one voxel are only
// known to be beyond.

struct Agreement {
  std::size_t queries = 0;
  double within_half_voxel = 0;  // fractions of the queries
  double within_voxel = 0;
  double median_voxels = 0;  // median distance in voxels (inf if more than half are beyond)
};

Agreement meshAgreement(const std::vector<float>& from, const std::vector<float>& to,
                        double voxel_size_m, std::size_t max_queries = 200000) {
  Agreement agreement;
  const std::size_t n_from = from.size() / 3, n_to = to.size() / 3;
  if (n_from == 0 || n_to == 0) return agreement;
  auto cellOf = [&](const float* p) {
    return Eigen::Vector3i(int(std::floor(p[0] / voxel_size_m)),
                           int(std::floor(p[1] / voxel_size_m)),
                           int(std::floor(p[2] / voxel_size_m)));
  };
  auto key = [](const Eigen::Vector3i& c) {
    constexpr std::int64_t kOffset = 1 << 20;
    return (std::uint64_t(c.x() + kOffset) << 42) | (std::uint64_t(c.y() + kOffset) << 21) |
           std::uint64_t(c.z() + kOffset);
  };
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> cells;
  cells.reserve(n_to);
  for (std::size_t i = 0; i < n_to; ++i) cells[key(cellOf(&to[3 * i]))].push_back(std::uint32_t(i));

  const std::size_t stride = std::max<std::size_t>(1, n_from / max_queries);
  std::vector<double> distances;
  for (std::size_t i = 0; i < n_from; i += stride) {
    const float* p = &from[3 * i];
    const Eigen::Vector3i c = cellOf(p);
    double best_sq = std::numeric_limits<double>::infinity();
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const auto it = cells.find(key(c + Eigen::Vector3i(dx, dy, dz)));
          if (it == cells.end()) continue;
          for (const std::uint32_t j : it->second) {
            const double ex = p[0] - to[3 * j], ey = p[1] - to[3 * j + 1],
                         ez = p[2] - to[3 * j + 2];
            best_sq = std::min(best_sq, ex * ex + ey * ey + ez * ez);
          }
        }
    const double d = std::sqrt(best_sq) / voxel_size_m;
    distances.push_back(d <= 1.0 ? d : std::numeric_limits<double>::infinity());
  }
  agreement.queries = distances.size();
  std::size_t half = 0, one = 0;
  for (const double d : distances) {
    half += d <= 0.5;
    one += d <= 1.0;
  }
  agreement.within_half_voxel = double(half) / double(distances.size());
  agreement.within_voxel = double(one) / double(distances.size());
  agreement.median_voxels = median(distances);
  return agreement;
}

json toJson(const Agreement& a) {
  return {{"queries", a.queries},
          {"fraction_within_half_voxel", a.within_half_voxel},
          {"fraction_within_one_voxel", a.within_voxel},
          {"median_distance_voxels",
           std::isfinite(a.median_voxels) ? json(a.median_voxels) : json("beyond one voxel")}};
}

// ---------------------------------------------------------------------------------------
// Child processes

void writeAll(int fd, const void* data, std::size_t size) {
  const char* bytes = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::write(fd, bytes, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw std::runtime_error(std::string("write to pipe: ") + std::strerror(errno));
    bytes += n;
    size -= std::size_t(n);
  }
}

void readAll(int fd, void* data, std::size_t size) {
  char* bytes = static_cast<char*>(data);
  while (size > 0) {
    const ssize_t n = ::read(fd, bytes, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw std::runtime_error("the benchmark child ended before sending its result");
    bytes += n;
    size -= std::size_t(n);
  }
}

struct Job {
  std::size_t setting_index = 0;
  std::string library;
  int pass = 0;
  RunRequest request;
};

RunResult runJob(const Job& job, const std::vector<io::RgbdFrame>& frames,
                 const PinholeIntrinsics& intrinsics) {
#ifdef HOBOS_WITH_OPEN3D
  if (job.library == "open3d") return runOpen3dTsdf(frames, intrinsics, job.request);
#endif
  return runHobosTsdf(frames, intrinsics, job.request);
}

// Runs the job in a forked child, which sends back its result as JSON followed by the mesh
// vertices. The parent has started no threads (no TBB, no OpenMP) before forking.
RunResult runJobInChild(const Job& job, const std::vector<io::RgbdFrame>& frames,
                        const PinholeIntrinsics& intrinsics) {
  int fds[2];
  if (::pipe(fds) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    ::close(fds[0]);
    int code = 0;
    std::string text;
    std::vector<float> vertices;
    try {
      RunResult result = runJob(job, frames, intrinsics);
      vertices = std::move(result.vertices);
      text = json(result).dump();
    } catch (const std::exception& e) {
      text = json{{"error", e.what()}}.dump();
      code = 1;
    }
    try {
      const std::uint64_t text_size = text.size(), vertex_count = vertices.size();
      writeAll(fds[1], &text_size, sizeof(text_size));
      writeAll(fds[1], text.data(), text.size());
      writeAll(fds[1], &vertex_count, sizeof(vertex_count));
      writeAll(fds[1], vertices.data(), vertices.size() * sizeof(float));
    } catch (const std::exception&) {
      code = 2;
    }
    ::close(fds[1]);
    std::fflush(nullptr);
    ::_exit(code);
  }
  ::close(fds[1]);
  std::string text;
  std::vector<float> vertices;
  std::string failure;
  try {
    std::uint64_t text_size = 0, vertex_count = 0;
    readAll(fds[0], &text_size, sizeof(text_size));
    text.resize(text_size);
    readAll(fds[0], text.data(), text.size());
    readAll(fds[0], &vertex_count, sizeof(vertex_count));
    vertices.resize(vertex_count);
    readAll(fds[0], vertices.data(), vertices.size() * sizeof(float));
  } catch (const std::exception& e) {
    failure = e.what();
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFSIGNALED(status))
    throw std::runtime_error(job.library + " run died with signal " +
                             std::to_string(WTERMSIG(status)));
  if (!failure.empty()) throw std::runtime_error(job.library + " run: " + failure);
  const json message = json::parse(text);
  if (message.contains("error"))
    throw std::runtime_error(job.library + " run failed: " + message["error"].get<std::string>());
  RunResult result = message.get<RunResult>();
  result.vertices = std::move(vertices);
  return result;
}

// ---------------------------------------------------------------------------------------
// Report

struct SettingReport {
  TsdfSetting setting;
  std::map<std::pair<std::string, int>, RunSummary> runs;  // (library, threads)
  std::optional<Agreement> hobos_to_open3d, open3d_to_hobos;
  std::vector<float> hobos_vertices, open3d_vertices;
};

// The table of one setting: a column per library and their ratio.
class SettingTable {
 public:
  SettingTable(const SettingReport& report, const std::vector<int>& threads)
      : report_(report),
        threads_(threads),
        has_hobos_(find("hobos", threads.front()) != nullptr),
        has_open3d_(find("open3d", threads.front()) != nullptr) {}

  void print(std::size_t frame_count, const PinholeIntrinsics& K, int repeats) const {
    std::printf("\n== voxel %.1f cm, truncation %.2f m: %zu frames %dx%d, %d pass(es) ==\n",
                report_.setting.voxel_size_m * 100.0, report_.setting.truncation_m, frame_count,
                K.width_px, K.height_px, repeats);
    if (both())
      printRow("", "HOBOS", "Open3D", "HOBOS/Open3D");
    else
      printRow("", has_hobos_ ? "HOBOS" : "Open3D", "", "");
    for (const int t : threads_) {
      const std::string thr = "integrate " + std::to_string(t) + " thr: ";
      row(thr + "median ms/frame", t, 2, true, [](const RunSummary& s) { return s.median_ms; });
      row(thr + "mean ms/frame", t, 2, true, [](const RunSummary& s) { return s.mean_ms; });
      row(thr + "p90 ms/frame", t, 2, true, [](const RunSummary& s) { return s.p90_ms; });
      row(thr + "total s", t, 2, true, [](const RunSummary& s) { return s.total_s; });
      row(thr + "threads reported", t, 0, false, [](const RunSummary& s) {
        const int observed = s.first().threads_observed;
        return observed > 0 ? double(observed) : std::nan("");
      });
      if (repeats > 1) printPassMedians(thr, t);
    }
    for (std::size_t i = 1; i < threads_.size(); ++i) {
      const int t0 = threads_.front(), t1 = threads_[i];
      const auto speedUp = [&](const char* library) {
        const RunSummary* a = find(library, t0);
        const RunSummary* b = find(library, t1);
        return a && b ? a->median_ms / b->median_ms : std::nan("");
      };
      printValues(
          "speed-up of the median, " + std::to_string(t0) + " -> " + std::to_string(t1) + " thr",
          speedUp("hobos"), speedUp("open3d"), 2, false);
    }
    for (const int t : threads_) {
      const std::string thr = "mesh extraction " + std::to_string(t) + " thr: ";
      row(thr + "median ms", t, 1, true, [](const RunSummary& s) { return s.mesh_ms; });
      if (has_hobos_) {
        const RunSummary* o = find("open3d", t);
        printValues(thr + "HOBOS without normals", find("hobos", t)->mesh_plain_ms,
                    o ? o->mesh_ms : std::nan(""), 1, true);
      }
    }
    const int t = threads_.front();
    row("mesh triangles", t, 0, true,
        [](const RunSummary& s) { return double(s.first().mesh_triangles); });
    row("mesh vertices", t, 0, true,
        [](const RunSummary& s) { return double(s.first().mesh_vertices); });
    row("blocks (HOBOS 8^3, Open3D units 16^3)", t, 0, false,
        [](const RunSummary& s) { return double(s.first().blocks); });
    row("voxels allocated", t, 0, true, [](const RunSummary& s) { return allocatedVoxels(s); });
    row("voxels observed (w > 0)", t, 0, true,
        [](const RunSummary& s) { return double(s.first().observed_voxels); });
    row("voxels observed within truncation", t, 0, true,
        [](const RunSummary& s) { return double(s.first().in_band_voxels); });
    row("bytes per voxel (sizeof)", t, 0, false,
        [](const RunSummary& s) { return double(s.first().voxel_bytes); });
    row("map MiB (HOBOS memoryBytes, Open3D estimate)", t, 1, true,
        [](const RunSummary& s) { return double(s.first().structure_bytes) / kMiB; });
    row("map bytes per allocated voxel", t, 2, true, [](const RunSummary& s) {
      return double(s.first().structure_bytes) / std::max(1.0, allocatedVoxels(s));
    });
    row("map bytes per observed voxel", t, 2, true, [](const RunSummary& s) {
      return double(s.first().structure_bytes) / std::max(1.0, double(s.first().observed_voxels));
    });
    row("peak RSS growth MiB, integration", t, 1, true,
        [](const RunSummary& s) { return s.rss_integration_mib; });
    row("peak RSS growth MiB, with meshing", t, 1, true,
        [](const RunSummary& s) { return s.rss_total_mib; });
    if (has_hobos_) {
      const RunResult& h = find("hobos", t)->first();
      const double n = double(frame_count);
      std::printf(
          "  HOBOS per frame: %.0f candidate blocks, %.0f updated (%.0f%%), %.0f voxel "
          "updates\n",
          double(h.candidate_blocks) / n, double(h.updated_blocks) / n,
          100.0 * double(h.updated_blocks) / std::max(1.0, double(h.candidate_blocks)),
          double(h.updated_voxels) / n);
    }
    if (report_.hobos_to_open3d)
      printAgreement("HOBOS mesh vertices near Open3D's", *report_.hobos_to_open3d);
    if (report_.open3d_to_hobos)
      printAgreement("Open3D mesh vertices near HOBOS's", *report_.open3d_to_hobos);
  }

 private:
  [[nodiscard]] bool both() const { return has_hobos_ && has_open3d_; }

  [[nodiscard]] const RunSummary* find(const std::string& library, int threads) const {
    const auto it = report_.runs.find({library, threads});
    return it == report_.runs.end() ? nullptr : &it->second;
  }

  static double allocatedVoxels(const RunSummary& s) {
    return double(s.first().blocks) * double(s.first().voxels_per_block);
  }

  static void printRow(const std::string& label, const std::string& first,
                       const std::string& second, const std::string& third) {
    if (second.empty() && third.empty())
      std::printf("  %-46s %14s\n", label.c_str(), first.c_str());
    else
      std::printf("  %-46s %14s %14s %14s\n", label.c_str(), first.c_str(), second.c_str(),
                  third.c_str());
  }

  void printValues(const std::string& label, double hobos, double open3d, int decimals,
                   bool show_ratio) const {
    if (both())
      printRow(label, fixed(hobos, decimals), fixed(open3d, decimals),
               show_ratio ? ratio(hobos, open3d) : "");
    else
      printRow(label, fixed(has_hobos_ ? hobos : open3d, decimals), "", "");
  }

  template <typename Value>
  void row(const std::string& label, int threads, int decimals, bool show_ratio,
           Value value) const {
    const RunSummary* h = find("hobos", threads);
    const RunSummary* o = find("open3d", threads);
    printValues(label, h ? value(*h) : std::nan(""), o ? value(*o) : std::nan(""), decimals,
                show_ratio);
  }

  void printPassMedians(const std::string& prefix, int threads) const {
    for (const char* library : {"hobos", "open3d"}) {
      const RunSummary* s = find(library, threads);
      if (!s) continue;
      std::string medians;
      for (const double m : s->pass_median_ms) medians += fixed(m, 2) + " ";
      std::printf("  %-46s %s\n", (prefix + library + " pass medians").c_str(), medians.c_str());
    }
  }

  static void printAgreement(const char* what, const Agreement& a) {
    std::printf(
        "  %s: %.1f%% within 0.5 voxel, %.1f%% within 1 voxel, median %s voxel "
        "(%zu vertices)\n",
        what, 100.0 * a.within_half_voxel, 100.0 * a.within_voxel,
        fixed(a.median_voxels, 3).c_str(), a.queries);
  }

  const SettingReport& report_;
  const std::vector<int>& threads_;
  bool has_hobos_, has_open3d_;
};

struct Options {
  std::string dataset;
  std::size_t first = 0;
  std::size_t frames = 300;
  std::vector<int> threads = {1, 2};
  std::optional<float> voxel_m, truncation_m;
  int repeats = 1;
  std::string only;
  bool no_fork = false;
  bool no_compare = false;
  std::string json_path;
};

int run(const Options& options, const std::string& command_line) {
  json environment;  // as started (the Open3D runs set OMP_NUM_THREADS in their child)
  for (const char* name : {"OMP_NUM_THREADS", "OMP_WAIT_POLICY", "GOMP_SPINCOUNT"}) {
    const char* value = std::getenv(name);
    environment[name] = value ? json(value) : json(nullptr);
  }
  std::vector<TsdfSetting> settings;
  if (options.voxel_m || options.truncation_m) {
    if (!options.voxel_m || !options.truncation_m)
      throw InputError("--voxel and --truncation go together (neither: the standard settings)");
    if (!(*options.voxel_m > 0.0f) || !(*options.truncation_m > 0.0f))
      throw InputError("--voxel and --truncation must be positive");
    settings.push_back({*options.voxel_m, *options.truncation_m});
  } else {
    settings = {{0.05f, 0.5f}, {0.02f, 0.1f}};
  }
  for (const int t : options.threads)
    if (t < 1) throw InputError("--threads: each thread count must be at least 1");
  if (options.repeats < 1) throw InputError("--repeats must be at least 1");
  if (options.frames < 1) throw InputError("--frames must be at least 1");

  std::vector<std::string> libraries;
  if (options.only.empty() || options.only == "hobos") libraries.push_back("hobos");
#ifdef HOBOS_WITH_OPEN3D
  if (options.only.empty() || options.only == "open3d") libraries.push_back("open3d");
#else
  if (options.only == "open3d")
    throw InputError("--only open3d: this build has no Open3D (HOBOS_WITH_OPEN3D is off)");
  std::fprintf(stderr, "note: built without Open3D, running HOBOS only\n");
#endif

  // Load everything before timing anything.
  const Clock::time_point load_start = Clock::now();
  const std::unique_ptr<io::RgbdSequence> sequence = io::openRgbdDataset(options.dataset);
  if (options.first + options.frames > sequence->size())
    throw InputError(options.dataset + ": asked for frames " + std::to_string(options.first) +
                     ".." + std::to_string(options.first + options.frames - 1) + " but it has " +
                     std::to_string(sequence->size()));
  const PinholeIntrinsics K = sequence->intrinsics();
  std::vector<io::RgbdFrame> frames;
  frames.reserve(options.frames);
  std::size_t valid_pixels = 0;
  for (std::size_t i = 0; i < options.frames; ++i) {
    frames.push_back(sequence->frame(options.first + i));
    if (frames.back().index != options.first + i)
      std::fprintf(stderr, "note: sequence entry %zu is frame number %zu (gaps in the dataset)\n",
                   options.first + i, frames.back().index);
    for (const float z : frames.back().depth.depth_m) valid_pixels += z > 0.0f;
  }
  std::printf(
      "dataset %s: frames %zu..%zu (numbers %zu..%zu), %dx%d, fx %.1f fy %.1f cx %.1f "
      "cy %.1f, %.1f%% valid depth; loaded in %.1f s\n",
      options.dataset.c_str(), options.first, options.first + options.frames - 1,
      frames.front().index, frames.back().index, K.width_px, K.height_px, K.fx_px, K.fy_px, K.cx_px,
      K.cy_px, 100.0 * double(valid_pixels) / double(frames.size() * K.width_px * K.height_px),
      millisecondsSince(load_start) / 1e3);
  std::fflush(stdout);
  if (options.no_fork)
    std::printf(
        "note: --no-fork: all runs share one process; peak RSS of later runs is "
        "understated when they reuse memory freed by earlier ones\n");

  std::vector<SettingReport> reports(settings.size());
  for (std::size_t s = 0; s < settings.size(); ++s) {
    reports[s].setting = settings[s];
    for (int pass = 0; pass < options.repeats; ++pass) {
      for (const int t : options.threads) {
        for (const std::string& library : libraries) {
          Job job;
          job.setting_index = s;
          job.library = library;
          job.pass = pass;
          job.request.setting = settings[s];
          job.request.threads = t;
          job.request.keep_vertices =
              !options.no_compare && pass == 0 && t == options.threads.front();
          std::fprintf(stderr, "[%s voxel %.3f trunc %.2f, %d thr, pass %d] ", library.c_str(),
                       settings[s].voxel_size_m, settings[s].truncation_m, t, pass + 1);
          RunResult result =
              options.no_fork ? runJob(job, frames, K) : runJobInChild(job, frames, K);
          std::fprintf(stderr, "median %.2f ms/frame, total %.2f s, mesh %.1f ms, peak +%.1f MiB\n",
                       median(result.frame_ms),
                       std::accumulate(result.frame_ms.begin(), result.frame_ms.end(), 0.0) / 1e3,
                       median(result.mesh_ms), mib(result.rss_total_bytes));
          if (job.request.keep_vertices) {
            (library == "hobos" ? reports[s].hobos_vertices : reports[s].open3d_vertices) =
                std::move(result.vertices);
          }
          result.vertices.clear();
          reports[s].runs[{library, t}].passes.push_back(std::move(result));
        }
      }
    }
    for (auto& [key, summary] : reports[s].runs) summary.summarize();
    if (!reports[s].hobos_vertices.empty() && !reports[s].open3d_vertices.empty()) {
      reports[s].hobos_to_open3d = meshAgreement(
          reports[s].hobos_vertices, reports[s].open3d_vertices, settings[s].voxel_size_m);
      reports[s].open3d_to_hobos = meshAgreement(
          reports[s].open3d_vertices, reports[s].hobos_vertices, settings[s].voxel_size_m);
    }
    reports[s].hobos_vertices = {};
    reports[s].open3d_vertices = {};
  }

  for (const SettingReport& report : reports)
    SettingTable(report, options.threads).print(frames.size(), K, options.repeats);
  std::printf(
      "\nHOBOS/Open3D < 1: HOBOS is faster or smaller. HOBOS: quadratic-decay weight, "
      "projective distance, no free-space carving, incidence limit 75 deg. Open3D: "
      "ScalableTSDFVolume(unit resolution 16, depth sampling stride 4), NoColor.\n");

  if (!options.json_path.empty()) {
    json out;
    out["command"] = command_line;
    out["dataset"] = options.dataset;
    out["first_frame"] = options.first;
    out["frames"] = frames.size();
    out["image_px"] = {K.width_px, K.height_px};
    out["intrinsics_px"] = {{"fx", K.fx_px}, {"fy", K.fy_px}, {"cx", K.cx_px}, {"cy", K.cy_px}};
    out["hardware_threads"] = std::thread::hardware_concurrency();
    out["forked_runs"] = !options.no_fork;
    out["repeats"] = options.repeats;
    const RunRequest defaults;
    out["range_m"] = {defaults.min_range_m, defaults.max_range_m};
    out["environment"] = environment;
#ifdef HOBOS_WITH_OPEN3D
    out["open3d"] = {{"version", open3dVersion()},
                     {"class", "open3d::pipelines::integration::ScalableTSDFVolume"},
                     {"volume_unit_resolution", 16},
                     {"depth_sampling_stride", 4},
                     {"color_type", "NoColor"}};
#endif
    for (const SettingReport& report : reports) {
      json setting = {{"voxel_size_m", report.setting.voxel_size_m},
                      {"truncation_m", report.setting.truncation_m}};
      for (const auto& [key, summary] : report.runs) {
        json run = summary.toJson();
        run["library"] = key.first;
        run["threads"] = key.second;
        setting["runs"].push_back(run);
      }
      for (const int t : options.threads) {
        const auto h = report.runs.find({"hobos", t});
        const auto o = report.runs.find({"open3d", t});
        if (h == report.runs.end() || o == report.runs.end()) continue;
        setting["hobos_over_open3d"][std::to_string(t) + "_threads"] = {
            {"median_ms_per_frame", h->second.median_ms / o->second.median_ms},
            {"mean_ms_per_frame", h->second.mean_ms / o->second.mean_ms},
            {"peak_rss_growth_integration",
             h->second.rss_integration_mib / o->second.rss_integration_mib},
            {"map_bytes",
             double(h->second.first().structure_bytes) / double(o->second.first().structure_bytes)},
            {"mesh_extraction_ms", h->second.mesh_ms / o->second.mesh_ms}};
      }
      if (report.hobos_to_open3d)
        setting["agreement"]["hobos_to_open3d"] = toJson(*report.hobos_to_open3d);
      if (report.open3d_to_hobos)
        setting["agreement"]["open3d_to_hobos"] = toJson(*report.open3d_to_hobos);
      out["settings"].push_back(setting);
    }
    std::ofstream file(options.json_path);
    file << out.dump(2) << "\n";
    if (!file) throw InputError("--json: cannot write " + options.json_path);
    std::printf("wrote %s\n", options.json_path.c_str());
  }
  return 0;
}

}  // namespace
}  // namespace hobos::bench

int main(int argc, char** argv) {
  hobos::bench::Options options;
  CLI::App app{"TSDF integration benchmark: HOBOS against Open3D's ScalableTSDFVolume"};
  app.add_option("--dataset", options.dataset, "RGB-D dataset folder (7-Scenes or TUM layout)")
      ->required()
      ->check(CLI::ExistingDirectory);
  app.add_option("--first", options.first, "first sequence index")->capture_default_str();
  app.add_option("--frames", options.frames, "number of frames")->capture_default_str();
  app.add_option("--threads", options.threads, "thread counts to run, e.g. 1,2")
      ->delimiter(',')
      ->capture_default_str();
  app.add_option("--voxel", options.voxel_m, "voxel size in metres (with --truncation)");
  app.add_option("--truncation", options.truncation_m, "truncation distance in metres");
  app.add_option("--repeats", options.repeats, "passes of each run")->capture_default_str();
  app.add_option("--only", options.only, "run one library only")
      ->check(CLI::IsMember({"hobos", "open3d"}));
  app.add_flag("--no-fork", options.no_fork, "run everything in this process (for profiling)");
  app.add_flag("--no-compare", options.no_compare, "skip the mesh agreement check");
  app.add_option("--json", options.json_path, "write the results as JSON to this file");
  CLI11_PARSE(app, argc, argv);

  std::string command_line;
  for (int i = 0; i < argc; ++i) command_line += (i ? " " : "") + std::string(argv[i]);
  try {
    return hobos::bench::run(options, command_line);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tsdf_vs_open3d: %s\n", e.what());
    return 1;
  }
}
