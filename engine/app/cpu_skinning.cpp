// The CPU skinning baseline over a whole field: engine/skin applies the matrices, engine/gpu
// only says where the vertices go.
#include "engine/app/player.h"

#include "engine/skin/skin.h"

namespace frond::app {

void skinOnCpu(const gpu::Renderer& r, gpu::CpuSkinTarget target,
               std::span<const SegmentMatrix> matrices, ThreadPool* pool) {
    auto work = [&](size_t first, size_t last) {
        for (size_t i = first; i < last; ++i) {
            const gpu::Instance& inst = r.geometry.instances[i];
            const gpu::MeshData& mesh = r.geometry.meshes[inst.mesh];
            const size_t n = mesh.positions.size();
            const uint32_t v = r.instanceVertex[i];
            skinVertices(mesh.positions, mesh.normals, mesh.tags, inst.segmentBase, matrices,
                         target.positions.subspan(v, n), target.normals.subspan(v, n));
        }
    };
    const size_t count = r.geometry.instances.size();
    if (pool) pool->parallelFor(count, work);
    else work(0, count);
}

}  // namespace frond::app
