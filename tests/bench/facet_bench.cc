// Facet benchmark (issue 5, paper 001 section 4): on every organized mOSD tabletop cloud the
// object coverage, then the time of each detection step at 640x480 (median of N runs, share
// of the total), with PCL's IntegralImageNormalEstimation alone on the same frame as the
// baseline measured in the same run. Coverage is scored two ways per labelled object:
// - strict (issue 10): the best facet lying >= 80 % on the object covers >= 50 % of the
//   object's labelled pixels; the mean of that best share is printed too;
// - purity, as before: some facet of >= 200 px lies >= 80 % on the object. An
//   over-segmenting detector passes it (any small pure piece will do), hence the strict one.
// Prints tables; asserts nothing (tests/perception/facet_figures_test.cc guards the figures).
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

#include "../test_utilities/shared_data.h"
#include "common/stopwatch.h"
#include "perception/facets.h"
#include "perception/internal_facet_steps.h"
#include "sensor/recorded_source.h"

namespace {

using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;
namespace tp = tandem::perception;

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
  return tandem::testing::FilesWithExtension(dir, ".pcd");
}

// What one scene's facets do for its labelled objects (mOSD labels: 1-9 table, 10 k ..
// 10 k + 9 parts of object k).
struct SceneScore {
  int objects = 0;
  int strict = 0;   // objects whose best pure facet covers >= 50 % of them
  int covered = 0;  // objects with a facet of >= 200 px lying >= 80 % on them (as before)
  double coverage_sum = 0, any_coverage_sum = 0, purity_sum = 0;
  long majority_px = 0, facet_px = 0;  // facet pixels on their facet's majority label
};

SceneScore Score(const tp::FacetSet& set, const tandem::LabelImage& facets,
                 const tandem::LabelImage& truth) {
  std::map<int, int> object_px;
  for (uint16_t l : truth.vector())
    if (l >= 10) ++object_px[l / 10];
  std::vector<std::map<int, int>> on(set.facets.size() + 1);  // facet -> label -> px
  for (size_t i = 0; i < facets.size(); ++i)
    if (facets.data()[i]) ++on[facets.data()[i]][truth.data()[i] / 10];
  SceneScore r;
  for (const auto& [object, px] : object_px) {
    double best_purity = 0, best_coverage = 0, any_coverage = 0;
    for (const tp::Facet& f : set.facets) {
      const auto it = on[f.id].find(object);
      if (it == on[f.id].end()) continue;
      const double purity = double(it->second) / f.pixel_count;
      const double coverage = double(it->second) / px;
      any_coverage = std::max(any_coverage, coverage);
      if (purity >= 0.8) best_coverage = std::max(best_coverage, coverage);
      if (f.pixel_count >= 200) best_purity = std::max(best_purity, purity);
    }
    ++r.objects;
    r.strict += best_coverage >= 0.5;
    r.covered += best_purity >= 0.8;
    r.coverage_sum += best_coverage;
    r.any_coverage_sum += any_coverage;
    r.purity_sum += best_purity;
  }
  for (size_t id = 1; id < on.size(); ++id) {
    int top = 0;
    for (const auto& entry : on[id]) {
      top = std::max(top, entry.second);
      r.facet_px += entry.second;
    }
    r.majority_px += top;
  }
  return r;
}

void CoverageTable(const Options& o) {
  std::printf(
      "\n## Coverage on mosd-tabletop\n\n"
      "strict: the best facet lying >= 80 %% on the object covers >= 50 %% of its pixels "
      "(mean best coverage: that share; any facet: the same without the purity bound);\n"
      "purity (as before): a facet of >= 200 px lies >= 80 %% on the object.\n\n");
  std::printf(
      "| scene | objects | strict >= 50 %% | mean best coverage | any facet | purity: covered "
      "| mean best purity | facets | facet purity | ms |\n");
  std::printf("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n");
  tp::FacetImages images;
  SceneScore all;
  for (const fs::path& file : OrganizedScenes(o.mosd)) {
    tandem::Snapshot s;
    try {
      s = tandem::sensor::LoadOrganizedPcd(file);
    } catch (const std::exception& e) {
      std::printf("| %s | skipped: %s |\n", file.stem().c_str(), e.what());
      continue;
    }
    const tp::FacetSet set = tp::DetectFacets(s.depth_m, s.intrinsics, s.X_WC, o.params, images);
    const SceneScore r = Score(set, images.labels, *s.labels);
    const double n = std::max(1, r.objects);
    std::printf("| %s | %d | %d | %.3f | %.3f | %d | %.3f | %zu | %.3f | %.1f |\n",
                file.stem().c_str(), r.objects, r.strict, r.coverage_sum / n,
                r.any_coverage_sum / n, r.covered, r.purity_sum / n, set.facets.size(),
                r.facet_px ? double(r.majority_px) / r.facet_px : 0.0, set.timings.total_ms());
    all.objects += r.objects;
    all.strict += r.strict;
    all.covered += r.covered;
    all.coverage_sum += r.coverage_sum;
    all.any_coverage_sum += r.any_coverage_sum;
    all.purity_sum += r.purity_sum;
  }
  const double n = std::max(1, all.objects);
  std::printf("| all | %d | %d | %.3f | %.3f | %d | %.3f | | | |\n", all.objects, all.strict,
              all.coverage_sum / n, all.any_coverage_sum / n, all.covered, all.purity_sum / n);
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
    wall.push_back(tandem::MsSince(t0));
  }
  return {Median(wall), Median(cpu)};
}

// Each step of DetectFacets (the same internal calls, in the same order) timed on its own.
std::vector<std::pair<double, double>> StepTimes(const tandem::Snapshot& s,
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
std::pair<double, double> PclNormalsAlone(const tandem::Snapshot& s, const tp::FacetParams& p,
                                          int runs) {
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
  const tandem::Snapshot s = tandem::sensor::LoadOrganizedPcd(file);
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
