// Compiles off the calling thread: a few worker threads (started at the first
// use, at most 4) that run queued work in order. Used to start a fragment
// stage's machine code and its fused routine when a draw's state is known,
// so that they compile while the vertex stage compiles and runs. The workers
// run under SCHED_BATCH: waking one never preempts the thread that queued
// the work.
// Work that is queued when the library is unloaded or the process exits is
// still run before the workers are joined (its owners may be waiting for it).
#pragma once
#include <functional>
#include <span>

namespace mosaic {

void run_in_background(std::function<void()> work);

// Starts a worker of each kind if none is there (vkCreateShaderModule: a
// pipeline's stages soon compile, run_together and run_ahead), so that the
// first work finds one waiting rather than waiting for a thread to start.
void start_background();

// Work done ahead of need (a pipeline's machine code, compiled from
// vkCreate*Pipelines until its first draw): one thread, in order, that does
// leaves the other cores to the application's threads and to the work needed
// now (run_in_background, the renderer).
void run_ahead(std::function<void()> work);

// Runs each of `work` once and returns when all are done: the first on this
// thread, the others offered to the background workers at once; what no worker
// has started when this thread is free it runs itself, so that it never waits
// behind a busy worker's queue (vkCreateGraphicsPipelines: its stages at once).
void run_together(std::span<const std::function<void()>> work);

}  // namespace mosaic
