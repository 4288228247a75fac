// The shader ABI: how raster/ and icd/ call a compiled stage. Plain structs,
// no Vulkan, no SPIR-V (DESIGN §1, §4). Everything a stage reads or writes
// reaches it through these structs; backends (interpreter, JIT) implement the
// entry points below and must agree bit for bit.
#pragma once
#include <atomic>
#include <cstdint>

namespace mosaic::abi {

// SIMD group width W. Values live as structure-of-arrays, one array of W
// lanes per scalar component: x[lane].
constexpr uint32_t kMaxSimdWidth = 16;
constexpr uint32_t kMaxWorkgroupInvocations = 1024;
constexpr uint32_t kMaxLocations = 32;

enum class Stage : uint32_t {  // SPIR-V ExecutionModel values
  kVertex = 0, kTessellationControl = 1, kTessellationEvaluation = 2, kGeometry = 3, kFragment = 4, kCompute = 5
};

// ---- Resources ---------------------------------------------------------------

// A uniform/storage buffer range as bound by a descriptor (offset already applied).
struct BufferDescriptor {
  uint8_t* data = nullptr;
  uint64_t size = 0;  // bytes; accesses outside [0, size) read 0 and drop writes
};

// Images and samplers are opaque to compiled code: raster/ defines what the
// handles point to (raster::SampledImage, raster::SamplerState) and provides
// the callbacks below. A combined image sampler fills both; the compiler pairs
// separate image and sampler descriptors into one of these per instruction.
struct ImageDescriptor {
  const void* image = nullptr;
  const void* sampler = nullptr;
};

// The inline sampler: what JIT-compiled code reads of an image view and a
// sampler to sample the common cases itself, without ImageCallbacks::sample:
// 2D views of RGBA8/BGRA8 UNORM or sRGB with the identity swizzle; one
// filter for magnification and minification, no anisotropy, REPEAT
// (power-of-two sizes), CLAMP_TO_EDGE or CLAMP_TO_BORDER; one level with any
// filter, or several with LINEAR filtering and either mipmap mode; implicit,
// explicit or gradient LOD and bias; texel offsets; and one-level depth views
// (X8_D24, D32) with the depth compare. raster::SampledImage and
// raster::SamplerState begin with these, so the descriptor's handles point at
// them; raster fills them (raster/sampler.h's inline_image and
// inline_sampler), and the generated code must repeat raster's formulas bit
// for bit. kNone: through the callback.
// kD24, kD32: depth views (X8_D24_UNORM_PACK32, D32_SFLOAT), decoded as (d, 0, 0, 1).
enum class InlineTexels : uint8_t { kNone, kRgba8, kBgra8, kRgba8Srgb, kBgra8Srgb, kD24, kD32 };
constexpr uint32_t kInlineLevels = 15;  // raster's kMaxSampledLevels
struct InlineLevel {
  const uint8_t* base = nullptr;
  int32_t size[2] = {0, 0};  // at most 2^24
  int32_t row_pitch = 0;     // bytes; row_pitch * height < 2^31
  uint32_t reserved = 0;
};
struct InlineImage {
  InlineTexels texels = InlineTexels::kNone;
  uint8_t pow2 = 0;    // bit k: size[k] of every level is a power of two
  uint8_t levels = 0;  // the view's level count, [1, kInlineLevels]
  uint8_t reserved = 0;
  // The decoded values of the 8-bit codes: red, green and blue (sRGB: the
  // sRGB transfer function's) and alpha's (always UNORM), 256 each.
  const float* rgb = nullptr;
  const float* alpha = nullptr;
  InlineLevel level[kInlineLevels];
};
enum class InlineFilter : uint8_t { kNone, kNearest, kLinear };
enum class InlineAddress : uint8_t { kRepeat, kClampToEdge, kClampToBorder };
enum class InlineMipmap : uint8_t { kNearest, kLinear };
struct InlineSampler {
  InlineFilter filter = InlineFilter::kNone;
  InlineAddress address[2] = {InlineAddress::kRepeat, InlineAddress::kRepeat};
  InlineMipmap mipmap = InlineMipmap::kNearest;
  uint8_t compare_op = 0;  // the depth compare's VkCompareOp, for instructions with a Dref
  uint8_t reserved[3] = {};
  float lod_bias = 0.0f, min_lod = 0.0f, max_lod = 0.0f;  // not NaN
  uint32_t border[4] = {};  // CLAMP_TO_BORDER: the border texel's bits (before a depth compare)
};

struct Descriptor {
  BufferDescriptor buffer;
  ImageDescriptor image;
};

// One binding number: `count` descriptors (descriptor arrays), indexed by the
// shader's array index.
struct DescriptorBinding {
  const Descriptor* elements = nullptr;
  uint32_t count = 0;
};

// Indexed by binding number; unused binding numbers have count 0.
struct DescriptorSet {
  const DescriptorBinding* bindings = nullptr;
  uint32_t binding_count = 0;
};

// Texel access supplied by raster/ (raster/sampler.h, raster/storage_image.h), called once per SIMD
// group and image instruction. Lanes are SoA arrays of lane_count words; only
// lanes whose bit is set in `mask` are written. Every operand pointer is
// non-null (absent operands point at zeros), so callers need no branches.
enum ImageOpFlags : uint32_t {
  kImageImplicitLod = 1u << 0,  // fragment: lambda from the quad's coordinate differences
                                // (lanes 4q..4q+3, read whatever `mask` says)
  kImageLod = 1u << 1,          // `lod` is an explicit LOD (float; fetch/query: int level)
  kImageBias = 1u << 2,         // `lod` is a bias added to the implicit LOD (float)
  kImageGrad = 1u << 3,         // grad_x / grad_y give the derivatives (float)
  kImageOffset = 1u << 4,       // `offset` is an integer texel offset
  kImageDref = 1u << 5,         // depth compare against `dref`; one result component
  kImageGatherOffsets = 1u << 6,  // gather: texel i of the footprint at gather_offsets[i]
  kImageSubpass = 1u << 7,        // read: an input attachment (subpassLoad): depth and stencil
                                  // planes read too, coord[3] is the sample of a multisampled one
  kImageSample = 1u << 8,       // storage read/write/atomic of a multisampled image: `lod` is the sample index (int)
};
struct ImageOperands {
  uint32_t lane_count = 0;
  uint32_t mask = 0;
  uint32_t flags = 0;
  const uint32_t* coord[4] = {};  // sample: float s,t,r,layer; fetch: int x,y,z/layer,layer
  const uint32_t* lod = nullptr;
  const uint32_t* grad_x[3] = {};
  const uint32_t* grad_y[3] = {};
  const uint32_t* offset[3] = {};
  const uint32_t* dref = nullptr;
  // write: the texel's 4 words (float bits, or int bits for integer formats);
  // atomic: texel[0] is the value, texel[1] the comparator (compare-exchange).
  const uint32_t* texel[4] = {};
  uint32_t atomic = 0;       // atomic: an ImageAtomicOp
  uint32_t component = 0;    // gather: the component gathered (0..3)
  int32_t gather_offsets[4][2] = {};  // gather with kImageGatherOffsets (constants of the instruction)
  uint32_t* result[4] = {};  // 4 words per lane: float bits, or int bits for integer formats
};
enum class ImageQuery : uint32_t { kSize, kLevels, kSamples };  // kSize: at level `lod` (int)
// Read-modify-write operations on one 32-bit integer texel; result[0] gets the
// old value (kStore: nothing).
enum class ImageAtomicOp : uint32_t {
  kAdd, kSub, kSMin, kSMax, kUMin, kUMax, kAnd, kOr, kXor, kExchange, kCompareExchange, kLoad, kStore
};

// Storage images and texel buffers use integer coordinates in coord[] (cube
// and cube arrays: x, y, layer-face); out-of-range reads give zero with the
// format's (0, 0, 1) for missing G, B, A (robustImageAccess2) and out-of-range
// writes and atomics do nothing; a null image reads (0, 0, 0, 0). Texel buffers are
// 1D images with one level, so fetch / read / write / query serve them too.
struct ImageCallbacks {
  void (*sample)(const ImageDescriptor* d, const ImageOperands* op) = nullptr;
  void (*fetch)(const ImageDescriptor* d, const ImageOperands* op) = nullptr;  // out of range: as read
  void (*query)(const ImageDescriptor* d, ImageQuery q, const ImageOperands* op) = nullptr;
  void (*read)(const ImageDescriptor* d, const ImageOperands* op) = nullptr;
  void (*write)(const ImageDescriptor* d, const ImageOperands* op) = nullptr;
  void (*atomic)(const ImageDescriptor* d, const ImageOperands* op) = nullptr;  // real atomics: threads share images
  // textureGather: the 4 texels of the bilinear footprint at the view's base
  // level, in the spec's order (i0j1, i1j1, i1j0, i0j0), one component each
  // (with kImageDref: each texel's comparison result).
  void (*gather)(const ImageDescriptor* d, const ImageOperands* op) = nullptr;
};

// Host memory [begin, end) of a buffer that shaders may reach through a
// PhysicalStorageBuffer pointer (bufferDeviceAddress: the address is the host
// pointer).
struct AddressRange {
  uint64_t begin = 0, end = 0;
};

struct Resources {
  const DescriptorSet* sets = nullptr;  // indexed by set number
  uint32_t set_count = 0;
  const uint8_t* push_constants = nullptr;
  uint32_t push_constant_size = 0;
  const ImageCallbacks* images = nullptr;
  // Sorted by begin, disjoint: physical accesses outside them read 0 and drop writes.
  const AddressRange* address_ranges = nullptr;
  uint32_t address_range_count = 0;
  // Watchdog (MOSAIC_WATCHDOG_MS): when the word is non-zero, stages stop at
  // their next loop iteration with kRuntimeLimit (the JIT reads the word with
  // a plain 32-bit load); nullptr: never cancelled.
  const std::atomic<uint32_t>* cancel = nullptr;
};

// ---- Compute -------------------------------------------------------------------

// One workgroup. A workgroup of N invocations runs as ceil(N/W) SIMD groups;
// the backend owns how they interleave so that barrier() is correct (the
// interpreter runs all groups in lockstep, see interp.h).
struct ComputeWorkgroup {
  uint32_t workgroup_id[3] = {0, 0, 0};
  uint32_t num_workgroups[3] = {1, 1, 1};
  uint32_t base_workgroup[3] = {0, 0, 0};  // vkCmdDispatchBase; added to workgroup_id for built-ins
  uint8_t* shared_memory = nullptr;        // >= Reflection::shared_memory_size bytes, zeroing not required
  uint32_t shared_memory_size = 0;
};

// ---- Graphics (vertex/fragment), one SIMD group per call -----------------------

// Interface slots: a Location-decorated input/output component is slot
// location * 4 + component; built-in outputs follow the user slots.
constexpr uint32_t kSlotPosition = kMaxLocations * 4;    // 4 slots: gl_Position.xyzw
constexpr uint32_t kSlotPointSize = kSlotPosition + 4;
constexpr uint32_t kSlotFragDepth = kSlotPointSize + 1;
constexpr uint32_t kSlotClipDistance = kSlotFragDepth + 1;  // 8 slots
// Fragment input gl_PointCoord.xy: an input slot the rasterizer fills for
// point primitives, so both backends read it as they read any input.
constexpr uint32_t kSlotPointCoord = kSlotClipDistance + 8;  // 2 slots
// Fragment output location 0 with Index 1: the second source of dual-source
// blending (Src1 blend factors).
constexpr uint32_t kSlotSecondColor = kSlotPointCoord + 2;  // 4 slots
constexpr uint32_t kSlotCullDistance = kSlotSecondColor + 4;  // 8 slots: gl_CullDistance
// gl_PrimitiveID: a geometry output; in the fragment stage an input the
// rasterizer fills per primitive (the geometry stage's value, else the
// primitive's index in its instance).
constexpr uint32_t kSlotPrimitiveId = kSlotCullDistance + 8;
// gl_Layer: a vertex or geometry output (the framebuffer layer a primitive
// goes to); in the fragment stage an input filled per primitive like gl_PrimitiveID.
constexpr uint32_t kSlotLayer = kSlotPrimitiveId + 1;
// gl_ViewportIndex: a vertex, evaluation or geometry output (the viewport and
// scissor of a primitive); in the fragment stage an input filled per primitive.
constexpr uint32_t kSlotViewportIndex = kSlotLayer + 1;
constexpr uint32_t kSlotCount = kSlotViewportIndex + 1;

// Geometry inputs are per-vertex arrays: vertex v's slot s is input slot
// v * kSlotCount + s, so SimdGroup::inputs holds kGeometryInputSlots pointers.
constexpr uint32_t kMaxGeometryInputVertices = 6;  // triangles with adjacency
// Limits of a geometry stage (VkPhysicalDeviceLimits, lavapipe's): OutputVertices
// x the declared output components (Location variables) may not pass
// kMaxGeometryTotalOutputComponents.
constexpr uint32_t kMaxGeometryOutputVertices = 1024;
constexpr uint32_t kMaxGeometryTotalOutputComponents = 1024;
constexpr uint32_t kMaxGeometryInvocations = 32;
constexpr uint32_t kGeometryInputSlots = kSlotCount * kMaxGeometryInputVertices;
// Tessellation. A tessellation control stage reads per-vertex input arrays
// as a geometry stage does (vertex v's slot s is input slot v * kSlotCount + s,
// up to kMaxPatchVertices vertices). Its outputs are the patch's memory,
// shared by all invocations of the patch (Space kWorkgroup: SimdGroup::patch):
// words [0, kSlotCount) are the patch constants (Patch-decorated locations,
// TessLevelOuter / TessLevelInner at the slots below), then vertex v's slots at
// (1 + v) * kSlotCount. The evaluation stage reads the same memory.
constexpr uint32_t kMaxPatchVertices = 32;  // maxTessellationPatchSize
constexpr uint32_t kTessInputSlots = kSlotCount * kMaxPatchVertices;
constexpr uint32_t kPatchSlotTessLevelOuter = kSlotPosition;      // 4 words of the patch constants
constexpr uint32_t kPatchSlotTessLevelInner = kSlotPosition + 4;  // 2 words
constexpr uint32_t patch_memory_words(uint32_t vertices) { return (1 + vertices) * kSlotCount; }
inline uint32_t input_slot_count(Stage s) {
  return s == Stage::kGeometry ? kGeometryInputSlots : s == Stage::kTessellationControl ? kTessInputSlots : kSlotCount;
}

// What a geometry SIMD group emits (one lane = one input primitive x
// invocation): EmitVertex appends the lane's current outputs[slots[k]] to its
// vertex list, EndPrimitive ends its current strip (compiler/geometry.h).
// The caller sets everything but count/cut, which it zeroes before the call.
struct GeometryOutput {
  uint32_t max_vertices = 0;         // per lane: vertices past it are dropped
  uint32_t slot_count = 0;           // words per vertex
  const uint32_t* slots = nullptr;   // output slot of each word (>= kSlotCount: 0)
  uint32_t* vertices = nullptr;      // [(lane * max_vertices + v) * slot_count + k]
  uint8_t* strip_start = nullptr;    // [lane * max_vertices + v]: 1 when vertex v begins a strip
  uint32_t count[kMaxSimdWidth] = {};  // vertices emitted per lane
  uint8_t cut[kMaxSimdWidth] = {};     // EndPrimitive since the lane's last vertex
};

// One SIMD group of a vertex or fragment stage: SoA, one array of
// lane_count 32-bit words per slot. For fragments, lanes 4q..4q+3 form 2x2
// quad q in the order (x,y), (x+1,y), (x,y+1), (x+1,y+1); derivatives use it.
struct SimdGroup {
  uint32_t lane_count = 0;   // W
  uint32_t exec_mask = 0;    // bit i set: lane i is a live invocation
  uint32_t helper_mask = 0;  // fragment: lanes that only feed derivatives (no writes)
  // Built-in inputs, one entry per lane (nullptr: zeros).
  const uint32_t* vertex_index = nullptr;
  const uint32_t* instance_index = nullptr;
  const float* frag_coord[4] = {nullptr, nullptr, nullptr, nullptr};
  const uint32_t* front_facing = nullptr;  // 0 or 1
  // inputs[slot] / outputs[slot]: arrays of lane_count words; nullptr inputs
  // read 0, nullptr outputs are not written. Arrays of kSlotCount pointers.
  const uint32_t* const* inputs = nullptr;
  uint32_t* const* outputs = nullptr;
  uint32_t killed_mask = 0;  // out: lanes that executed OpKill / OpTerminateInvocation
  // Vertex: the draw's parameters (BaseVertex: vertexOffset or firstVertex;
  // BaseInstance: firstInstance; DrawIndex: the draw of a multi-draw).
  uint32_t base_vertex = 0, base_instance = 0, draw_index = 0;
  // Vertex and fragment: ViewIndex, the view of a multiview subpass (else 0).
  uint32_t view_index = 0;
  // Geometry: gl_PrimitiveIDIn and gl_InvocationID per lane, and the sink of
  // EmitVertex / EndPrimitive (required for a geometry stage).
  const uint32_t* primitive_id = nullptr;
  const uint32_t* invocation_id = nullptr;
  GeometryOutput* geometry = nullptr;
  // Tessellation: the patch's memory (see kMaxPatchVertices; control: read and
  // written by every lane of the patch, evaluation: read), gl_PatchVerticesIn,
  // and gl_TessCoord per lane (evaluation). primitive_id is gl_PrimitiveID and
  // invocation_id the control stage's gl_InvocationID.
  uint8_t* patch = nullptr;
  uint32_t patch_size = 0;  // bytes; accesses past it read 0 and drop writes
  uint32_t patch_vertices = 0;
  const float* tess_coord[3] = {nullptr, nullptr, nullptr};
};

// ---- Entry points ----------------------------------------------------------------

// Opaque compiled stage, owned by the compiler (mosaic::Shader).
struct CompiledStage;

// Return value: 0 on success, otherwise a mosaic::StatusCode (runtime limit).
using ComputeWorkgroupFn = int (*)(const CompiledStage* stage, const Resources* res, const ComputeWorkgroup* wg);
using SimdGroupFn = int (*)(const CompiledStage* stage, const Resources* res, SimdGroup* group);

// ---- Fused fragment routines ---------------------------------------------------
// A pipeline's fragment work for the quads of one primitive in one compiled
// routine, specialised on the fixed-function state below: interpolation of
// the inputs and gl_FragCoord, the shader over SIMD groups of W / 4 quads,
// and the colour write (blended or not) into the tile buffer. It covers
// single-sampled 8-bit RGBA/BGRA UNORM attachments with all four channels
// written; depth and stencil tests have run before it (early tests). The
// rasterizer keeps its own path as the reference and for everything else.
constexpr uint32_t kMaxFusedInputs = kMaxLocations * 4;
constexpr uint32_t kMaxFusedTargets = 8;
enum class FusedInterpolation : uint8_t { kPerspective, kFlat, kNoPerspective };
enum class FusedTarget : uint8_t { kNone, kRGBA8, kBGRA8 };
enum class FusedDepth : uint8_t { kNone, kD16, kX8D24, kD32F };
// Vulkan's numbering of VkBlendFactor and VkBlendOp (Add .. Max); factors
// with a second source (dual-source blending) are not taken.
struct FusedBlend {
  uint8_t enable = 0, src_color = 1, dst_color = 0, color_op = 0, src_alpha = 1, dst_alpha = 0, alpha_op = 0, pad = 0;
};
// Compared as bytes: no padding.
struct FusedFragmentState {
  uint32_t simd_width = 8;
  uint32_t input_count = 0;  // input slots [0, input_count) are interpolated
  FusedInterpolation interpolation[kMaxFusedInputs] = {};
  FusedTarget target[kMaxFusedTargets] = {};
  FusedBlend blend[kMaxFusedTargets] = {};
  // The early depth test (no stencil test, no depth bounds, one sample), or
  // kNone: the caller tests. Compare ops numbered as VkCompareOp.
  FusedDepth depth_format = FusedDepth::kNone;
  uint8_t depth_compare = 0;
  uint8_t depth_write = 0;
  uint8_t reserved = 0;
};
// A 2x2 quad: pixel i is (x + (i & 1), y + (i >> 1)), covered where bit i is set.
struct FusedQuad {
  int32_t x, y;
  uint32_t coverage;
};
// One call: quads of one primitive. Edge functions E_i(p) = a_i px + b_i py + c_i
// in fixed point (8 sub-pixel bits) at pixel centres, every value at these
// quads' pixels below 2^53 in magnitude (exact in double); barycentrics
// l_i = E_i * inv_area2, perspective-weighted by inv_w; inputs per slot as
// v0 (bits) and the float differences d1 = v1 - v0, d2 = v2 - v0.
struct FusedFragmentArgs {
  const FusedQuad* quads = nullptr;
  uint32_t quad_count = 0;
  int32_t edge_a[3] = {}, edge_b[3] = {};
  int64_t edge_c[3] = {};
  float inv_area2 = 0, inv_w[3] = {};
  float z0 = 0, dz1 = 0, dz2 = 0, depth_min = 0, depth_max = 1;  // z = clamp(z0 + l1 dz1 + l2 dz2)
  const uint32_t* inputs = nullptr;  // [slot * 3 + k]
  // The shader's interface, the caller's memory: the SimdGroup tables of
  // input and output slots, and the rows of input slots [0, input_count)
  // (slot c at input_rows + c * kMaxSimdWidth), which the routine writes, as
  // it writes the colour outputs' rows and gl_FragDepth's (the caller fills
  // gl_Layer's, gl_PrimitiveID's and gl_ViewportIndex's).
  const uint32_t* const* input_slots = nullptr;
  uint32_t* const* output_slots = nullptr;
  uint32_t* input_rows = nullptr;
  uint32_t front_facing = 0, view_index = 0;
  // Tile buffers: the texel of pixel (x, y) is at color[a] + (y - origin_y) * pitch[a] + (x - origin_x) * 4.
  uint8_t* color[kMaxFusedTargets] = {};
  uint32_t color_pitch[kMaxFusedTargets] = {};
  int32_t origin_x = 0, origin_y = 0;
  float blend_constants[4] = {};  // clamped to [0, 1]
  // With FusedFragmentState::depth_format: the tile's depth buffer (pixel
  // (x, y) at depth + (y - origin_y) * depth_pitch + (x - origin_x) * bytes)
  // and its 8x8 blocks' hierarchical bounds, which written quads widen as the
  // rasterizer's early test does (raster/fragment.cpp); quads the test
  // leaves without coverage are not shaded and counted in *depth_killed.
  uint8_t* depth = nullptr;
  uint32_t depth_pitch = 0;
  float* block_zmin = nullptr;
  float* block_zmax = nullptr;
  bool* block_dirty = nullptr;
  uint8_t* block_writes = nullptr;
  uint32_t blocks_per_row = 0;  // block of (x, y): ((y - origin_y) / 8) * blocks_per_row + (x - origin_x) / 8
  uint32_t* depth_killed = nullptr;
};
struct FusedFragment {
  // Return value: 0, or a mosaic::StatusCode (runtime limit) of the first SIMD group that failed.
  int (*run)(const FusedFragment* self, const Resources* res, const FusedFragmentArgs* args) = nullptr;
  // Whether the shader may read the input slots kSlotLayer, kSlotPrimitiveId
  // or kSlotViewportIndex (the caller's rows of the primitive's values).
  bool reads_primitive_slots = true;
};
// The routine for `state`, owned by the stage and valid as long as it is; or
// nullptr where the backend has none (the interpreter, a state it does not take).
using FusedFragmentFn = const FusedFragment* (*)(const CompiledStage* stage, const FusedFragmentState* state);
// Starts building that routine off the calling thread, when a draw's state is
// known and before its vertices are shaded; fused_fragment then waits for it.
using PrepareFusedFragmentFn = void (*)(const CompiledStage* stage, const FusedFragmentState* state);

// ---- Fused vertex routines ---------------------------------------------------
// A pipeline's vertex work for the vertices of one front-end task in one
// compiled routine, specialised on the vertex input state below: per SIMD
// group of vertex ids, the attributes fetched straight into the shader's
// input rows (32-bit word formats, RGBA8 / BGRA8 UNORM), then the vertex
// shader. Bit-identical to the front end's fetch (raster/vertex_fetch.cpp)
// and shader call, which stay the reference and take every other state.
constexpr uint32_t kMaxFusedVertexBindings = 32;
enum class FusedFetch : uint8_t { kWords, kRGBA8Unorm, kBGRA8Unorm };
struct FusedAttribute {
  uint32_t slot = 0;     // first input slot (location * 4); 4 slots are written
  uint32_t binding = 0;  // < kMaxFusedVertexBindings
  uint32_t offset = 0, stride = 0;  // the attribute's byte offset, its binding's stride
  FusedFetch fetch = FusedFetch::kWords;
  uint8_t words = 0;  // kWords: the format's 32-bit components R, G, B, A (1..4)
  uint8_t pad[2] = {};
  // Each slot's word when the element is out of range (zero_texel), and of
  // the components the format lacks.
  uint32_t fill[4] = {};
};
// Compared as bytes: no padding.
struct FusedVertexState {
  uint32_t simd_width = 8;
  uint32_t attribute_count = 0;  // per-vertex attributes, in the fetch's order
  FusedAttribute attributes[kMaxLocations] = {};
};
// One call: group_count SIMD groups of W vertices. Vertex i of the task has
// gl_VertexIndex vertex_ids[i], which is also its element index in every
// binding; lanes past vertex_count are not live.
struct FusedVertexArgs {
  const uint32_t* vertex_ids = nullptr;  // group_count * W of them
  uint32_t vertex_count = 0, group_count = 0;
  const uint8_t* buffers[kMaxFusedVertexBindings] = {};
  uint64_t buffer_sizes[kMaxFusedVertexBindings] = {};  // reads past it (or a null buffer) get the fill words
  uint32_t instance_index = 0, base_vertex = 0, base_instance = 0, draw_index = 0, view_index = 0;
  // The shader's interface, the caller's memory: the SimdGroup tables of
  // input and output slots; input slot s of an attribute is the row
  // input_rows + s * kMaxSimdWidth, which the routine writes per group.
  // Output slot output_list[j] of group g is output_base[j] + g * W: the
  // routine points the table there before each group.
  const uint32_t* const* input_slots = nullptr;
  uint32_t* input_rows = nullptr;
  uint32_t** output_slots = nullptr;
  const uint32_t* output_list = nullptr;
  uint32_t* const* output_base = nullptr;
  uint32_t output_count = 0;
};
struct FusedVertex {
  // Return value: 0, or a mosaic::StatusCode (runtime limit) of the first SIMD group that failed.
  int (*run)(const FusedVertex* self, const Resources* res, const FusedVertexArgs* args) = nullptr;
};
// The routine for `state`, owned by the stage and valid as long as it is; or
// nullptr where the backend has none (the interpreter, a state it does not take).
using FusedVertexFn = const FusedVertex* (*)(const CompiledStage* stage, const FusedVertexState* state);

struct StageEntry {
  const CompiledStage* stage = nullptr;
  uint32_t simd_width = 8;
  ComputeWorkgroupFn run_workgroup = nullptr;  // compute
  SimdGroupFn run_simd_group = nullptr;        // vertex/geometry/fragment
  FusedFragmentFn fused_fragment = nullptr;    // fragment
  FusedVertexFn fused_vertex = nullptr;        // vertex
  PrepareFusedFragmentFn prepare_fused_fragment = nullptr;  // fragment (optional)
};

// ---- Reflection ------------------------------------------------------------------

enum class DescriptorKind : uint32_t {
  kUniformBuffer, kStorageBuffer, kSampledImage, kStorageImage, kSampler, kCombinedImageSampler,
  kUniformTexelBuffer, kStorageTexelBuffer
};

struct DescriptorUse {
  uint32_t set = 0;
  uint32_t binding = 0;
  uint32_t array_size = 1;  // 0: runtime-sized array
  DescriptorKind kind = DescriptorKind::kStorageBuffer;
  bool written = false;  // the stage stores or performs atomics through it
};

}  // namespace mosaic::abi
