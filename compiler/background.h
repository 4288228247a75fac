// Compiles off the calling thread: a few worker threads (started at the first
// use, at most 4) that run queued work in order. Used to start a fragment
// stage's machine code and its fused routine when a draw's state is known,
// so that they compile while the vertex stage compiles and runs.
// Work that is queued when the library is unloaded or the process exits is
// still run before the workers are joined (its owners may be waiting for it).
#pragma once
#include <functional>

namespace mosaic {

void run_in_background(std::function<void()> work);

// Work done ahead of need (a pipeline's machine code, compiled from
// vkCreate*Pipelines until its first draw): one thread, in order, that does
// not preempt the thread that queued it, so that the application's thread and
// the work needed now (run_in_background, the renderer) keep their cores.
void run_ahead(std::function<void()> work);

}  // namespace mosaic
