#include "sensor/internal_pcl.h"

#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>

#include <cstring>
#include <stdexcept>

namespace tandem::sensor::internal {
namespace {

const pcl::PCLPointField* FindField(const pcl::PCLPointCloud2& cloud, const std::string& name) {
  for (const auto& f : cloud.fields) {
    if (f.name == name) {
      return &f;
    }
  }
  return nullptr;
}

const pcl::PCLPointField& RequireFloatField(const pcl::PCLPointCloud2& cloud,
                                            const std::string& name,
                                            const std::filesystem::path& path) {
  const pcl::PCLPointField* f = FindField(cloud, name);
  if (f == nullptr) {
    throw std::runtime_error(path.string() + ": PCD has no field \"" + name + "\"");
  }
  if (f->datatype != pcl::PCLPointField::FLOAT32 || f->count != 1) {
    throw std::runtime_error(path.string() + ": PCD field \"" + name +
                             "\" must be one FLOAT32 (TYPE F SIZE 4 COUNT 1), got datatype " +
                             std::to_string(f->datatype) + " count " + std::to_string(f->count));
  }
  return *f;
}

// An unsigned integer field of 1, 2 or 4 bytes (or a signed one, read as its value).
uint32_t ReadInteger(const uint8_t* p, uint8_t datatype) {
  switch (datatype) {
    case pcl::PCLPointField::UINT8:
      return *p;
    case pcl::PCLPointField::INT8:
      return static_cast<uint32_t>(static_cast<int8_t>(*p));
    case pcl::PCLPointField::UINT16: {
      uint16_t x;
      std::memcpy(&x, p, 2);
      return x;
    }
    case pcl::PCLPointField::INT16: {
      int16_t x;
      std::memcpy(&x, p, 2);
      return static_cast<uint32_t>(x);
    }
    default: {
      uint32_t x;
      std::memcpy(&x, p, 4);
      return x;
    }
  }
}

const pcl::PCLPointField* ColorField(const pcl::PCLPointCloud2& cloud,
                                     const std::filesystem::path& path) {
  const pcl::PCLPointField* f = FindField(cloud, "rgba");
  if (f == nullptr) {
    f = FindField(cloud, "rgb");
  }
  if (f == nullptr) {
    return nullptr;
  }
  const bool four_bytes = f->datatype == pcl::PCLPointField::FLOAT32 ||
                          f->datatype == pcl::PCLPointField::UINT32 ||
                          f->datatype == pcl::PCLPointField::INT32;
  if (!four_bytes || f->count != 1) {
    throw std::runtime_error(path.string() + ": PCD field \"" + f->name +
                             "\" must be one 4-byte value (packed 0xAARRGGBB), got datatype " +
                             std::to_string(f->datatype));
  }
  return f;
}

void CopyLabels(const pcl::PCLPointCloud2& cloud, const pcl::PCLPointField& f,
                const std::filesystem::path& path, LabelImage& labels) {
  labels.Resize(static_cast<int>(cloud.width), static_cast<int>(cloud.height), 1);
  for (size_t i = 0; i < labels.size(); ++i) {
    const uint32_t label = ReadInteger(&cloud.data[i * cloud.point_step + f.offset], f.datatype);
    if (label > 65535) {
      throw std::runtime_error(path.string() + ": PCD field \"label\" value " +
                               std::to_string(label) + " at point " + std::to_string(i) +
                               " exceeds 65535");
    }
    labels.data()[i] = static_cast<uint16_t>(label);
  }
}

void CheckExists(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw std::runtime_error(path.string() + ": no such PCD file");
  }
}

}  // namespace

PcdHeader ReadPcdHeader(const std::filesystem::path& path) {
  CheckExists(path);
  pcl::PCLPointCloud2 cloud;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0, data_type = 0;
  unsigned int data_idx = 0;
  pcl::PCDReader reader;
  if (reader.readHeader(path.string(), cloud, origin, orientation, version, data_type, data_idx) <
      0) {
    throw std::runtime_error(path.string() + ": not a readable PCD header");
  }
  PcdHeader header;
  header.width = static_cast<int>(cloud.width);
  header.height = static_cast<int>(cloud.height);
  for (const auto& f : cloud.fields) {
    header.fields.push_back(f.name);
  }
  return header;
}

PcdFrame ReadOrganizedPcd(const std::filesystem::path& path) {
  CheckExists(path);
  pcl::PCLPointCloud2 cloud;
  if (pcl::io::loadPCDFile(path.string(), cloud) < 0) {
    throw std::runtime_error(path.string() + ": PCL could not read the PCD (see PCL's log)");
  }
  if (cloud.height <= 1) {
    throw std::runtime_error(
        path.string() + ": PCD is unorganized (WIDTH " + std::to_string(cloud.width) + " HEIGHT " +
        std::to_string(cloud.height) + "); a snapshot needs an organized cloud (HEIGHT > 1)");
  }
  const auto& fx = RequireFloatField(cloud, "x", path);
  const auto& fy = RequireFloatField(cloud, "y", path);
  const auto& fz = RequireFloatField(cloud, "z", path);
  const pcl::PCLPointField* fc = ColorField(cloud, path);
  PcdFrame frame;
  frame.has_color = fc != nullptr;
  frame.cloud.width = static_cast<int>(cloud.width);
  frame.cloud.height = static_cast<int>(cloud.height);
  frame.cloud.points.resize(static_cast<size_t>(cloud.width) * cloud.height);
  for (size_t i = 0; i < frame.cloud.points.size(); ++i) {
    const uint8_t* p = &cloud.data[i * cloud.point_step];
    PointXyzRgb& q = frame.cloud.points[i];
    std::memcpy(&q.x, p + fx.offset, 4);
    std::memcpy(&q.y, p + fy.offset, 4);
    std::memcpy(&q.z, p + fz.offset, 4);
    if (fc != nullptr) {
      uint32_t rgb;
      std::memcpy(&rgb, p + fc->offset, 4);
      q.r = static_cast<uint8_t>(rgb >> 16);
      q.g = static_cast<uint8_t>(rgb >> 8);
      q.b = static_cast<uint8_t>(rgb);
    }
  }
  if (const pcl::PCLPointField* fl = FindField(cloud, "label")) {
    frame.labels.emplace();
    CopyLabels(cloud, *fl, path, *frame.labels);
  }
  return frame;
}

}  // namespace tandem::sensor::internal
