// Facet benchmark (issue 5, paper 001 section 4): on every organized mOSD tabletop cloud the
// object coverage (objects with a facet of >= 200 px lying for >= 80 % on them) and purity,
// then the time of each detection step at 640x480 (median of N runs, share of the total),
// with PCL's IntegralImageNormalEstimation alone on the same frame as the baseline measured in
// the same run. Prints tables; asserts nothing.
//
//   build/tests/bench/facet_bench [--mosd DIR] [--runs N] [--scene NAME] [--no-coverage]
//       [--set key=value]...
#include <malloc.h>
#include <pcl/features/integral_image_normal.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "perception/facets.h"
#include "perception/internal_facet_steps.h"
#include "sensor/recorded_source.h"

namespace {

using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;
namespace tp = tandem::perception;

double Ms(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

struct Options {
  std::string mosd = TANDEM_SHARED_DATA_DIR "/mosd-tabletop";
  int runs = 15;
  std::string scene = "test55";
  bool coverage = true;
  tp::FacetParams params;
};

void SetParam(tp::FacetParams& p, const std::string& kv) {
  const size_t eq = kv.find('=');
  const std::string k = kv.substr(0, eq);
  const double v = std::stod(kv.substr(eq + 1));
  if (k == "depth_jump_m")
    p.depth_jump_m = v;
  else if (k == "normal_radius_px")
    p.normal_radius_px = static_cast<int>(v);
  else if (k == "normal_max_depth_diff_m")
    p.normal_max_depth_diff_m = v;
  else if (k == "mean_shift_downscale")
    p.mean_shift_downscale = static_cast<int>(v);
  else if (k == "mean_shift_spatial_px")
    p.mean_shift_spatial_px = v;
  else if (k == "mean_shift_color")
    p.mean_shift_color = v;
  else if (k == "region_color_tolerance")
    p.region_color_tolerance = v;
  else if (k == "min_facet_px")
    p.min_facet_px = static_cast<int>(v);
  else if (k == "pcl")
    p.normal_method = v != 0 ? tp::NormalMethod::kPclIntegralImage : tp::NormalMethod::kPcaWindow;
  else
    throw std::invalid_argument("unknown parameter " + k);
}

std::vector<fs::path> OrganizedScenes(const std::string& dir) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".pcd") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

// Coverage and purity per scene (mOSD labels: 1-9 table, 10 k .. 10 k + 9 parts of object k).
void CoverageTable(const Options& o) {
  std::printf("\n## Coverage on mosd-tabletop (facets >= 200 px, >= 80 %% on one object)\n\n");
  std::printf("| scene | objects | covered | mean best purity | facets | facet purity | ms |\n");
  std::printf("| --- | ---: | ---: | ---: | ---: | ---: | ---: |\n");
  tp::FacetImages images;
  int all_objects = 0, all_covered = 0;
  for (const fs::path& file : OrganizedScenes(o.mosd)) {
    tandem::sensor::Snapshot s;
    try {
      s = tandem::sensor::LoadOrganizedPcd(file);
    } catch (const std::exception& e) {
      std::printf("| %s | skipped: %s |\n", file.stem().c_str(), e.what());
      continue;
    }
    const tp::FacetSet set = tp::DetectFacets(s.depth_m, s.intrinsics, s.X_WC, o.params, images);
    std::map<int, int> object_px;
    for (uint16_t l : s.labels->vector())
      if (l >= 10) ++object_px[l / 10];
    std::vector<std::map<int, int>> on(set.facets.size() + 1);
    for (size_t i = 0; i < images.labels.size(); ++i)
      if (images.labels.data()[i]) ++on[images.labels.data()[i]][s.labels->data()[i] / 10];
    int covered = 0;
    double purity_sum = 0;
    for (const auto& entry : object_px) {
      double best = 0;
      for (const tp::Facet& f : set.facets) {
        if (f.pixel_count < 200) continue;
        const auto it = on[f.id].find(entry.first);
        if (it != on[f.id].end()) best = std::max(best, double(it->second) / f.pixel_count);
      }
      covered += best >= 0.8;
      purity_sum += best;
    }
    // Facet purity: share of facet pixels on their facet's majority label (table counts).
    long majority = 0, total = 0;
    for (size_t id = 1; id < on.size(); ++id) {
      int top = 0, sum = 0;
      for (const auto& entry : on[id]) {
        top = std::max(top, entry.second);
        sum += entry.second;
      }
      majority += top;
      total += sum;
    }
    all_objects += static_cast<int>(object_px.size());
    all_covered += covered;
    std::printf("| %s | %zu | %d | %.3f | %zu | %.3f | %.1f |\n", file.stem().c_str(),
                object_px.size(), covered, purity_sum / std::max<size_t>(1, object_px.size()),
                set.facets.size(), total ? double(majority) / total : 0.0, set.timings.total_ms());
  }
  std::printf("| all | %d | %d | | | | |\n", all_objects, all_covered);
}

// Thread CPU time, ms: robust to other processes on a shared machine, unlike wall time.
double CpuMs() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

// Runs `step` `runs` times; median wall and CPU ms.
template <typename F>
std::pair<double, double> Time(int runs, F&& step) {
  std::vector<double> wall, cpu;
  for (int r = 0; r < runs; ++r) {
    const auto t0 = Clock::now();
    const double c0 = CpuMs();
    step();
    cpu.push_back(CpuMs() - c0);
    wall.push_back(Ms(t0));
  }
  return {Median(wall), Median(cpu)};
}

// Each step of DetectFacets (the same internal calls, in the same order) timed on its own.
std::vector<std::pair<double, double>> StepTimes(const tandem::sensor::Snapshot& s,
                                                 const tp::FacetParams& p, int runs) {
  namespace ti = tp::internal;
  tp::FacetImages im;
  tp::DetectFacets(s.depth_m, s.intrinsics, s.X_WC, p, im);  // warm-up: buffers sized
  std::vector<std::pair<double, double>> t;
  t.push_back(
      Time(runs, [&] { ti::ComputeDepthEdges(s.depth_m, p.depth_jump_m, im.depth_edges); }));
  t.push_back(Time(runs, [&] {
    ti::ComputePoints(s.depth_m, s.intrinsics, im.scratch);
    if (p.normal_method == tp::NormalMethod::kPcaWindow)
      ti::ComputePcaNormals(p.normal_radius_px, p.normal_max_depth_diff_m, im.scratch);
    else
      ti::ComputePclNormals(p.normal_radius_px, p.normal_max_depth_diff_m, im.scratch);
  }));
  t.push_back(Time(runs, [&] {
    ti::ComputeNormalImages(im.scratch, im.depth_edges, im.normals_rgb, im.overlay);
  }));
  t.push_back(Time(runs, [&] { ti::MeanShift(p, im); }));
  t.push_back(Time(runs, [&] { ti::ExtractRegions(p, im); }));
  t.push_back(Time(runs, [&] {
    const auto plane = ti::FitPlaneRansac(im.scratch.points_C, s.X_WC, 0.01, 2000);
    const auto facets = tp::AnalyzeFacets(im.labels, s.depth_m, s.intrinsics, s.X_WC,
                                          plane.value_or(tp::SupportSurface{}));
    (void)facets;
  }));
  double wall = 0, cpu = 0;
  for (const auto& [w, c] : t) wall += w, cpu += c;
  t.push_back({wall, cpu});
  return t;
}

// PCL's integral-image normals alone on a prepared cloud: the baseline.
std::pair<double, double> PclNormalsAlone(const tandem::sensor::Snapshot& s,
                                          const tp::FacetParams& p, int runs) {
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>(s.cloud_C.width, s.cloud_C.height);
  for (size_t i = 0; i < s.cloud_C.points.size(); ++i) {
    const auto& q = s.cloud_C.points[i];
    (*cloud)[i] = pcl::PointXYZ(q.x, q.y, q.z);
  }
  cloud->is_dense = false;
  pcl::IntegralImageNormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
  ne.setNormalEstimationMethod(ne.COVARIANCE_MATRIX);
  ne.setMaxDepthChangeFactor(static_cast<float>(p.normal_max_depth_diff_m / 4));
  ne.setNormalSmoothingSize(static_cast<float>(2 * p.normal_radius_px + 1));
  pcl::PointCloud<pcl::Normal> normals;
  return Time(runs, [&] {
    ne.setInputCloud(cloud);
    ne.compute(normals);
  });
}

void TimingTable(const Options& o) {
  const fs::path file = fs::path(o.mosd) / (o.scene + ".pcd");
  const tandem::sensor::Snapshot s = tandem::sensor::LoadOrganizedPcd(file);
  std::printf("\n## Time per step at %dx%d (%s, median of %d runs, one thread)\n\n",
              s.intrinsics.width, s.intrinsics.height, o.scene.c_str(), o.runs);
  tp::FacetParams pca = o.params, pcl = o.params;
  pca.normal_method = tp::NormalMethod::kPcaWindow;
  pcl.normal_method = tp::NormalMethod::kPclIntegralImage;
  const auto a = StepTimes(s, pca, o.runs), b = StepTimes(s, pcl, o.runs);
  const auto base = PclNormalsAlone(s, o.params, o.runs);
  const char* names[7] = {"depth edges", "normals",  "overlay", "mean shift",
                          "regions",     "analysis", "total"};
  std::printf("CPU ms is the thread's CPU time (what one free core would take); wall ms\n");
  std::printf("includes waiting for a core on a loaded machine.\n\n");
  std::printf(
      "| step | PCA window: CPU ms | share | wall ms | PCL normals: CPU ms | share | wall ms |\n");
  std::printf("| --- | ---: | ---: | ---: | ---: | ---: | ---: |\n");
  for (int k = 0; k < 7; ++k)
    std::printf("| %s | %.2f | %.0f %% | %.2f | %.2f | %.0f %% | %.2f |\n", names[k], a[k].second,
                100 * a[k].second / a[6].second, a[k].first, b[k].second,
                100 * b[k].second / b[6].second, b[k].first);
  std::printf(
      "\nPCL IntegralImageNormalEstimation alone (COVARIANCE_MATRIX, window %d): "
      "%.2f ms CPU, %.2f ms wall\n",
      2 * o.params.normal_radius_px + 1, base.second, base.first);
  std::printf("PCA-window normals / PCL alone (CPU): %.2f; whole detection / PCL alone: %.2f\n",
              a[1].second / base.second, a[6].second / base.second);
}

}  // namespace

int main(int argc, char** argv) {
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--mosd" && i + 1 < argc) {
      o.mosd = argv[++i];
    } else if (a == "--runs" && i + 1 < argc) {
      o.runs = std::max(1, std::stoi(argv[++i]));
    } else if (a == "--scene" && i + 1 < argc) {
      o.scene = argv[++i];
    } else if (a == "--no-coverage") {
      o.coverage = false;
    } else if (a == "--set" && i + 1 < argc) {
      SetParam(o.params, argv[++i]);
    } else {
      std::fprintf(stderr, "unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  o.params.Validate();
  setvbuf(stdout, nullptr, _IOLBF, 0);
  std::printf("# facet_bench: facets of organized RGB-D frames (paper 001, section 4)\n");
  if (o.coverage) CoverageTable(o);
  TimingTable(o);
  return 0;
}
