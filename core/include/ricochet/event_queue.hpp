#pragma once
// Calendar queue with one entry per particle (after G. Paul, J. Comput. Phys. 221, 615 (2007)): an array
// of time buckets over a moving window plus an overflow list. Insert, update and erase are O(1); popping
// scans the current bucket, which holds O(1) entries when the bucket width is tuned to the event rate.
//
// Order is exact and independent of the tuning: entries are popped by (time, id), because the bucket index
// is a monotonic function of time. That is what makes a continued run identical to an uninterrupted one.
//
// The width the owner chooses suits the entries pending at that moment (a fresh lattice, say), not always
// those of later on: the queue watches the scans of its current bucket and, if they stay long (or the
// buckets it skips stay many), re-tunes itself by the owner's rule, at most once per size() scans.
#include "ricochet/huge_pages.hpp"

#include <cstdint>
#include <vector>

namespace ricochet {

class EventQueue {
public:
    /// `size` ids; window of `buckets` buckets of width `width` starting at `start`.
    void reset(std::uint32_t size, double start, double width, std::uint32_t buckets);
    /// Inserts or moves id to `time` (time >= the last popped time).
    void update(std::uint32_t id, double time);
    void erase(std::uint32_t id);
    bool empty() const { return count_ == 0; }
    std::uint32_t size() const { return count_; }
    /// Id with the earliest (time, id); the queue must not be empty.
    std::uint32_t top();
    double time(std::uint32_t id) const { return nodes_[id].key; }
    /// After top(): a guess at the id whose event comes next (another of the current bucket, else the first of
    /// the next few buckets), or -1. A hint for prefetching: often right, never needed to be.
    std::int32_t guessNext() const {
        std::int32_t k = head_[current_];
        if (k == cachedTop_) k = nodes_[k].next;
        for (std::uint32_t b = current_ + 1; k == kNone && b < nBuckets_ && b <= current_ + 4; ++b) k = head_[b];
        return k;
    }
    double width() const { return width_; }
    std::uint32_t buckets() const { return nBuckets_; }

private:
    static constexpr std::int32_t kNone = -1;
    static constexpr std::int32_t kAbsent = -2;  ///< the prev of an id not in the queue
    std::uint32_t bucketOf(double time) const;
    void link(std::uint32_t id, std::uint32_t bucket);
    void unlink(std::uint32_t id);
    void advanceWindow();
    void sortCurrent();
    void retuneIfMistuned();
    double earliestKey() const;
    double widthFromFront() const;
    void respread(double width);
    bool before(std::uint32_t a, std::uint32_t b) const {
        const double ka = nodes_[a].key, kb = nodes_[b].key;
        return ka < kb || (ka == kb && a < b);
    }

    /// Everything about one id in one place, 16 bytes: an update touches one cache line, never two. Its
    /// bucket is not stored: a queued node is always in bucketOf(key) (the clamp to current_ included, as
    /// buckets before current_ are empty; advanceWindow and respread re-link every node they move).
    struct alignas(16) Node {
        double key;
        std::int32_t next, prev;  ///< prev: kAbsent if the id is not queued
    };
    bool queued(std::uint32_t id) const { return nodes_[id].prev != kAbsent; }
    LargeVector<Node> nodes_;  // both in huge pages once large: touched at random
    LargeVector<std::int32_t> head_;    ///< nBuckets_ + 1 lists; the last is the overflow
    double start_ = 0, width_ = 1, invWidth_ = 1;
    std::uint32_t nBuckets_ = 1, current_ = 0, count_ = 0;
    std::int32_t cachedTop_ = kNone;
    /// The current bucket's list is in (time, id) order. Set when a long list was scanned (many events at the
    /// same time, e.g. a fresh start: otherwise popping m of them costs m^2/2), kept by ordered inserts.
    bool currentSorted_ = false;
    std::vector<std::int32_t> scratch_;
    // Self-tuning: over a period of scans, the entries scanned and the empty buckets skipped.
    std::uint64_t periodScans_ = 0, periodScanned_ = 0, periodSkipped_ = 0, checkEvery_ = 1024;
};

}  // namespace ricochet
