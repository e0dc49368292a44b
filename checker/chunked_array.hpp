#pragma once
/// An append-only array in blocks: past its first block, growing never copies, and never
/// holds more than one partly used block, so its memory is close to its size. The first
/// block doubles from a few KiB up to the block size (copying at most one block's worth in
/// all): the stores make many small arrays (one per table, and one store per check in a
/// sweep), and a whole block each would be allocated afresh, and faulted in, every time.

#include <algorithm>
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
    if (size_ == capacity_) grow();
    blocks_.back()[size_ & (block_size - 1)] = value;
    ++size_;
  }
  [[nodiscard]] const T& operator[](std::size_t i) const {
    assert(i < size_);
    return blocks_[i >> BlockBits][i & (block_size - 1)];
  }
  [[nodiscard]] std::size_t size() const { return size_; }
  [[nodiscard]] std::size_t memory_bytes() const {
    return capacity_ * sizeof(T) + blocks_.capacity() * sizeof(void*);
  }

 private:
  static constexpr std::size_t first_block = std::min<std::size_t>(block_size, 512);

  void grow() {
    if (capacity_ >= block_size) {
      blocks_.push_back(std::make_unique_for_overwrite<T[]>(block_size));
      capacity_ += block_size;
      return;
    }
    const std::size_t capacity = capacity_ == 0 ? first_block : 2 * capacity_;
    auto block = std::make_unique_for_overwrite<T[]>(capacity);
    if (!blocks_.empty()) std::copy_n(blocks_[0].get(), size_, block.get());
    blocks_.clear();
    blocks_.push_back(std::move(block));
    capacity_ = capacity;
  }

  std::vector<std::unique_ptr<T[]>> blocks_;
  std::size_t size_ = 0;
  std::size_t capacity_ = 0;  ///< Values the blocks hold.
};

}  // namespace sortcheck::checker
