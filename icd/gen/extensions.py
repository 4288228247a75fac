"""The extensions Mosaic exposes. List one only once it is implemented and tested:
the generator makes its commands reachable through the proc-address queries."""

INSTANCE = [
    "VK_EXT_headless_surface",
    "VK_KHR_get_physical_device_properties2",
    "VK_KHR_get_surface_capabilities2",
    "VK_KHR_surface",
    "VK_KHR_xcb_surface",
    "VK_KHR_xlib_surface",
]

DEVICE = [
    "VK_EXT_conditional_rendering",
    "VK_KHR_bind_memory2",
    "VK_KHR_copy_commands2",
    "VK_KHR_dedicated_allocation",
    "VK_KHR_get_memory_requirements2",
    "VK_KHR_swapchain",
    "VK_KHR_synchronization2",
    "VK_KHR_timeline_semaphore",
]
