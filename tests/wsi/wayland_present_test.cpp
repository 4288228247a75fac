// Presenting to Wayland surfaces on a private headless weston (started by the
// test with the pixman renderer; skipped where there is no weston): surface
// queries, acquire/present loops in every present mode, a swapchain recreated
// at another size, and the compositor's own screenshot (weston-screenshooter)
// shows a window of exactly the swapchain's size in exactly the cleared colour. A surface without a
// role never gets frame callbacks: FIFO must still make progress. A compositor
// that dies gives VK_ERROR_SURFACE_LOST_KHR without a crash.
#include "wsi/wsi_fixture.h"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <wayland-client.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "tools/imagediff/png_io.h"
#include "xdg-shell-client-protocol.h"

// After vulkan.h and wayland-client.h.
#include <vulkan/vulkan_wayland.h>

namespace mosaic_test {
namespace {

constexpr int kOutputWidth = 640, kOutputHeight = 480;

std::string g_runtime_dir;  // private XDG_RUNTIME_DIR (0700) for every compositor of this process

void remove_tree(const std::string& dir) {
  if (DIR* d = opendir(dir.c_str())) {
    while (dirent* e = readdir(d))
      if (std::strcmp(e->d_name, ".") && std::strcmp(e->d_name, "..")) unlink((dir + "/" + e->d_name).c_str());
    closedir(d);
  }
  rmdir(dir.c_str());
}

// Runs a program with stdout/stderr to /dev/null, in directory `cwd` (or
// ours), with `env` added to the environment; returns its pid, or -1. Only
// async-signal-safe calls between fork and exec: other threads may hold malloc's lock.
pid_t spawn(const std::vector<std::string>& argv, const char* cwd = nullptr, const std::vector<std::string>& env = {}) {
  std::vector<char*> args, envp;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  for (char** e = environ; *e; ++e) envp.push_back(*e);
  for (const std::string& e : env) envp.push_back(const_cast<char*>(e.c_str()));
  envp.push_back(nullptr);
  pid_t pid = fork();
  if (pid == 0) {
    int devnull = open("/dev/null", O_WRONLY);
    dup2(devnull, 1);
    dup2(devnull, 2);
    if (cwd && chdir(cwd) != 0) _exit(126);
    execvpe(args[0], args.data(), envp.data());
    _exit(127);
  }
  return pid;
}

// A headless weston on its own socket in g_runtime_dir.
class Weston {
 public:
  explicit Weston(const std::string& socket) : socket_(socket) {
    // No fade-in of the output or of new windows: the screenshots show the colours as presented.
    const std::string config = g_runtime_dir + "/" + socket + ".ini";
    if (FILE* f = std::fopen(config.c_str(), "w")) {
      std::fputs("[shell]\nstartup-animation=none\nanimation=none\nclose-animation=none\n", f);
      std::fclose(f);
    }
    // --debug offers the screenshooter protocol; pixman renders real pixels.
    pid_ = spawn({"weston", "--config=" + config, "--backend=headless-backend.so", "--use-pixman", "--debug",
                  "--socket=" + socket, "--width=" + std::to_string(kOutputWidth),
                  "--height=" + std::to_string(kOutputHeight), "--idle-time=0"});
    for (int i = 0; pid_ > 0 && i < 500; ++i) {  // up to 10 s
      if (waitpid(pid_, nullptr, WNOHANG) == pid_) {
        pid_ = -1;  // no weston, or it could not start
        break;
      }
      if (wl_display* d = wl_display_connect(socket.c_str())) {
        wl_display_disconnect(d);
        return;
      }
      usleep(20000);
    }
    stop();
  }
  ~Weston() { stop(); }
  bool running() const { return pid_ > 0; }
  const std::string& socket() const { return socket_; }
  void stop() {
    if (pid_ > 0) {
      kill(pid_, SIGTERM);
      waitpid(pid_, nullptr, 0);
    }
    pid_ = -1;
  }

 private:
  std::string socket_;
  pid_t pid_ = -1;
};

Weston* g_weston = nullptr;

// The globals the test binds, and the xdg-shell handshake.
struct Client {
  wl_display* display = nullptr;
  wl_compositor* compositor = nullptr;
  xdg_wm_base* wm_base = nullptr;
  wl_surface* surface = nullptr;
  xdg_surface* xsurface = nullptr;
  xdg_toplevel* toplevel = nullptr;
  bool configured = false;

  ~Client() {
    if (toplevel) xdg_toplevel_destroy(toplevel);
    if (xsurface) xdg_surface_destroy(xsurface);
    if (surface) wl_surface_destroy(surface);
    if (wm_base) xdg_wm_base_destroy(wm_base);
    if (compositor) wl_compositor_destroy(compositor);
    if (display) wl_display_disconnect(display);
  }
};

const wl_registry_listener kRegistry = {
    [](void* data, wl_registry* reg, uint32_t name, const char* iface, uint32_t version) {
      auto* c = static_cast<Client*>(data);
      if (!std::strcmp(iface, wl_compositor_interface.name))
        c->compositor = static_cast<wl_compositor*>(wl_registry_bind(reg, name, &wl_compositor_interface, std::min(version, 4u)));
      else if (!std::strcmp(iface, xdg_wm_base_interface.name))
        c->wm_base = static_cast<xdg_wm_base*>(wl_registry_bind(reg, name, &xdg_wm_base_interface, 1));
    },
    [](void*, wl_registry*, uint32_t) {}};
const xdg_wm_base_listener kWmBase = {[](void*, xdg_wm_base* b, uint32_t serial) { xdg_wm_base_pong(b, serial); }};
const xdg_surface_listener kXdgSurface = {[](void* data, xdg_surface* s, uint32_t serial) {
  xdg_surface_ack_configure(s, serial);
  static_cast<Client*>(data)->configured = true;
}};
const xdg_toplevel_listener kToplevel = {[](void*, xdg_toplevel*, int32_t, int32_t, wl_array*) {},
                                          [](void*, xdg_toplevel*) {}};

class WaylandPresent : public WsiTest {
 protected:
  WaylandPresent() { instance_extensions_ = {"VK_KHR_surface", "VK_KHR_wayland_surface"}; }

  static void SetUpTestSuite() {
    char tmpl[] = "/tmp/mosaic-wayland-XXXXXX";
    if (!mkdtemp(tmpl)) return;  // mkdtemp makes it 0700, as libwayland wants
    g_runtime_dir = tmpl;
    setenv("XDG_RUNTIME_DIR", tmpl, 1);
    g_weston = new Weston("mosaic-" + std::to_string(getpid()));
  }
  static void TearDownTestSuite() {
    delete g_weston;
    g_weston = nullptr;
    if (!g_runtime_dir.empty()) remove_tree(g_runtime_dir);
  }

  void SetUp() override {
    if (!g_weston || !g_weston->running()) GTEST_SKIP() << "no weston (headless backend)";
    WsiTest::SetUp();
  }

  void TearDown() override {
    WsiTest::TearDown();  // the swapchains and the VkSurfaceKHR go before the wl_surface
    surface_ = VK_NULL_HANDLE;
    client_.reset();
  }

  // Connects to `socket`; a toplevel window when `toplevel`, else a wl_surface without a role, which is never shown.
  void connect(const std::string& socket, bool toplevel) {
    client_ = std::make_unique<Client>();
    Client& c = *client_;
    c.display = wl_display_connect(socket.c_str());
    ASSERT_NE(c.display, nullptr);
    wl_registry* reg = wl_display_get_registry(c.display);
    wl_registry_add_listener(reg, &kRegistry, &c);
    ASSERT_GE(wl_display_roundtrip(c.display), 0);
    wl_registry_destroy(reg);
    ASSERT_NE(c.compositor, nullptr);
    ASSERT_NE(c.wm_base, nullptr);
    xdg_wm_base_add_listener(c.wm_base, &kWmBase, nullptr);
    c.surface = wl_compositor_create_surface(c.compositor);
    if (toplevel) {
      c.xsurface = xdg_wm_base_get_xdg_surface(c.wm_base, c.surface);
      xdg_surface_add_listener(c.xsurface, &kXdgSurface, &c);
      c.toplevel = xdg_surface_get_toplevel(c.xsurface);
      xdg_toplevel_add_listener(c.toplevel, &kToplevel, &c);
      wl_surface_commit(c.surface);  // no buffer yet: asks for the first configure
      while (!c.configured) ASSERT_GE(wl_display_dispatch(c.display), 0);
    }
    VkWaylandSurfaceCreateInfoKHR ci{VK_STRUCTURE_TYPE_WAYLAND_SURFACE_CREATE_INFO_KHR};
    ci.display = c.display;
    ci.surface = c.surface;
    ASSERT_EQ(VK_SUCCESS, vkCreateWaylandSurfaceKHR(instance_, &ci, nullptr, &surface_));
  }

  // Presents `frames` frames of `color`; every present must give `expect`.
  void present_frames(VkSwapchainKHR sc, int frames, VkClearColorValue color) {
    std::vector<VkImage> images = images_of(sc);
    VkSemaphore acquired = make_semaphore(), rendered = make_semaphore();
    VkCommandBuffer cb = allocate_command_buffer();
    VkFence done = make_fence(true);
    for (int i = 0; i < frames; ++i) {
      ASSERT_EQ(VK_SUCCESS, frame(sc, images, acquired, rendered, cb, done, color)) << "frame " << i;
      // The application's own queue keeps being read, as a real client's would be.
      wl_display_dispatch_pending(client_->display);
    }
    ASSERT_EQ(VK_SUCCESS, vkQueueWaitIdle(queue_));
  }

  // The compositor's output, from weston-screenshooter; empty when there is none.
  mosaic::imagediff::Image screenshot() {
    mosaic::imagediff::Image img;
    const std::string dir = g_runtime_dir + "/shot";
    mkdir(dir.c_str(), 0700);
    pid_t pid = spawn({"weston-screenshooter"}, dir.c_str(), {"WAYLAND_DISPLAY=" + g_weston->socket()});
    int status = 0;
    if (pid < 0 || waitpid(pid, &status, 0) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0) return img;
    if (DIR* d = opendir(dir.c_str())) {
      while (dirent* e = readdir(d)) {
        std::string name = e->d_name, error;
        if (name.size() > 4 && name.substr(name.size() - 4) == ".png") {
          EXPECT_TRUE(mosaic::imagediff::load_png(dir + "/" + name, img, error)) << error;
          unlink((dir + "/" + name).c_str());
        }
      }
      closedir(d);
    }
    rmdir(dir.c_str());
    return img;
  }

  std::unique_ptr<Client> client_;
};

TEST_F(WaylandPresent, PresentationSupportAndSurfaceQueries) {
  connect(g_weston->socket(), true);
  EXPECT_TRUE(vkGetPhysicalDeviceWaylandPresentationSupportKHR(physical_, 0, client_->display));
  VkBool32 supported = VK_FALSE;
  ASSERT_EQ(VK_SUCCESS, vkGetPhysicalDeviceSurfaceSupportKHR(physical_, 0, surface_, &supported));
  EXPECT_TRUE(supported);
  VkSurfaceCapabilitiesKHR caps{};
  ASSERT_EQ(VK_SUCCESS, vkGetPhysicalDeviceSurfaceCapabilitiesKHR(physical_, surface_, &caps));
  // On Wayland the swapchain decides the window's size.
  EXPECT_EQ(caps.currentExtent.width, 0xFFFFFFFFu);
  EXPECT_EQ(caps.currentExtent.height, 0xFFFFFFFFu);
  EXPECT_GE(caps.minImageCount, 2u);
  EXPECT_GE(caps.maxImageCount, caps.minImageCount);
  EXPECT_EQ(caps.minImageExtent.width, 1u);
  EXPECT_GE(caps.maxImageExtent.width, 4096u);
  EXPECT_TRUE(caps.supportedUsageFlags & VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT);
  EXPECT_EQ(caps.supportedCompositeAlpha, VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR);

  uint32_t n = 0;
  ASSERT_EQ(VK_SUCCESS, vkGetPhysicalDeviceSurfaceFormatsKHR(physical_, surface_, &n, nullptr));
  std::vector<VkSurfaceFormatKHR> formats(n);
  ASSERT_EQ(VK_SUCCESS, vkGetPhysicalDeviceSurfaceFormatsKHR(physical_, surface_, &n, formats.data()));
  auto has_format = [&](VkFormat f) {
    return std::any_of(formats.begin(), formats.end(), [&](const VkSurfaceFormatKHR& s) {
      return s.format == f && s.colorSpace == VK_COLOR_SPACE_SRGB_NONLINEAR_KHR;
    });
  };
  EXPECT_TRUE(has_format(VK_FORMAT_B8G8R8A8_UNORM));
  EXPECT_TRUE(has_format(VK_FORMAT_B8G8R8A8_SRGB));

  ASSERT_EQ(VK_SUCCESS, vkGetPhysicalDeviceSurfacePresentModesKHR(physical_, surface_, &n, nullptr));
  std::vector<VkPresentModeKHR> modes(n);
  ASSERT_EQ(VK_SUCCESS, vkGetPhysicalDeviceSurfacePresentModesKHR(physical_, surface_, &n, modes.data()));
  for (VkPresentModeKHR m : {VK_PRESENT_MODE_FIFO_KHR, VK_PRESENT_MODE_MAILBOX_KHR, VK_PRESENT_MODE_IMMEDIATE_KHR})
    EXPECT_NE(std::find(modes.begin(), modes.end(), m), modes.end()) << "present mode " << m;
}

// Where the window shows exactly `rgb`: the bounding box of those pixels and
// how many there are.
struct Found {
  uint32_t x0 = UINT32_MAX, y0 = UINT32_MAX, x1 = 0, y1 = 0, count = 0;
  uint32_t width() const { return count ? x1 - x0 + 1 : 0; }
  uint32_t height() const { return count ? y1 - y0 + 1 : 0; }
};
Found find_colour(const mosaic::imagediff::Image& img, uint8_t r, uint8_t g, uint8_t b) {
  Found f;
  for (uint32_t y = 0; y < img.height; ++y)
    for (uint32_t x = 0; x < img.width; ++x) {
      const uint8_t* p = img.pixel(x, y);
      if (p[0] != r || p[1] != g || p[2] != b) continue;
      f.x0 = std::min(f.x0, x), f.y0 = std::min(f.y0, y), f.x1 = std::max(f.x1, x), f.y1 = std::max(f.y1, y);
      ++f.count;
    }
  return f;
}

// Every mode, each swapchain replacing the previous one, then a smaller one:
// the compositor shows a window of the swapchain's size, all of it in the
// last colour presented, and after the resize nothing of the old colour.
TEST_F(WaylandPresent, EveryPresentModeAndResizeReachTheCompositor) {
  connect(g_weston->socket(), true);
  const uint32_t w = 200, h = 150;
  const VkPresentModeKHR modes[] = {VK_PRESENT_MODE_FIFO_KHR, VK_PRESENT_MODE_MAILBOX_KHR,
                                    VK_PRESENT_MODE_IMMEDIATE_KHR};
  VkSwapchainKHR old = VK_NULL_HANDLE;
  for (VkPresentModeKHR mode : modes) {
    VkSwapchainCreateInfoKHR ci = swapchain_info(w, h, 3, mode);
    ci.oldSwapchain = old;
    VkSwapchainKHR sc = make_swapchain(ci);
    ASSERT_NE(sc, VK_NULL_HANDLE);
    const auto start = std::chrono::steady_clock::now();
    present_frames(sc, 12, {{0.0f, 0.0f, 1.0f, 1.0f}});
    // FIFO shows at most one image per refresh (60 Hz); 12 frames take 10 refreshes at least.
    if (mode == VK_PRESENT_MODE_FIFO_KHR) {
      EXPECT_GT(seconds_since(start), 10.0 / 60.0);
    }
    EXPECT_LT(seconds_since(start), 10.0) << "present mode " << mode;
    old = sc;
  }
  // The last image reaches the compositor a little after the queue is idle.
  auto settled = [&](uint32_t ww, uint32_t hh, uint8_t r, uint8_t b) {
    mosaic::imagediff::Image img;
    for (int attempt = 0; attempt < 10; ++attempt) {
      wl_display_roundtrip(client_->display);
      usleep(100000);
      img = screenshot();
      if (!img.width || find_colour(img, r, 0, b).count == ww * hh) break;
    }
    return img;
  };
  mosaic::imagediff::Image before = settled(w, h, 0, 255);
  if (before.width) {
    Found blue = find_colour(before, 0, 0, 255);
    EXPECT_EQ(blue.width(), w);
    EXPECT_EQ(blue.height(), h);
    EXPECT_EQ(blue.count, w * h);
  }

  const uint32_t w2 = 120, h2 = 90;
  VkSwapchainCreateInfoKHR ci = swapchain_info(w2, h2, 2, VK_PRESENT_MODE_FIFO_KHR);
  ci.oldSwapchain = old;
  VkSwapchainKHR small = make_swapchain(ci);
  ASSERT_NE(small, VK_NULL_HANDLE);
  present_frames(small, 6, {{1.0f, 0.0f, 0.0f, 1.0f}});
  mosaic::imagediff::Image after = settled(w2, h2, 255, 0);
  if (!before.width || !after.width) GTEST_SKIP() << "no weston-screenshooter: the content was not checked";
  Found red = find_colour(after, 255, 0, 0);
  EXPECT_EQ(red.width(), w2);
  EXPECT_EQ(red.height(), h2);
  EXPECT_EQ(red.count, w2 * h2);
  EXPECT_EQ(find_colour(after, 0, 0, 255).count, 0u) << "the old image is still shown";
}

// A surface without a role is never shown, so no frame callback ever comes:
// FIFO and MAILBOX must go on at a bounded pace, not block.
TEST_F(WaylandPresent, UnshownSurfaceDoesNotBlockFifo) {
  connect(g_weston->socket(), false);
  for (VkPresentModeKHR mode : {VK_PRESENT_MODE_FIFO_KHR, VK_PRESENT_MODE_MAILBOX_KHR}) {
    VkSwapchainKHR sc = make_swapchain(swapchain_info(64, 64, 2, mode));
    ASSERT_NE(sc, VK_NULL_HANDLE);
    const auto start = std::chrono::steady_clock::now();
    present_frames(sc, 10, {{0.0f, 1.0f, 0.0f, 1.0f}});
    EXPECT_LT(seconds_since(start), 5.0) << "present mode " << mode;
    vkDestroySwapchainKHR(device_, sc, nullptr);
    swapchains_.clear();
  }
}

// A compositor that goes away: SURFACE_LOST from the queries and acquires once
// the application's connection has seen it, and never a crash.
TEST_F(WaylandPresent, CompositorGoneIsSurfaceLost) {
  Weston own("mosaic-lost-" + std::to_string(getpid()));
  ASSERT_TRUE(own.running());
  connect(own.socket(), true);
  VkSwapchainKHR sc = make_swapchain(swapchain_info(kOutputWidth, kOutputHeight, 2, VK_PRESENT_MODE_FIFO_KHR));
  ASSERT_NE(sc, VK_NULL_HANDLE);
  present_frames(sc, 3, {{0.0f, 0.0f, 1.0f, 1.0f}});
  own.stop();
  EXPECT_LT(wl_display_roundtrip(client_->display), 0);  // the connection is broken now
  uint32_t index = 0;
  EXPECT_EQ(VK_ERROR_SURFACE_LOST_KHR, vkAcquireNextImageKHR(device_, sc, 0, VK_NULL_HANDLE, make_fence(false), &index));
  // (Not vkCreateSwapchainKHR: the validation layer checks it against capabilities it cannot get now.)
  VkSurfaceCapabilitiesKHR caps;
  EXPECT_EQ(VK_ERROR_SURFACE_LOST_KHR, vkGetPhysicalDeviceSurfaceCapabilitiesKHR(physical_, surface_, &caps));
}

}  // namespace
}  // namespace mosaic_test
