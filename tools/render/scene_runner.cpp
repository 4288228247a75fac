#include "tools/render/scene_runner.h"

#include <algorithm>
#include <chrono>
#include <cstring>

#include "tools/render/shadow_map.h"
#include "tools/render/vk_objects.h"
#include "tools/vkutil/driver.h"

namespace mosaic_tools {

double SceneResult::median_ms() const {
  if (frame_ms.empty()) return 0;
  std::vector<double> v = frame_ms;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct SceneRunner::Impl {
  Driver driver;
  Impl(const std::string& m, bool validation) : driver(m, validation) {}
};

SceneRunner::SceneRunner(const std::string& icd_manifest, bool validation)
    : impl_(new Impl(icd_manifest, validation)) {}
std::vector<std::string> SceneRunner::take_validation_errors() {
  std::vector<std::string> e;
  e.swap(impl_->driver.validation_errors);
  return e;
}
SceneRunner::~SceneRunner() { delete impl_; }
bool SceneRunner::ok() const { return impl_->driver.ok(); }
const std::string& SceneRunner::device_name() const { return impl_->driver.name; }
const std::string& SceneRunner::error() const { return impl_->driver.error; }

namespace {

// Bytes of one layer of a level of w x h texels: RGBA8, or BC blocks.
VkDeviceSize texture_level_bytes(VkFormat f, uint32_t w, uint32_t h) {
  if (f >= VK_FORMAT_BC1_RGB_UNORM_BLOCK && f <= VK_FORMAT_BC7_SRGB_BLOCK) {
    const bool eight = f <= VK_FORMAT_BC1_RGBA_SRGB_BLOCK || f == VK_FORMAT_BC4_UNORM_BLOCK ||
                       f == VK_FORMAT_BC4_SNORM_BLOCK;
    return VkDeviceSize((w + 3) / 4) * ((h + 3) / 4) * (eight ? 8 : 16);
  }
  return VkDeviceSize(w) * h * 4;
}


using Clock = std::chrono::steady_clock;

}  // namespace

SceneResult SceneRunner::render(const Scene& sc) {
  SceneResult res;
  const Driver& d = impl_->driver;
  if (!d.ok()) {
    res.error = d.error;
    return res;
  }
  const VkFormat color_format = sc.color_format, depth_format = sc.depth_format;
  const bool msaa = sc.samples != VK_SAMPLE_COUNT_1_BIT;
  Image color = make_image(d, color_format, sc.width, sc.height, sc.samples,
                           VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                           VK_IMAGE_ASPECT_COLOR_BIT);
  Image resolve, depth;
  if (msaa)
    resolve = make_image(d, color_format, sc.width, sc.height, VK_SAMPLE_COUNT_1_BIT,
                         VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                         VK_IMAGE_ASPECT_COLOR_BIT);
  if (sc.depth)
    depth = make_image(d, depth_format, sc.width, sc.height, sc.samples, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT,
                       VK_IMAGE_ASPECT_DEPTH_BIT);
  VkImage final_image = msaa ? resolve.image : color.image;
  // Further colour attachments (blend_states past the first), single-sampled.
  const uint32_t color_count = std::max<uint32_t>(1, uint32_t(sc.blend_states.size()));
  if (color_count > 1 && msaa) {
    res.error = "extra colour attachments need a single-sampled scene";
    return res;
  }
  std::vector<Image> extra;
  for (uint32_t i = 1; i < color_count; ++i)
    extra.push_back(make_image(d, color_format, sc.width, sc.height, VK_SAMPLE_COUNT_1_BIT,
                               VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
                               VK_IMAGE_ASPECT_COLOR_BIT));

  // Render pass and framebuffer (unless dynamic rendering).
  VkRenderPass pass = VK_NULL_HANDLE;
  VkFramebuffer fb = VK_NULL_HANDLE;
  if (!sc.dynamic_rendering) {
    std::vector<VkAttachmentDescription> atts;
    atts.push_back({0, color_format, sc.samples, VK_ATTACHMENT_LOAD_OP_CLEAR,
                    msaa ? VK_ATTACHMENT_STORE_OP_DONT_CARE : VK_ATTACHMENT_STORE_OP_STORE,
                    VK_ATTACHMENT_LOAD_OP_DONT_CARE, VK_ATTACHMENT_STORE_OP_DONT_CARE, VK_IMAGE_LAYOUT_UNDEFINED,
                    msaa ? VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL : VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL});
    VkAttachmentReference color_ref{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
    VkAttachmentReference depth_ref{1, VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL};
    VkAttachmentReference resolve_ref{sc.depth ? 2u : 1u, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
    if (sc.depth)
      atts.push_back({0, depth_format, sc.samples, VK_ATTACHMENT_LOAD_OP_CLEAR, VK_ATTACHMENT_STORE_OP_DONT_CARE,
                      VK_ATTACHMENT_LOAD_OP_DONT_CARE, VK_ATTACHMENT_STORE_OP_DONT_CARE, VK_IMAGE_LAYOUT_UNDEFINED,
                      VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL});
    if (msaa)
      atts.push_back({0, color_format, VK_SAMPLE_COUNT_1_BIT, VK_ATTACHMENT_LOAD_OP_DONT_CARE,
                      VK_ATTACHMENT_STORE_OP_STORE, VK_ATTACHMENT_LOAD_OP_DONT_CARE, VK_ATTACHMENT_STORE_OP_DONT_CARE,
                      VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL});
    std::vector<VkAttachmentReference> color_refs{color_ref};
    for (uint32_t i = 1; i < color_count; ++i) {
      color_refs.push_back({uint32_t(atts.size()), VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL});
      atts.push_back(atts[0]);
    }
    VkSubpassDescription sub{0, VK_PIPELINE_BIND_POINT_GRAPHICS, 0, nullptr, color_count, color_refs.data(),
                             msaa ? &resolve_ref : nullptr, sc.depth ? &depth_ref : nullptr, 0, nullptr};
    // The copy after the pass reads what the pass wrote.
    VkSubpassDependency dep{0, VK_SUBPASS_EXTERNAL, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT,
                            VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT,
                            VK_ACCESS_TRANSFER_READ_BIT, 0};
    VkRenderPassCreateInfo rpci{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO, nullptr, 0, uint32_t(atts.size()),
                                atts.data(), 1, &sub, 1, &dep};
    vkCreateRenderPass(d.device, &rpci, nullptr, &pass);
    std::vector<VkImageView> views{color.view};
    if (sc.depth) views.push_back(depth.view);
    if (msaa) views.push_back(resolve.view);
    for (const Image& e : extra) views.push_back(e.view);
    VkFramebufferCreateInfo fci{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO, nullptr, 0, pass, uint32_t(views.size()),
                                views.data(), sc.width, sc.height, 1};
    vkCreateFramebuffer(d.device, &fci, nullptr, &fb);
  }

  // Descriptors: an optional uniform buffer at set 0 binding 0 and an optional
  // texture at set 0 binding 1.
  Driver::Buffer ubo{}, staging{};
  VkDescriptorSetLayout dsl = VK_NULL_HANDLE;
  VkDescriptorPool dpool = VK_NULL_HANDLE;
  VkDescriptorSet set = VK_NULL_HANDLE;
  const SceneTexture& tx = sc.texture;
  const bool textured = tx.width != 0;
  VkImage tex_image = VK_NULL_HANDLE;
  VkDeviceMemory tex_memory = VK_NULL_HANDLE;
  VkImageView tex_view = VK_NULL_HANDLE;
  VkSampler sampler = VK_NULL_HANDLE;
  std::vector<VkBufferImageCopy> tex_copies;
  const uint32_t tex_layers = tx.cube ? 6 * std::max(tx.cubes, 1u) : 1;
  if (textured) {
    VkImageCreateInfo ici{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
    ici.imageType = VK_IMAGE_TYPE_2D;
    ici.format = tx.format;
    ici.extent = {tx.width, tx.height, 1};
    ici.mipLevels = tx.levels;
    ici.arrayLayers = tex_layers;
    ici.flags = tx.cube ? VK_IMAGE_CREATE_CUBE_COMPATIBLE_BIT : 0;
    ici.samples = VK_SAMPLE_COUNT_1_BIT;
    ici.tiling = VK_IMAGE_TILING_OPTIMAL;
    ici.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    vkCreateImage(d.device, &ici, nullptr, &tex_image);
    VkMemoryRequirements req;
    vkGetImageMemoryRequirements(d.device, tex_image, &req);
    VkMemoryAllocateInfo mai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO, nullptr, req.size,
                             d.memory_type(req.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT)};
    vkAllocateMemory(d.device, &mai, nullptr, &tex_memory);
    vkBindImageMemory(d.device, tex_image, tex_memory, 0);
    VkImageViewCreateInfo vci{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    vci.image = tex_image;
    vci.viewType = !tx.cube ? VK_IMAGE_VIEW_TYPE_2D : tx.cubes > 1 ? VK_IMAGE_VIEW_TYPE_CUBE_ARRAY : VK_IMAGE_VIEW_TYPE_CUBE;
    vci.format = ici.format;
    vci.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, tx.levels, 0, ici.arrayLayers};
    vkCreateImageView(d.device, &vci, nullptr, &tex_view);
    VkSamplerCreateInfo sci{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
    sci.magFilter = tx.mag;
    sci.minFilter = tx.min;
    sci.mipmapMode = tx.mipmap;
    sci.addressModeU = sci.addressModeV = sci.addressModeW = tx.address;
    sci.maxLod = tx.max_lod;
    sci.anisotropyEnable = tx.max_anisotropy > 1.0f;
    sci.maxAnisotropy = tx.max_anisotropy > 1.0f ? tx.max_anisotropy : 1.0f;
    vkCreateSampler(d.device, &sci, nullptr, &sampler);
    staging = d.make_buffer(tx.rgba.size(), VK_BUFFER_USAGE_TRANSFER_SRC_BIT);
    std::memcpy(staging.map, tx.rgba.data(), tx.rgba.size());
    VkDeviceSize offset = 0;
    for (uint32_t l = 0; l < tx.levels; ++l) {
      uint32_t w = std::max(tx.width >> l, 1u), h = std::max(tx.height >> l, 1u);
      const uint32_t layers = tex_layers;
      tex_copies.push_back({offset, 0, 0, {VK_IMAGE_ASPECT_COLOR_BIT, l, 0, layers}, {0, 0, 0}, {w, h, 1}});
      offset += texture_level_bytes(tx.format, w, h) * layers;
    }
  }
  const bool with_ubo = !sc.uniforms.empty(), shadowed = sc.shadow.size != 0;
  std::vector<VkDescriptorSetLayoutBinding> dsb;
  const VkShaderStageFlags vf = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;
  if (with_ubo) dsb.push_back({0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1, vf, nullptr});
  if (textured) dsb.push_back({1, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr});
  if (shadowed) dsb.push_back({2, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr});
  VkDescriptorSetLayoutCreateInfo dslci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO, nullptr, 0,
                                        uint32_t(dsb.size()), dsb.data()};
  vkCreateDescriptorSetLayout(d.device, &dslci, nullptr, &dsl);
  if (!dsb.empty()) {
    VkDescriptorPoolSize ps[2] = {{VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1}, {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 2}};
    VkDescriptorPoolCreateInfo dpci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO, nullptr, 0, 1, 2, ps};
    vkCreateDescriptorPool(d.device, &dpci, nullptr, &dpool);
    VkDescriptorSetAllocateInfo dsai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO, nullptr, dpool, 1, &dsl};
    vkAllocateDescriptorSets(d.device, &dsai, &set);
  }
  if (with_ubo) {
    ubo = d.make_buffer(sc.uniforms.size(), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
    std::memcpy(ubo.map, sc.uniforms.data(), sc.uniforms.size());
    VkDescriptorBufferInfo bi{ubo.buffer, 0, VK_WHOLE_SIZE};
    VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, nullptr, set, 0, 0, 1,
                           VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, nullptr, &bi, nullptr};
    vkUpdateDescriptorSets(d.device, 1, &w, 0, nullptr);
  }
  if (textured) {
    VkDescriptorImageInfo ii{sampler, tex_view, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, nullptr, set, 1, 0, 1,
                           VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, &ii, nullptr, nullptr};
    vkUpdateDescriptorSets(d.device, 1, &w, 0, nullptr);
  }
  VkPipelineLayoutCreateInfo plci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO, nullptr, 0, 1, &dsl, 0, nullptr};
  VkPipelineLayout layout;
  vkCreatePipelineLayout(d.device, &plci, nullptr, &layout);

  // The pipeline.
  VkShaderModule vs = make_module(d, sc.vertex_spirv), fs = make_module(d, sc.fragment_spirv);
  VkShaderModule gs = sc.geometry_spirv.empty() ? VK_NULL_HANDLE : make_module(d, sc.geometry_spirv);
  VkPipelineShaderStageCreateInfo stages[3] = {
      {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_VERTEX_BIT, vs, "main", nullptr},
      {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_FRAGMENT_BIT, fs, "main",
       nullptr},
      {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_GEOMETRY_BIT, gs, "main",
       nullptr}};
  VkVertexInputBindingDescription vb{0, sc.stride, VK_VERTEX_INPUT_RATE_VERTEX};
  VkPipelineVertexInputStateCreateInfo vi{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO, nullptr, 0,
                                          sc.stride ? 1u : 0u, &vb, uint32_t(sc.attributes.size()),
                                          sc.attributes.data()};
  VkPipelineInputAssemblyStateCreateInfo ia{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO, nullptr, 0,
                                            sc.topology, sc.primitive_restart};
  VkViewport viewport{0, 0, float(sc.width), float(sc.height), 0, 1};
  VkRect2D scissor{{0, 0}, {sc.width, sc.height}};
  VkPipelineViewportStateCreateInfo vp{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO, nullptr, 0, 1, &viewport,
                                       1, &scissor};
  VkPipelineRasterizationStateCreateInfo rs{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
  rs.polygonMode = sc.polygon_mode;
  rs.cullMode = sc.cull;
  rs.frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
  rs.lineWidth = sc.dynamic_line_width ? 1.0f : sc.line_width;
  VkPipelineRasterizationLineStateCreateInfoEXT line_state{
      VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_LINE_STATE_CREATE_INFO_EXT};
  if (sc.line_mode) {
    line_state.lineRasterizationMode = *sc.line_mode;
    rs.pNext = &line_state;
  }
  const VkDynamicState line_width_state = VK_DYNAMIC_STATE_LINE_WIDTH;
  VkPipelineDynamicStateCreateInfo dyn{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO, nullptr, 0, 1,
                                       &line_width_state};
  rs.depthClampEnable = sc.depth_clamp;
  rs.depthBiasEnable = sc.depth_bias;
  rs.depthBiasConstantFactor = sc.depth_bias_constant;
  rs.depthBiasClamp = sc.depth_bias_clamp;
  rs.depthBiasSlopeFactor = sc.depth_bias_slope;
  VkPipelineMultisampleStateCreateInfo ms{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
  ms.rasterizationSamples = sc.samples;
  ms.sampleShadingEnable = sc.min_sample_shading > 0;
  ms.minSampleShading = sc.min_sample_shading;
  ms.alphaToOneEnable = sc.alpha_to_one;
  VkPipelineDepthStencilStateCreateInfo ds{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
  ds.depthTestEnable = sc.depth;
  ds.depthWriteEnable = sc.depth && sc.depth_write;
  ds.depthCompareOp = sc.depth_compare;
  ds.depthBoundsTestEnable = sc.depth_bounds;
  ds.minDepthBounds = sc.min_depth_bounds;
  ds.maxDepthBounds = sc.max_depth_bounds;
  VkPipelineColorBlendAttachmentState cba{};
  cba.colorWriteMask = 0xf;
  if (sc.blend) {
    cba.blendEnable = VK_TRUE;
    cba.srcColorBlendFactor = VK_BLEND_FACTOR_SRC_ALPHA;
    cba.dstColorBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
    cba.colorBlendOp = VK_BLEND_OP_ADD;
    cba.srcAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
    cba.dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
    cba.alphaBlendOp = VK_BLEND_OP_ADD;
  }
  std::vector<VkPipelineColorBlendAttachmentState> blends = sc.blend_states;
  if (blends.empty()) blends.push_back(cba);
  VkPipelineColorBlendStateCreateInfo cb_state{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
  cb_state.logicOpEnable = sc.logic_op_enable;
  cb_state.logicOp = sc.logic_op;
  cb_state.attachmentCount = color_count;
  cb_state.pAttachments = blends.data();
  const std::vector<VkFormat> color_formats(color_count, color_format);
  VkPipelineRenderingCreateInfo prci{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
  prci.colorAttachmentCount = color_count;
  prci.pColorAttachmentFormats = color_formats.data();
  prci.depthAttachmentFormat = sc.depth ? depth_format : VK_FORMAT_UNDEFINED;
  VkGraphicsPipelineCreateInfo gpci{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
  gpci.pNext = sc.dynamic_rendering ? &prci : nullptr;
  gpci.stageCount = gs ? 3 : 2;
  gpci.pStages = stages;
  gpci.pVertexInputState = &vi;
  gpci.pInputAssemblyState = &ia;
  gpci.pViewportState = &vp;
  gpci.pRasterizationState = &rs;
  gpci.pMultisampleState = &ms;
  gpci.pDepthStencilState = &ds;
  gpci.pColorBlendState = &cb_state;
  gpci.pDynamicState = sc.dynamic_line_width ? &dyn : nullptr;
  gpci.layout = layout;
  gpci.renderPass = pass;
  VkPipeline pipeline = VK_NULL_HANDLE;
  auto t0 = Clock::now();
  VkResult pr = vkCreateGraphicsPipelines(d.device, VK_NULL_HANDLE, 1, &gpci, nullptr, &pipeline);
  res.pipeline_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  ShadowMapPass shadow;
  if (shadowed) {
    if (!shadow.create(d, sc, vi, layout, res.error)) pr = VK_ERROR_INITIALIZATION_FAILED;
    res.pipeline_ms += shadow.pipeline_ms;
    VkDescriptorImageInfo ii = shadow.descriptor();
    VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET, nullptr, set, 2, 0, 1,
                           VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, &ii, nullptr, nullptr};
    vkUpdateDescriptorSets(d.device, 1, &w, 0, nullptr);
  }

  // Geometry and readback.
  Driver::Buffer vbuf = d.make_buffer(sc.vertices.size(), VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
  std::memcpy(vbuf.map, sc.vertices.data(), sc.vertices.size());
  Driver::Buffer ibuf{};
  if (!sc.indices.empty()) {
    ibuf = d.make_buffer(sc.indices.size() * 4, VK_BUFFER_USAGE_INDEX_BUFFER_BIT);
    std::memcpy(ibuf.map, sc.indices.data(), sc.indices.size() * 4);
  }
  Driver::Buffer indirect = d.make_buffer(64, VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT);
  const VkDeviceSize image_bytes = VkDeviceSize(sc.width) * sc.height * 4;
  Driver::Buffer readback = d.make_buffer(image_bytes * color_count, VK_BUFFER_USAGE_TRANSFER_DST_BIT);

  VkCommandPoolCreateInfo cpci{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  VkCommandPool cpool;
  vkCreateCommandPool(d.device, &cpci, nullptr, &cpool);
  VkCommandBufferAllocateInfo cai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO, nullptr, cpool,
                                  VK_COMMAND_BUFFER_LEVEL_PRIMARY, 1};
  VkCommandBuffer cb;
  vkAllocateCommandBuffers(d.device, &cai, &cb);
  if (pr == VK_SUCCESS && pipeline) {
    VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    vkBeginCommandBuffer(cb, &bi);
    if (textured) {  // upload every level, then make the texture readable by fragment shaders
      image_barrier(cb, tex_image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                    VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_2_NONE, 0, VK_PIPELINE_STAGE_2_TRANSFER_BIT,
                    VK_ACCESS_2_TRANSFER_WRITE_BIT, tx.levels, tex_layers);
      vkCmdCopyBufferToImage(cb, staging.buffer, tex_image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                             uint32_t(tex_copies.size()), tex_copies.data());
      image_barrier(cb, tex_image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                    VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_TRANSFER_BIT,
                    VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                    VK_ACCESS_2_SHADER_SAMPLED_READ_BIT, tx.levels, tex_layers);
    }
    // The scene's draw call with its vertex and index buffers, recorded by every pass.
    auto draw = [&](VkCommandBuffer cb) {
      VkDeviceSize zero = 0;
      vkCmdBindVertexBuffers(cb, 0, 1, &vbuf.buffer, &zero);
      uint32_t vertex_count = sc.stride ? uint32_t(sc.vertices.size() / sc.stride) : 3;
      if (!sc.indices.empty()) {
        vkCmdBindIndexBuffer(cb, ibuf.buffer, 0, VK_INDEX_TYPE_UINT32);
        if (sc.indirect) {
          VkDrawIndexedIndirectCommand c{uint32_t(sc.indices.size()), sc.instances, 0, sc.vertex_offset,
                                         sc.first_instance};
          std::memcpy(static_cast<uint8_t*>(indirect.map) + 16, &c, sizeof(c));
          vkCmdDrawIndexedIndirect(cb, indirect.buffer, 16, 1, sizeof(c));
        } else {
          vkCmdDrawIndexed(cb, uint32_t(sc.indices.size()), sc.instances, 0, sc.vertex_offset, sc.first_instance);
        }
      } else if (sc.indirect) {
        VkDrawIndirectCommand c{vertex_count, sc.instances, 0, sc.first_instance};
        std::memcpy(static_cast<uint8_t*>(indirect.map) + 16, &c, sizeof(c));
        vkCmdDrawIndirect(cb, indirect.buffer, 16, 1, sizeof(c));
      } else {
        vkCmdDraw(cb, vertex_count, sc.instances, 0, sc.first_instance);
      }
    };
    if (shadowed) shadow.record(cb, layout, set, draw);
    // Clear values by attachment index: colour, depth, resolve, then the extra colours.
    std::vector<VkClearValue> clears(3 + extra.size());
    std::memcpy(clears[0].color.float32, sc.clear, sizeof(sc.clear));
    clears[1].depthStencil = {sc.clear_depth, 0};
    for (size_t i = 2; i < clears.size(); ++i) clears[i] = clears[0];
    if (!sc.dynamic_rendering) {
      std::vector<VkClearValue> pass_clears{clears[0]};
      if (sc.depth) pass_clears.push_back(clears[1]);
      if (msaa) pass_clears.push_back(clears[0]);
      for (size_t i = 0; i < extra.size(); ++i) pass_clears.push_back(clears[0]);
      VkRenderPassBeginInfo rpbi{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO, nullptr, pass, fb, scissor,
                                 uint32_t(pass_clears.size()), pass_clears.data()};
      vkCmdBeginRenderPass(cb, &rpbi, VK_SUBPASS_CONTENTS_INLINE);
    } else {
      const VkPipelineStageFlags2 out = VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT;
      image_barrier(cb, color.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                    VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_2_NONE, 0, out,
                    VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
      for (const Image& e : extra)
        image_barrier(cb, e.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                      VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_2_NONE, 0, out,
                      VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
      if (msaa)
        image_barrier(cb, resolve.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                      VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_2_NONE, 0, out,
                      VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
      if (sc.depth)
        image_barrier(cb, depth.image, VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                      VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_2_NONE, 0,
                      VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT, VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT);
      VkRenderingAttachmentInfo ca{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
      ca.imageView = color.view;
      ca.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
      ca.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
      ca.storeOp = msaa ? VK_ATTACHMENT_STORE_OP_DONT_CARE : VK_ATTACHMENT_STORE_OP_STORE;
      ca.clearValue = clears[0];
      if (msaa) {
        ca.resolveMode = VK_RESOLVE_MODE_AVERAGE_BIT;
        ca.resolveImageView = resolve.view;
        ca.resolveImageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
      }
      VkRenderingAttachmentInfo da{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
      da.imageView = depth.view;
      da.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
      da.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
      da.storeOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
      da.clearValue = clears[1];
      VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
      ri.renderArea = scissor;
      ri.layerCount = 1;
      std::vector<VkRenderingAttachmentInfo> cas{ca};
      for (const Image& e : extra) {
        cas.push_back(ca);
        cas.back().imageView = e.view;
      }
      ri.colorAttachmentCount = color_count;
      ri.pColorAttachments = cas.data();
      ri.pDepthAttachment = sc.depth ? &da : nullptr;
      vkCmdBeginRendering(cb, &ri);
    }
    vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline);
    if (sc.dynamic_line_width) vkCmdSetLineWidth(cb, sc.line_width);
    if (set) vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, layout, 0, 1, &set, 0, nullptr);
    draw(cb);
    if (!sc.dynamic_rendering) {
      vkCmdEndRenderPass(cb);
    } else {
      vkCmdEndRendering(cb);
      std::vector<VkImage> outs{final_image};
      for (const Image& e : extra) outs.push_back(e.image);
      for (VkImage im : outs)
        image_barrier(cb, im, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                      VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                      VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_2_TRANSFER_BIT,
                      VK_ACCESS_2_TRANSFER_READ_BIT);
    }
    VkBufferImageCopy region{0, 0, 0, {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1}, {0, 0, 0}, {sc.width, sc.height, 1}};
    vkCmdCopyImageToBuffer(cb, final_image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback.buffer, 1, &region);
    for (size_t i = 0; i < extra.size(); ++i) {
      region.bufferOffset = image_bytes * (i + 1);
      vkCmdCopyImageToBuffer(cb, extra[i].image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback.buffer, 1, &region);
    }
    vkEndCommandBuffer(cb);
    VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO, nullptr, 0, nullptr, nullptr, 1, &cb, 0, nullptr};
    for (uint32_t f = 0; f < std::max(sc.frames, 1u); ++f) {
      auto t = Clock::now();
      vkQueueSubmit(d.queue, 1, &si, VK_NULL_HANDLE);
      vkQueueWaitIdle(d.queue);
      res.frame_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t).count());
    }
    const uint8_t* rb = static_cast<const uint8_t*>(readback.map);
    res.rgba.assign(rb, rb + image_bytes);
    for (size_t i = 0; i < extra.size(); ++i)
      res.extra.emplace_back(rb + image_bytes * (i + 1), rb + image_bytes * (i + 2));
    if (color_format == VK_FORMAT_B8G8R8A8_UNORM) {  // results are RGBA
      auto swap = [](std::vector<uint8_t>& px) {
        for (size_t i = 0; i + 3 < px.size(); i += 4) std::swap(px[i], px[i + 2]);
      };
      swap(res.rgba);
      for (auto& e : res.extra) swap(e);
    }
    res.ok = true;
  } else {
    if (res.error.empty()) res.error = "vkCreateGraphicsPipelines failed";
  }
  vkDestroyCommandPool(d.device, cpool, nullptr);
  d.destroy(readback);
  d.destroy(indirect);
  d.destroy(vbuf);
  if (ibuf.buffer) d.destroy(ibuf);
  if (ubo.buffer) d.destroy(ubo);
  if (staging.buffer) d.destroy(staging);
  vkDestroySampler(d.device, sampler, nullptr);
  vkDestroyImageView(d.device, tex_view, nullptr);
  vkDestroyImage(d.device, tex_image, nullptr);
  vkFreeMemory(d.device, tex_memory, nullptr);
  vkDestroyPipeline(d.device, pipeline, nullptr);
  shadow.destroy(d);
  vkDestroyShaderModule(d.device, vs, nullptr);
  vkDestroyShaderModule(d.device, fs, nullptr);
  if (gs) vkDestroyShaderModule(d.device, gs, nullptr);
  vkDestroyPipelineLayout(d.device, layout, nullptr);
  vkDestroyDescriptorPool(d.device, dpool, nullptr);
  vkDestroyDescriptorSetLayout(d.device, dsl, nullptr);
  vkDestroyFramebuffer(d.device, fb, nullptr);
  vkDestroyRenderPass(d.device, pass, nullptr);
  destroy(d, color);
  if (msaa) destroy(d, resolve);
  if (sc.depth) destroy(d, depth);
  for (Image& e : extra) destroy(d, e);
  return res;
}

}  // namespace mosaic_tools
