#pragma once
//! \file attribute.h
//! \brief Typed per-element arrays that a Mesh keeps in step with its elements.

#include <rectatlas/mesh/handle.h>

#include <Eigen/Core>

#include <cstddef>
#include <memory>
#include <span>
#include <type_traits>
#include <utility>
#include <vector>

namespace rectatlas {

namespace detail {

template <class T>
struct IsInterpolable : std::is_floating_point<T> {};
template <class S, int R, int C, int O, int MR, int MC>
struct IsInterpolable<Eigen::Matrix<S, R, C, O, MR, MC>> : std::is_floating_point<S> {};

//! What the mesh needs of an attribute when it adds elements.
class AttributeStorageBase {
 public:
  AttributeStorageBase() = default;
  AttributeStorageBase(const AttributeStorageBase&) = delete;
  AttributeStorageBase& operator=(const AttributeStorageBase&) = delete;
  virtual ~AttributeStorageBase() = default;
  //! Grows to n elements, new ones set to the default value.
  virtual void resize(std::size_t n) = 0;
  //! value[dst] = Σ weights[i] value[sources[i]] for floating-point values; for other types, the
  //! value of the source with the largest weight (the first on ties).
  virtual void interpolate(Index dst, std::span<const Index> sources,
                           std::span<const double> weights) = 0;
};

template <class T>
class AttributeStorage final : public AttributeStorageBase {
 public:
  AttributeStorage(std::size_t n, T default_value)
      : data(n, default_value), default_value(std::move(default_value)) {}
  void resize(std::size_t n) override { data.resize(n, default_value); }
  void interpolate(Index dst, std::span<const Index> sources,
                   std::span<const double> weights) override {
    if constexpr (IsInterpolable<T>::value) {
      T sum = data[sources[0]] * weights[0];
      for (std::size_t i = 1; i < sources.size(); ++i) sum += data[sources[i]] * weights[i];
      data[dst] = sum;
    } else {
      std::size_t best = 0;
      for (std::size_t i = 1; i < sources.size(); ++i)
        if (weights[i] > weights[best]) best = i;
      data[dst] = data[sources[best]];
    }
  }

  std::vector<T> data;
  T default_value;
};

}  // namespace detail

//! A value of type T per element of kind H. Copies share the same array. Obtain one from
//! Mesh::add_*_attribute(); a default-constructed Attribute is empty.
template <class H, class T>
class Attribute {
 public:
  Attribute() = default;
  explicit Attribute(std::shared_ptr<detail::AttributeStorage<T>> storage)
      : storage_(std::move(storage)) {}

  T& operator[](H h) { return storage_->data[h.idx()]; }
  const T& operator[](H h) const { return storage_->data[h.idx()]; }
  std::size_t size() const { return storage_ ? storage_->data.size() : 0; }
  bool empty() const { return !storage_; }
  //! The underlying array, indexed by handle index.
  std::vector<T>& values() { return storage_->data; }
  const std::vector<T>& values() const { return storage_->data; }

 private:
  std::shared_ptr<detail::AttributeStorage<T>> storage_;
};

template <class T>
using VertexAttribute = Attribute<Vertex, T>;
template <class T>
using HalfedgeAttribute = Attribute<Halfedge, T>;
template <class T>
using EdgeAttribute = Attribute<Edge, T>;
template <class T>
using FaceAttribute = Attribute<Face, T>;

}  // namespace rectatlas
