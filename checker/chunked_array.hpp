#pragma once
/// An append-only array in fixed-size blocks: growing never copies, and never holds more
/// than one partly used block, so its memory is close to its size.

#include <cassert>
#include <cstddef>
#include <memory>
#include <vector>

namespace sortcheck::checker {

template <class T, std::size_t BlockBits = 16>
class ChunkedArray {
 public:
  static constexpr std::size_t block_size = std::size_t{1} << BlockBits;

  void push_back(const T& value) {
    if (size_ % block_size == 0) blocks_.push_back(std::make_unique_for_overwrite<T[]>(block_size));
    blocks_.back()[size_ % block_size] = value;
    ++size_;
  }
  [[nodiscard]] const T& operator[](std::size_t i) const {
    assert(i < size_);
    return blocks_[i >> BlockBits][i & (block_size - 1)];
  }
  [[nodiscard]] std::size_t size() const { return size_; }
  [[nodiscard]] std::size_t memory_bytes() const {
    return blocks_.size() * block_size * sizeof(T) + blocks_.capacity() * sizeof(void*);
  }

 private:
  std::vector<std::unique_ptr<T[]>> blocks_;
  std::size_t size_ = 0;
};

}  // namespace sortcheck::checker
