// Presenting to X11 windows on a private Xvfb (started by the test; skipped
// where there is none): the window shows exactly the cleared colour, read back
// with GetImage, through MIT-SHM and through PutImage, for xcb and xlib
// surfaces; a resized window makes presents SUBOPTIMAL and acquires
// OUT_OF_DATE; a destroyed window gives SURFACE_LOST without a crash.
#include "wsi/wsi_fixture.h"
// The window systems' headers after gtest's (Xlib's macros clash with its names).
#include <X11/Xlib-xcb.h>
#include <X11/Xlib.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>
#include <xcb/xcb.h>

#include <cstdlib>
#include <string>

// After vulkan.h and the window systems' headers.
#include <vulkan/vulkan_xcb.h>
#include <vulkan/vulkan_xlib.h>

namespace mosaic_test {
namespace {

pid_t g_xvfb = -1;
std::string g_display;

bool can_connect(const std::string& display) {
  xcb_connection_t* c = xcb_connect(display.c_str(), nullptr);
  bool ok = !xcb_connection_has_error(c);
  xcb_disconnect(c);
  return ok;
}

// Starts Xvfb on a display number unlikely to be taken (a low one may be in
// use by another server that shares the abstract socket namespace but not our
// /tmp, which Xvfb's own free-display search cannot see); tries a few.
void start_xvfb() {
  for (int attempt = 0; attempt < 5; ++attempt) {
    const int number = 200 + int((getpid() * 7 + attempt * 131) % 700);
    const std::string display = ":" + std::to_string(number);
    if (can_connect(display)) continue;  // someone's server
    pid_t pid = fork();
    if (pid == 0) {
      int devnull = open("/dev/null", O_WRONLY);
      dup2(devnull, 1);
      dup2(devnull, 2);
      execlp("Xvfb", "Xvfb", display.c_str(), "-screen", "0", "320x240x24", "-nolisten", "tcp", nullptr);
      _exit(127);
    }
    if (pid < 0) return;
    for (int i = 0; i < 250; ++i) {  // up to 5 s
      if (waitpid(pid, nullptr, WNOHANG) == pid) {
        pid = -1;  // it exited: display taken, or no Xvfb
        break;
      }
      if (can_connect(display)) {
        g_xvfb = pid;
        g_display = display;
        return;
      }
      usleep(20000);
    }
    if (pid > 0) {
      kill(pid, SIGTERM);
      waitpid(pid, nullptr, 0);
    }
  }
}

class X11Present : public WsiTest {
 protected:
  X11Present() {
    instance_extensions_ = {"VK_KHR_surface", "VK_KHR_xcb_surface", "VK_KHR_xlib_surface"};
  }
  static void SetUpTestSuite() { start_xvfb(); }
  static void TearDownTestSuite() {
    if (g_xvfb > 0) {
      kill(g_xvfb, SIGTERM);
      waitpid(g_xvfb, nullptr, 0);
      g_xvfb = -1;
    }
  }

  void SetUp() override {
    if (g_display.empty()) GTEST_SKIP() << "no Xvfb";
    WsiTest::SetUp();
  }

  void TearDown() override {
    WsiTest::TearDown();
    surface_ = VK_NULL_HANDLE;
    if (conn_) xcb_disconnect(conn_);
    if (dpy_) XCloseDisplay(dpy_);
    unsetenv("MOSAIC_X11_NO_SHM");
  }

  // A mapped window of the given size on its own xcb connection.
  void make_xcb_window(uint16_t w, uint16_t h) {
    conn_ = xcb_connect(g_display.c_str(), nullptr);
    ASSERT_EQ(0, xcb_connection_has_error(conn_)) << "cannot connect to Xvfb on " << g_display;
    xcb_screen_t* screen = xcb_setup_roots_iterator(xcb_get_setup(conn_)).data;
    window_ = xcb_generate_id(conn_);
    xcb_create_window(conn_, XCB_COPY_FROM_PARENT, window_, screen->root, 0, 0, w, h, 0,
                      XCB_WINDOW_CLASS_INPUT_OUTPUT, screen->root_visual, 0, nullptr);
    xcb_map_window(conn_, window_);
    xcb_flush(conn_);
    VkXcbSurfaceCreateInfoKHR ci{VK_STRUCTURE_TYPE_XCB_SURFACE_CREATE_INFO_KHR};
    ci.connection = conn_;
    ci.window = window_;
    ASSERT_EQ(VK_SUCCESS, vkCreateXcbSurfaceKHR(instance_, &ci, nullptr, &surface_));
  }

  void make_xlib_window(unsigned w, unsigned h) {
    dpy_ = XOpenDisplay(g_display.c_str());
    ASSERT_NE(dpy_, nullptr) << "cannot connect to Xvfb on " << g_display;
    Window win = XCreateSimpleWindow(dpy_, DefaultRootWindow(dpy_), 0, 0, w, h, 0, 0, 0);
    XMapWindow(dpy_, win);
    XSync(dpy_, False);
    window_ = xcb_window_t(win);
    conn_ = nullptr;
    VkXlibSurfaceCreateInfoKHR ci{VK_STRUCTURE_TYPE_XLIB_SURFACE_CREATE_INFO_KHR};
    ci.dpy = dpy_;
    ci.window = win;
    ASSERT_EQ(VK_SUCCESS, vkCreateXlibSurfaceKHR(instance_, &ci, nullptr, &surface_));
  }

  xcb_connection_t* reader() { return conn_ ? conn_ : XGetXCBConnection(dpy_); }

  // Polls the window until pixel (x, y) is the expected 0xRRGGBB, for up to 2 s.
  uint32_t wait_for_pixel(int16_t x, int16_t y, uint32_t want) {
    uint32_t got = 0xdeadbeef;
    for (int i = 0; i < 200; ++i) {
      xcb_get_image_reply_t* r = xcb_get_image_reply(
          reader(), xcb_get_image(reader(), XCB_IMAGE_FORMAT_Z_PIXMAP, window_, x, y, 1, 1, ~0u), nullptr);
      if (r) {
        std::memcpy(&got, xcb_get_image_data(r), 4);
        got &= 0xffffff;
        std::free(r);
      }
      if (got == want) break;
      usleep(10000);
    }
    return got;
  }

  // Clears every image to `color` and presents one frame, returning its result.
  VkResult present_color(VkSwapchainKHR sc, VkClearColorValue color) {
    if (!acquired_) {
      acquired_ = make_semaphore();
      rendered_ = make_semaphore();
      done_ = make_fence(true);
      cb_ = allocate_command_buffer();
    }
    return frame(sc, images_of(sc), acquired_, rendered_, cb_, done_, color);
  }

  void presents_exact_colour(VkPresentModeKHR mode) {
    // 101 wide: rows of the image are padded, the window's are not.
    VkSwapchainKHR sc = make_swapchain(swapchain_info(101, 75, 3, mode));
    ASSERT_NE(sc, VK_NULL_HANDLE);
    // UNORM: 1.0 -> 255, 0.5 -> 128 (round to nearest), 0.25 -> 64.
    ASSERT_EQ(VK_SUCCESS, present_color(sc, {{1.0f, 0.5f, 0.25f, 1.0f}}));
    EXPECT_EQ(0xff8040u, wait_for_pixel(0, 0, 0xff8040u));
    EXPECT_EQ(0xff8040u, wait_for_pixel(100, 74, 0xff8040u));
    ASSERT_EQ(VK_SUCCESS, present_color(sc, {{0.0f, 1.0f, 0.0f, 1.0f}}));
    EXPECT_EQ(0x00ff00u, wait_for_pixel(50, 37, 0x00ff00u));
    vkQueueWaitIdle(queue_);
  }

  xcb_connection_t* conn_ = nullptr;
  Display* dpy_ = nullptr;
  xcb_window_t window_ = 0;
  VkSemaphore acquired_ = VK_NULL_HANDLE, rendered_ = VK_NULL_HANDLE;
  VkFence done_ = VK_NULL_HANDLE;
  VkCommandBuffer cb_ = VK_NULL_HANDLE;
};

TEST_F(X11Present, XcbSharedMemory) {
  make_xcb_window(101, 75);
  VkSurfaceCapabilitiesKHR caps;
  ASSERT_EQ(VK_SUCCESS, vkGetPhysicalDeviceSurfaceCapabilitiesKHR(physical_, surface_, &caps));
  EXPECT_EQ(caps.currentExtent.width, 101u);
  EXPECT_EQ(caps.currentExtent.height, 75u);
  presents_exact_colour(VK_PRESENT_MODE_FIFO_KHR);
}

TEST_F(X11Present, XcbPutImage) {
  setenv("MOSAIC_X11_NO_SHM", "1", 1);
  make_xcb_window(101, 75);
  presents_exact_colour(VK_PRESENT_MODE_IMMEDIATE_KHR);
}

TEST_F(X11Present, Xlib) {
  make_xlib_window(101, 75);
  presents_exact_colour(VK_PRESENT_MODE_MAILBOX_KHR);
}

TEST_F(X11Present, ResizeMakesSwapchainOutOfDate) {
  make_xcb_window(64, 64);
  VkSwapchainKHR sc = make_swapchain(swapchain_info(64, 64, 2, VK_PRESENT_MODE_FIFO_KHR));
  ASSERT_NE(sc, VK_NULL_HANDLE);
  ASSERT_EQ(VK_SUCCESS, present_color(sc, {{0, 0, 1, 1}}));
  EXPECT_EQ(0x0000ffu, wait_for_pixel(10, 10, 0x0000ffu));
  uint32_t size[2] = {40, 30};
  xcb_configure_window(conn_, window_, XCB_CONFIG_WINDOW_WIDTH | XCB_CONFIG_WINDOW_HEIGHT, size);
  free(xcb_get_input_focus_reply(conn_, xcb_get_input_focus(conn_), nullptr));
  VkSurfaceCapabilitiesKHR caps;
  ASSERT_EQ(VK_SUCCESS, vkGetPhysicalDeviceSurfaceCapabilitiesKHR(physical_, surface_, &caps));
  EXPECT_EQ(caps.currentExtent.width, 40u);
  EXPECT_EQ(caps.currentExtent.height, 30u);
  uint32_t index;
  VkFence unused = make_fence(false);
  EXPECT_EQ(VK_ERROR_OUT_OF_DATE_KHR, vkAcquireNextImageKHR(device_, sc, 0, VK_NULL_HANDLE, unused, &index));
  // The application recreates the swapchain for the new size.
  VkSwapchainCreateInfoKHR ci = swapchain_info(40, 30, 2, VK_PRESENT_MODE_FIFO_KHR);
  ci.oldSwapchain = sc;
  VkSwapchainKHR sc2 = make_swapchain(ci);
  ASSERT_NE(sc2, VK_NULL_HANDLE);
  ASSERT_EQ(VK_SUCCESS, present_color(sc2, {{1, 0, 0, 1}}));
  EXPECT_EQ(0xff0000u, wait_for_pixel(39, 29, 0xff0000u));
  vkQueueWaitIdle(queue_);
}

TEST_F(X11Present, SuboptimalWhenResizedAfterAcquire) {
  make_xcb_window(64, 64);
  VkSwapchainKHR sc = make_swapchain(swapchain_info(64, 64, 2, VK_PRESENT_MODE_IMMEDIATE_KHR));
  ASSERT_NE(sc, VK_NULL_HANDLE);
  ASSERT_EQ(VK_SUCCESS, present_color(sc, {{0, 0, 1, 1}}));
  vkQueueWaitIdle(queue_);
  // Acquire, then the window changes size before the present.
  VkFence f = make_fence(false);
  uint32_t index;
  ASSERT_EQ(VK_SUCCESS, vkAcquireNextImageKHR(device_, sc, 1'000'000'000ull, VK_NULL_HANDLE, f, &index));
  vkWaitForFences(device_, 1, &f, VK_TRUE, 1'000'000'000ull);
  VkCommandBuffer cb = begin_commands();
  record_clear(cb, images_of(sc)[index], {{0, 1, 0, 1}});
  submit_and_wait(cb);
  uint32_t size[2] = {80, 48};
  xcb_configure_window(conn_, window_, XCB_CONFIG_WINDOW_WIDTH | XCB_CONFIG_WINDOW_HEIGHT, size);
  free(xcb_get_input_focus_reply(conn_, xcb_get_input_focus(conn_), nullptr));
  VkPresentInfoKHR pi{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
  pi.swapchainCount = 1;
  pi.pSwapchains = &sc;
  pi.pImageIndices = &index;
  EXPECT_EQ(VK_SUBOPTIMAL_KHR, vkQueuePresentKHR(queue_, &pi));
  vkQueueWaitIdle(queue_);
}

class X11PresentNoValidation : public X11Present {
 protected:
  X11PresentNoValidation() { use_validation_ = false; }
};

TEST_F(X11PresentNoValidation, DestroyedWindowIsSurfaceLost) {
  make_xcb_window(32, 32);
  VkSwapchainKHR sc = make_swapchain(swapchain_info(32, 32, 2, VK_PRESENT_MODE_FIFO_KHR));
  ASSERT_NE(sc, VK_NULL_HANDLE);
  ASSERT_EQ(VK_SUCCESS, present_color(sc, {{0, 1, 1, 1}}));
  VkFence f = make_fence(false);
  uint32_t index;
  ASSERT_EQ(VK_SUCCESS, vkAcquireNextImageKHR(device_, sc, 1'000'000'000ull, VK_NULL_HANDLE, f, &index));
  xcb_destroy_window(conn_, window_);
  free(xcb_get_input_focus_reply(conn_, xcb_get_input_focus(conn_), nullptr));
  VkSurfaceCapabilitiesKHR caps;
  EXPECT_EQ(VK_ERROR_SURFACE_LOST_KHR, vkGetPhysicalDeviceSurfaceCapabilitiesKHR(physical_, surface_, &caps));
  uint32_t other;
  VkFence unused = make_fence(false);
  EXPECT_EQ(VK_ERROR_SURFACE_LOST_KHR, vkAcquireNextImageKHR(device_, sc, 0, VK_NULL_HANDLE, unused, &other));
  VkPresentInfoKHR pi{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
  pi.swapchainCount = 1;
  pi.pSwapchains = &sc;
  pi.pImageIndices = &index;
  EXPECT_EQ(VK_ERROR_SURFACE_LOST_KHR, vkQueuePresentKHR(queue_, &pi));
  vkQueueWaitIdle(queue_);
  VkSwapchainCreateInfoKHR ci = swapchain_info(32, 32, 2, VK_PRESENT_MODE_FIFO_KHR);
  ci.oldSwapchain = sc;
  VkSwapchainKHR sc2 = VK_NULL_HANDLE;
  EXPECT_EQ(VK_ERROR_SURFACE_LOST_KHR, vkCreateSwapchainKHR(device_, &ci, nullptr, &sc2));
}

}  // namespace
}  // namespace mosaic_test
