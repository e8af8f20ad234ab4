#include "core/jobs/prefetcher.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

namespace seedumi {
namespace {

TEST(Prefetcher, HandsOutEveryItemInOrderThenTheEnd) {
  int produced = 0;
  Prefetcher<std::vector<int>> ahead(3, [&produced](std::vector<int>& slot) {
    if (produced == 100) return false;
    slot.assign(1000, produced++);  // the slot's buffer is reused after the first lap
    return true;
  });
  for (int i = 0; i < 100; ++i) {
    std::vector<int>* item = ahead.next();
    ASSERT_NE(item, nullptr) << "item " << i;
    ASSERT_EQ(item->size(), 1000u);
    EXPECT_EQ(item->front(), i);
    EXPECT_EQ(item->back(), i);
  }
  EXPECT_EQ(ahead.next(), nullptr);
  EXPECT_EQ(ahead.next(), nullptr);  // the end stays the end
}

TEST(Prefetcher, TheProducersErrorArrivesAfterTheItemsBeforeIt) {
  int produced = 0;
  Prefetcher<int> ahead(2, [&produced](int& slot) {
    if (produced == 3) throw std::runtime_error("frame 3 does not decode");
    slot = produced++;
    return true;
  });
  for (int i = 0; i < 3; ++i) {
    int* item = ahead.next();
    ASSERT_NE(item, nullptr);
    EXPECT_EQ(*item, i);
  }
  try {
    ahead.next();
    FAIL() << "the producer's error was swallowed";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "frame 3 does not decode");
  }
}

TEST(Prefetcher, AHeldItemIsNeverOverwrittenAndTheProducerStaysBounded) {
  std::atomic<int> produced{0};
  Prefetcher<int> ahead(3, [&produced](int& slot) {
    slot = produced++;
    return true;
  });
  int* first = ahead.next();
  ASSERT_NE(first, nullptr);
  // However long the consumer holds item 0, the producer fills at most the two other slots.
  for (int spin = 0; spin < 200 && produced.load() < 3; ++spin)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(produced.load(), 3);
  EXPECT_EQ(*first, 0);
  EXPECT_EQ(*ahead.next(), 1);
}

TEST(Prefetcher, DestroyedMidStreamStopsAnEndlessProducer) {
  std::atomic<int> produced{0};
  {
    Prefetcher<int> ahead(2, [&produced](int& slot) {
      slot = produced++;
      return true;  // never ends by itself
    });
    EXPECT_EQ(*ahead.next(), 0);
  }  // the destructor must not hang
  const int after = produced.load();
  std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_EQ(produced.load(), after);
}

}  // namespace
}  // namespace seedumi
