// What the geometry keeps between calls, and letting go of it.
#pragma once

namespace weave::geom {

/// Lets go of what the geometry keeps for the next call on the same mesh (the topologies of the
/// last meshes, detail::shared_topology): for a process that is done with its passes and about to
/// exit, so that the memory can be handed back. Results already returned stay valid. Thread-safe.
void release_caches();

}  // namespace weave::geom
