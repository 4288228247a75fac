// VK_KHR_wayland_surface and the Wayland presenter: each presented image is
// copied into a free wl_shm buffer (XRGB8888, which is B8G8R8A8 in memory),
// attached to the application's wl_surface, damaged and committed. Buffers the
// compositor still holds (no wl_buffer.release yet) are never written. FIFO
// waits for the frame callback of the previous commit, at most kFrameWait, so a
// compositor that throttles a hidden window slows presentation down instead of
// blocking it. MAILBOX does not wait (the swapchain paces it at kRefreshHz):
// the image being shown is held meanwhile, and the application must not be. libwayland-client is opened with dlopen on first
// use (no link dependency) and the protocol requests are marshalled here from
// their opcodes, not with the scanner's inline wrappers, which would need the
// interface symbols at link time. The swapchain's objects live on a private
// event queue, so the application's queue is never dispatched by Mosaic.
#define VK_USE_PLATFORM_WAYLAND_KHR
#include <dlfcn.h>
#include <errno.h>
#include <poll.h>
#include <sys/mman.h>
#include <unistd.h>
#include <wayland-client-core.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <mutex>

#include "icd/wsi.h"

using namespace mosaic;

static_assert(offsetof(WaylandSurfaceData, display) == offsetof(VkIcdSurfaceWayland, display));
static_assert(offsetof(WaylandSurfaceData, surface) == offsetof(VkIcdSurfaceWayland, surface));
static_assert(sizeof(WaylandSurfaceData) == sizeof(VkIcdSurfaceWayland));

namespace {

#define MOSAIC_WL_FUNCTIONS(X)                                                                              \
  X(wl_proxy_marshal_flags) X(wl_proxy_add_listener) X(wl_proxy_destroy) X(wl_proxy_get_version)          \
  X(wl_proxy_create_wrapper) X(wl_proxy_wrapper_destroy) X(wl_proxy_set_queue) X(wl_display_create_queue) \
  X(wl_event_queue_destroy) X(wl_display_roundtrip_queue) X(wl_display_dispatch_queue_pending)           \
  X(wl_display_prepare_read_queue) X(wl_display_read_events) X(wl_display_cancel_read)                   \
  X(wl_display_flush) X(wl_display_get_fd) X(wl_display_get_error)
#define MOSAIC_WL_INTERFACES(X) X(wl_registry_interface) X(wl_shm_interface) X(wl_shm_pool_interface) \
  X(wl_buffer_interface) X(wl_callback_interface)

// libwayland-client's entry points and interface descriptions, resolved once per process.
struct WaylandLibrary {
#define MOSAIC_DECLARE(f) decltype(&::f) f = nullptr;
  MOSAIC_WL_FUNCTIONS(MOSAIC_DECLARE)
#undef MOSAIC_DECLARE
#define MOSAIC_DECLARE(i) const wl_interface* i = nullptr;
  MOSAIC_WL_INTERFACES(MOSAIC_DECLARE)
#undef MOSAIC_DECLARE
  bool ok = false;
};

const WaylandLibrary& wl() {
  static WaylandLibrary lib;
  static std::once_flag once;
  std::call_once(once, [] {
    void* so = dlopen("libwayland-client.so.0", RTLD_NOW | RTLD_LOCAL);
    if (!so) return;
    bool ok = true;
#define MOSAIC_RESOLVE(f) ok = (lib.f = reinterpret_cast<decltype(lib.f)>(dlsym(so, #f))) && ok;
    MOSAIC_WL_FUNCTIONS(MOSAIC_RESOLVE)
    MOSAIC_WL_INTERFACES(MOSAIC_RESOLVE)
#undef MOSAIC_RESOLVE
    lib.ok = ok;  // wl_proxy_marshal_flags needs libwayland 1.20 or later
  });
  return lib;
}

// Request and event numbers, from wayland.xml.
enum : uint32_t {
  kDisplayGetRegistry = 1,
  kRegistryBind = 0,
  kShmCreatePool = 0,
  kShmPoolCreateBuffer = 0,
  kShmPoolDestroy = 1,
  kBufferDestroy = 0,
  kSurfaceAttach = 1,
  kSurfaceDamage = 2,
  kSurfaceFrame = 3,
  kSurfaceCommit = 6,
  kSurfaceDamageBuffer = 9,  // since wl_surface version 4
  kShmFormatXrgb8888 = 1,
};

// Listener tables: one function per event, in the protocol's order.
struct RegistryListener {
  void (*global)(void*, wl_proxy*, uint32_t name, const char* interface, uint32_t version);
  void (*global_remove)(void*, wl_proxy*, uint32_t name);
};
struct BufferListener {
  void (*release)(void*, wl_proxy*);
};
struct CallbackListener {
  void (*done)(void*, wl_proxy*, uint32_t);
};

using Clock = std::chrono::steady_clock;
// The longest FIFO wait for a frame callback, and the longest wait for a buffer release.
constexpr auto kFrameWait = std::chrono::milliseconds(50);
constexpr auto kReleaseWait = std::chrono::milliseconds(1000);
constexpr int kBufferCount = 3;  // one shown, one pending, one to fill

struct ShmBuffer {
  wl_proxy* buffer = nullptr;
  uint8_t* pixels = nullptr;
  size_t size = 0;
  bool busy = false;  // attached and not released by the compositor yet
};

class WaylandPresenter final : public Presenter {
 public:
  WaylandPresenter(wl_display* display, wl_proxy* surface, bool wait_frame)
      : display_(display), surface_(surface), wait_frame_(wait_frame) {}

  ~WaylandPresenter() override {
    const WaylandLibrary& w = wl();
    for (ShmBuffer& b : buffers_) {
      if (b.buffer) w.wl_proxy_marshal_flags(b.buffer, kBufferDestroy, nullptr, 1, WL_MARSHAL_FLAG_DESTROY);
      if (b.pixels) munmap(b.pixels, b.size);
    }
    if (frame_) w.wl_proxy_destroy(frame_);
    if (shm_) w.wl_proxy_destroy(shm_);  // version 1: no release request
    if (registry_) w.wl_proxy_destroy(registry_);
    if (surface_wrapper_) w.wl_proxy_wrapper_destroy(surface_wrapper_);
    if (display_wrapper_) w.wl_proxy_wrapper_destroy(display_wrapper_);
    if (queue_) {
      w.wl_display_flush(display_);
      w.wl_event_queue_destroy(queue_);
    }
  }

  // Binds wl_shm on the private queue; the reason for a failure in *result.
  bool connect(VkResult* result) {
    const WaylandLibrary& w = wl();
    *result = VK_ERROR_SURFACE_LOST_KHR;
    if (w.wl_display_get_error(display_)) MOSAIC_FAIL(false, "Wayland presentation: the display connection has failed");
    queue_ = w.wl_display_create_queue(display_);
    display_wrapper_ = static_cast<wl_proxy*>(w.wl_proxy_create_wrapper(display_));
    surface_wrapper_ = static_cast<wl_proxy*>(w.wl_proxy_create_wrapper(surface_));
    if (!queue_ || !display_wrapper_ || !surface_wrapper_) {
      *result = VK_ERROR_OUT_OF_HOST_MEMORY;
      return false;
    }
    w.wl_proxy_set_queue(display_wrapper_, queue_);
    w.wl_proxy_set_queue(surface_wrapper_, queue_);  // frame callbacks come to our queue
    registry_ = w.wl_proxy_marshal_flags(display_wrapper_, kDisplayGetRegistry, w.wl_registry_interface,
                                         w.wl_proxy_get_version(display_wrapper_), 0, nullptr);
    static const RegistryListener listener = {
        [](void* self, wl_proxy*, uint32_t name, const char* interface, uint32_t) {
          if (std::strcmp(interface, "wl_shm") == 0) static_cast<WaylandPresenter*>(self)->shm_name_ = name;
        },
        [](void*, wl_proxy*, uint32_t) {}};
    if (!registry_ || add_listener(registry_, &listener) != 0 || w.wl_display_roundtrip_queue(display_, queue_) < 0)
      MOSAIC_FAIL(false, "Wayland presentation: the registry could not be read");
    if (!shm_name_) MOSAIC_FAIL(false, "Wayland presentation: the compositor offers no wl_shm");
    shm_ = w.wl_proxy_marshal_flags(registry_, kRegistryBind, w.wl_shm_interface, 1, 0, shm_name_,
                                    w.wl_shm_interface->name, 1u, nullptr);
    if (!shm_ || w.wl_display_flush(display_) < 0) MOSAIC_FAIL(false, "Wayland presentation: wl_shm could not be bound");
    *result = VK_SUCCESS;
    return true;
  }

  bool window_extent(VkExtent2D* extent) override {
    if (lost_.load(std::memory_order_relaxed) || wl().wl_display_get_error(display_)) return false;
    *extent = {0xFFFFFFFFu, 0xFFFFFFFFu};  // the surface takes the size of its buffer
    return true;
  }

  bool show(const uint8_t* pixels, uint32_t width, uint32_t height, size_t row_pitch) override {
    if (lost_.load(std::memory_order_relaxed)) return false;
    if (!show_frame(pixels, width, height, row_pitch)) {
      lost_.store(true, std::memory_order_relaxed);
      return false;
    }
    return true;
  }

 private:
  template <class L>
  int add_listener(wl_proxy* proxy, const L* listener) {
    return wl().wl_proxy_add_listener(proxy, reinterpret_cast<void (**)(void)>(const_cast<L*>(listener)), this);
  }

  bool show_frame(const uint8_t* pixels, uint32_t width, uint32_t height, size_t row_pitch) {
    const WaylandLibrary& w = wl();
    if (w.wl_display_get_error(display_)) return false;
    if (!buffers_[0].buffer && !create_buffers(width, height)) return false;
    if (!dispatch_until(Clock::now(), [] { return false; })) return false;  // take in releases that arrived
    if (wait_frame_ && frame_) {
      if (!dispatch_until(frame_requested_ + kFrameWait, [&] { return frame_ == nullptr; })) return false;
      if (frame_) {  // throttled: go on without it; a late "done" is dropped with the proxy
        w.wl_proxy_destroy(frame_);
        frame_ = nullptr;
      }
    }
    ShmBuffer* free_buffer = nullptr;
    auto find_free = [&] {
      for (ShmBuffer& b : buffers_)
        if (!b.busy) free_buffer = &b;
      return free_buffer != nullptr;
    };
    if (!dispatch_until(Clock::now() + kReleaseWait, find_free)) return false;
    if (!free_buffer) return true;  // the compositor holds every buffer: this image is dropped unshown
    const size_t packed = size_t(width) * 4;
    for (uint32_t y = 0; y < height; ++y) std::memcpy(free_buffer->pixels + y * packed, pixels + y * row_pitch, packed);
    free_buffer->busy = true;
    w.wl_proxy_marshal_flags(surface_, kSurfaceAttach, nullptr, w.wl_proxy_get_version(surface_), 0,
                             free_buffer->buffer, 0, 0);
    if (w.wl_proxy_get_version(surface_) >= 4)
      w.wl_proxy_marshal_flags(surface_, kSurfaceDamageBuffer, nullptr, w.wl_proxy_get_version(surface_), 0, 0, 0,
                               int32_t(width), int32_t(height));
    else  // surface coordinates: the same as the buffer's at scale 1, and clipped anyway
      w.wl_proxy_marshal_flags(surface_, kSurfaceDamage, nullptr, w.wl_proxy_get_version(surface_), 0, 0, 0,
                               int32_t(width), int32_t(height));
    if (wait_frame_) {
      static const CallbackListener done = {[](void* self, wl_proxy* callback, uint32_t) {
        auto* p = static_cast<WaylandPresenter*>(self);
        wl().wl_proxy_destroy(callback);
        if (p->frame_ == callback) p->frame_ = nullptr;
      }};
      frame_ = w.wl_proxy_marshal_flags(surface_wrapper_, kSurfaceFrame, w.wl_callback_interface, 1, 0, nullptr);
      if (frame_) add_listener(frame_, &done);
      frame_requested_ = Clock::now();
    }
    w.wl_proxy_marshal_flags(surface_, kSurfaceCommit, nullptr, w.wl_proxy_get_version(surface_), 0);
    return flush();
  }

  // Each buffer has its own pool, so that the largest swapchain images (1 GiB)
  // stay within a pool's 32-bit size.
  bool create_buffers(uint32_t width, uint32_t height) {
    const WaylandLibrary& w = wl();
    static const BufferListener release = {[](void* data, wl_proxy* buffer) {
      for (ShmBuffer& b : static_cast<WaylandPresenter*>(data)->buffers_)
        if (b.buffer == buffer) b.busy = false;
    }};
    const int32_t stride = int32_t(width * 4);
    for (ShmBuffer& b : buffers_) {
      b.size = size_t(stride) * height;
      int fd = memfd_create("mosaic-wayland-swapchain", MFD_CLOEXEC);
      if (fd < 0) MOSAIC_FAIL(false, "Wayland presentation: memfd_create failed (%s)", std::strerror(errno));
      if (ftruncate(fd, off_t(b.size)) != 0) {
        close(fd);
        MOSAIC_FAIL(false, "Wayland presentation: no shared memory for a %ux%u buffer", width, height);
      }
      void* addr = mmap(nullptr, b.size, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
      if (addr == MAP_FAILED) {
        close(fd);
        MOSAIC_FAIL(false, "Wayland presentation: mmap of a %ux%u buffer failed", width, height);
      }
      b.pixels = static_cast<uint8_t*>(addr);
      wl_proxy* pool = w.wl_proxy_marshal_flags(shm_, kShmCreatePool, w.wl_shm_pool_interface, 1, 0, nullptr, fd,
                                                int32_t(b.size));
      close(fd);  // the request has been marshalled with a duplicate
      if (!pool) return false;
      b.buffer = w.wl_proxy_marshal_flags(pool, kShmPoolCreateBuffer, w.wl_buffer_interface, 1, 0, nullptr, 0,
                                          int32_t(width), int32_t(height), stride, kShmFormatXrgb8888);
      // The buffer keeps the pool's memory; the pool itself is not needed any more.
      w.wl_proxy_marshal_flags(pool, kShmPoolDestroy, nullptr, 1, WL_MARSHAL_FLAG_DESTROY);
      if (!b.buffer) return false;
      add_listener(b.buffer, &release);
    }
    return flush();
  }

  bool flush() {
    // EAGAIN: the socket is full; what is left goes out with the next flush.
    return wl().wl_display_flush(display_) >= 0 || errno == EAGAIN;
  }

  // Dispatches the private queue until done() or the deadline; false when the
  // connection fails. Reads with prepare_read/read_events, so the application's
  // thread may read the same display meanwhile.
  template <class Done>
  bool dispatch_until(Clock::time_point deadline, Done done) {
    const WaylandLibrary& w = wl();
    for (;;) {
      if (w.wl_display_dispatch_queue_pending(display_, queue_) < 0) return false;
      if (done()) return true;
      if (w.wl_display_prepare_read_queue(display_, queue_) != 0) continue;  // events arrived meanwhile
      if (!flush()) {
        w.wl_display_cancel_read(display_);
        return false;
      }
      const auto left = std::chrono::ceil<std::chrono::milliseconds>(deadline - Clock::now()).count();
      pollfd pfd{w.wl_display_get_fd(display_), POLLIN, 0};
      int n = left > 0 ? poll(&pfd, 1, int(left)) : poll(&pfd, 1, 0);
      if (n <= 0) {
        w.wl_display_cancel_read(display_);
        if (n < 0 && errno != EINTR) return false;
        if (n == 0 && left <= 0) return w.wl_display_dispatch_queue_pending(display_, queue_) >= 0;
        continue;
      }
      if (w.wl_display_read_events(display_) < 0) return false;
    }
  }

  wl_display* display_;
  wl_proxy* surface_;  // the application's, on its queue
  bool wait_frame_;
  wl_event_queue* queue_ = nullptr;
  wl_proxy* display_wrapper_ = nullptr;
  wl_proxy* surface_wrapper_ = nullptr;  // the surface, with new objects on queue_
  wl_proxy* registry_ = nullptr;
  wl_proxy* shm_ = nullptr;
  uint32_t shm_name_ = 0;
  wl_proxy* frame_ = nullptr;  // the frame callback of the last commit, until done
  Clock::time_point frame_requested_{};
  ShmBuffer buffers_[kBufferCount];
  std::atomic<bool> lost_{false};
};

}  // namespace

namespace mosaic {

std::unique_ptr<Presenter> make_wayland_presenter(const Surface* s, bool wait_frame, VkResult* result) {
  *result = VK_ERROR_SURFACE_LOST_KHR;
  if (!wl().ok) MOSAIC_FAIL(nullptr, "Wayland presentation: libwayland-client.so.0 (1.20 or later) could not be loaded");
  if (!s->wayland.display || !s->wayland.surface) MOSAIC_FAIL(nullptr, "Wayland presentation: no display or surface");
  try {
    auto p = std::make_unique<WaylandPresenter>(static_cast<wl_display*>(s->wayland.display),
                                                static_cast<wl_proxy*>(s->wayland.surface), wait_frame);
    if (!p->connect(result)) return nullptr;
    return p;
  } catch (const std::bad_alloc&) {
    *result = VK_ERROR_OUT_OF_HOST_MEMORY;
    return nullptr;
  }
}

VkResult wayland_surface_status(const Surface* s) {
  if (!wl().ok) MOSAIC_FAIL(VK_ERROR_SURFACE_LOST_KHR, "Wayland surface: libwayland-client.so.0 could not be loaded");
  if (!s->wayland.display || wl().wl_display_get_error(static_cast<wl_display*>(s->wayland.display)))
    MOSAIC_FAIL(VK_ERROR_SURFACE_LOST_KHR, "Wayland surface: the display connection has failed");
  return VK_SUCCESS;
}

}  // namespace mosaic

VKAPI_ATTR VkResult VKAPI_CALL mosaic_CreateWaylandSurfaceKHR(VkInstance instance,
                                                              const VkWaylandSurfaceCreateInfoKHR* pInfo,
                                                              const VkAllocationCallbacks* pAllocator,
                                                              VkSurfaceKHR* pSurface) {
  auto* inst = from_handle<Instance>(instance);
  Surface* s = host_new<Surface>(choose_allocator(pAllocator, inst->allocator), VK_SYSTEM_ALLOCATION_SCOPE_OBJECT);
  if (!s) MOSAIC_FAIL(VK_ERROR_OUT_OF_HOST_MEMORY, "vkCreateWaylandSurfaceKHR: out of host memory");
  s->wayland.base.platform = VK_ICD_WSI_PLATFORM_WAYLAND;
  s->wayland.display = pInfo->display;
  s->wayland.surface = pInfo->surface;
  *pSurface = reinterpret_cast<VkSurfaceKHR>(s);
  return VK_SUCCESS;
}

// Any wl_display with wl_shm works (every compositor has it); the library must load.
VKAPI_ATTR VkBool32 VKAPI_CALL mosaic_GetPhysicalDeviceWaylandPresentationSupportKHR(VkPhysicalDevice,
                                                                                     uint32_t queueFamilyIndex,
                                                                                     wl_display*) {
  return queueFamilyIndex == 0 && wl().ok;
}
