// Window-system integration: surfaces, the presenters that put an image on a
// window, and what surface queries and swapchains share.
#pragma once
#include <memory>

#include "icd/instance.h"

namespace mosaic {

// A VkSurfaceKHR is one of the loader's VkIcdSurface* structures (vk_icd.h) and
// nothing more: the loader may create it itself and hand it to the ICD, so no
// Mosaic state can live in it. These mirror the structures without needing the
// window systems' headers (wsi_x11.cpp checks the layouts against vk_icd.h).
struct XcbSurfaceData {
  VkIcdSurfaceBase base;
  void* connection;  // xcb_connection_t*
  uint32_t window;   // xcb_window_t
};
struct XlibSurfaceData {
  VkIcdSurfaceBase base;
  void* display;         // Display*
  unsigned long window;  // Window
};
struct WaylandSurfaceData {
  VkIcdSurfaceBase base;
  void* display;  // wl_display*
  void* surface;  // wl_surface*
};
union Surface {
  VkIcdSurfaceBase base;
  XcbSurfaceData xcb;
  XlibSurfaceData xlib;
  WaylandSurfaceData wayland;
  VkIcdSurfaceHeadless headless;
};

inline Surface* surface_of(VkSurfaceKHR s) { return reinterpret_cast<Surface*>(s); }

// Puts B8G8R8A8 pixels on a window. One per swapchain; called from the
// swapchain's presentation thread and, for the size, from the application's.
class Presenter {
 public:
  virtual ~Presenter() = default;
  // The window's size now; false when the window no longer exists. A window
  // that takes the size of what is shown on it (Wayland) gives
  // {0xFFFFFFFF, 0xFFFFFFFF}: every swapchain extent fits it.
  virtual bool window_extent(VkExtent2D* extent) = 0;
  // Shows one image (rows of width * 4 bytes, row_pitch apart) at the window's
  // top-left corner; false when the window is gone.
  virtual bool show(const uint8_t* pixels, uint32_t width, uint32_t height, size_t row_pitch) = 0;
};

// The X11 presenter of an xcb or xlib surface (wsi_x11.cpp); nullptr with the
// reason in *result when the X libraries or the connection are unusable.
std::unique_ptr<Presenter> make_x11_presenter(const Surface* surface, VkResult* result);

// The wl_shm presenter of a Wayland surface (wsi_wayland.cpp); nullptr with the
// reason in *result when libwayland-client or the display is unusable. FIFO
// swapchains (wait_frame) wait, boundedly, for the compositor's frame callback
// of the previous image before showing the next.
std::unique_ptr<Presenter> make_wayland_presenter(const Surface* surface, bool wait_frame, VkResult* result);
// VK_SUCCESS, or VK_ERROR_SURFACE_LOST_KHR when the library does not load or the
// display's connection has failed.
VkResult wayland_surface_status(const Surface* surface);

// The presenter for a window surface (not headless).
std::unique_ptr<Presenter> make_presenter(const Surface* surface, VkPresentModeKHR mode, VkResult* result);

// The window's size for the surface queries: VK_SUCCESS, or
// VK_ERROR_SURFACE_LOST_KHR when the window is gone. Headless and Wayland
// surfaces have no size of their own (the swapchain decides): {0xFFFFFFFF, 0xFFFFFFFF}.
VkResult surface_current_extent(const Surface* surface, VkExtent2D* extent);

// The formats, present modes and image usages a swapchain may use.
inline constexpr VkSurfaceFormatKHR kSurfaceFormats[] = {
    {VK_FORMAT_B8G8R8A8_UNORM, VK_COLOR_SPACE_SRGB_NONLINEAR_KHR},
    {VK_FORMAT_B8G8R8A8_SRGB, VK_COLOR_SPACE_SRGB_NONLINEAR_KHR},
};
inline constexpr VkPresentModeKHR kPresentModes[] = {
    VK_PRESENT_MODE_FIFO_KHR, VK_PRESENT_MODE_MAILBOX_KHR, VK_PRESENT_MODE_IMMEDIATE_KHR};
inline constexpr uint32_t kMinSwapchainImages = 2, kMaxSwapchainImages = 8;
inline constexpr uint32_t kMaxSwapchainExtent = 16384;
// FIFO and MAILBOX show at most one image per refresh of this rate.
inline constexpr uint32_t kRefreshHz = 60;

VkImageUsageFlags swapchain_usage_flags();
bool surface_platform_supported(const Surface* surface);

}  // namespace mosaic
