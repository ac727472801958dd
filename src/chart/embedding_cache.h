#pragma once
// Solved chart embeddings kept from one round of parameterize() to the next. The split rounds
// change only the charts next to a split, yet each redid every chart's solves; a chart's solve
// is a deterministic function of its disk (positions, triangles, boundary and its texel
// positions), so a disk seen before gets the very UVs a new solve would give.

#include <rectatlas/chart/embed.h>

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace rectatlas::chart::detail {

//! Everything a chart's solve reads: its disk's vertex positions, triangles, boundary vertices
//! and their texel positions.
struct DiskKey {
  std::vector<Eigen::Vector3d> points;
  std::vector<std::array<Index, 3>> tris;
  std::vector<Vertex> boundary;
  std::vector<Eigen::Vector2d> boundary_uv;
  bool operator==(const DiskKey& o) const;
};

std::uint64_t hash_of(const DiskKey& key);

class EmbeddingCache {
 public:
  struct Solved {
    std::vector<Eigen::Vector2d> uv;  //!< per disk vertex
    std::size_t relaxation_steps_kept = 0;
  };
  //! The solve of an identical disk from the previous round, or null.
  const Solved* find(const DiskKey& key, std::uint64_t hash) const;
  //! Records a solve for the next round.
  void keep(DiskKey key, std::uint64_t hash, Solved solved);
  //! Ends a round: what was kept in it is what the next round can find.
  void next_round();
  std::size_t hits = 0;  //!< charts that reused a solve, over all rounds

 private:
  struct Entry {
    DiskKey key;
    Solved solved;
  };
  std::unordered_multimap<std::uint64_t, Entry> previous_, current_;
};

//! embed_charts() reusing, and filling, `cache` (null: no reuse).
RectangleEmbedding embed_charts_cached(Mesh& mesh, cluster::Clustering& clustering,
                                       const Borders& borders, const CornerResult& corners,
                                       const RectangleEmbeddingOptions& options,
                                       EmbeddingCache* cache);

}  // namespace rectatlas::chart::detail
