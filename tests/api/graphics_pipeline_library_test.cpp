// VK_KHR_pipeline_library + VK_EXT_graphics_pipeline_library through the
// loader. One scene (vertex input with two formats, depth test and write, a
// stencil test with a dynamic reference, additive blending, a fragment shader
// reading a uniform buffer and push constants) is drawn with a monolithic
// pipeline and with pipelines linked from 4 libraries, from 2, from a library
// linked from libraries, with and without link-time optimization, with inline
// shader modules; the libraries are destroyed before drawing. Every pixel is
// compared with a per-pixel model of the depth, stencil and blend state
// computed here, and each linked image with the monolithic one. Bad links
// (a missing part, a part given twice, a pipeline that is not a library) and
// binding a library give errors or nothing, never a crash.
#include <algorithm>
#include <array>

#include "api/graphics_util.h"

using namespace mosaic_test;

namespace {

constexpr VkGraphicsPipelineLibraryFlagsEXT kVertexInput = VK_GRAPHICS_PIPELINE_LIBRARY_VERTEX_INPUT_INTERFACE_BIT_EXT;
constexpr VkGraphicsPipelineLibraryFlagsEXT kPreRaster = VK_GRAPHICS_PIPELINE_LIBRARY_PRE_RASTERIZATION_SHADERS_BIT_EXT;
constexpr VkGraphicsPipelineLibraryFlagsEXT kFragment = VK_GRAPHICS_PIPELINE_LIBRARY_FRAGMENT_SHADER_BIT_EXT;
constexpr VkGraphicsPipelineLibraryFlagsEXT kOutput = VK_GRAPHICS_PIPELINE_LIBRARY_FRAGMENT_OUTPUT_INTERFACE_BIT_EXT;
constexpr VkGraphicsPipelineLibraryFlagsEXT kAll = kVertexInput | kPreRaster | kFragment | kOutput;

struct Vertex {
  float x, y, z;
  uint8_t rgba[4];  // R8G8B8A8_UNORM attribute
};

// One rectangle of the scene, drawn with its stencil reference.
struct SceneDraw {
  PixelRect rect;
  float z;
  std::array<uint8_t, 4> color;
  uint32_t stencil_reference;
};

// Stencil GREATER with REPLACE: a draw passes where its reference is above
// what earlier draws left; depth LESS with writes.
const SceneDraw kDraws[] = {
    {{8, 8, 40, 40}, 0.5f, {128, 64, 200, 255}, 2},
    {{24, 24, 56, 56}, 0.25f, {100, 150, 10, 255}, 1},  // stencil-rejected over the first
    {{4, 36, 60, 44}, 0.75f, {60, 30, 90, 255}, 3},     // depth-rejected over the first two
    {{44, 4, 60, 20}, 0.125f, {200, 250, 0, 255}, 4},   // blends to saturation over the clear colour
};
constexpr std::array<uint8_t, 4> kClear = {0, 16, 64, 255};
// The fragment shader's uniform tint and push-constant offset (in 1/255).
constexpr float kTint[4] = {1, 1, 0, 1};
constexpr uint8_t kOffset[4] = {0, 0, 32, 0};

class GraphicsPipelineLibrary : public GraphicsTest {
 protected:
  GraphicsPipelineLibrary() {
    device_extensions_.push_back(VK_KHR_PIPELINE_LIBRARY_EXTENSION_NAME);
    device_extensions_.push_back(VK_EXT_GRAPHICS_PIPELINE_LIBRARY_EXTENSION_NAME);
    gpl_features_.graphicsPipelineLibrary = VK_TRUE;
    features13_.pNext = &gpl_features_;
  }

  void SetUp() override {
    GraphicsTest::SetUp();
    if (HasFatalFailure()) return;
    vs_code_ = load_spirv("gpl.vert");
    fs_code_ = load_spirv("gpl.frag");
    ASSERT_FALSE(vs_code_.empty() || fs_code_.empty());
    VkShaderModuleCreateInfo ci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO, nullptr, 0, vs_code_.size() * 4,
                                vs_code_.data()};
    VK_CHECK(vkCreateShaderModule(device_, &ci, nullptr, &gpl_vs_));
    ci.codeSize = fs_code_.size() * 4;
    ci.pCode = fs_code_.data();
    VK_CHECK(vkCreateShaderModule(device_, &ci, nullptr, &gpl_fs_));
    fragment_module_ = gpl_fs_;

    VkDescriptorSetLayoutBinding b{0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr};
    VkDescriptorSetLayoutCreateInfo dslci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO, nullptr, 0, 1, &b};
    VK_CHECK(vkCreateDescriptorSetLayout(device_, &dslci, nullptr, &set_layout_));
    VkPushConstantRange range{VK_SHADER_STAGE_FRAGMENT_BIT, 0, 16};
    VkPipelineLayoutCreateInfo plci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO, nullptr, 0, 1, &set_layout_, 1,
                                    &range};
    VK_CHECK(vkCreatePipelineLayout(device_, &plci, nullptr, &gpl_layout_));
    pre_raster_layout_ = fragment_layout_ = link_layout_ = gpl_layout_;
    VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1};
    VkDescriptorPoolCreateInfo dpci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO, nullptr, 0, 1, 1, &size};
    VK_CHECK(vkCreateDescriptorPool(device_, &dpci, nullptr, &pool_set_));
    VkDescriptorSetAllocateInfo dsai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO, nullptr, pool_set_, 1,
                                     &set_layout_};
    VK_CHECK(vkAllocateDescriptorSets(device_, &dsai, &set_));
    tint_ = make_buffer(16, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
    std::memcpy(tint_.data, kTint, 16);
    VkDescriptorBufferInfo dbi{tint_.buffer, 0, 16};
    VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, nullptr, set_, 0, 0, 1,
                           VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, nullptr, &dbi};
    vkUpdateDescriptorSets(device_, 1, &w, 0, nullptr);

    for (VkFormat f : {VK_FORMAT_D32_SFLOAT_S8_UINT, VK_FORMAT_D24_UNORM_S8_UINT}) {
      VkFormatProperties fp;
      vkGetPhysicalDeviceFormatProperties(physical_, f, &fp);
      if (fp.optimalTilingFeatures & VK_FORMAT_FEATURE_DEPTH_STENCIL_ATTACHMENT_BIT) {
        ds_format_ = f;
        break;
      }
    }
    ASSERT_NE(ds_format_, VK_FORMAT_UNDEFINED);
    color_ = make_image_2d(VK_FORMAT_R8G8B8A8_UNORM, kSize, kSize,
                           VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
    ds_ = make_image_2d(ds_format_, kSize, kSize, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT);
    auto view = [&](VkImage img, VkFormat f, VkImageAspectFlags aspect, VkImageView* out) {
      VkImageViewCreateInfo vci{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
      vci.image = img;
      vci.viewType = VK_IMAGE_VIEW_TYPE_2D;
      vci.format = f;
      vci.subresourceRange = {aspect, 0, 1, 0, 1};
      VK_CHECK(vkCreateImageView(device_, &vci, nullptr, out));
    };
    view(color_.image, VK_FORMAT_R8G8B8A8_UNORM, VK_IMAGE_ASPECT_COLOR_BIT, &color_view_);
    view(ds_.image, ds_format_, VK_IMAGE_ASPECT_DEPTH_BIT | VK_IMAGE_ASPECT_STENCIL_BIT, &ds_view_);

    scene_ = make_buffer(sizeof(Vertex) * 6 * std::size(kDraws), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
    auto* v = reinterpret_cast<Vertex*>(scene_.data);
    auto nx = [](int x) { return 2.0f * float(x) / float(kSize) - 1.0f; };
    for (const SceneDraw& d : kDraws) {
      float x0 = nx(d.rect.x0), x1 = nx(d.rect.x1), y0 = nx(d.rect.y0), y1 = nx(d.rect.y1);
      const float corners[6][2] = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y0}, {x1, y1}, {x0, y1}};
      for (const auto& c : corners) {
        *v = {c[0], c[1], d.z, {}};
        std::copy(d.color.begin(), d.color.end(), v->rgba);
        ++v;
      }
    }
  }

  void TearDown() override {
    if (device_) {
      vkDeviceWaitIdle(device_);
      for (VkPipeline p : kept_) vkDestroyPipeline(device_, p, nullptr);
      vkDestroyImageView(device_, color_view_, nullptr);
      vkDestroyImageView(device_, ds_view_, nullptr);
      vkDestroyDescriptorPool(device_, pool_set_, nullptr);
      vkDestroyPipelineLayout(device_, gpl_layout_, nullptr);
      vkDestroyDescriptorSetLayout(device_, set_layout_, nullptr);
      vkDestroyShaderModule(device_, gpl_vs_, nullptr);
      vkDestroyShaderModule(device_, gpl_fs_, nullptr);
    }
    GraphicsTest::TearDown();
  }

  // The scene as the spec defines it, pixel by pixel: RGBA8 bytes, rows top to bottom.
  static std::vector<uint8_t> reference() {
    std::vector<uint8_t> rgba(kSize * kSize * 4);
    for (uint32_t y = 0; y < kSize; ++y)
      for (uint32_t x = 0; x < kSize; ++x) {
        std::array<int, 4> c = {kClear[0], kClear[1], kClear[2], kClear[3]};
        float depth = 1.0f;
        uint32_t stencil = 0;
        for (const SceneDraw& d : kDraws) {
          const PixelRect& r = d.rect;
          if (int(x) < r.x0 || int(x) >= r.x1 || int(y) < r.y0 || int(y) >= r.y1) continue;
          if (!(d.stencil_reference > stencil) || !(d.z < depth)) continue;
          stencil = d.stencil_reference;
          depth = d.z;
          for (int k = 0; k < 3; ++k)  // ONE + ONE, clamped
            c[k] = std::min(255, c[k] + int(d.color[k] * kTint[k]) + kOffset[k]);
          c[3] = int(d.color[3] * kTint[3]) + kOffset[3];  // alpha: ONE, ZERO
        }
        for (int k = 0; k < 4; ++k) rgba[(y * kSize + x) * 4 + k] = uint8_t(c[k]);
      }
    return rgba;
  }

  // A pipeline holding `parts`, given in the create info and/or taken from
  // `libs`. All four parts and no libraries: the monolithic create info, without
  // VkGraphicsPipelineLibraryCreateInfoEXT. Only the members of `parts` are set.
  VkResult create(VkGraphicsPipelineLibraryFlagsEXT parts, VkPipelineCreateFlags flags,
                  const std::vector<VkPipeline>& libs, VkPipeline* out, bool inline_modules = false) {
    VkShaderModuleCreateInfo vs_inline{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO, nullptr, 0, vs_code_.size() * 4,
                                       vs_code_.data()};
    VkShaderModuleCreateInfo fs_inline{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO, nullptr, 0, fs_code_.size() * 4,
                                       fs_code_.data()};
    std::vector<VkPipelineShaderStageCreateInfo> stages;
    if (parts & kPreRaster)
      stages.push_back({VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, inline_modules ? &vs_inline : nullptr, 0,
                        VK_SHADER_STAGE_VERTEX_BIT, inline_modules ? VK_NULL_HANDLE : gpl_vs_, "main"});
    if (parts & kFragment)
      stages.push_back({VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, inline_modules ? &fs_inline : nullptr, 0,
                        VK_SHADER_STAGE_FRAGMENT_BIT, inline_modules ? VK_NULL_HANDLE : fragment_module_, "main"});
    VkVertexInputBindingDescription bind{0, sizeof(Vertex), VK_VERTEX_INPUT_RATE_VERTEX};
    VkVertexInputAttributeDescription attrs[2] = {{0, 0, VK_FORMAT_R32G32B32_SFLOAT, 0},
                                                  {1, 0, VK_FORMAT_R8G8B8A8_UNORM, offsetof(Vertex, rgba)}};
    VkPipelineVertexInputStateCreateInfo vi{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO, nullptr, 0, 1,
                                            &bind, 2, attrs};
    VkPipelineInputAssemblyStateCreateInfo ia{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
    ia.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
    VkPipelineViewportStateCreateInfo vp{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
    vp.viewportCount = 1;
    vp.scissorCount = 1;
    VkPipelineRasterizationStateCreateInfo rs{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
    rs.polygonMode = VK_POLYGON_MODE_FILL;
    rs.cullMode = VK_CULL_MODE_NONE;
    rs.lineWidth = 1.0f;
    VkPipelineMultisampleStateCreateInfo ms{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
    ms.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
    VkPipelineDepthStencilStateCreateInfo ds{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
    ds.depthTestEnable = VK_TRUE;
    ds.depthWriteEnable = VK_TRUE;
    ds.depthCompareOp = VK_COMPARE_OP_LESS;
    ds.stencilTestEnable = VK_TRUE;
    ds.front = {VK_STENCIL_OP_KEEP, VK_STENCIL_OP_REPLACE, VK_STENCIL_OP_KEEP, VK_COMPARE_OP_GREATER, 0xff, 0xff, 0};
    ds.back = ds.front;
    VkPipelineColorBlendAttachmentState cba{VK_TRUE,
                                            VK_BLEND_FACTOR_ONE,
                                            VK_BLEND_FACTOR_ONE,
                                            VK_BLEND_OP_ADD,
                                            VK_BLEND_FACTOR_ONE,
                                            VK_BLEND_FACTOR_ZERO,
                                            VK_BLEND_OP_ADD,
                                            0xf};
    VkPipelineColorBlendStateCreateInfo cb{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
    cb.attachmentCount = 1;
    cb.pAttachments = &cba;
    // Each part's own dynamic states: viewport and scissor (pre-rasterization), stencil reference (fragment shader).
    std::vector<VkDynamicState> dyn;
    if (parts & kPreRaster) dyn.insert(dyn.end(), {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR});
    if (parts & kFragment) dyn.push_back(VK_DYNAMIC_STATE_STENCIL_REFERENCE);
    VkPipelineDynamicStateCreateInfo dy{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO, nullptr, 0,
                                        uint32_t(dyn.size()), dyn.data()};
    VkFormat color_format = VK_FORMAT_R8G8B8A8_UNORM;
    VkPipelineRenderingCreateInfo ri{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
    ri.colorAttachmentCount = 1;
    ri.pColorAttachmentFormats = &color_format;
    ri.depthAttachmentFormat = ds_format_;
    ri.stencilAttachmentFormat = ds_format_;
    // The attachment formats go to the fragment parts only (a link that gives no
    // part takes them from its libraries): the validation layer (1.3.239)
    // misreads them in a pre-rasterization library.
    const void* rendering = (parts & (kFragment | kOutput)) ? &ri : nullptr;
    VkPipelineLibraryCreateInfoKHR li{VK_STRUCTURE_TYPE_PIPELINE_LIBRARY_CREATE_INFO_KHR, rendering,
                                      uint32_t(libs.size()), libs.data()};
    // (This structure's pNext is not const in the headers.)
    VkGraphicsPipelineLibraryCreateInfoEXT gli{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_LIBRARY_CREATE_INFO_EXT,
                                               libs.empty() ? const_cast<void*>(rendering) : &li, parts};
    VkGraphicsPipelineCreateInfo gp{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
    bool monolithic = parts == kAll && libs.empty() && !(flags & VK_PIPELINE_CREATE_LIBRARY_BIT_KHR);
    // A link that gives no part itself names no VkGraphicsPipelineLibraryCreateInfoEXT: as if its flags were 0.
    gp.pNext = monolithic ? static_cast<const void*>(&ri) : parts ? static_cast<const void*>(&gli) : &li;
    gp.flags = flags;
    gp.stageCount = uint32_t(stages.size());
    gp.pStages = stages.data();
    if (parts & kVertexInput) {
      gp.pVertexInputState = &vi;
      gp.pInputAssemblyState = &ia;
    }
    if (parts & kPreRaster) {
      gp.pViewportState = &vp;
      gp.pRasterizationState = &rs;
    }
    if (parts & kFragment) gp.pDepthStencilState = &ds;
    if (parts & (kFragment | kOutput)) gp.pMultisampleState = &ms;
    if (parts & kOutput) gp.pColorBlendState = &cb;
    // Where the part they belong to is not given, other depth/stencil and
    // blend states, which the spec says are ignored (the image would show
    // them otherwise). The validation layer (1.3.239) wants them there.
    VkPipelineDepthStencilStateCreateInfo ignored_ds{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
    VkPipelineColorBlendAttachmentState ignored_cba{};
    ignored_cba.colorWriteMask = 0xf;
    VkPipelineColorBlendStateCreateInfo ignored_cb = cb;
    ignored_cb.pAttachments = &ignored_cba;
    if (!(parts & kFragment)) gp.pDepthStencilState = &ignored_ds;
    if (!(parts & kOutput)) gp.pColorBlendState = &ignored_cb;
    if (!dyn.empty()) gp.pDynamicState = &dy;
    if (!(flags & VK_PIPELINE_CREATE_LIBRARY_BIT_KHR)) gp.layout = link_layout_;
    else if (parts & kFragment) gp.layout = fragment_layout_;
    else if (parts & kPreRaster) gp.layout = pre_raster_layout_;
    *out = VK_NULL_HANDLE;
    return vkCreateGraphicsPipelines(device_, VK_NULL_HANDLE, 1, &gp, nullptr, out);
  }

  VkPipeline library(VkGraphicsPipelineLibraryFlagsEXT parts, VkPipelineCreateFlags extra = 0,
                     const std::vector<VkPipeline>& libs = {}, bool inline_modules = false) {
    VkPipeline p;
    EXPECT_EQ(VK_SUCCESS, create(parts, VK_PIPELINE_CREATE_LIBRARY_BIT_KHR | extra, libs, &p, inline_modules));
    return p;
  }

  // Links `libs` into a pipeline and destroys them, or with `keep` leaves them to TearDown.
  VkPipeline link(const std::vector<VkPipeline>& libs, VkPipelineCreateFlags flags = 0, bool keep = false) {
    VkPipeline p;
    EXPECT_EQ(VK_SUCCESS, create(0, flags, libs, &p));
    for (VkPipeline l : libs) {
      if (keep) kept_.push_back(l);
      else vkDestroyPipeline(device_, l, nullptr);
    }
    return p;
  }

  // Clears, draws the scene (or `count` vertices of `other` with stencil
  // reference 1) with `pipeline`, reads the colour back.
  std::vector<uint8_t> render(VkPipeline pipeline, const TestBuffer* other = nullptr, uint32_t count = 0) {
    VkCommandBuffer cb = begin_commands();
    VkImageMemoryBarrier b[2] = {{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER}, {VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER}};
    b[0].dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
    b[0].oldLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    b[0].newLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    b[0].srcQueueFamilyIndex = b[0].dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b[0].image = color_.image;
    b[0].subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    b[1] = b[0];
    b[1].dstAccessMask = VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
    b[1].newLayout = VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL;
    b[1].image = ds_.image;
    b[1].subresourceRange.aspectMask = VK_IMAGE_ASPECT_DEPTH_BIT | VK_IMAGE_ASPECT_STENCIL_BIT;
    vkCmdPipelineBarrier(cb, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT,
                         VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT | VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT, 0,
                         0, nullptr, 0, nullptr, 2, b);
    VkRenderingAttachmentInfo ca{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    ca.imageView = color_view_;
    ca.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    ca.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    ca.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    for (int k = 0; k < 4; ++k) ca.clearValue.color.float32[k] = float(kClear[k]) / 255.0f;
    VkRenderingAttachmentInfo da = ca;
    da.imageView = ds_view_;
    da.imageLayout = VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL;
    da.clearValue.depthStencil = {1.0f, 0};
    VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
    ri.renderArea = {{0, 0}, {kSize, kSize}};
    ri.layerCount = 1;
    ri.colorAttachmentCount = 1;
    ri.pColorAttachments = &ca;
    ri.pDepthAttachment = &da;
    ri.pStencilAttachment = &da;
    vkCmdBeginRendering(cb, &ri);
    vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline);
    VkViewport v{0, 0, float(kSize), float(kSize), 0, 1};
    VkRect2D s{{0, 0}, {kSize, kSize}};
    vkCmdSetViewport(cb, 0, 1, &v);
    vkCmdSetScissor(cb, 0, 1, &s);
    vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, link_layout_, 0, 1, &set_, 0, nullptr);
    float offset[4];
    for (int k = 0; k < 4; ++k) offset[k] = float(kOffset[k]) / 255.0f;
    vkCmdPushConstants(cb, link_layout_, VK_SHADER_STAGE_FRAGMENT_BIT, 0, 16, offset);
    VkDeviceSize zero = 0;
    vkCmdBindVertexBuffers(cb, 0, 1, other ? &other->buffer : &scene_.buffer, &zero);
    for (uint32_t i = 0; i < (other ? 1 : std::size(kDraws)); ++i) {
      vkCmdSetStencilReference(cb, VK_STENCIL_FACE_FRONT_AND_BACK, other ? 1 : kDraws[i].stencil_reference);
      vkCmdDraw(cb, other ? count : 6, 1, i * 6, 0);
    }
    vkCmdEndRendering(cb);
    TestBuffer out = make_buffer(kSize * kSize * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT);
    VkImageMemoryBarrier rb = b[0];
    rb.srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
    rb.dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
    rb.oldLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    rb.newLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
    vkCmdPipelineBarrier(cb, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 0,
                         nullptr, 0, nullptr, 1, &rb);
    VkBufferImageCopy region{};
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    region.imageExtent = {kSize, kSize, 1};
    vkCmdCopyImageToBuffer(cb, color_.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, out.buffer, 1, &region);
    submit_and_wait(cb);
    return std::vector<uint8_t>(out.data, out.data + kSize * kSize * 4);
  }

  // Every pixel as reference() says, and the same bytes as the monolithic pipeline's.
  void expect_scene(VkPipeline pipeline) {
    ASSERT_NE(pipeline, VK_NULL_HANDLE);
    std::vector<uint8_t> got = render(pipeline), want = reference();
    int wrong = 0;
    for (uint32_t i = 0; i < kSize * kSize; ++i)
      for (int k = 0; k < 4; ++k)
        if (got[i * 4 + k] != want[i * 4 + k] && wrong++ < 5)
          ADD_FAILURE() << "pixel " << i % kSize << "," << i / kSize << " channel " << k << ": "
                        << int(got[i * 4 + k]) << ", expected " << int(want[i * 4 + k]);
    EXPECT_EQ(0, wrong);
    VkPipeline mono;
    ASSERT_EQ(VK_SUCCESS, create(kAll, 0, {}, &mono));
    EXPECT_TRUE(render(mono) == got) << "the linked pipeline's image differs from the monolithic one's";
    vkDestroyPipeline(device_, mono, nullptr);
    vkDestroyPipeline(device_, pipeline, nullptr);
  }

  VkPhysicalDeviceGraphicsPipelineLibraryFeaturesEXT gpl_features_{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_GRAPHICS_PIPELINE_LIBRARY_FEATURES_EXT};
  std::vector<uint32_t> vs_code_, fs_code_;
  std::vector<VkPipeline> kept_;
  VkShaderModule gpl_vs_ = VK_NULL_HANDLE, gpl_fs_ = VK_NULL_HANDLE;
  VkShaderModule fragment_module_ = VK_NULL_HANDLE;  // the fragment stage create() uses
  VkDescriptorSetLayout set_layout_ = VK_NULL_HANDLE;
  VkPipelineLayout gpl_layout_ = VK_NULL_HANDLE;
  // The layouts create() gives libraries with these parts, and pipelines that are not libraries.
  VkPipelineLayout pre_raster_layout_ = VK_NULL_HANDLE, fragment_layout_ = VK_NULL_HANDLE,
                   link_layout_ = VK_NULL_HANDLE;
  VkDescriptorPool pool_set_ = VK_NULL_HANDLE;
  VkDescriptorSet set_ = VK_NULL_HANDLE;
  TestBuffer tint_, scene_;
  VkFormat ds_format_ = VK_FORMAT_UNDEFINED;
  TestImage color_, ds_;
  VkImageView color_view_ = VK_NULL_HANDLE, ds_view_ = VK_NULL_HANDLE;
};

TEST_F(GraphicsPipelineLibrary, FeatureAndProperties) {
  VkPhysicalDeviceGraphicsPipelineLibraryFeaturesEXT f{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_GRAPHICS_PIPELINE_LIBRARY_FEATURES_EXT};
  VkPhysicalDeviceFeatures2 f2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f};
  vkGetPhysicalDeviceFeatures2(physical_, &f2);
  EXPECT_TRUE(f.graphicsPipelineLibrary);
  VkPhysicalDeviceGraphicsPipelineLibraryPropertiesEXT p{
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_GRAPHICS_PIPELINE_LIBRARY_PROPERTIES_EXT};
  VkPhysicalDeviceProperties2 p2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2, &p};
  vkGetPhysicalDeviceProperties2(physical_, &p2);
  EXPECT_TRUE(p.graphicsPipelineLibraryFastLinking);
  EXPECT_TRUE(p.graphicsPipelineLibraryIndependentInterpolationDecoration);
  uint32_t n = 0;
  vkEnumerateDeviceExtensionProperties(physical_, nullptr, &n, nullptr);
  std::vector<VkExtensionProperties> exts(n);
  vkEnumerateDeviceExtensionProperties(physical_, nullptr, &n, exts.data());
  int found = 0;
  for (const VkExtensionProperties& e : exts)
    found += !std::strcmp(e.extensionName, VK_KHR_PIPELINE_LIBRARY_EXTENSION_NAME) ||
             !std::strcmp(e.extensionName, VK_EXT_GRAPHICS_PIPELINE_LIBRARY_EXTENSION_NAME);
  EXPECT_EQ(2, found);
}

TEST_F(GraphicsPipelineLibrary, MonolithicMatchesReference) {
  VkPipeline p;
  ASSERT_EQ(VK_SUCCESS, create(kAll, 0, {}, &p));
  expect_scene(p);
}

TEST_F(GraphicsPipelineLibrary, FourLibrariesLinked) {
  // The libraries live until the end: see LibrariesDestroyedFirst.
  expect_scene(link({library(kVertexInput), library(kPreRaster), library(kFragment), library(kOutput)}, 0, true));
}

TEST_F(GraphicsPipelineLibrary, TwoLibrariesWithInlineShaderModules) {
  // The stages name no VkShaderModule: the SPIR-V is chained to them.
  expect_scene(
      link({library(kVertexInput | kPreRaster, 0, {}, true), library(kFragment | kOutput, 0, {}, true)}, 0, true));
}

TEST_F(GraphicsPipelineLibrary, IndependentInterpolationDecoration) {
  // gpl.vert's output has no Flat; gpl_flat.frag's input has: the fragment
  // library decides, so the triangle has its first (provoking) vertex's colour.
  std::vector<uint32_t> code = load_spirv("gpl_flat.frag");
  ASSERT_FALSE(code.empty());
  VkShaderModuleCreateInfo ci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO, nullptr, 0, code.size() * 4, code.data()};
  VkShaderModule flat;
  VK_CHECK(vkCreateShaderModule(device_, &ci, nullptr, &flat));
  VkPipeline front = library(kVertexInput | kPreRaster);
  fragment_module_ = flat;
  VkPipeline back = library(kFragment | kOutput);
  VkPipeline p = link({front, back}, 0, true);
  ASSERT_NE(VK_NULL_HANDLE, p);
  TestBuffer tri = make_buffer(sizeof(Vertex) * 3, VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
  const Vertex v[3] = {{-1, -1, 0.5f, {255, 0, 0, 255}}, {1, -1, 0.5f, {0, 255, 0, 255}},
                       {-1, 1, 0.5f, {0, 0, 255, 255}}};
  std::memcpy(tri.data, v, sizeof(v));
  std::vector<uint8_t> got = render(p, &tri, 3);
  // Red * tint + offset, added to the clear colour; pixel centres with x + y < 63 are inside.
  const std::array<uint8_t, 4> inside = {255, 16, 96, 255};
  int wrong = 0;
  for (uint32_t y = 0; y < kSize; ++y)
    for (uint32_t x = 0; x < kSize; ++x) {
      if (x + y == 63) continue;  // centres on the edge
      const std::array<uint8_t, 4>& want = x + y < 63 ? inside : kClear;
      if (!std::equal(want.begin(), want.end(), got.begin() + (y * kSize + x) * 4) && wrong++ < 5)
        ADD_FAILURE() << "pixel " << x << "," << y << ": " << int(got[(y * kSize + x) * 4]) << ","
                      << int(got[(y * kSize + x) * 4 + 1]) << "," << int(got[(y * kSize + x) * 4 + 2]);
    }
  EXPECT_EQ(0, wrong);
  vkDestroyPipeline(device_, p, nullptr);
  vkDestroyShaderModule(device_, flat, nullptr);
}

TEST_F(GraphicsPipelineLibrary, IndependentSetLayouts) {
  // VK_PIPELINE_LAYOUT_CREATE_INDEPENDENT_SETS_BIT_EXT: the pre-rasterization
  // library's layout leaves set 0 out (the vertex stage has no descriptors).
  VkPushConstantRange range{VK_SHADER_STAGE_FRAGMENT_BIT, 0, 16};
  VkDescriptorSetLayout none = VK_NULL_HANDLE;
  VkPipelineLayoutCreateInfo plci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO, nullptr,
                                  VK_PIPELINE_LAYOUT_CREATE_INDEPENDENT_SETS_BIT_EXT, 1, &none, 1, &range};
  VkPipelineLayout partial, full;
  VK_CHECK(vkCreatePipelineLayout(device_, &plci, nullptr, &partial));
  plci.pSetLayouts = &set_layout_;
  VK_CHECK(vkCreatePipelineLayout(device_, &plci, nullptr, &full));
  pre_raster_layout_ = partial;
  fragment_layout_ = link_layout_ = full;
  expect_scene(link({library(kVertexInput), library(kPreRaster), library(kFragment | kOutput)}, 0, true));
  vkDestroyPipelineLayout(device_, partial, nullptr);
  vkDestroyPipelineLayout(device_, full, nullptr);
}

TEST_F(GraphicsPipelineLibrary, ComputeStageWithInlineShaderModule) {
  // The extension lets any stage give its SPIR-V inline, compute ones too.
  make_counter_pipeline();
  if (HasFatalFailure()) return;
  std::vector<uint32_t> code = load_spirv("invocations");
  VkShaderModuleCreateInfo smci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO, nullptr, 0, code.size() * 4, code.data()};
  VkComputePipelineCreateInfo cpci{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
  cpci.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, &smci, 0, VK_SHADER_STAGE_COMPUTE_BIT,
                VK_NULL_HANDLE, "main"};
  cpci.layout = cpl_;
  VkPipeline p;
  VK_CHECK(vkCreateComputePipelines(device_, VK_NULL_HANDLE, 1, &cpci, nullptr, &p));
  VkCommandBuffer cb = begin_commands();
  vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_COMPUTE, p);
  vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_COMPUTE, cpl_, 0, 1, &cset_, 0, nullptr);
  vkCmdDispatch(cb, 3, 1, 1);
  submit_and_wait(cb);
  EXPECT_EQ(3u * 4 * 2, counter_value());
  vkDestroyPipeline(device_, p, nullptr);
}

// The libraries (and with them everything the linked pipeline took from them)
// are destroyed before it draws. Without the validation layer: 1.3.239 crashes
// in vkCmdDraw on a pipeline whose libraries are gone.
class LibrariesDestroyedFirst : public GraphicsPipelineLibrary {
 protected:
  LibrariesDestroyedFirst() { use_validation_ = false; }
};

TEST_F(LibrariesDestroyedFirst, FourLibrariesLinked) {
  expect_scene(link({library(kVertexInput), library(kPreRaster), library(kFragment), library(kOutput)}));
}

TEST_F(LibrariesDestroyedFirst, FourLibrariesLinkTimeOptimized) {
  constexpr VkPipelineCreateFlags kRetain = VK_PIPELINE_CREATE_RETAIN_LINK_TIME_OPTIMIZATION_INFO_BIT_EXT;
  // In another order than the parts': the order of pLibraries does not matter.
  expect_scene(link({library(kOutput, kRetain), library(kFragment, kRetain), library(kPreRaster, kRetain),
                     library(kVertexInput, kRetain)},
                    VK_PIPELINE_CREATE_LINK_TIME_OPTIMIZATION_BIT_EXT));
}

TEST_F(LibrariesDestroyedFirst, TwoLibrariesWithInlineShaderModules) {
  expect_scene(link({library(kVertexInput | kPreRaster, 0, {}, true), library(kFragment | kOutput, 0, {}, true)}));
}

TEST_F(LibrariesDestroyedFirst, LibraryLinkedFromLibraries) {
  VkPipeline vi = library(kVertexInput), pr = library(kPreRaster);
  VkPipeline front = library(0, 0, {vi, pr});  // a library of two libraries, which then go away
  vkDestroyPipeline(device_, vi, nullptr);
  vkDestroyPipeline(device_, pr, nullptr);
  expect_scene(link({front, library(kFragment | kOutput)}));
}

TEST_F(LibrariesDestroyedFirst, PartsGivenDirectlyAndFromLibraries) {
  // The fragment parts in the create info itself, the others from a library.
  VkPipeline front = library(kVertexInput | kPreRaster);
  VkPipeline p;
  ASSERT_EQ(VK_SUCCESS, create(kFragment | kOutput, 0, {front}, &p));
  vkDestroyPipeline(device_, front, nullptr);
  expect_scene(p);
}

// Invalid usage, so without the validation layer: errors or nothing drawn, never a crash.
class GraphicsPipelineLibraryBadInput : public GraphicsPipelineLibrary {
 protected:
  GraphicsPipelineLibraryBadInput() { use_validation_ = false; }
};

TEST_F(GraphicsPipelineLibraryBadInput, MissingPartIsAnError) {
  VkPipeline vi = library(kVertexInput), pr = library(kPreRaster), fs = library(kFragment);
  VkPipeline p;
  EXPECT_NE(VK_SUCCESS, create(0, 0, {vi, pr, fs}, &p));
  EXPECT_EQ(VK_NULL_HANDLE, p);
  for (VkPipeline l : {vi, pr, fs}) vkDestroyPipeline(device_, l, nullptr);
}

TEST_F(GraphicsPipelineLibraryBadInput, PartGivenTwiceIsAnError) {
  VkPipeline a = library(kVertexInput | kPreRaster), b = library(kPreRaster), c = library(kFragment | kOutput);
  VkPipeline p;
  EXPECT_NE(VK_SUCCESS, create(0, 0, {a, b, c}, &p));
  EXPECT_EQ(VK_NULL_HANDLE, p);
  EXPECT_NE(VK_SUCCESS, create(kOutput, 0, {a, c}, &p));  // given directly and by a library
  EXPECT_EQ(VK_NULL_HANDLE, p);
  for (VkPipeline l : {a, b, c}) vkDestroyPipeline(device_, l, nullptr);
}

TEST_F(GraphicsPipelineLibraryBadInput, PipelineThatIsNotALibraryIsAnError) {
  VkPipeline mono, p;
  ASSERT_EQ(VK_SUCCESS, create(kAll, 0, {}, &mono));
  EXPECT_NE(VK_SUCCESS, create(0, 0, {mono}, &p));
  EXPECT_EQ(VK_NULL_HANDLE, p);
  VkPipeline none = VK_NULL_HANDLE;
  EXPECT_NE(VK_SUCCESS, create(0, 0, {none}, &p));
  EXPECT_EQ(VK_NULL_HANDLE, p);
  vkDestroyPipeline(device_, mono, nullptr);
}

TEST_F(GraphicsPipelineLibraryBadInput, BindingALibraryDrawsNothing) {
  VkPipeline lib = library(kAll);  // complete, but a library
  ASSERT_NE(VK_NULL_HANDLE, lib);
  std::vector<uint8_t> got = render(lib);
  for (uint32_t i = 0; i < kSize * kSize; ++i)
    ASSERT_TRUE(std::equal(kClear.begin(), kClear.end(), got.begin() + i * 4)) << "pixel " << i;
  vkDestroyPipeline(device_, lib, nullptr);
}

}  // namespace
