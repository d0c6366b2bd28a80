// What engine/gpu's compute passes (sim_pass.h, draw_list.h) build alike: a pipeline whose one
// descriptor set holds storage buffers only (binding b is the set's buffer b) with a push
// constant range, a pool of such sets, and a set pointed at its buffers.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "engine/gpu/context.h"

namespace frond::gpu {

// The set layout of `bindings` storage buffers, the pipeline layout with `pushBytes` of push
// constants, and the pipeline of the SPIR-V `code` (`bytes` long, entry point main).
void createStorageComputePipeline(const Context& ctx, const uint32_t* code, size_t bytes, uint32_t bindings,
                                  uint32_t pushBytes, VkDescriptorSetLayout& setLayout, VkPipelineLayout& layout,
                                  VkPipeline& pipeline);
// Destroys what it made (null handles are skipped) and nulls them.
void destroyStorageComputePipeline(const Context& ctx, VkDescriptorSetLayout& setLayout, VkPipelineLayout& layout,
                                   VkPipeline& pipeline);

// A pool for `sets` sets of `bindings` storage buffers each.
VkDescriptorPool createStoragePool(const Context& ctx, uint32_t sets, uint32_t bindings);

// A set of `layout` from `pool` whose binding b is the whole of buffers[b].
VkDescriptorSet allocateStorageSet(const Context& ctx, VkDescriptorPool pool, VkDescriptorSetLayout layout,
                                   std::span<const VkBuffer> buffers);

}  // namespace frond::gpu
