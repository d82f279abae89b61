#pragma once
// The runs a sweep (or a shard of it) does, by index: first, first + step, ... as three numbers
// (a shard's runs, shard_indices: a sweep of 10^6 runs holds no list of them), or any list (the
// runs a resume has left to do, a batch of tune's or bound's).

#include <cstddef>
#include <initializer_list>
#include <utility>
#include <vector>

namespace racsim::sweep {

class RunList {
 public:
  RunList() = default;
  /// first, first + step, ..., `count` runs.
  RunList(std::size_t first, std::size_t step, std::size_t count) : first_(first), step_(step), count_(count) {}
  /// The runs of `list`, in its order (implicit: every list of run indices is a RunList).
  RunList(std::vector<std::size_t> list) : listed_(true), list_(std::move(list)) {}  // NOLINT(google-explicit-constructor)
  RunList(std::initializer_list<std::size_t> list) : listed_(true), list_(list) {}

  std::size_t size() const { return listed_ ? list_.size() : count_; }
  bool empty() const { return size() == 0; }
  /// The k-th run's index.
  std::size_t operator[](std::size_t k) const { return listed_ ? list_[k] : first_ + k * step_; }
  /// The runs in order (a range-for over a RunList as over a list).
  class const_iterator {
   public:
    using value_type = std::size_t;
    const_iterator(const RunList* l, std::size_t k) : l_(l), k_(k) {}
    std::size_t operator*() const { return (*l_)[k_]; }
    const_iterator& operator++() { return ++k_, *this; }
    bool operator!=(const const_iterator& o) const { return k_ != o.k_; }
    bool operator==(const const_iterator& o) const { return k_ == o.k_; }

   private:
    const RunList* l_;
    std::size_t k_;
  };
  const_iterator begin() const { return {this, 0}; }
  const_iterator end() const { return {this, size()}; }
  std::vector<std::size_t> to_vector() const {
    if (listed_) return list_;
    std::vector<std::size_t> v(count_);
    for (std::size_t k = 0; k < count_; ++k) v[k] = first_ + k * step_;
    return v;
  }

 private:
  bool listed_ = false;
  std::size_t first_ = 0, step_ = 1, count_ = 0;
  std::vector<std::size_t> list_;
};

}  // namespace racsim::sweep
