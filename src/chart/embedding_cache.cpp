#include "chart/embedding_cache.h"

namespace rectatlas::chart::detail {
namespace {

// FNV-1a over the bytes of the values: equal keys hash equally, which is all the cache needs.
struct Hasher {
  std::uint64_t h = 1469598103934665603ULL;
  template <class T>
  void add(const T* data, std::size_t count) {
    const auto* bytes = reinterpret_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < count * sizeof(T); ++i) {
      h ^= bytes[i];
      h *= 1099511628211ULL;
    }
  }
};

}  // namespace

bool DiskKey::operator==(const DiskKey& o) const {
  return points == o.points && tris == o.tris && boundary == o.boundary &&
         boundary_uv == o.boundary_uv;
}

std::uint64_t hash_of(const DiskKey& key) {
  Hasher hasher;
  for (const Eigen::Vector3d& p : key.points) hasher.add(p.data(), 3);
  hasher.add(key.tris.data(), key.tris.size());
  hasher.add(key.boundary.data(), key.boundary.size());
  for (const Eigen::Vector2d& q : key.boundary_uv) hasher.add(q.data(), 2);
  return hasher.h;
}

const EmbeddingCache::Solved* EmbeddingCache::find(const DiskKey& key, std::uint64_t hash) const {
  const auto [begin, end] = previous_.equal_range(hash);
  for (auto it = begin; it != end; ++it)
    if (it->second.key == key) return &it->second.solved;
  return nullptr;
}

void EmbeddingCache::keep(DiskKey key, std::uint64_t hash, Solved solved) {
  current_.emplace(hash, Entry{std::move(key), std::move(solved)});
}

void EmbeddingCache::next_round() {
  previous_ = std::move(current_);
  current_.clear();
}

}  // namespace rectatlas::chart::detail
