// vkCreateGraphicsPipelines: a pipeline is made of the four parts of
// VK_EXT_graphics_pipeline_library (icd/graphics_state.h), each given in the
// create info itself or taken from a library named in its
// VkPipelineLibraryCreateInfoKHR. A library keeps its parts; a pipeline that
// is not a library links them: it compiles the vertex and fragment stages it
// was given, links them (unread varyings removed), and derives the shader
// interface. A monolithic pipeline is the case of all four parts given at once.
#include <functional>
#include <vector>

#include "compiler/background.h"
#include "icd/dynamic_state.h"
#include "icd/graphics_state.h"
#include "icd/physical_device.h"
#include "icd/pipeline.h"
#include "icd/pipeline_cache.h"

using namespace mosaic;

namespace {

constexpr const char* kWhere = "vkCreateGraphicsPipelines";

VkResult compile_stage(const Device& dev, const VkPipelineShaderStageCreateInfo& s, abi::Stage stage, StageSource& src,
                       std::shared_ptr<Shader>& out) {
  if (VkResult r = stage_source(dev, s, stage, kWhere, src)) return r;
  std::unique_ptr<Shader> shader;
  Status st = compile(*src.module, src.options, shader);
  if (!st.is_ok()) MOSAIC_FAIL(VK_ERROR_UNKNOWN, "%s: %s: %s", kWhere, status_code_name(st.code), st.message.c_str());
  out = std::move(shader);
  return check_subgroup_size(s, out->reflection(), kWhere);
}

uint32_t output_count(const Reflection& r) {
  uint32_t n = 0;
  for (const ir::InterfaceVar& o : r.outputs) n = std::max(n, o.location * 4 + o.component + o.slots);
  return n;
}

// The varyings as the rasterizer interpolates them: the fragment stage's
// inputs decide interpolation; every slot the last pre-rasterization stage
// (geometry, else tessellation evaluation, else vertex) writes is carried.
void fill_interface(const Shader& vs, const Shader* tes, const Shader* gs, const Shader* fs, raster::ShaderInterface& io) {
  io = raster::ShaderInterface{};
  const Reflection& v = vs.reflection();
  const Reflection& last = gs ? gs->reflection() : tes ? tes->reflection() : v;
  io.varying_count = output_count(last);
  io.writes_point_size = last.builtin_outputs & 2;
  io.writes_clip_distance = last.builtin_outputs & 8;
  io.vertex_output_count = output_count(v);
  io.vertex_writes_point_size = v.builtin_outputs & 2;
  io.vertex_writes_clip_distance = v.builtin_outputs & 8;
  io.writes_cull_distance = !gs && !tes && (v.builtin_outputs & 32);  // a geometry or evaluation stage's are not carried yet
  io.writes_layer = last.builtin_outputs & 128;
  io.writes_viewport_index = last.builtin_outputs & 256;
  io.writes_primitive_id = gs && (last.builtin_outputs & 64);
  if (!fs) return;
  io.reads_primitive_id = fs->reflection().reads_primitive_id;
  const Reflection& f = fs->reflection();
  for (const ir::InterfaceVar& in : f.inputs) {
    uint32_t first = in.location * 4 + in.component;
    for (uint32_t k = 0; k < in.slots && first + k < raster::kMaxVaryingComponents; ++k) {
      raster::Varying& var = io.varyings[first + k];
      var.interpolation = in.flat ? raster::Interpolation::Flat
                                  : in.no_perspective ? raster::Interpolation::NoPerspective
                                                      : raster::Interpolation::Smooth;
      var.location = in.sample ? raster::InterpolationLocation::Sample
                               : in.centroid ? raster::InterpolationLocation::Centroid
                                             : raster::InterpolationLocation::Center;
    }
  }
  for (const ir::InterfaceVar& o : f.outputs) io.color_outputs |= 1u << o.location;
  io.fragment_discards = f.discards;
  io.fragment_writes_depth = f.builtin_outputs & 4;
  io.reads_point_coord = f.reads_point_coord;
  io.fragment_has_side_effects = f.has_side_effects;
  io.early_fragment_tests = f.early_fragment_tests;
}

// Both tessellation stages' entries and their execution modes merged (either
// may declare each; spacing and order default to equal and counter-clockwise).
VkResult link_tessellation(const Shader& tcs, const Shader& tes, raster::TessellationState& ts) {
  const ir::TessInfo& a = tcs.reflection().tess;
  const ir::TessInfo& b = tes.reflection().tess;
  ts.control = tcs.entry();
  ts.evaluation = tes.entry();
  ts.output_vertices = a.output_vertices ? a.output_vertices : b.output_vertices;
  if (ts.output_vertices == 0 || ts.output_vertices > abi::kMaxPatchVertices)
    MOSAIC_FAIL(VK_ERROR_UNKNOWN, "%s: tessellation OutputVertices missing or over %u", kWhere, abi::kMaxPatchVertices);
  if (ts.patch_control_points == 0 || ts.patch_control_points > abi::kMaxPatchVertices)
    MOSAIC_FAIL(VK_ERROR_UNKNOWN, "%s: patchControlPoints %u is not in [1, %u]", kWhere, ts.patch_control_points,
                abi::kMaxPatchVertices);
  const ir::TessDomainKind domain = a.domain != ir::TessDomainKind::kNone ? a.domain : b.domain;
  if (domain == ir::TessDomainKind::kNone)
    MOSAIC_FAIL(VK_ERROR_UNKNOWN, "%s: no tessellation primitive mode (Triangles, Quads, Isolines)", kWhere);
  const ir::TessSpacingKind spacing = a.spacing != ir::TessSpacingKind::kNone ? a.spacing : b.spacing;
  const ir::TessOrder order = a.order != ir::TessOrder::kNone ? a.order : b.order;
  raster::TessMode& m = ts.mode;
  m.domain = domain == ir::TessDomainKind::kTriangles ? raster::TessDomain::Triangles
             : domain == ir::TessDomainKind::kQuads   ? raster::TessDomain::Quads
                                                      : raster::TessDomain::Isolines;
  m.spacing = spacing == ir::TessSpacingKind::kFractionalEven  ? raster::TessSpacing::FractionalEven
              : spacing == ir::TessSpacingKind::kFractionalOdd ? raster::TessSpacing::FractionalOdd
                                                               : raster::TessSpacing::Equal;
  m.ccw = order != ir::TessOrder::kCw;
  m.point_mode = a.point_mode || b.point_mode;
  const Reflection& e = tes.reflection();
  ts.evaluation_output_count = output_count(e);
  ts.evaluation_writes_clip_distance = e.builtin_outputs & 8;
  ts.evaluation_writes_point_size = e.builtin_outputs & 2;
  return VK_SUCCESS;
}

// The parts the create info gives itself: its VkGraphicsPipelineLibraryCreateInfoEXT's,
// else none for a library or a link and all four for a monolithic pipeline.
VkGraphicsPipelineLibraryFlagsEXT direct_parts(const VkGraphicsPipelineCreateInfo& ci,
                                               const VkPipelineLibraryCreateInfoKHR* libs) {
  if (const auto* g = find_in_chain<VkGraphicsPipelineLibraryCreateInfoEXT>(
          ci.pNext, VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_LIBRARY_CREATE_INFO_EXT))
    return g->flags & kAllGraphicsParts;
  bool linking = (ci.flags & VK_PIPELINE_CREATE_LIBRARY_BIT_KHR) || (libs && libs->libraryCount);
  return linking ? 0 : kAllGraphicsParts;
}

// The parts given in the create info itself: dynamic states, fixed-function
// state and the shader stages that belong to them.
VkResult add_direct_parts(const VkGraphicsPipelineCreateInfo& ci, VkGraphicsPipelineLibraryFlagsEXT parts,
                          const Device& dev, const DeviceCaps& caps, Pipeline* p, bool& vertex_compiled) {
  if (const VkPipelineDynamicStateCreateInfo* d = ci.pDynamicState)
    for (uint32_t i = 0; i < d->dynamicStateCount; ++i) {
      uint64_t bit = dynamic_bit(d->pDynamicStates[i]);
      if (!bit) MOSAIC_FAIL(VK_ERROR_UNKNOWN, "%s: dynamic state %d not supported", kWhere, int(d->pDynamicStates[i]));
      p->dynamic_mask |= bit & dynamic_part_mask(parts);
    }
  if (VkResult r = fill_part_state(parts, ci, caps, p->state)) return r;
  // The stages compile at once (run_together), each into its own place; the
  // first failure in the order of pStages is the result.
  struct Job {
    const VkPipelineShaderStageCreateInfo* info;
    abi::Stage stage;
    std::shared_ptr<Shader>* out;
    StageSource* source;  // kept (the vertex stage's), else `own`
    StageSource own;
    VkResult result = VK_SUCCESS;
  };
  std::vector<Job> jobs;
  jobs.reserve(ci.stageCount);
  VkShaderStageFlags seen = 0;
  for (uint32_t i = 0; i < ci.stageCount; ++i) {
    const VkPipelineShaderStageCreateInfo& st = ci.pStages[i];
    Job j{&st, abi::Stage::kVertex, nullptr, nullptr, {}};
    if (st.stage == VK_SHADER_STAGE_VERTEX_BIT) {
      if (!(parts & VK_GRAPHICS_PIPELINE_LIBRARY_PRE_RASTERIZATION_SHADERS_BIT_EXT)) continue;
      j.out = &p->vertex;
      j.source = &p->vertex_source;
    } else if (st.stage == VK_SHADER_STAGE_GEOMETRY_BIT) {
      if (!(parts & VK_GRAPHICS_PIPELINE_LIBRARY_PRE_RASTERIZATION_SHADERS_BIT_EXT)) continue;
      j.stage = abi::Stage::kGeometry;
      j.out = &p->geometry;
    } else if (st.stage == VK_SHADER_STAGE_TESSELLATION_CONTROL_BIT ||
               st.stage == VK_SHADER_STAGE_TESSELLATION_EVALUATION_BIT) {
      if (!(parts & VK_GRAPHICS_PIPELINE_LIBRARY_PRE_RASTERIZATION_SHADERS_BIT_EXT)) continue;
      const bool control = st.stage == VK_SHADER_STAGE_TESSELLATION_CONTROL_BIT;
      j.stage = control ? abi::Stage::kTessellationControl : abi::Stage::kTessellationEvaluation;
      j.out = control ? &p->tess_control : &p->tess_evaluation;
    } else if (st.stage == VK_SHADER_STAGE_FRAGMENT_BIT) {
      if (!(parts & VK_GRAPHICS_PIPELINE_LIBRARY_FRAGMENT_SHADER_BIT_EXT)) continue;
      j.stage = abi::Stage::kFragment;
      j.out = &p->fragment;
    } else {
      MOSAIC_FAIL(VK_ERROR_UNKNOWN, "%s: shader stage 0x%x not supported", kWhere, unsigned(st.stage));
    }
    if (seen & st.stage) MOSAIC_FAIL(VK_ERROR_UNKNOWN, "%s: two shaders for stage 0x%x", kWhere, unsigned(st.stage));
    seen |= st.stage;
    jobs.push_back(std::move(j));
  }
  std::vector<std::function<void()>> work;
  for (Job& j : jobs)
    work.emplace_back([&dev, &j] {
      try {
        j.result = compile_stage(dev, *j.info, j.stage, j.source ? *j.source : j.own, *j.out);
      } catch (const std::bad_alloc&) {
        j.result = VK_ERROR_OUT_OF_HOST_MEMORY;
      }
    });
  run_together(work);
  for (const Job& j : jobs) {
    if (j.result != VK_SUCCESS) return j.result;
    if (j.stage == abi::Stage::kVertex) vertex_compiled = true;
  }
  if ((parts & VK_GRAPHICS_PIPELINE_LIBRARY_PRE_RASTERIZATION_SHADERS_BIT_EXT) && !p->vertex)
    MOSAIC_FAIL(VK_ERROR_UNKNOWN, "%s: pre-rasterization shader state without a vertex shader", kWhere);
  if (bool(p->tess_control) != bool(p->tess_evaluation))
    MOSAIC_FAIL(VK_ERROR_UNKNOWN, "%s: a tessellation control shader needs an evaluation shader and the reverse", kWhere);
  p->parts |= parts;
  return VK_SUCCESS;
}

// The parts of the libraries: shared shaders, copied state.
VkResult add_library_parts(const VkPipelineLibraryCreateInfoKHR& libs, Pipeline* p) {
  if (libs.libraryCount && !libs.pLibraries) MOSAIC_FAIL(VK_ERROR_UNKNOWN, "%s: pLibraries is null", kWhere);
  for (uint32_t i = 0; i < libs.libraryCount; ++i) {
    const Pipeline* lib = from_handle<Pipeline>(libs.pLibraries[i]);
    if (!lib || !lib->is_library || lib->bind_point != VK_PIPELINE_BIND_POINT_GRAPHICS)
      MOSAIC_FAIL(VK_ERROR_UNKNOWN, "%s: pLibraries[%u] is not a graphics pipeline library", kWhere, i);
    if (lib->parts & p->parts)
      MOSAIC_FAIL(VK_ERROR_UNKNOWN, "%s: pLibraries[%u] gives parts 0x%x that the pipeline already has", kWhere, i,
                  unsigned(lib->parts & p->parts));
    copy_part_state(lib->parts, lib->state, p->state);
    p->dynamic_mask |= lib->dynamic_mask;
    if (lib->parts & VK_GRAPHICS_PIPELINE_LIBRARY_PRE_RASTERIZATION_SHADERS_BIT_EXT) {
      p->vertex = lib->vertex;
      p->geometry = lib->geometry;
      p->tess_control = lib->tess_control;
      p->tess_evaluation = lib->tess_evaluation;
      p->vertex_source = lib->vertex_source;
    }
    if (lib->parts & VK_GRAPHICS_PIPELINE_LIBRARY_FRAGMENT_SHADER_BIT_EXT) p->fragment = lib->fragment;
    p->parts |= lib->parts;
  }
  return VK_SUCCESS;
}

// A complete pipeline from its parts. Unread varyings are removed from a
// vertex stage compiled for this pipeline; one from a library is shared as it
// is (fast linking) unless LINK_TIME_OPTIMIZATION asks for it to be compiled
// again for this fragment stage.
VkResult link(const VkGraphicsPipelineCreateInfo& ci, bool vertex_compiled, Pipeline* p) {
  constexpr VkGraphicsPipelineLibraryFlagsEXT kRequired =
      VK_GRAPHICS_PIPELINE_LIBRARY_VERTEX_INPUT_INTERFACE_BIT_EXT |
      VK_GRAPHICS_PIPELINE_LIBRARY_PRE_RASTERIZATION_SHADERS_BIT_EXT;
  // Without rasterizer discard the fragment parts are needed too.
  bool discard = p->state.rasterizer_discard && !(p->dynamic_mask & kDynRasterizerDiscard);
  VkGraphicsPipelineLibraryFlagsEXT needed = discard ? kRequired : kAllGraphicsParts;
  if ((p->parts & needed) != needed)
    MOSAIC_FAIL(VK_ERROR_UNKNOWN, "%s: the pipeline lacks parts 0x%x (VkGraphicsPipelineLibraryFlagBitsEXT)", kWhere,
                unsigned(needed & ~p->parts));
  const raster::Topology topo = p->state.topology;
  const bool tess = p->tess_control != nullptr;
  if (!(p->dynamic_mask & kDynTopology)) {
    if (tess != (topo == raster::Topology::PatchList))
      MOSAIC_FAIL(VK_ERROR_UNKNOWN, "%s: tessellation stages need the patch list topology and the reverse", kWhere);
  }
  if (tess) {
    if (VkResult r = link_tessellation(*p->tess_control, *p->tess_evaluation, p->state.tessellation)) return r;
  }
  // With a geometry or tessellation stage the vertex outputs feed it, so none are removed.
  if (p->fragment && !p->geometry && !tess) {
    if (!vertex_compiled && (ci.flags & VK_PIPELINE_CREATE_LINK_TIME_OPTIMIZATION_BIT_EXT)) {
      std::unique_ptr<Shader> own;
      Status st = compile(*p->vertex_source.module, p->vertex_source.options, own);
      if (!st.is_ok()) MOSAIC_FAIL(VK_ERROR_UNKNOWN, "%s: %s: %s", kWhere, status_code_name(st.code), st.message.c_str());
      p->vertex = std::move(own);
      vertex_compiled = true;
    }
    if (vertex_compiled) {
      Status st = eliminate_unread_outputs(*p->vertex, *p->fragment);
      if (!st.is_ok()) MOSAIC_FAIL(VK_ERROR_UNKNOWN, "%s: %s", kWhere, st.message.c_str());
    }
  }
  p->state.vertex = p->vertex->entry();
  if (p->fragment) p->state.fragment = p->fragment->entry();
  if (p->geometry) {
    const ir::GeometryInfo& g = p->geometry->reflection().geometry;
    raster::GeometryState& gs = p->state.geometry;
    gs.entry = p->geometry->entry();
    gs.input_vertices = g.input_vertices;
    gs.output = g.output == ir::GeometryOutputKind::kPoints      ? raster::GeometryStrip::Points
                : g.output == ir::GeometryOutputKind::kLineStrip ? raster::GeometryStrip::LineStrip
                                                                 : raster::GeometryStrip::TriangleStrip;
    gs.max_vertices = g.max_vertices;
    gs.invocations = g.invocations;
    // maxGeometryTotalOutputComponents (of the Location variables; built-ins
    // are not counted): the raster's vertex lists hold only the declared slots.
    uint32_t components = 0;
    std::fill(std::begin(gs.output_mask), std::end(gs.output_mask), 0u);
    for (const ir::InterfaceVar& o : p->geometry->reflection().outputs) {
      components += o.components;
      for (uint32_t k = o.location * 4 + o.component, e = k + o.slots; k < e && k < raster::kMaxVaryingComponents; ++k)
        gs.output_mask[k / 32] |= 1u << (k % 32);
    }
    if (uint64_t(components) * g.max_vertices > abi::kMaxGeometryTotalOutputComponents)
      MOSAIC_FAIL(VK_ERROR_UNKNOWN, "%s: geometry OutputVertices %u x %u output components is over %u", kWhere,
                  g.max_vertices, components, abi::kMaxGeometryTotalOutputComponents);
  }
  fill_interface(*p->vertex, p->tess_evaluation.get(), p->geometry.get(), p->fragment.get(), p->state.interface);
  return VK_SUCCESS;
}

VkResult create_graphics_pipeline(VkDevice device, PipelineCache* cache, const VkGraphicsPipelineCreateInfo& ci,
                                  const VkAllocationCallbacks* pAllocator, VkPipeline* out) {
  const DeviceCaps& caps = device_caps(from_handle<Device>(device)->physical);
  const auto* libs = find_in_chain<VkPipelineLibraryCreateInfoKHR>(ci.pNext, VK_STRUCTURE_TYPE_PIPELINE_LIBRARY_CREATE_INFO_KHR);
  Pipeline* p;
  if (VkResult r = create_object(device, pAllocator, &p)) return r;
  p->bind_point = VK_PIPELINE_BIND_POINT_GRAPHICS;
  p->is_library = ci.flags & VK_PIPELINE_CREATE_LIBRARY_BIT_KHR;
  VkResult r = VK_SUCCESS;
  try {
    bool vertex_compiled = false;
    r = add_direct_parts(ci, direct_parts(ci, libs), *from_handle<Device>(device), caps, p, vertex_compiled);
    if (r == VK_SUCCESS && libs) r = add_library_parts(*libs, p);
    if (r == VK_SUCCESS && !p->is_library) r = link(ci, vertex_compiled, p);
    if (r == VK_SUCCESS) r = use_pipeline_cache(cache, ci.flags, {p->vertex.get(), p->geometry.get(), p->fragment.get()});
  } catch (const std::bad_alloc&) {
    r = VK_ERROR_OUT_OF_HOST_MEMORY;
  }
  if (r != VK_SUCCESS) {
    destroy_object(p, pAllocator);
    return r;
  }
  // The stages are final now: their machine code compiles in the background
  // until the first draw needs it (a library's stages too: they are shared as
  // they are).
  for (const Shader* s : {p->vertex.get(), p->tess_control.get(), p->tess_evaluation.get(), p->geometry.get(),
                          p->fragment.get()})
    if (s) s->prepare_machine_code();
  *out = to_handle<VkPipeline>(p);
  return VK_SUCCESS;
}

}  // namespace

VKAPI_ATTR VkResult VKAPI_CALL mosaic_CreateGraphicsPipelines(VkDevice device, VkPipelineCache pipelineCache, uint32_t count,
                                                              const VkGraphicsPipelineCreateInfo* pCreateInfos,
                                                              const VkAllocationCallbacks* pAllocator,
                                                              VkPipeline* pPipelines) {
  return create_pipelines(count, pCreateInfos, pPipelines, [&](const auto& ci, VkPipeline* out) {
    return create_graphics_pipeline(device, from_handle<PipelineCache>(pipelineCache), ci, pAllocator, out);
  });
}
