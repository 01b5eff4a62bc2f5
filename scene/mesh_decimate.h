// Quadric edge-collapse decimation (Garland & Heckbert, "Surface Simplification Using Quadric
// Error Metrics", SIGGRAPH 1997) that keeps a closed manifold closed, manifold and unfolded.
#pragma once

#include "scene/mesh_types.h"

namespace ph::scene {

struct DecimateOptions {
  int target_triangles = 40000;
  // A collapse may not leave a triangle below this quality (4√3·area / Σ edge², 1 equilateral)
  // unless the worst triangle around the edge was already worse before it.
  double min_quality = 0.15;
  // Nor turn a triangle's normal by more than acos of this.
  double min_normal_cos = 0.5;
  // Tie-breaker favouring short edges on flat parts (relative to the quadric error, m²).
  double length_weight = 1e-5;
};

// Collapses the cheapest edges of a closed, consistently oriented manifold until it has at most
// target_triangles triangles (or no allowed collapse is left), then drops unused vertices.
void Decimate(IndexedMesh* mesh, const DecimateOptions& options);

}  // namespace ph::scene
