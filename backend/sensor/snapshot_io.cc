#include "sensor/snapshot_io.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <tuple>

#include "common/image_io.h"
#include "sensor/false_color.h"
#include "sensor/internal_json.h"
#include "sensor/internal_pcl.h"

namespace tandem::sensor {
namespace fs = std::filesystem;
namespace {

// The cloud to write: the snapshot's own when it matches the images, else built from them.
OrganizedCloud CloudOf(const Snapshot& s) {
  if (s.cloud_C.width == s.intrinsics.width && s.cloud_C.height == s.intrinsics.height &&
      s.cloud_C.points.size() == static_cast<size_t>(s.cloud_C.width) * s.cloud_C.height) {
    return s.cloud_C;
  }
  OrganizedCloud cloud;
  BuildOrganizedCloud(s.color, s.depth_m, s.intrinsics, cloud);
  return cloud;
}

void CheckSnapshotSizes(const Snapshot& s) {
  s.intrinsics.Validate();
  auto check = [&](const char* what, int w, int h) {
    if (w != s.intrinsics.width || h != s.intrinsics.height) {
      throw std::invalid_argument("WriteSnapshotFiles: " + std::string(what) + " is " +
                                  std::to_string(w) + "x" + std::to_string(h) +
                                  ", intrinsics say " + std::to_string(s.intrinsics.width) + "x" +
                                  std::to_string(s.intrinsics.height));
    }
  };
  check("color", s.color.width(), s.color.height());
  check("depth_m", s.depth_m.width(), s.depth_m.height());
  if (s.labels) {
    check("labels", s.labels->width(), s.labels->height());
  }
}

// Range of the valid depths, for an automatic false-colour scale.
nlohmann::json SnapshotJson(const Snapshot& s, bool wrote_cloud) {
  nlohmann::json files = {"color.png", "depth.png", "depth_color.png"};
  if (s.labels) {
    files.push_back("labels.png"), files.push_back("labels16.png");
  }
  if (wrote_cloud) {
    files.push_back("cloud.pcd");
  }
  return {{"id", s.id},
          {"time_unix_ms", s.time_unix_ms},
          {"source", s.source},
          {"intrinsics", internal::IntrinsicsToJson(s.intrinsics)},
          {"X_WC", internal::PoseToJson(s.X_WC)},
          {"has_labels", s.labels.has_value()},
          {"label_names", s.label_names},
          {"files", files}};
}

void AppendText(std::vector<uint8_t>& out, const std::string& text) {
  out.insert(out.end(), text.begin(), text.end());
}

std::string ReadText(const fs::path& path) {
  const std::vector<uint8_t> bytes = ReadFileBytes(path);
  return std::string(bytes.begin(), bytes.end());
}

void RequireSize(const fs::path& path, int w, int h, const CameraIntrinsics& k) {
  if (w != k.width || h != k.height) {
    throw std::runtime_error(path.string() + ": is " + std::to_string(w) + "x" + std::to_string(h) +
                             " but snapshot.json's intrinsics say " + std::to_string(k.width) +
                             "x" + std::to_string(k.height));
  }
}

ImageU16 ReadPng16(const fs::path& path) {
  const std::vector<uint8_t> bytes = ReadFileBytes(path);
  try {
    return DecodePng16(bytes);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path.string() + ": " + e.what());
  }
}

// snapshot.json's metadata fields (everything but the images).
void ReadMetadata(const fs::path& path, Snapshot& s) {
  const std::string where = path.string();
  const nlohmann::json j = internal::ParseJson(ReadText(path), where);
  if (!j.is_object() || !j.contains("intrinsics")) {
    throw std::runtime_error(where + ": field \"intrinsics\" is missing");
  }
  s.intrinsics = internal::IntrinsicsFromJson(j["intrinsics"], where);
  if (j.contains("X_WC")) {
    s.X_WC = internal::PoseFromJson(j["X_WC"], where + " X_WC");
  }
  try {
    s.id = j.value("id", "");
    s.time_unix_ms = j.value("time_unix_ms", int64_t{0});
    s.source = j.value("source", "");
    s.label_names = j.value("label_names", std::vector<std::string>{});
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(where + ": " + e.what());
  }
}

}  // namespace

ImageU16 DepthToMillimetres(const DepthImage& depth_m) {
  ImageU16 mm(depth_m.width(), depth_m.height(), 1);
  for (size_t i = 0; i < depth_m.size(); ++i) {
    const float z = depth_m.data()[i];
    if (!(z > 0) || !std::isfinite(z)) {
      continue;
    }
    mm.data()[i] = static_cast<uint16_t>(std::min(65535.0f, std::round(z * 1000.0f)));
  }
  return mm;
}

std::vector<uint8_t> EncodeCloudPcd(const OrganizedCloud& cloud) {
  TANDEM_DEMAND(cloud.points.size() == static_cast<size_t>(cloud.width) * cloud.height);
  const std::string header =
      "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z rgb\n"
      "SIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\nWIDTH " +
      std::to_string(cloud.width) + "\nHEIGHT " + std::to_string(cloud.height) +
      "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + std::to_string(cloud.points.size()) +
      "\nDATA binary\n";
  std::vector<uint8_t> out;
  out.reserve(header.size() + 16 * cloud.points.size());
  AppendText(out, header);
  const size_t start = out.size();
  out.resize(start + 16 * cloud.points.size());
  uint8_t* dst = out.data() + start;
  for (const PointXyzRgb& p : cloud.points) {
    const uint32_t rgb = (uint32_t{p.r} << 16) | (uint32_t{p.g} << 8) | p.b;
    std::memcpy(dst, &p.x, 4);
    std::memcpy(dst + 4, &p.y, 4);
    std::memcpy(dst + 8, &p.z, 4);
    std::memcpy(dst + 12, &rgb, 4);  // PCD is little-endian, as this machine
    dst += 16;
  }
  return out;
}

std::vector<uint8_t> EncodeCloudPcd(const Snapshot& snapshot) {
  return EncodeCloudPcd(CloudOf(snapshot));
}

void WriteSnapshotFiles(const Snapshot& s, const fs::path& dir, const SnapshotWriteParams& params) {
  CheckSnapshotSizes(s);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) {
    throw std::runtime_error(dir.string() + ": cannot create folder: " + ec.message());
  }
  const int level = params.png_level;
  WriteFileBytes(dir / "color.png", EncodePng(s.color, level));
  WriteFileBytes(dir / "depth.png", EncodePng16(DepthToMillimetres(s.depth_m), level));
  double lo = params.depth_color_min_m, hi = params.depth_color_max_m;
  if (!(hi > lo)) {
    std::tie(lo, hi) = ValidDepthRange(s.depth_m);
  }
  WriteFileBytes(dir / "depth_color.png", EncodePng(FalseColorDepth(s.depth_m, lo, hi), level));
  if (s.labels) {
    WriteFileBytes(dir / "labels.png", EncodePng(LabelColors(*s.labels), level));
    WriteFileBytes(dir / "labels16.png", EncodePng16(*s.labels, level));
  }
  if (params.write_cloud) {
    WriteFileBytes(dir / "cloud.pcd", EncodeCloudPcd(s));
  }
  WriteFileText(dir / "snapshot.json", SnapshotJson(s, params.write_cloud).dump(2) + "\n");
}

Snapshot ReadSnapshotFiles(const fs::path& dir) {
  Snapshot s;
  ReadMetadata(dir / "snapshot.json", s);
  s.color = ReadColorImage(dir / "color.png");
  RequireSize(dir / "color.png", s.color.width(), s.color.height(), s.intrinsics);
  if (fs::is_regular_file(dir / "labels16.png")) {
    s.labels = ReadPng16(dir / "labels16.png");
    RequireSize(dir / "labels16.png", s.labels->width(), s.labels->height(), s.intrinsics);
  }
  if (fs::is_regular_file(dir / "cloud.pcd")) {
    internal::PcdFrame frame = internal::ReadOrganizedPcd(dir / "cloud.pcd");
    RequireSize(dir / "cloud.pcd", frame.cloud.width, frame.cloud.height, s.intrinsics);
    s.depth_m.Resize(frame.cloud.width, frame.cloud.height, 1);
    for (size_t i = 0; i < frame.cloud.points.size(); ++i) {
      const PointXyzRgb& p = frame.cloud.points[i];
      s.depth_m.data()[i] = p.valid() && p.z > 0 ? p.z : 0.0f;
    }
    s.cloud_C = std::move(frame.cloud);
    return s;
  }
  const ImageU16 mm = ReadPng16(dir / "depth.png");
  RequireSize(dir / "depth.png", mm.width(), mm.height(), s.intrinsics);
  s.depth_m.Resize(mm.width(), mm.height(), 1);
  for (size_t i = 0; i < mm.size(); ++i) {
    s.depth_m.data()[i] = mm.data()[i] * 0.001f;
  }
  BuildOrganizedCloud(s.color, s.depth_m, s.intrinsics, s.cloud_C);
  return s;
}

}  // namespace tandem::sensor
