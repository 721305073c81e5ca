// A stand-in for `tandem serve`: the page's API (web/protocol/wire.js) over tandem_server,
// with images ray-cast from a few boxes and cylinders instead of the real renderer. Why it
// still exists beside the real executable (which the other browser tests drive): it is the
// server library's end-to-end test without EGL, physics or the app (browser_page_fake, a few
// seconds), and it shows that the page works against any server that speaks the wire, the
// contract a ROS bridge will serve too.
//
//   fake_workstation serve [--port N] [--data-dir DIR] [--web-root DIR] [--token T]
//
// Prints "Tandem ready: http://127.0.0.1:PORT/?token=TOKEN" once listening; stops on
// SIGINT/SIGTERM.
#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <mutex>
#include <sstream>
#include <thread>

#include "common/image_io.h"
#include "server/event_hub.h"
#include "server/http_server.h"
#include "server/json_error.h"
#include "server/mjpeg_stream.h"
#include "server/request_fields.h"

namespace tandem::fake {
namespace {

using Eigen::Vector3d;
using nlohmann::json;
using server::Method;
using server::Request;
using server::Response;

// --- A tiny ray-cast world ---------------------------------------------------------------

struct Shape {
  std::string name;
  bool cylinder = false;
  Vector3d lo, hi;  // box corners, or the cylinder's bounding box (axis vertical)
  Vector3d rgb;
  int label = 0;
};

struct Hit {
  double t = 1e30;
  Vector3d normal = Vector3d::UnitZ();
  const Shape* shape = nullptr;
};

bool IntersectBox(const Vector3d& o, const Vector3d& d, const Shape& s, Hit& hit) {
  double t0 = 1e-6, t1 = hit.t;
  int axis = -1;
  double sign = 1;
  for (int a = 0; a < 3; ++a) {
    const double inv = 1.0 / d[a];
    double near = (s.lo[a] - o[a]) * inv, far = (s.hi[a] - o[a]) * inv;
    const double face_sign = inv < 0 ? 1.0 : -1.0;
    if (near > far) std::swap(near, far);
    if (near > t0) {
      t0 = near;
      axis = a;
      sign = face_sign;
    }
    t1 = std::min(t1, far);
    if (t0 > t1) return false;
  }
  if (axis < 0) return false;
  hit.t = t0;
  hit.normal = Vector3d::Zero();
  hit.normal[axis] = sign;
  hit.shape = &s;
  return true;
}

bool IntersectCylinder(const Vector3d& o, const Vector3d& d, const Shape& s, Hit& hit) {
  const Vector3d c = (s.lo + s.hi) / 2;
  const double r = (s.hi.x() - s.lo.x()) / 2;
  bool found = false;
  // Side: solve |(o + t d - c)_xy| = r.
  const double ox = o.x() - c.x(), oy = o.y() - c.y();
  const double a = d.x() * d.x() + d.y() * d.y(), b = 2 * (ox * d.x() + oy * d.y());
  const double disc = b * b - 4 * a * (ox * ox + oy * oy - r * r);
  if (a > 1e-12 && disc >= 0) {
    const double t = (-b - std::sqrt(disc)) / (2 * a);
    const double z = o.z() + t * d.z();
    if (t > 1e-6 && t < hit.t && z >= s.lo.z() && z <= s.hi.z()) {
      hit = {t, Vector3d(ox + t * d.x(), oy + t * d.y(), 0).normalized(), &s};
      found = true;
    }
  }
  // Top cap.
  if (std::abs(d.z()) > 1e-12) {
    const double t = (s.hi.z() - o.z()) / d.z();
    const Vector3d p = o + t * d;
    if (t > 1e-6 && t < hit.t && std::hypot(p.x() - c.x(), p.y() - c.y()) <= r) {
      hit = {t, Vector3d::UnitZ(), &s};
      found = true;
    }
  }
  return found;
}

std::vector<Shape> MakeWorld() {
  const double h = 0.75;
  auto box = [](std::string n, Vector3d lo, Vector3d hi, Vector3d rgb, int label) {
    return Shape{std::move(n), false, lo, hi, rgb, label};
  };
  auto cyl = [h](std::string n, double x, double y, double r, double height, Vector3d rgb,
                 int label) {
    return Shape{std::move(n), true, {x - r, y - r, h}, {x + r, y + r, h + height}, rgb, label};
  };
  return {
      box("table", {0.55, -0.6, h - 0.04}, {1.35, 0.6, h}, {0.55, 0.42, 0.30}, 0),
      box("leg", {0.57, -0.58, 0}, {0.62, -0.53, h - 0.04}, {0.35, 0.27, 0.2}, 0),
      box("leg", {0.57, 0.53, 0}, {0.62, 0.58, h - 0.04}, {0.35, 0.27, 0.2}, 0),
      box("leg", {1.28, -0.58, 0}, {1.33, -0.53, h - 0.04}, {0.35, 0.27, 0.2}, 0),
      box("leg", {1.28, 0.53, 0}, {1.33, 0.58, h - 0.04}, {0.35, 0.27, 0.2}, 0),
      cyl("red_glass", 0.80, -0.30, 0.035, 0.12, {0.85, 0.12, 0.12}, 1),
      cyl("coffee_cup", 0.78, 0.05, 0.04, 0.09, {0.93, 0.93, 0.90}, 2),
      cyl("soup_can", 0.95, 0.30, 0.033, 0.10, {0.80, 0.25, 0.15}, 3),
      cyl("white_bowl", 1.05, -0.12, 0.08, 0.05, {0.95, 0.95, 0.97}, 4),
      box("cereal_box", {1.10, 0.10, h}, {1.16, 0.28, h + 0.25}, {0.95, 0.75, 0.15}, 5),
      cyl("bottle", 1.15, -0.38, 0.03, 0.24, {0.15, 0.55, 0.30}, 6),
      box("robot_base", {-0.30, -0.30, 0}, {0.30, 0.30, 0.30}, {0.22, 0.24, 0.28}, 0),
      box("robot_torso", {-0.15, -0.12, 0.30}, {0.10, 0.12, 1.20}, {0.70, 0.72, 0.76}, 0),
      box("robot_head", {-0.05, -0.10, 1.28}, {0.12, 0.10, 1.42}, {0.30, 0.32, 0.36}, 0),
      box("robot_arm", {0.05, -0.26, 0.95}, {0.45, -0.18, 1.02}, {0.70, 0.72, 0.76}, 0),
  };
}

struct Camera {
  Vector3d eye, forward, right, up;
  double fx, fy, cx, cy;
  int width, height;
};

Camera LookAt(const Vector3d& eye, const Vector3d& forward, int w, int h, double hfov_rad) {
  Camera c;
  c.eye = eye;
  c.forward = forward.normalized();
  c.right = c.forward.cross(Vector3d::UnitZ()).normalized();
  c.up = c.right.cross(c.forward);
  c.width = w;
  c.height = h;
  c.fx = c.fy = (w / 2.0) / std::tan(hfov_rad / 2);
  c.cx = w / 2.0;
  c.cy = h / 2.0;
  return c;
}

struct Frame {
  ImageRgb8 color;
  DepthImage depth_m;
  LabelImage labels;
};

Vector3d Shade(const Hit& hit, const Vector3d& d, const Vector3d& p) {
  const Vector3d light = Vector3d(0.4, 0.3, 1.0).normalized();
  if (!hit.shape) {
    if (d.z() < 0) {  // floor: a dim grid
      const bool line = std::fmod(std::abs(p.x()) + 0.01, 0.5) < 0.02 ||
                        std::fmod(std::abs(p.y()) + 0.01, 0.5) < 0.02;
      return line ? Vector3d(0.23, 0.25, 0.28) : Vector3d(0.15, 0.16, 0.18);
    }
    return Vector3d(0.08, 0.09, 0.11) + 0.08 * d.z() * Vector3d::Ones();
  }
  const double lambert = 0.35 + 0.65 * std::max(0.0, hit.normal.dot(light));
  return hit.shape->rgb * lambert;
}

Frame Render(const Camera& cam, const std::vector<Shape>& world, bool show_robot) {
  Frame f{ImageRgb8(cam.width, cam.height, 3), DepthImage(cam.width, cam.height, 1),
          LabelImage(cam.width, cam.height, 1)};
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) {
      const Vector3d d = (cam.forward + ((u + 0.5 - cam.cx) / cam.fx) * cam.right -
                          ((v + 0.5 - cam.cy) / cam.fy) * cam.up)
                             .normalized();
      Hit hit;
      for (const Shape& s : world) {
        if (!show_robot && s.name.rfind("robot", 0) == 0) continue;
        s.cylinder ? IntersectCylinder(cam.eye, d, s, hit) : IntersectBox(cam.eye, d, s, hit);
      }
      double t = hit.t;
      if (!hit.shape && d.z() < 0) t = -cam.eye.z() / d.z();
      const Vector3d p = cam.eye + t * d;
      const Vector3d rgb = Shade(hit, d, p);
      for (int c = 0; c < 3; ++c) {
        f.color.at(u, v, c) = static_cast<uint8_t>(std::clamp(rgb[c], 0.0, 1.0) * 255);
      }
      f.depth_m.at(u, v) =
          (hit.shape || d.z() < 0) ? static_cast<float>(t * d.dot(cam.forward)) : 0;
      f.labels.at(u, v) = hit.shape ? static_cast<uint16_t>(hit.shape->label) : 0;
    }
  }
  return f;
}

// --- Images of a frame ---------------------------------------------------------------------

std::string ToString(const std::vector<uint8_t>& bytes) { return {bytes.begin(), bytes.end()}; }

Vector3d Turbo(double x) {
  // Polynomial fit of the "turbo" colour map: dark blue (near) to dark red (far).
  x = std::clamp(x, 0.0, 1.0);
  const double r =
      0.13572138 +
      x * (4.61539260 +
           x * (-42.66032258 + x * (132.13108234 + x * (-152.94239396 + x * 59.28637943))));
  const double g =
      0.09140261 +
      x * (2.19418839 + x * (4.84296658 + x * (-14.18503333 + x * (4.27729857 + x * 2.82956604))));
  const double b =
      0.10667330 +
      x * (12.64194608 +
           x * (-60.58204836 + x * (110.36276771 + x * (-89.90310912 + x * 27.34824973))));
  return Vector3d(r, g, b).cwiseMax(0.0).cwiseMin(1.0);
}

std::string DepthPng(const DepthImage& depth) {
  ImageRgb8 out(depth.width(), depth.height(), 3);
  for (int v = 0; v < depth.height(); ++v) {
    for (int u = 0; u < depth.width(); ++u) {
      const float z = depth.at(u, v);
      const Vector3d c = z > 0 ? Turbo((z - 0.4) / 2.6) : Vector3d::Zero();
      for (int k = 0; k < 3; ++k) out.at(u, v, k) = static_cast<uint8_t>(c[k] * 255);
    }
  }
  return ToString(EncodePng(out, 1));
}

std::string Depth16Png(const DepthImage& depth) {
  ImageU16 out(depth.width(), depth.height(), 1);
  for (size_t i = 0; i < depth.size(); ++i) {
    out.data()[i] = static_cast<uint16_t>(std::min(65535.0f, depth.data()[i] * 1000.0f));
  }
  return ToString(EncodePng16(out, 1));
}

std::string LabelsPng(const LabelImage& labels) {
  ImageRgb8 out(labels.width(), labels.height(), 3);
  for (int v = 0; v < labels.height(); ++v) {
    for (int u = 0; u < labels.width(); ++u) {
      const int l = labels.at(u, v);
      for (int k = 0; k < 3; ++k)
        out.at(u, v, k) = l ? static_cast<uint8_t>(60 + (l * (53 + 71 * k)) % 196) : 0;
    }
  }
  return ToString(EncodePng(out, 1));
}

std::string CloudPcd(const Frame& f, const Camera& cam) {
  std::ostringstream os;
  os << "# .PCD v0.7 - fake workstation\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n"
     << "COUNT 1 1 1\nWIDTH " << cam.width << "\nHEIGHT " << cam.height
     << "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << cam.width * cam.height << "\nDATA ascii\n";
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) {
      const float z = f.depth_m.at(u, v);
      if (z <= 0) {
        os << "nan nan nan\n";
        continue;
      }
      os << (u - cam.cx) / cam.fx * z << " " << (v - cam.cy) / cam.fy * z << " " << z << "\n";
    }
  }
  return os.str();
}

// --- The workstation state -----------------------------------------------------------------

constexpr double kPanLimits[2] = {-2.8, 2.8};
constexpr double kTiltLimits[2] = {-0.5, 1.2};
constexpr int kWidth = 640, kHeight = 480;
constexpr double kHfovRad = 58.0 * M_PI / 180.0;

struct Snapshot {
  std::string id;
  int64_t time_unix_ms;
  std::string color, depth, depth16, labels, cloud;
};

class Workstation {
 public:
  Workstation() : world_(MakeWorld()) {}

  Camera HeadCamera() const {
    std::lock_guard lock(mutex_);
    const Vector3d f(std::cos(tilt_) * std::cos(pan_), std::cos(tilt_) * std::sin(pan_),
                     -std::sin(tilt_));
    return LookAt({0.05, 0.0, 1.40}, f, kWidth, kHeight, kHfovRad);
  }
  json HeadJson() const {
    std::lock_guard lock(mutex_);
    return {{"pan_rad", pan_},
            {"tilt_rad", tilt_},
            {"pan_limits_rad", {kPanLimits[0], kPanLimits[1]}},
            {"tilt_limits_rad", {kTiltLimits[0], kTiltLimits[1]}}};
  }
  void SetHead(double pan, double tilt) {
    std::lock_guard lock(mutex_);
    pan_ = pan;
    tilt_ = tilt;
  }
  json StateJson() const;
  json SnapshotJson(const Snapshot& s) const;
  json TakeSnapshot();
  std::optional<Snapshot> Find(const std::string& id) const {
    std::lock_guard lock(mutex_);
    for (const Snapshot& s : snapshots_)
      if (s.id == id) return s;
    return std::nullopt;
  }
  json ListSnapshots() const {
    std::lock_guard lock(mutex_);
    json list = json::array();
    for (const Snapshot& s : snapshots_) list.push_back(SnapshotJson(s));
    return {{"snapshots", list}};
  }
  const std::vector<Shape>& world() const { return world_; }

 private:
  const std::vector<Shape> world_;
  mutable std::mutex mutex_;
  double pan_ = 0.0, tilt_ = 0.55;
  std::vector<Snapshot> snapshots_;
};

json Workstation::StateJson() const {
  json objects = json::array();
  for (const Shape& s : world_) {
    if (s.label == 0) continue;
    const Vector3d c = (s.lo + s.hi) / 2;
    objects.push_back({{"name", s.name},
                       {"label", s.label},
                       {"xyz_m", {c.x(), c.y(), s.lo.z()}},
                       {"rgba", {s.rgb.x(), s.rgb.y(), s.rgb.z(), 1.0}},
                       {"material", "opaque"}});
  }
  const Camera cam = HeadCamera();
  json head = HeadJson();
  return {{"scene",
           {{"name", "default_tabletop"},
            {"table", {{"height_m", 0.75}, {"size_m", {0.8, 1.2}}}},
            {"objects", objects}}},
          {"robot",
           {{"name", "fake_mobile_manipulator"},
            {"joints",
             {{{"name", "head_pan_joint"},
               {"position", head["pan_rad"]},
               {"lower", kPanLimits[0]},
               {"upper", kPanLimits[1]}},
              {{"name", "head_tilt_joint"},
               {"position", head["tilt_rad"]},
               {"lower", kTiltLimits[0]},
               {"upper", kTiltLimits[1]}}}},
            {"head", head}}},
          {"camera",
           {{"width", cam.width},
            {"height", cam.height},
            {"fx_px", cam.fx},
            {"fy_px", cam.fy},
            {"cx_px", cam.cx},
            {"cy_px", cam.cy}}},
          {"source", "sim"},
          {"renderer", "fake_workstation ray caster (tests/server)"}};
}

json Workstation::SnapshotJson(const Snapshot& s) const {
  const std::string base = "/api/v1/snapshots/" + s.id;
  return {{"id", s.id},
          {"time_unix_ms", s.time_unix_ms},
          {"width", kWidth},
          {"height", kHeight},
          {"source", "sim"},
          {"urls",
           {{"color", base + "/color.jpg"},
            {"depth", base + "/depth.png"},
            {"depth16", base + "/depth16.png"},
            {"labels", base + "/labels.png"},
            {"cloud", base + "/cloud.pcd"}}}};
}

json Workstation::TakeSnapshot() {
  const Camera cam = HeadCamera();
  const Frame f = Render(cam, world_, false);
  Snapshot s;
  s.time_unix_ms = std::chrono::duration_cast<std::chrono::milliseconds>(
                       std::chrono::system_clock::now().time_since_epoch())
                       .count();
  s.color = ToString(EncodeJpeg(f.color, 90));
  s.depth = DepthPng(f.depth_m);
  s.depth16 = Depth16Png(f.depth_m);
  s.labels = LabelsPng(f.labels);
  s.cloud = CloudPcd(f, cam);
  std::lock_guard lock(mutex_);
  char id[16];
  std::snprintf(id, sizeof(id), "s%04zu", snapshots_.size() + 1);
  s.id = id;
  snapshots_.push_back(s);
  return SnapshotJson(s);
}

// --- Routes --------------------------------------------------------------------------------

Response SnapshotFile(Workstation& ws, const Request& r, const std::string& kind) {
  auto s = ws.Find(r.path_params.at("id"));
  if (!s) {
    throw server::HttpError(404, "not_found", "no snapshot " + r.path_params.at("id"), "id");
  }
  if (kind == "color.jpg") return Response::Bytes("image/jpeg", s->color);
  if (kind == "depth.png") return Response::Bytes("image/png", s->depth);
  if (kind == "depth16.png") return Response::Bytes("image/png", s->depth16);
  if (kind == "labels.png") return Response::Bytes("image/png", s->labels);
  return Response::Bytes("text/plain", s->cloud);
}

Response OrbitView(const Workstation& ws, const Request& r) {
  const double az = server::QueryNumber(r, "azimuth_deg", 200, -3600, 3600) * M_PI / 180;
  const double el = server::QueryNumber(r, "elevation_deg", 30, -89, 89) * M_PI / 180;
  const double dist = server::QueryNumber(r, "distance_m", 3.0, 0.2, 50);
  const int w = server::QueryInt(r, "width", 480, 16, 2048);
  const int h = server::QueryInt(r, "height", 360, 16, 2048);
  Vector3d target(0.7, 0.0, 0.75);
  if (auto it = r.query.find("target"); it != r.query.end()) {
    std::istringstream is(it->second);
    char comma;
    if (!(is >> target.x() >> comma >> target.y() >> comma >> target.z())) {
      throw server::HttpError(400, "invalid_field", "target must be 'x,y,z' in meters", "target");
    }
  }
  const Vector3d eye = target + dist * Vector3d(std::cos(el) * std::cos(az),
                                                std::cos(el) * std::sin(az), std::sin(el));
  const Frame f = Render(LookAt(eye, target - eye, w, h, 50 * M_PI / 180), ws.world(), true);
  return Response::Bytes("image/jpeg", ToString(EncodeJpeg(f.color, 85)));
}

void AddRoutes(server::HttpServer& srv, Workstation& ws, server::EventHub& hub,
               server::LatestJpegSource& live) {
  srv.Handle(Method::kGet, "/api/v1/state",
             [&](const Request&) { return Response::Json(ws.StateJson()); });
  srv.Handle(Method::kPost, "/api/v1/snapshots", [&](const Request& r) {
    (void)server::OptionalBool(r.JsonBody(), "noise");
    json s = ws.TakeSnapshot();
    hub.Publish("snapshot", s);
    return Response::Json(s, 201);
  });
  srv.Handle(Method::kGet, "/api/v1/snapshots",
             [&](const Request&) { return Response::Json(ws.ListSnapshots()); });
  srv.Handle(Method::kGet, "/api/v1/snapshots/{id}", [&](const Request& r) {
    auto s = ws.Find(r.path_params.at("id"));
    if (!s)
      throw server::HttpError(404, "not_found", "no snapshot " + r.path_params.at("id"), "id");
    return Response::Json(ws.SnapshotJson(*s));
  });
  for (std::string kind : {"color.jpg", "depth.png", "depth16.png", "labels.png", "cloud.pcd"}) {
    srv.Handle(Method::kGet, "/api/v1/snapshots/{id}/" + kind,
               [&ws, kind](const Request& r) { return SnapshotFile(ws, r, kind); });
  }
  srv.Handle(Method::kGet, "/api/v1/view.jpg", [&](const Request& r) { return OrbitView(ws, r); });
  srv.Handle(Method::kPost, "/api/v1/head", [&](const Request& r) {
    const json body = r.JsonBody();
    double pan = 0, tilt = 0;
    if (body.is_object() && body.contains("look_at_m")) {
      // The fake's camera turns about its own center: aim it straight at the point.
      const json& p = body["look_at_m"];
      if (!p.is_array() || p.size() != 3 || !p[0].is_number() || !p[1].is_number() ||
          !p[2].is_number()) {
        throw server::HttpError(400, "invalid_field", "look_at_m must be [x, y, z]", "look_at_m");
      }
      const Vector3d d = Vector3d(p[0].get<double>(), p[1].get<double>(), p[2].get<double>()) -
                         Vector3d(0.05, 0.0, 1.40);
      pan = std::clamp(std::atan2(d.y(), d.x()), kPanLimits[0], kPanLimits[1]);
      tilt = std::clamp(std::atan2(-d.z(), d.head<2>().norm()), kTiltLimits[0], kTiltLimits[1]);
    } else {
      pan = server::RequireNumber(body, "pan_rad", kPanLimits[0], kPanLimits[1]);
      tilt = server::RequireNumber(body, "tilt_rad", kTiltLimits[0], kTiltLimits[1]);
    }
    ws.SetHead(pan, tilt);
    json head = ws.HeadJson();
    hub.Publish("state", {{"robot", {{"head", head}}}});
    return Response::Json(head);
  });
  srv.Handle(Method::kGet, "/api/v1/events",
             server::EventStreamHandler(hub, {}, [](const Request& r) {
               return std::make_optional(std::make_pair(
                   std::string("hello"),
                   json{{"server", "tandem 0.1 (fake)"}, {"session", r.session_id.value_or("")}}));
             }));
  srv.Handle(Method::kGet, "/api/v1/live.mjpg", server::MjpegHandler(live, {.max_fps = 10}));
}

std::atomic<bool> g_stop{false};  // set from the signal handler only

int Serve(const std::vector<std::string>& args) {
  server::ServerParams params;
  for (size_t i = 0; i + 1 < args.size(); i += 2) {
    if (args[i] == "--port")
      params.port = std::stoi(args[i + 1]);
    else if (args[i] == "--web-root")
      params.web_root = args[i + 1];
    else if (args[i] == "--token")
      params.token = args[i + 1];
    else if (args[i] != "--data-dir") {
      std::cerr << "unknown option " << args[i] << "\n";
      return 2;
    }
  }
  Workstation ws;
  server::EventHub hub;
  server::LatestJpegSource live;
  server::HttpServer srv(params);
  AddRoutes(srv, ws, hub, live);
  srv.Start();
  std::cout << "Tandem ready: " << srv.PageUrl() << std::endl;
  std::signal(SIGINT, [](int) { g_stop = true; });
  std::signal(SIGTERM, [](int) { g_stop = true; });
  // The live camera: the head view at ~8 fps, with a moving tick so frames differ.
  for (int frame = 0; !g_stop; ++frame) {
    Frame f = Render(ws.HeadCamera(), ws.world(), false);
    for (int u = 0; u < 40; ++u) {
      for (int v = kHeight - 4; v < kHeight; ++v) f.color.at((frame * 8 + u) % kWidth, v, 1) = 220;
    }
    live.Push(ToString(EncodeJpeg(f.color, 80)));
    std::this_thread::sleep_for(std::chrono::milliseconds(120));
  }
  srv.Stop();
  return 0;
}

}  // namespace
}  // namespace tandem::fake

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] != "serve") {
    std::cerr << "usage: fake_workstation serve [--port N] [--data-dir DIR] [--web-root DIR] "
                 "[--token T]\n";
    return 2;
  }
  try {
    return tandem::fake::Serve({args.begin() + 1, args.end()});
  } catch (const std::exception& e) {
    std::cerr << "fake_workstation: " << e.what() << "\n";
    return 1;
  }
}
