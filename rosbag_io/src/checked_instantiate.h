#pragma once
// Deserialising a bag message with a length check first. roscpp's vector
// deserialiser resizes to the length a message declares before it checks the
// bytes are there: one lying uint32 in a 1 kB LaserScan zero-fills 16 GB.
// The message is first read into the same type with an allocator that
// refuses any block larger than the message could hold (16x its serialized
// size: a float is 4 bytes on the wire and in memory, a std::string element
// 4 on the wire and 32 in memory), then, if that succeeds, as the real type.

#include <rosbag/message_instance.h>

#include <boost/shared_ptr.hpp>
#include <cstddef>
#include <memory>
#include <new>
#include <stdexcept>
#include <string>

#include "twintag/common/errors.h"

namespace twintag::rosbag_io {

namespace internal {
inline thread_local size_t allocation_limit_bytes = static_cast<size_t>(-1);
}

template <typename T>
struct BoundedAllocator {
  using value_type = T;
  template <typename U>
  struct rebind {  // The generated messages use the C++03 spelling.
    using other = BoundedAllocator<U>;
  };
  BoundedAllocator() = default;
  template <typename U>
  BoundedAllocator(const BoundedAllocator<U>&) {}  // NOLINT: allocators convert implicitly.
  T* allocate(size_t n) {
    if (n > internal::allocation_limit_bytes / sizeof(T)) {
      throw std::length_error("declares " + std::to_string(n) + " elements");
    }
    return std::allocator<T>().allocate(n);
  }
  void deallocate(T* p, size_t n) { std::allocator<T>().deallocate(p, n); }
  template <typename U>
  bool operator==(const BoundedAllocator<U>&) const {
    return true;
  }
  template <typename U>
  bool operator!=(const BoundedAllocator<U>&) const {
    return false;
  }
};

inline constexpr size_t kAllocationPerWireByte = 16;
inline constexpr size_t kAllocationSlackBytes = 4096;

// Message<std::allocator<void>> from the bag, or null if the connection's
// type differs; InputError naming the topic if a length in it lies.
template <template <typename> class Message>
boost::shared_ptr<Message<std::allocator<void>>> InstantiateChecked(const rosbag::MessageInstance& m) {
  struct Limit {
    explicit Limit(size_t bytes) { internal::allocation_limit_bytes = bytes; }
    ~Limit() { internal::allocation_limit_bytes = static_cast<size_t>(-1); }
  };
  try {
    Limit limit(kAllocationPerWireByte * m.size() + kAllocationSlackBytes);
    if (!m.instantiate<Message<BoundedAllocator<void>>>()) return nullptr;
  } catch (const std::length_error& e) {
    throw InputError({"", 0, ""}, "topic " + m.getTopic() + ": a message of " + std::to_string(m.size()) +
                                      " bytes " + e.what() + " (damaged)");
  }
  return m.instantiate<Message<std::allocator<void>>>();
}

}  // namespace twintag::rosbag_io
