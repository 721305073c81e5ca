#include "render/internal_egl_context.h"

#include <cstdio>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "common/log.h"

namespace tandem::render::internal {
namespace {

/** Extension entry points, loaded with eglGetProcAddress (they are not exported). */
struct EglExtensions {
  std::string client;  // the client extension string
  PFNEGLGETPLATFORMDISPLAYEXTPROC get_platform_display = nullptr;
  PFNEGLQUERYDEVICESEXTPROC query_devices = nullptr;
  PFNEGLQUERYDEVICESTRINGEXTPROC query_device_string = nullptr;
};

/** True if the space-separated extension list holds `token` as a whole word. */
bool HasToken(const char* list, std::string_view token) {
  if (list == nullptr) {
    return false;
  }
  std::string_view rest(list);
  while (!rest.empty()) {
    const size_t end = rest.find(' ');
    if (rest.substr(0, end) == token) {
      return true;
    }
    if (end == std::string_view::npos) {
      break;
    }
    rest.remove_prefix(end + 1);
  }
  return false;
}

EglExtensions LoadExtensions() {
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (client == nullptr) {
    ThrowEglError("eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS)",
                  "EGL_EXT_client_extensions is missing");
  }
  EglExtensions ext;
  ext.client = client;
  if (HasToken(client, "EGL_EXT_platform_base")) {
    ext.get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
        eglGetProcAddress("eglGetPlatformDisplayEXT"));
  }
  if (HasToken(client, "EGL_EXT_device_enumeration") || HasToken(client, "EGL_EXT_device_base")) {
    ext.query_devices =
        reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
    ext.query_device_string = reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(
        eglGetProcAddress("eglQueryDeviceStringEXT"));
  }
  if (ext.get_platform_display == nullptr) {
    throw std::runtime_error(
        "EGL has no eglGetPlatformDisplayEXT (EGL_EXT_platform_base); client extensions: " +
        ext.client);
  }
  return ext;
}

enum class DeviceKind { kHardware, kUnknown, kSoftware };

/** A display to try: a platform and its native handle (an EGLDeviceEXT or none). */
struct Candidate {
  EGLenum platform;
  void* native;
  std::string name;
  DeviceKind kind;
};

/** EGL devices, classified by their extension strings. */
std::vector<Candidate> EnumerateDevices(const EglExtensions& ext) {
  if (ext.query_devices == nullptr || ext.query_device_string == nullptr) {
    return {};
  }
  EGLint count = 0;
  if (!ext.query_devices(0, nullptr, &count)) {
    ThrowEglError("eglQueryDevicesEXT(count)");
  }
  std::vector<EGLDeviceEXT> devices(static_cast<size_t>(count));
  if (count > 0 && !ext.query_devices(count, devices.data(), &count)) {
    ThrowEglError("eglQueryDevicesEXT");
  }
  std::vector<Candidate> out;
  for (EGLint i = 0; i < count; ++i) {
    const char* exts = ext.query_device_string(devices[i], EGL_EXTENSIONS);
    const bool software = HasToken(exts, "EGL_MESA_device_software");
    const char* drm = HasToken(exts, "EGL_EXT_device_drm")
                          ? ext.query_device_string(devices[i], EGL_DRM_DEVICE_FILE_EXT)
                          : nullptr;
    const bool cuda = HasToken(exts, "EGL_NV_device_cuda");
    const DeviceKind kind = software                   ? DeviceKind::kSoftware
                            : (drm != nullptr || cuda) ? DeviceKind::kHardware
                                                       : DeviceKind::kUnknown;
    std::string name = "device " + (drm != nullptr ? std::string(drm) : "#" + std::to_string(i));
    if (software) {
      name += " (software)";
    }
    out.push_back({EGL_PLATFORM_DEVICE_EXT, devices[i], name, kind});
  }
  return out;
}

/** Displays to try for `platform`, best first. */
std::vector<Candidate> Candidates(const std::string& platform, const EglExtensions& ext) {
  const char* client = ext.client.c_str();
  const std::vector<Candidate> devices = HasToken(client, "EGL_EXT_platform_device")
                                             ? EnumerateDevices(ext)
                                             : std::vector<Candidate>{};
  std::vector<Candidate> out;
  auto add_devices = [&](DeviceKind kind) {
    for (const Candidate& c : devices) {
      if (c.kind == kind) {
        out.push_back(c);
      }
    }
  };
  auto add_surfaceless = [&] {
    if (HasToken(client, "EGL_MESA_platform_surfaceless")) {
      out.push_back({EGL_PLATFORM_SURFACELESS_MESA, nullptr, "surfaceless", DeviceKind::kUnknown});
    }
  };
  if (platform == "surfaceless") {
    add_surfaceless();
  } else {
    add_devices(DeviceKind::kHardware);
    if (platform == "auto") {
      add_surfaceless();
    }
    add_devices(DeviceKind::kUnknown);
    add_devices(DeviceKind::kSoftware);
  }
  if (out.empty()) {
    throw std::runtime_error("EGL offers no display for platform '" + platform +
                             "' (needs EGL_EXT_platform_device or "
                             "EGL_MESA_platform_surfaceless); client extensions: " +
                             ext.client);
  }
  return out;
}

EGLConfig ChooseConfig(EGLDisplay display, const char* display_exts, const std::string& name) {
  // No surface is ever made, but some drivers only list configs that name one.
  for (EGLint surface_type : {EGL_PBUFFER_BIT, EGL_DONT_CARE}) {
    const EGLint attribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_SURFACE_TYPE, surface_type,
                              EGL_NONE};
    EGLConfig config = nullptr;
    EGLint n = 0;
    if (!eglChooseConfig(display, attribs, &config, 1, &n)) {
      ThrowEglError("eglChooseConfig", name);
    }
    if (n > 0) {
      return config;
    }
  }
  if (HasToken(display_exts, "EGL_KHR_no_config_context")) {
    return EGL_NO_CONFIG_KHR;
  }
  throw std::runtime_error(name + ": eglChooseConfig found no config with EGL_OPENGL_BIT");
}

struct Created {
  EGLDisplay display;
  EGLContext context;
  std::string description;
};

Created TryCreate(const EglExtensions& ext, const Candidate& c) {
  EGLDisplay display = ext.get_platform_display(c.platform, c.native, nullptr);
  if (display == EGL_NO_DISPLAY) {
    ThrowEglError("eglGetPlatformDisplayEXT", c.name);
  }
  EGLint major = 0, minor = 0;
  if (!eglInitialize(display, &major, &minor)) {
    ThrowEglError("eglInitialize", c.name);
  }
  const char* exts = eglQueryString(display, EGL_EXTENSIONS);
  if (!HasToken(exts, "EGL_KHR_surfaceless_context")) {
    throw std::runtime_error(c.name + ": display lacks EGL_KHR_surfaceless_context");
  }
  if (!HasToken(exts, "EGL_KHR_create_context") && major * 10 + minor < 15) {
    throw std::runtime_error(c.name + ": EGL " + std::to_string(major) + "." +
                             std::to_string(minor) +
                             " without EGL_KHR_create_context cannot ask for a core profile");
  }
  if (!eglBindAPI(EGL_OPENGL_API)) {
    ThrowEglError("eglBindAPI(EGL_OPENGL_API)", c.name);
  }
  const EGLConfig config = ChooseConfig(display, exts, c.name);
  const EGLint attribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                            3,
                            EGL_CONTEXT_MINOR_VERSION,
                            3,
                            EGL_CONTEXT_OPENGL_PROFILE_MASK,
                            EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                            EGL_NONE};
  EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, attribs);
  if (context == EGL_NO_CONTEXT) {
    ThrowEglError("eglCreateContext(OpenGL 3.3 core)", c.name);
  }
  if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
    const EGLint code = eglGetError();
    eglDestroyContext(display, context);
    throw std::runtime_error("eglMakeCurrent(no surface) failed: " + EglErrorString(code) + " (" +
                             c.name + ")");
  }
  return {display, context,
          "EGL " + std::to_string(major) + "." + std::to_string(minor) + " " + c.name};
}

}  // namespace

std::string EglErrorString(EGLint code) {
  const char* name = "unknown EGL error";
  switch (code) {
    case EGL_SUCCESS:
      name = "EGL_SUCCESS";
      break;
    case EGL_NOT_INITIALIZED:
      name = "EGL_NOT_INITIALIZED";
      break;
    case EGL_BAD_ACCESS:
      name = "EGL_BAD_ACCESS";
      break;
    case EGL_BAD_ALLOC:
      name = "EGL_BAD_ALLOC";
      break;
    case EGL_BAD_ATTRIBUTE:
      name = "EGL_BAD_ATTRIBUTE";
      break;
    case EGL_BAD_CONFIG:
      name = "EGL_BAD_CONFIG";
      break;
    case EGL_BAD_CONTEXT:
      name = "EGL_BAD_CONTEXT";
      break;
    case EGL_BAD_CURRENT_SURFACE:
      name = "EGL_BAD_CURRENT_SURFACE";
      break;
    case EGL_BAD_DISPLAY:
      name = "EGL_BAD_DISPLAY";
      break;
    case EGL_BAD_MATCH:
      name = "EGL_BAD_MATCH";
      break;
    case EGL_BAD_NATIVE_PIXMAP:
      name = "EGL_BAD_NATIVE_PIXMAP";
      break;
    case EGL_BAD_NATIVE_WINDOW:
      name = "EGL_BAD_NATIVE_WINDOW";
      break;
    case EGL_BAD_PARAMETER:
      name = "EGL_BAD_PARAMETER";
      break;
    case EGL_BAD_SURFACE:
      name = "EGL_BAD_SURFACE";
      break;
    case EGL_CONTEXT_LOST:
      name = "EGL_CONTEXT_LOST";
      break;
    default:
      break;
  }
  char hex[16];
  std::snprintf(hex, sizeof(hex), "0x%04X", static_cast<unsigned>(code));
  return std::string(name) + " (" + hex + ")";
}

void ThrowEglError(const std::string& call, const std::string& context) {
  std::string message = call + " failed: " + EglErrorString(eglGetError());
  if (!context.empty()) {
    message += " (" + context + ")";
  }
  throw std::runtime_error(message);
}

std::unique_ptr<EglContext> EglContext::Create(const std::string& platform) {
  if (platform != "auto" && platform != "device" && platform != "surfaceless") {
    throw std::invalid_argument("EGL platform '" + platform +
                                "' is not one of auto, device, surfaceless");
  }
  const EglExtensions ext = LoadExtensions();
  std::string failures;
  for (const Candidate& candidate : Candidates(platform, ext)) {
    try {
      Created c = TryCreate(ext, candidate);
      return std::unique_ptr<EglContext>(
          new EglContext(c.display, c.context, std::move(c.description)));
    } catch (const std::runtime_error& e) {
      failures += std::string("\n  ") + e.what();
    }
  }
  throw std::runtime_error("no EGL display gave an OpenGL 3.3 core context (platform '" + platform +
                           "'):" + failures);
}

EglContext::~EglContext() {
  // The display stays initialized: EGL displays are per process and not reference counted,
  // so eglTerminate here would pull the display from under any other Renderer using it.
  if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT) ||
      !eglDestroyContext(display_, context_)) {
    TANDEM_LOG(kWarning, "EGL context teardown failed: " << EglErrorString(eglGetError()));
  }
  eglReleaseThread();
}

}  // namespace tandem::render::internal
