#include "sensor/recorded_source.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "common/image_io.h"
#include "sensor/internal_json.h"
#include "sensor/internal_pcl.h"

namespace tandem::sensor {
namespace fs = std::filesystem;
namespace {

constexpr double kMaxFitResidualPx = 2.0;

// Least squares of t = f * a + c; returns {f, c}.
struct LineFit {
  double n = 0, sa = 0, saa = 0, st = 0, sat = 0;
  void Add(double a, double t) { n += 1, sa += a, saa += a * a, st += t, sat += a * t; }
  bool Solve(double& f, double& c) const {
    const double det = n * saa - sa * sa;
    if (!(std::abs(det) > 1e-12 * n * n)) {
      return false;
    }
    f = (n * sat - sa * st) / det;
    c = (st - f * sa) / n;
    return true;
  }
};

std::string SizeString(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

void CheckImageSize(const fs::path& path, int w, int h, const CameraIntrinsics& k,
                    const fs::path& intrinsics_path) {
  if (w != k.width || h != k.height) {
    throw std::runtime_error(path.string() + ": image is " + SizeString(w, h) + " but " +
                             intrinsics_path.string() +
                             " says width x height = " + SizeString(k.width, k.height));
  }
}

DepthImage DepthFromMillimetres(const fs::path& path) {
  ImageU16 mm;
  try {
    mm = DecodePng16(ReadFileBytes(path));
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    if (what.find(path.string()) != std::string::npos) {
      throw;
    }
    throw std::runtime_error(path.string() + ": depth PNG: " + what);
  }
  DepthImage depth(mm.width(), mm.height(), 1);
  for (size_t i = 0; i < mm.size(); ++i) {
    depth.data()[i] = mm.data()[i] * 0.001f;
  }
  return depth;
}

// Color and depth images of an organized cloud (depth = z, 0 where invalid).
void ImagesFromCloud(const internal::PcdFrame& frame, Snapshot& s) {
  const OrganizedCloud& c = frame.cloud;
  s.color.Resize(c.width, c.height, 3, 128);
  s.depth_m.Resize(c.width, c.height, 1);
  for (size_t i = 0; i < c.points.size(); ++i) {
    const PointXyzRgb& p = c.points[i];
    if (frame.has_color) {
      s.color.data()[3 * i] = p.r;
      s.color.data()[3 * i + 1] = p.g;
      s.color.data()[3 * i + 2] = p.b;
    }
    s.depth_m.data()[i] = (p.valid() && p.z > 0) ? p.z : 0.0f;
  }
}

void NameLabels(const LabelImage& labels, std::vector<std::string>& names) {
  uint16_t max_label = 0;
  for (size_t i = 0; i < labels.size(); ++i) {
    max_label = std::max(max_label, labels.data()[i]);
  }
  names.assign(static_cast<size_t>(max_label) + 1, "");
  std::vector<bool> present(names.size(), false);
  for (size_t i = 0; i < labels.size(); ++i) {
    present[labels.data()[i]] = true;
  }
  for (size_t k = 1; k < names.size(); ++k) {
    if (present[k]) {
      names[k] = "label_" + std::to_string(k);
    }
  }
}

bool HasExtension(const fs::path& p, const char* ext) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e == ext;
}

// color.png, else color.jpg, else color.jpeg (with an optional "<stem>_" prefix).
fs::path FindColor(const fs::path& dir, const std::string& prefix) {
  for (const char* ext : {".png", ".jpg", ".jpeg"}) {
    fs::path p = dir / (prefix + "color" + ext);
    if (fs::is_regular_file(p)) {
      return p;
    }
  }
  return {};
}

}  // namespace

IntrinsicsFit FitIntrinsics(const OrganizedCloud& cloud) {
  LineFit fu, fv;
  for (int v = 0; v < cloud.height; ++v) {
    for (int u = 0; u < cloud.width; ++u) {
      const PointXyzRgb& p = cloud.at(u, v);
      if (!p.valid() || !(p.z > 0)) {
        continue;
      }
      fu.Add(p.x / p.z, u);
      fv.Add(p.y / p.z, v);
    }
  }
  if (fu.n < 100) {
    throw std::runtime_error("FitIntrinsics: only " + std::to_string(static_cast<size_t>(fu.n)) +
                             " valid points (z > 0), need at least 100");
  }
  IntrinsicsFit fit;
  CameraIntrinsics& k = fit.intrinsics;
  k.width = cloud.width;
  k.height = cloud.height;
  if (!fu.Solve(k.fx_px, k.cx_px) || !fv.Solve(k.fy_px, k.cy_px)) {
    throw std::runtime_error(
        "FitIntrinsics: degenerate fit (all valid points on one row or column)");
  }
  double sum_sq = 0;
  for (int v = 0; v < cloud.height; ++v) {
    for (int u = 0; u < cloud.width; ++u) {
      const PointXyzRgb& p = cloud.at(u, v);
      if (!p.valid() || !(p.z > 0)) {
        continue;
      }
      const Eigen::Vector2d uv = k.Project(Eigen::Vector3d(p.x, p.y, p.z));
      sum_sq += (uv - Eigen::Vector2d(u, v)).squaredNorm();
    }
  }
  fit.points_used = static_cast<size_t>(fu.n);
  fit.rms_residual_px = std::sqrt(sum_sq / fu.n);
  return fit;
}

Snapshot LoadRgbdFrame(const fs::path& color_path, const fs::path& depth_png_path,
                       const fs::path& intrinsics_json_path) {
  const std::string where = intrinsics_json_path.string();
  std::vector<uint8_t> bytes = ReadFileBytes(intrinsics_json_path);
  const nlohmann::json j = internal::ParseJson(std::string(bytes.begin(), bytes.end()), where);
  // A snapshot.json keeps the intrinsics under "intrinsics"; a plain file at the top level.
  const bool nested = j.is_object() && j.contains("intrinsics");
  Snapshot s;
  s.intrinsics = internal::IntrinsicsFromJson(nested ? j["intrinsics"] : j, where);
  if (j.is_object() && j.contains("X_WC")) {
    s.X_WC = internal::PoseFromJson(j["X_WC"], where + " X_WC");
  }
  s.color = ReadColorImage(color_path);
  CheckImageSize(color_path, s.color.width(), s.color.height(), s.intrinsics, intrinsics_json_path);
  s.depth_m = DepthFromMillimetres(depth_png_path);
  CheckImageSize(depth_png_path, s.depth_m.width(), s.depth_m.height(), s.intrinsics,
                 intrinsics_json_path);
  s.source = "recorded:" + depth_png_path.string();
  BuildOrganizedCloud(s.color, s.depth_m, s.intrinsics, s.cloud_C);
  return s;
}

Snapshot LoadOrganizedPcd(const fs::path& pcd_path) {
  internal::PcdFrame frame = internal::ReadOrganizedPcd(pcd_path);
  IntrinsicsFit fit;
  try {
    fit = FitIntrinsics(frame.cloud);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(pcd_path.string() + ": " + e.what());
  }
  if (fit.rms_residual_px > kMaxFitResidualPx) {
    throw std::runtime_error(pcd_path.string() + ": points are not a pinhole projection in the " +
                             "camera's optical frame (intrinsics fit RMS residual " +
                             std::to_string(fit.rms_residual_px) + " px > " +
                             std::to_string(kMaxFitResidualPx) + " px)");
  }
  Snapshot s;
  s.source = "recorded:" + pcd_path.string();
  s.intrinsics = fit.intrinsics;
  ImagesFromCloud(frame, s);
  if (frame.labels) {
    NameLabels(*frame.labels, s.label_names);
    s.labels = std::move(frame.labels);
  }
  s.cloud_C = std::move(frame.cloud);
  return s;
}

RecordedSource::RecordedSource(const fs::path& path) {
  std::error_code ec;
  if (fs::is_regular_file(path, ec) && HasExtension(path, ".pcd")) {
    AddPcd(path);
  } else if (fs::is_directory(path, ec)) {
    ScanFolder(path);
  } else {
    throw std::runtime_error(path.string() +
                             ": recorded source is neither a .pcd file nor a folder");
  }
  if (frames_.empty()) {
    std::string why = path.string() + ": no replayable frames found";
    for (const std::string& s : skipped_) {
      why += "; skipped " + s;
    }
    throw std::runtime_error(why);
  }
}

void RecordedSource::AddPcd(const fs::path& path) {
  const internal::PcdHeader header = internal::ReadPcdHeader(path);
  if (header.height <= 1) {
    skipped_.push_back(path.string() + " (unorganized PCD, HEIGHT " +
                       std::to_string(header.height) + ")");
    return;
  }
  RecordedFrame f;
  f.name = path.stem().string();
  f.pcd = path;
  frames_.push_back(std::move(f));
}

void RecordedSource::ScanFolder(const fs::path& dir) {
  std::vector<fs::path> entries;
  for (const auto& e : fs::directory_iterator(dir)) {
    entries.push_back(e.path());
  }
  std::sort(entries.begin(), entries.end());
  const fs::path shared_intrinsics = dir / "intrinsics.json";
  for (const fs::path& p : entries) {
    const std::string name = p.filename().string();
    if (fs::is_regular_file(p) && HasExtension(p, ".pcd")) {
      AddPcd(p);
    } else if (fs::is_regular_file(p) && name.size() > 10 && name.ends_with("_depth.png")) {
      const std::string stem = name.substr(0, name.size() - 10);
      RecordedFrame f{stem, {}, FindColor(dir, stem + "_"), p, dir / (stem + "_intrinsics.json")};
      if (!fs::is_regular_file(f.intrinsics)) {
        f.intrinsics = shared_intrinsics;
      }
      if (f.color.empty() || !fs::is_regular_file(f.intrinsics)) {
        skipped_.push_back(p.string() + " (no " + stem + "_color.png|jpg or intrinsics JSON)");
      } else {
        frames_.push_back(std::move(f));
      }
    } else if (fs::is_directory(p) && fs::is_regular_file(p / "depth.png")) {
      RecordedFrame f{name, {}, FindColor(p, ""), p / "depth.png", p / "intrinsics.json"};
      if (!fs::is_regular_file(f.intrinsics)) {
        f.intrinsics = p / "snapshot.json";
      }
      if (f.color.empty() || !fs::is_regular_file(f.intrinsics)) {
        skipped_.push_back(p.string() + " (no color.png|jpg or intrinsics.json/snapshot.json)");
      } else {
        frames_.push_back(std::move(f));
      }
    }
  }
}

Snapshot RecordedSource::Load(size_t i) const {
  if (i >= frames_.size()) {
    throw std::out_of_range("RecordedSource::Load: frame " + std::to_string(i) + " of " +
                            std::to_string(frames_.size()));
  }
  const RecordedFrame& f = frames_[i];
  return f.pcd.empty() ? LoadRgbdFrame(f.color, f.depth, f.intrinsics) : LoadOrganizedPcd(f.pcd);
}

Snapshot RecordedSource::Next() {
  const size_t i = cursor_.fetch_add(1) % frames_.size();
  Snapshot s = Load(i);
  s.time_unix_ms = std::chrono::duration_cast<std::chrono::milliseconds>(
                       std::chrono::system_clock::now().time_since_epoch())
                       .count();
  return s;
}

}  // namespace tandem::sensor
