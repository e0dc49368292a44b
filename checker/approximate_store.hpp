#pragma once
/// Visited sets that may take a new state for one seen before, and so miss part of the
/// state space: hash compaction (Wolper & Leroy 1993) and bitstate hashing (Holzmann's
/// supertrace). Each says how much it may have missed. They keep no state and no parent:
/// the approximate search (checker/approximate_explorer.hpp) holds its path on its stack.

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <new>
#include <vector>

#include "checker/hash.hpp"
#include "checker/process_memory.hpp"

namespace sortcheck::checker {

/// `words` zeroed 64-bit words from calloc: large ones come as untouched zero pages, so
/// the resident set grows with the bits set, not with the array's size.
class ZeroedWords {
 public:
  explicit ZeroedWords(std::size_t words)
      : words_(static_cast<std::uint64_t*>(std::calloc(words, sizeof(std::uint64_t)))),
        size_(words) {
    if (words_ == nullptr) throw std::bad_alloc();
  }
  [[nodiscard]] std::uint64_t& operator[](std::size_t i) { return words_.get()[i]; }
  [[nodiscard]] std::uint64_t operator[](std::size_t i) const { return words_.get()[i]; }
  [[nodiscard]] std::size_t size() const { return size_; }

 private:
  struct Free {
    void operator()(std::uint64_t* p) const { std::free(p); }
  };
  std::unique_ptr<std::uint64_t[], Free> words_;
  std::size_t size_;
};

/// Hash compaction: a set of 64-bit hashes of the encodings, open addressing with linear
/// probing, grown at 3/4 full. Two states are confused only when their hashes are equal.
class HashCompactionSet {
 public:
  /// `memory_limit` (bytes of the process's resident set, 0 for none): the table does not
  /// grow past it (a GrowthBudget asks), it says full() instead.
  explicit HashCompactionSet(std::uint64_t memory_limit = 0)
      : slots_(std::size_t{1} << 16, 0), budget_(memory_limit) {}

  /// Adds `hash`; true if it was not there (the state is taken for new). Once full(), adds
  /// nothing and returns false.
  bool insert(std::uint64_t hash) {
    if (hash == 0) hash = 1;  // 0 marks an empty slot.
    if (4 * (size_ + 1) > 3 * slots_.size() && !grow()) return false;
    if (!place(slots_, hash)) return false;
    ++size_;
    return true;
  }
  /// Growing the table would pass the memory limit: the search must stop.
  [[nodiscard]] bool full() const { return budget_.refused(); }
  [[nodiscard]] std::uint64_t size() const { return size_; }
  [[nodiscard]] std::size_t memory_bytes() const { return slots_.size() * sizeof(std::uint64_t); }
  /// The expected number of states missed, an upper bound: the i-th new state is taken for
  /// one seen before with probability at most i / 2^64, so at most n(n-1) / 2^65 in all.
  [[nodiscard]] double expected_omitted() const {
    const auto n = static_cast<double>(size_);
    return n * (n - 1) / std::ldexp(1.0, 65);
  }

 private:
  /// Puts `hash` into `slots`; false if it is there already.
  static bool place(std::vector<std::uint64_t>& slots, std::uint64_t hash) {
    const std::size_t mask = slots.size() - 1;
    for (std::size_t i = mix64(hash) & mask;; i = (i + 1) & mask) {
      if (slots[i] == hash) return false;
      if (slots[i] == 0) {
        slots[i] = hash;
        return true;
      }
    }
  }
  /// Doubles the table, unless the old and the new one together would pass the limit.
  bool grow() {
    if (!budget_.allows(2 * memory_bytes())) return false;
    std::vector<std::uint64_t> bigger(slots_.size() * 2, 0);
    for (const std::uint64_t h : slots_)
      if (h != 0) place(bigger, h);
    slots_ = std::move(bigger);
    return true;
  }

  std::vector<std::uint64_t> slots_;
  std::uint64_t size_ = 0;
  GrowthBudget budget_;
};

/// Bitstate hashing: 2^log2_bits bits; a state sets `hash_count` of them, chosen from two
/// seeded hashes of its encoding (Kirsch & Mitzenmacher's double hashing), and is taken
/// for seen when all of them are set already.
class BitstateSet {
 public:
  static constexpr unsigned hash_count = 3;  // SPIN's default (-k3).

  BitstateSet(unsigned log2_bits, std::uint64_t seed)
      : log2_bits_(log2_bits),
        seed_(mix64(seed ^ 0x5bd1e9955bd1e995ULL)),
        words_((std::size_t{1} << log2_bits) / 64 + 1) {}

  bool insert(std::uint64_t hash) {
    const std::uint64_t mask = (std::uint64_t{1} << log2_bits_) - 1;
    const std::uint64_t h1 = mix64(hash ^ seed_), h2 = mix64(h1 + seed_) | 1;
    const double fill_before = fill();
    bool fresh = false;
    for (unsigned i = 0; i < hash_count; ++i) {
      const std::uint64_t bit = (h1 + i * h2) & mask;
      std::uint64_t& word = words_[bit / 64];
      const std::uint64_t one = std::uint64_t{1} << (bit % 64);
      if ((word & one) == 0) {
        word |= one;
        ++set_;
        fresh = true;
      }
    }
    if (fresh) {
      // Before it was added, a new state was taken for seen with probability p = fill^k;
      // each one added stands for 1 / (1 - p) tried, p / (1 - p) of them missed.
      const double p = std::pow(fill_before, hash_count);
      ++size_;
      expected_omitted_ += p < 1 ? p / (1 - p) : 1;
    }
    return fresh;
  }
  [[nodiscard]] std::uint64_t size() const { return size_; }
  [[nodiscard]] std::size_t memory_bytes() const { return words_.size() * sizeof(std::uint64_t); }
  /// The fraction of bits set.
  [[nodiscard]] double fill() const {
    return static_cast<double>(set_) / std::ldexp(1.0, static_cast<int>(log2_bits_));
  }
  /// An estimate, from the fill at each insertion, of the new states taken for seen.
  [[nodiscard]] double expected_omitted() const { return expected_omitted_; }

 private:
  unsigned log2_bits_;
  std::uint64_t seed_;
  ZeroedWords words_;
  std::uint64_t set_ = 0, size_ = 0;
  double expected_omitted_ = 0;
};

/// The states a swarm's workers covered together: one bit per state (one hash), shared,
/// set atomically. Distinct states are estimated from the fill, n = -m ln(1 - X/m), with X
/// counted as bits flip from 0 to 1: no scan of the array after the search.
class CoverageBits {
 public:
  explicit CoverageBits(unsigned log2_bits)
      : log2_bits_(log2_bits), words_((std::size_t{1} << log2_bits) / 64 + 1) {}

  void add(std::uint64_t hash) {
    const std::uint64_t bit =
        mix64(hash ^ 0x2545f4914f6cdd1dULL) & ((std::uint64_t{1} << log2_bits_) - 1);
    const std::uint64_t one = std::uint64_t{1} << (bit % 64);
    std::atomic_ref<std::uint64_t> word(words_[bit / 64]);
    // Only the add that flips the bit counts it: X is exact, however the adds interleave.
    if ((word.load(std::memory_order_relaxed) & one) == 0 &&
        (word.fetch_or(one, std::memory_order_relaxed) & one) == 0)
      set_.fetch_add(1, std::memory_order_relaxed);
  }
  /// The bits set (X).
  [[nodiscard]] std::uint64_t bits_set() const { return set_.load(std::memory_order_relaxed); }
  /// The bits set, counted by a scan of the whole array (after the workers are joined): what
  /// bits_set() counts as it goes, for tests.
  [[nodiscard]] std::uint64_t scanned_bits_set() const {
    std::uint64_t set = 0;
    for (std::size_t i = 0; i < words_.size(); ++i)
      set += static_cast<std::uint64_t>(std::popcount(words_[i]));
    return set;
  }
  [[nodiscard]] double estimated_states() const {
    const double m = std::ldexp(1.0, static_cast<int>(log2_bits_));
    const double x = std::min(static_cast<double>(bits_set()), m - 1);
    return -m * std::log1p(-x / m);
  }
  [[nodiscard]] std::size_t memory_bytes() const { return words_.size() * sizeof(std::uint64_t); }

 private:
  unsigned log2_bits_;
  ZeroedWords words_;
  std::atomic<std::uint64_t> set_{0};
};

}  // namespace sortcheck::checker
