#pragma once
//! \file handle.h
//! \brief Typed element handles (an index per element kind) and ranges over them.

#include <compare>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>

namespace rectatlas {

using Index = std::uint32_t;
inline constexpr Index kInvalidIndex = std::numeric_limits<Index>::max();

//! An element index that cannot be confused with another kind's. Default-constructed: invalid.
template <class Tag>
class Handle {
 public:
  constexpr Handle() = default;
  constexpr explicit Handle(Index idx) : idx_(idx) {}
  constexpr Index idx() const { return idx_; }
  constexpr bool is_valid() const { return idx_ != kInvalidIndex; }
  // clang-tidy 14 takes the 0 that a defaulted <=> is compared with for a null pointer.
  // NOLINTNEXTLINE(modernize-use-nullptr)
  constexpr auto operator<=>(const Handle&) const = default;

 private:
  Index idx_ = kInvalidIndex;
};

struct VertexTag {};
struct HalfedgeTag {};
struct EdgeTag {};
struct FaceTag {};
using Vertex = Handle<VertexTag>;
using Halfedge = Handle<HalfedgeTag>;
using Edge = Handle<EdgeTag>;
using Face = Handle<FaceTag>;

//! The handles 0 .. n-1 of one kind, for range-for.
template <class H>
class HandleRange {
 public:
  class Iterator {
   public:
    using value_type = H;
    using difference_type = std::ptrdiff_t;
    constexpr Iterator() = default;
    constexpr explicit Iterator(Index i) : i_(i) {}
    constexpr H operator*() const { return H(i_); }
    constexpr Iterator& operator++() {
      ++i_;
      return *this;
    }
    constexpr Iterator operator++(int) {
      Iterator old = *this;
      ++i_;
      return old;
    }
    constexpr bool operator==(const Iterator&) const = default;

   private:
    Index i_ = 0;
  };
  constexpr explicit HandleRange(std::size_t n) : n_(static_cast<Index>(n)) {}
  constexpr Iterator begin() const { return Iterator(0); }
  constexpr Iterator end() const { return Iterator(n_); }
  constexpr std::size_t size() const { return n_; }

 private:
  Index n_;
};

}  // namespace rectatlas

template <class Tag>
struct std::hash<rectatlas::Handle<Tag>> {
  std::size_t operator()(rectatlas::Handle<Tag> h) const noexcept {
    return std::hash<rectatlas::Index>()(h.idx());
  }
};
