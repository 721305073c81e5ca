// Table, objects and rows (issue 14, paper 002): the time of AnalyseTable on a 640x480 frame of
// the Doro scene (Kinect noise), beside PCL's integral-image normals + organized multi-plane
// segmentation alone in the same run (the baseline AnalyseTable builds on); then the object
// counts on the organized mOSD clouds against their labels (recorded frames: no base frame,
// up from the camera, no table height).
//   build/tests/bench/table_scene_bench [--reps N (20)] [--mosd DIR]
#include <malloc.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "../test_utilities/doro_view.h"
#include "../test_utilities/shared_data.h"
#include "common/stopwatch.h"
#include "perception/internal_table_pcl.h"
#include "perception/table_scene.h"
#include "render/render_thread.h"
#include "scene/kinematics.h"
#include "scene/scene_robot.h"
#include "scene/world.h"
#include "sensor/head_camera.h"
#include "sensor/internal_pcl.h"
#include "sensor/recorded_source.h"

namespace {

namespace fs = std::filesystem;
namespace tp = tandem::perception;

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

tandem::Snapshot DoroFrame(double table_height_m, double tilt_rad) {
  using namespace tandem;
  const scene::Scene sc = testing::WithTableAt(
      scene::LoadSceneFile(fs::path(TANDEM_SOURCE_DIR) / "scenes/doro_rows.json"), table_height_m);
  return testing::SeeAtTilt(sc, scene::LoadPlacedRobot(sc.robot), tilt_rad, 1);
}

}  // namespace

int main(int argc, char** argv) {
  // The workstation's allocator settings (backend/app/main.cc), so both sides reuse buffers.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  int reps = 20;
  std::string mosd = TANDEM_SHARED_DATA_DIR "/mosd-tabletop";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--reps" && i + 1 < argc) {
      reps = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--mosd" && i + 1 < argc) {
      mosd = argv[++i];
    } else {
      std::fprintf(stderr, "unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  const tp::TableSceneParams params;
  std::printf(
      "## AnalyseTable on the Doro scene (640x480, Kinect noise), %d reps each, median ms\n", reps);
  std::printf(
      "(PCL MPS: integral-image normals + OrganizedMultiPlaneSegmentation on every pixel)\n");
  std::printf("%-8s | %8s | %8s %8s %8s | %8s | %s\n", "table", "PCL MPS", "ours", "planes",
              "objects", "ours/PCL", "found");
  for (const double h : {0.70, 0.85, 1.00}) {
    const tandem::Snapshot s = DoroFrame(h, tp::NeckAngle(h, tp::NeckAngleParams{}));
    std::vector<double> base, ours, planes, objects;
    tp::TableScene last;
    for (int r = 0; r < reps; ++r) {
      tandem::Stopwatch t;
      const auto p = tp::internal::FindOrganizedPlanes(
          s.cloud_C, params, tp::ScaledPoints(params.plane_min_inliers, 640L * 480L));
      base.push_back(t.ms());
      last = tp::AnalyseTable(s, true, params);
      ours.push_back(last.total_ms);
      planes.push_back(last.normals_ms + last.planes_ms);
      objects.push_back(last.objects_ms);
      (void)p;
    }
    std::printf("%-8.2f | %8.1f | %8.1f %8.1f %8.1f | %8.2f | height %.3f m, %zu objects\n", h,
                Median(base), Median(ours), Median(planes), Median(objects),
                Median(ours) / Median(base), last.table_height_m.value_or(-1.0),
                last.objects.size());
  }

  std::printf("\n## mosd-tabletop (recorded Kinect clouds; up from the camera, no base frame)\n");
  std::printf("%-10s | %6s | %7s | %7s | %22s | %s\n", "cloud", "table", "objects", "labels",
              "rejected small/large/off", "ms");
  int found_tables = 0, clouds = 0, exact = 0;
  double abs_diff = 0;
  for (const auto& f : tandem::testing::FilesWithExtension(mosd, ".pcd")) {
    if (tandem::sensor::internal::ReadPcdHeader(f).height <= 1) continue;
    const tandem::sensor::internal::PcdFrame pcd = tandem::sensor::internal::ReadOrganizedPcd(f);
    const tandem::Snapshot s = tandem::sensor::LoadOrganizedPcd(f);
    // mOSD labels: 10k..10k+9 are the parts of object k (k >= 2).
    std::set<int> truth;
    for (const uint16_t l : pcd.labels->vector()) {
      if (l >= 20) truth.insert(l / 10);
    }
    const tp::TableScene t = tp::AnalyseTable(s, false, params);
    ++clouds;
    found_tables += t.table_found;
    const int n = static_cast<int>(t.objects.size()), m = static_cast<int>(truth.size());
    exact += n == m;
    abs_diff += std::abs(n - m);
    std::printf("%-10s | %6s | %7d | %7d | %12d / %3d / %3d | %.1f%s\n", f.stem().c_str(),
                t.table_found ? "yes" : "no", n, m, t.too_small, t.too_large, t.off_table,
                t.total_ms, t.table_found ? "" : (" (" + t.reason + ")").c_str());
  }
  if (clouds > 0) {
    std::printf(
        "tables found %d/%d; object count equal to the labels' in %d/%d, mean |diff| %.2f\n",
        found_tables, clouds, exact, clouds, abs_diff / clouds);
  }
  return 0;
}
