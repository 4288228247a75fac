// Storage images and texel buffers: imageLoad / imageStore / image atomics on
// one texel, called through abi::ImageCallbacks once per SIMD group. A
// storage image descriptor points at the view's SampledImage (level[0] is the
// view's one mip level); a texel buffer descriptor points at a SampledImage of
// view type k1D with one level whose width is the buffer view's element count.
//
// Texels are converted by the one format table (decode_texel / encode_texel),
// always in the view's format: with a declared format the spec requires it to
// match the view's, and without one (shaderStorageImageRead/WriteWithoutFormat)
// the view's format is the one to use. Out-of-range coordinates read 0 and
// drop writes and atomics. Atomics are std::atomic_ref read-modify-writes on
// the 32-bit texel (R32_UINT / R32_SINT only), since workgroups run on several
// threads; within a SIMD group lanes apply in lane order. Multisampled images
// (shaderStorageImageMultisample) address one sample: abi::kImageSample with
// the index in op->lod; an index >= the image's samples is out of range.
#pragma once
#include "compiler/shader_abi.h"
#include "raster/format.h"

namespace mosaic::raster {

void storage_read(const abi::ImageDescriptor* d, const abi::ImageOperands* op);
void storage_write(const abi::ImageDescriptor* d, const abi::ImageOperands* op);
void storage_atomic(const abi::ImageDescriptor* d, const abi::ImageOperands* op);

// Formats whose texels image atomics operate on.
bool storage_atomic_format(FormatId id);

}  // namespace mosaic::raster
