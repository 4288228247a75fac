// VK_KHR_xcb_surface and VK_KHR_xlib_surface, and the X11 presenter: images go
// to the window with MIT-SHM when the server offers it (one shared segment per
// swapchain), else with PutImage in bands that fit the request size. libxcb,
// libxcb-shm and libX11-xcb are opened with dlopen when first needed, so the ICD
// has no link dependency on them and loads on machines without X.
#define VK_USE_PLATFORM_XCB_KHR
#define VK_USE_PLATFORM_XLIB_KHR
#include <dlfcn.h>
#include <sys/ipc.h>
#include <sys/shm.h>
#include <xcb/shm.h>
#include <xcb/xcb.h>
#include <X11/Xlib-xcb.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <vector>

#include "icd/wsi.h"

using namespace mosaic;

static_assert(offsetof(XcbSurfaceData, connection) == offsetof(VkIcdSurfaceXcb, connection));
static_assert(offsetof(XcbSurfaceData, window) == offsetof(VkIcdSurfaceXcb, window));
static_assert(sizeof(XcbSurfaceData) == sizeof(VkIcdSurfaceXcb));
static_assert(offsetof(XlibSurfaceData, display) == offsetof(VkIcdSurfaceXlib, dpy));
static_assert(offsetof(XlibSurfaceData, window) == offsetof(VkIcdSurfaceXlib, window));
static_assert(sizeof(XlibSurfaceData) == sizeof(VkIcdSurfaceXlib));

namespace {

#define MOSAIC_XCB_FUNCTIONS(X)                                                                       \
  X(xcb_get_geometry) X(xcb_get_geometry_reply) X(xcb_generate_id) X(xcb_create_gc) X(xcb_free_gc) \
  X(xcb_put_image) X(xcb_flush) X(xcb_get_maximum_request_length) X(xcb_request_check)             \
  X(xcb_connection_has_error)
#define MOSAIC_SHM_FUNCTIONS(X) \
  X(xcb_shm_query_version) X(xcb_shm_query_version_reply) X(xcb_shm_attach_checked) X(xcb_shm_detach) X(xcb_shm_put_image)

// The client libraries' entry points, resolved once per process.
struct X11Library {
#define MOSAIC_DECLARE(f) decltype(&::f) f = nullptr;
  MOSAIC_XCB_FUNCTIONS(MOSAIC_DECLARE)
  MOSAIC_SHM_FUNCTIONS(MOSAIC_DECLARE)
#undef MOSAIC_DECLARE
  decltype(&::XGetXCBConnection) XGetXCBConnection = nullptr;
  bool xcb = false, shm = false;  // which parts loaded
};

template <class F>
bool resolve(void* lib, const char* name, F& out) {
  out = lib ? reinterpret_cast<F>(dlsym(lib, name)) : nullptr;
  return out != nullptr;
}

const X11Library& x11() {
  static X11Library lib;
  static std::once_flag once;
  std::call_once(once, [] {
    void* xcb = dlopen("libxcb.so.1", RTLD_NOW | RTLD_LOCAL);
    bool ok = xcb != nullptr;
#define MOSAIC_RESOLVE(f) ok = resolve(xcb, #f, lib.f) && ok;
    MOSAIC_XCB_FUNCTIONS(MOSAIC_RESOLVE)
    lib.xcb = ok;
    void* shm = dlopen("libxcb-shm.so.0", RTLD_NOW | RTLD_LOCAL);
    ok = shm != nullptr;
    MOSAIC_SHM_FUNCTIONS(MOSAIC_RESOLVE)
#undef MOSAIC_RESOLVE
    lib.shm = ok;
    resolve(dlopen("libX11-xcb.so.1", RTLD_NOW | RTLD_LOCAL), "XGetXCBConnection", lib.XGetXCBConnection);
  });
  return lib;
}

bool shm_disabled() {
  const char* v = std::getenv("MOSAIC_X11_NO_SHM");
  return v && std::strcmp(v, "0") != 0;
}

class X11Presenter final : public Presenter {
 public:
  X11Presenter(xcb_connection_t* c, xcb_window_t w) : conn_(c), window_(w) {}
  ~X11Presenter() override {
    const X11Library& x = x11();
    if (shm_addr_) {
      x.xcb_shm_detach(conn_, shm_seg_);
      shmdt(shm_addr_);
    }
    if (gc_) x.xcb_free_gc(conn_, gc_);
    x.xcb_flush(conn_);
  }

  bool window_extent(VkExtent2D* extent) override {
    uint8_t depth;
    return geometry(extent, &depth);
  }

  bool show(const uint8_t* pixels, uint32_t width, uint32_t height, size_t row_pitch) override {
    const X11Library& x = x11();
    VkExtent2D e;
    uint8_t depth = 0;
    if (!geometry(&e, &depth)) return false;
    if (depth != 24 && depth != 32) return false;  // only 32-bit-pixel TrueColor windows
    if (!gc_) {
      gc_ = x.xcb_generate_id(conn_);
      uint32_t no_exposures = 0;
      x.xcb_create_gc(conn_, gc_, window_, XCB_GC_GRAPHICS_EXPOSURES, &no_exposures);
    }
    const size_t packed = size_t(width) * 4;
    if (try_shm(width, height)) {
      for (uint32_t y = 0; y < height; ++y) std::memcpy(shm_addr_ + y * packed, pixels + y * row_pitch, packed);
      x.xcb_shm_put_image(conn_, window_, gc_, uint16_t(width), uint16_t(height), 0, 0, uint16_t(width),
                          uint16_t(height), 0, 0, depth, XCB_IMAGE_FORMAT_Z_PIXMAP, 0, shm_seg_, 0);
    } else {
      put_bands(pixels, width, height, row_pitch, depth);
    }
    // The reply comes after the server has read the pixels, so the segment
    // (and the image) may be reused once it is here.
    return geometry(&e, &depth);
  }

 private:
  bool geometry(VkExtent2D* extent, uint8_t* depth) {
    const X11Library& x = x11();
    if (x.xcb_connection_has_error(conn_)) return false;
    xcb_generic_error_t* err = nullptr;
    xcb_get_geometry_reply_t* g = x.xcb_get_geometry_reply(conn_, x.xcb_get_geometry(conn_, window_), &err);
    std::free(err);
    if (!g) return false;
    *extent = {g->width, g->height};
    *depth = g->depth;
    std::free(g);
    return true;
  }

  // Attaches a shared segment for images of this size once; false when the
  // server has no MIT-SHM or cannot attach (a remote server).
  bool try_shm(uint32_t width, uint32_t height) {
    if (shm_addr_) return true;
    const X11Library& x = x11();
    if (shm_failed_ || !x.shm || shm_disabled()) return false;
    shm_failed_ = true;
    xcb_shm_query_version_reply_t* v = x.xcb_shm_query_version_reply(conn_, x.xcb_shm_query_version(conn_), nullptr);
    if (!v) return false;
    std::free(v);
    int id = shmget(IPC_PRIVATE, size_t(width) * height * 4, IPC_CREAT | 0600);
    if (id < 0) return false;
    void* addr = shmat(id, nullptr, 0);
    if (addr == reinterpret_cast<void*>(-1)) {
      shmctl(id, IPC_RMID, nullptr);
      return false;
    }
    uint32_t seg = x.xcb_generate_id(conn_);
    xcb_generic_error_t* err = x.xcb_request_check(conn_, x.xcb_shm_attach_checked(conn_, seg, uint32_t(id), 1));
    shmctl(id, IPC_RMID, nullptr);  // freed once both sides detach
    if (err) {
      std::free(err);
      shmdt(addr);
      return false;
    }
    shm_addr_ = static_cast<uint8_t*>(addr);
    shm_seg_ = seg;
    shm_failed_ = false;
    return true;
  }

  void put_bands(const uint8_t* pixels, uint32_t width, uint32_t height, size_t row_pitch, uint8_t depth) {
    const X11Library& x = x11();
    const size_t packed = size_t(width) * 4;
    // Maximum request length is in 4-byte units; PutImage's header takes 24 bytes.
    size_t max_bytes = size_t(x.xcb_get_maximum_request_length(conn_)) * 4;
    uint32_t rows = max_bytes > 24 + packed ? uint32_t((max_bytes - 24) / packed) : 1;
    for (uint32_t y = 0; y < height; y += rows) {
      uint32_t n = std::min(rows, height - y);
      staging_.resize(packed * n);
      for (uint32_t r = 0; r < n; ++r) std::memcpy(&staging_[r * packed], pixels + (y + r) * row_pitch, packed);
      x.xcb_put_image(conn_, XCB_IMAGE_FORMAT_Z_PIXMAP, window_, gc_, uint16_t(width), uint16_t(n), 0, int16_t(y), 0,
                      depth, uint32_t(staging_.size()), staging_.data());
    }
  }

  xcb_connection_t* conn_;
  xcb_window_t window_;
  xcb_gcontext_t gc_ = 0;
  uint8_t* shm_addr_ = nullptr;
  xcb_shm_seg_t shm_seg_ = 0;
  bool shm_failed_ = false;
  std::vector<uint8_t> staging_;
};

}  // namespace

namespace mosaic {

std::unique_ptr<Presenter> make_x11_presenter(const Surface* s, VkResult* result) {
  const X11Library& x = x11();
  *result = VK_ERROR_SURFACE_LOST_KHR;
  if (!x.xcb) MOSAIC_FAIL(nullptr, "X11 presentation: libxcb.so.1 could not be loaded");
  xcb_connection_t* conn = nullptr;
  xcb_window_t window = 0;
  if (s->base.platform == VK_ICD_WSI_PLATFORM_XCB) {
    conn = static_cast<xcb_connection_t*>(s->xcb.connection);
    window = s->xcb.window;
  } else if (s->base.platform == VK_ICD_WSI_PLATFORM_XLIB) {
    if (!x.XGetXCBConnection) MOSAIC_FAIL(nullptr, "X11 presentation: libX11-xcb.so.1 could not be loaded");
    conn = x.XGetXCBConnection(static_cast<Display*>(s->xlib.display));
    window = xcb_window_t(s->xlib.window);
  }
  if (!conn) MOSAIC_FAIL(nullptr, "X11 presentation: no connection");
  try {
    auto p = std::make_unique<X11Presenter>(conn, window);
    *result = VK_SUCCESS;
    return p;
  } catch (const std::bad_alloc&) {
    *result = VK_ERROR_OUT_OF_HOST_MEMORY;
    return nullptr;
  }
}

}  // namespace mosaic

static VkResult new_surface(VkInstance instance, const VkAllocationCallbacks* pAllocator, Surface** out) {
  auto* inst = from_handle<Instance>(instance);
  *out = host_new<Surface>(choose_allocator(pAllocator, inst->allocator), VK_SYSTEM_ALLOCATION_SCOPE_OBJECT);
  if (!*out) MOSAIC_FAIL(VK_ERROR_OUT_OF_HOST_MEMORY, "creating a surface: out of host memory");
  return VK_SUCCESS;
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_CreateXcbSurfaceKHR(VkInstance instance, const VkXcbSurfaceCreateInfoKHR* pInfo,
                                                          const VkAllocationCallbacks* pAllocator,
                                                          VkSurfaceKHR* pSurface) {
  Surface* s;
  if (VkResult r = new_surface(instance, pAllocator, &s)) return r;
  s->xcb.base.platform = VK_ICD_WSI_PLATFORM_XCB;
  s->xcb.connection = pInfo->connection;
  s->xcb.window = pInfo->window;
  *pSurface = reinterpret_cast<VkSurfaceKHR>(s);
  return VK_SUCCESS;
}

VKAPI_ATTR VkResult VKAPI_CALL mosaic_CreateXlibSurfaceKHR(VkInstance instance, const VkXlibSurfaceCreateInfoKHR* pInfo,
                                                           const VkAllocationCallbacks* pAllocator,
                                                           VkSurfaceKHR* pSurface) {
  Surface* s;
  if (VkResult r = new_surface(instance, pAllocator, &s)) return r;
  s->xlib.base.platform = VK_ICD_WSI_PLATFORM_XLIB;
  s->xlib.display = pInfo->dpy;
  s->xlib.window = pInfo->window;
  *pSurface = reinterpret_cast<VkSurfaceKHR>(s);
  return VK_SUCCESS;
}

// Any visual of a 24- or 32-bit TrueColor window works; the libraries must load.
VKAPI_ATTR VkBool32 VKAPI_CALL mosaic_GetPhysicalDeviceXcbPresentationSupportKHR(VkPhysicalDevice, uint32_t family,
                                                                                 xcb_connection_t*, xcb_visualid_t) {
  return family == 0 && x11().xcb;
}

VKAPI_ATTR VkBool32 VKAPI_CALL mosaic_GetPhysicalDeviceXlibPresentationSupportKHR(VkPhysicalDevice, uint32_t family,
                                                                                  Display*, VisualID) {
  return family == 0 && x11().xcb && x11().XGetXCBConnection;
}
