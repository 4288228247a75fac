// Command pools and command buffers. vkCmd* calls append compact commands to the
// command buffer's arena (DESIGN §2, recording); nothing runs until the queue
// worker executes the buffer.
#pragma once
#include <cstring>
#include <memory>
#include <type_traits>
#include <utility>
#include <vector>

#include "icd/arena.h"
#include "icd/device.h"
#include "raster/draw.h"

namespace mosaic {

struct CommandBuffer;

struct Buffer;
struct ResolvedResources;
struct DescriptorSet;
struct Framebuffer;
struct ImageView;
struct Pipeline;
struct QueryPool;
struct RenderPass;

// Descriptor sets and dynamic offsets bound at one bind point.
struct BoundDescriptors {
  static constexpr uint32_t kMaxSets = 8, kMaxDynamic = 32;
  const DescriptorSet* sets[kMaxSets] = {};
  uint32_t dynamic_offsets[kMaxSets][kMaxDynamic] = {};
};

struct BoundBuffer {
  const Buffer* buffer = nullptr;
  VkDeviceSize offset = 0, size = 0;  // size: VK_WHOLE_SIZE resolved
};

// Views of a multiview subpass (maxMultiviewViewCount); view mask bits past it
// are not drawn.
inline constexpr uint32_t kMaxViews = 8;

// The render pass instance being executed: which attachments, which subpass.
struct PassInstance {
  const RenderPass* pass = nullptr;  // null outside a pass
  uint32_t subpass = 0;
  const ImageView* views[16] = {};   // per attachment: framebuffer or imageless begin info
  uint32_t attachment_count = 0;
  VkRect2D area = {};
  VkClearValue clears[16] = {};
  uint32_t layers = 1;
  uint32_t view_mask = 0;  // of the current subpass (or VkRenderingInfo); 0: no multiview
  bool dynamic_rendering = false;
};

struct ActiveQuery {
  QueryPool* pool = nullptr;  // null: none
  uint32_t query = 0;
  bool operator==(const ActiveQuery& o) const { return pool == o.pool && query == o.query; }
};

// Queries while command buffers execute (icd/cmd_query.cpp): the active
// occlusion and statistics queries, and for the current Renderer pass which
// queries each query slot's counters go to; what waits for the pass's flush.
struct QueryState {
  ActiveQuery occlusion, statistics;
  struct Slot {
    ActiveQuery occlusion, statistics;
  };
  std::vector<Slot> slots;
  std::vector<ActiveQuery> ended;       // ended inside the pass: available once it flushed
  std::vector<ActiveQuery> timestamps;  // written inside the pass: when it flushed
};

// State the queue worker carries while it executes command buffers.
struct ExecContext {
  Queue* queue;
  Device* device;
  const Pipeline* compute_pipeline = nullptr;
  BoundDescriptors compute_descriptors;
  uint8_t push_constants[256] = {};

  const Pipeline* graphics_pipeline = nullptr;
  BoundDescriptors graphics_descriptors;
  raster::DrawState draw_state;  // the bound pipeline's state with dynamic state applied
  BoundBuffer vertex_buffers[raster::kMaxVertexBindings];
  BoundBuffer index_buffer;
  VkIndexType index_type = VK_INDEX_TYPE_UINT32;
  PassInstance pass;
  // The Renderer passes of the current subpass: one, or under multiview one
  // per view, each drawing into the view's layer (so a draw runs once per view).
  // The renderers read the targets until end(); renderers are made on first use.
  raster::RenderTarget targets[kMaxViews];
  uint32_t view_index[kMaxViews] = {};
  uint32_t view_count = 0;  // Renderer passes begun; 0 outside a pass
  raster::Renderer* renderers[kMaxViews] = {};
  // Descriptors of the draws of the current subpass: fragment shading reads them
  // when the subpass is flushed, so they live until then.
  std::vector<std::unique_ptr<ResolvedResources>> draw_resources;
  raster::RenderStats* stats = nullptr;  // the submission's counters (MOSAIC_STATS)
  QueryState queries;
  bool discarding = false;  // inside conditional rendering whose predicate discards
  ~ExecContext();
};

// Begins the Renderer passes of a subpass: `target` (layer 0) as is when
// `view_mask` is 0, else one pass per view, at layer = view index. Views past
// kMaxViews or past an attachment's layers are not drawn (invalid usage).
void begin_render_pass(ExecContext& ctx, const raster::RenderTarget& target, uint32_t view_mask);

// A recorded command: a node in the buffer's list with the function that runs it.
struct Cmd {
  void (*execute)(const Cmd*, ExecContext&);
  Cmd* next;
};

struct CommandPool : Object {
  CommandPool() : Object(VK_OBJECT_TYPE_COMMAND_POOL) {}
  Device* device = nullptr;
  VkCommandPoolCreateFlags flags = 0;
  std::vector<CommandBuffer*> buffers;  // allocated from this pool, for reset and destroy
};

struct CommandBuffer : DispatchableObject {
  CommandBuffer() : DispatchableObject(VK_OBJECT_TYPE_COMMAND_BUFFER) {}
  enum class State { Initial, Recording, Executable, Invalid };
  Device* device = nullptr;
  CommandPool* pool = nullptr;
  VkCommandBufferLevel level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  VkCommandBufferUsageFlags usage = 0;
  State state = State::Initial;
  VkResult record_result = VK_SUCCESS;  // first failure while recording, reported by vkEndCommandBuffer
  Arena arena;
  Cmd* first = nullptr;
  Cmd* last = nullptr;
  // VK_KHR_push_descriptor: the last set pushed per bind point (0 graphics,
  // 1 compute), in the arena; the next push starts from a copy of it, since
  // pushes update incrementally.
  DescriptorSet* pushed[2] = {};

  void clear();  // back to the initial state, keeping one arena chunk

  // Copies n items into the arena; nullptr (and record_result set) when out of memory.
  template <class T>
  T* copy_array(const T* src, uint32_t n) {
    static_assert(std::is_trivially_copyable_v<T>);
    if (n == 0) return nullptr;
    void* mem = arena.alloc(sizeof(T) * n, alignof(T));
    if (!mem) {
      record_result = VK_ERROR_OUT_OF_HOST_MEMORY;
      return nullptr;
    }
    std::memcpy(mem, src, sizeof(T) * n);
    return static_cast<T*>(mem);
  }
};

// Appends a command of type T (a Cmd with a `void run(ExecContext&) const`).
// Returns nullptr when out of memory; recording then fails at vkEndCommandBuffer.
template <class T, class... Args>
T* record(CommandBuffer* cb, Args&&... args) {
  static_assert(std::is_trivially_destructible_v<T>, "commands are freed with the arena");
  void* mem = cb->arena.alloc(sizeof(T), alignof(T));
  if (!mem) {
    cb->record_result = VK_ERROR_OUT_OF_HOST_MEMORY;
    return nullptr;
  }
  T* c = new (mem) T(std::forward<Args>(args)...);
  c->execute = [](const Cmd* self, ExecContext& ctx) { static_cast<const T*>(self)->run(ctx); };
  c->next = nullptr;
  if (cb->last)
    cb->last->next = c;
  else
    cb->first = c;
  cb->last = c;
  return c;
}

inline CommandBuffer* cmd_buffer(VkCommandBuffer h) { return from_handle<CommandBuffer>(h); }

// Ends the current Renderer passes and adds their counters to the submission's.
void end_render_pass(ExecContext& ctx);
// Queries used inside the current subpass take one query per view (at least one).
uint32_t pass_query_count(const ExecContext& ctx);

// icd/cmd_query.cpp: the query slot a draw counts into now (raster::kNoQuerySlot
// when no occlusion or statistics query is active); after a pass's flush, its
// counters into the queries, and what ended inside it made available.
uint32_t draw_query_slot(ExecContext& ctx);
void finish_pass_queries(ExecContext& ctx);
void count_compute_invocations(ExecContext& ctx, uint64_t invocations);

// Run by the queue worker.
void execute_command_buffer(Queue* q, CommandBuffer* cb, raster::RenderStats* stats);
void execute_commands(const CommandBuffer* cb, ExecContext& ctx);
// Called at submission (one-time-submit buffers become invalid once submitted).
void command_buffer_submitted(CommandBuffer* cb);

}  // namespace mosaic
