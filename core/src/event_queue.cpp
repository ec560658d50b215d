#include "ricochet/event_queue.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ricochet {

namespace {
/// Mistuned: per scan, the current bucket's entries read (by the scan, or by ordered inserts into a sorted
/// current bucket) exceed kCrowded on average (a tuned queue reads about 2), or more than kSparse empty
/// buckets are skipped (a tuned queue: about 1).
constexpr std::uint64_t kCrowded = 4, kSparse = 16;
/// A new width must differ from the old one by more than this factor to be worth re-spreading the entries.
constexpr double kWorthwhile = 2;
}

void EventQueue::reset(std::uint32_t size, double start, double width, std::uint32_t buckets) {
    nodes_.assign(size, Node{INFINITY, kNone, kAbsent});
    nBuckets_ = buckets < 1 ? 1 : buckets;
    head_.assign(nBuckets_ + 1, kNone);
    start_ = start;
    width_ = width > 0 && std::isfinite(width) ? width : 1.0;
    invWidth_ = 1.0 / width_;
    current_ = 0;
    count_ = 0;
    cachedTop_ = kNone;
    currentSorted_ = false;
    periodScans_ = periodScanned_ = periodSkipped_ = 0;
    checkEvery_ = std::max<std::uint64_t>(size, 1024);
}

std::uint32_t EventQueue::bucketOf(double time) const {
    // Monotonic in time (IEEE subtraction and multiplication are), so bucket order never contradicts time order.
    double position = (time - start_) * invWidth_;
    if (!(position < double(nBuckets_))) return nBuckets_;  // overflow, also +inf
    std::uint32_t b = position > 0 ? std::uint32_t(position) : 0;
    return b < current_ ? current_ : b;
}

void EventQueue::link(std::uint32_t id, std::uint32_t b) {
    if (b == current_ && currentSorted_) {  // keep the sorted current bucket sorted
        std::int32_t before = kNone, after = head_[b];
        while (after != kNone && this->before(std::uint32_t(after), id))
            before = after, after = nodes_[after].next, ++periodScanned_;  // a scan too, for the tuning
        nodes_[id].prev = before;
        nodes_[id].next = after;
        if (before != kNone) nodes_[before].next = std::int32_t(id);
        else head_[b] = std::int32_t(id);
        if (after != kNone) nodes_[after].prev = std::int32_t(id);
        return;
    }
    Node& node = nodes_[id];
    node.prev = kNone;
    node.next = head_[b];
    if (head_[b] != kNone) nodes_[head_[b]].prev = std::int32_t(id);
    head_[b] = std::int32_t(id);
}

void EventQueue::unlink(std::uint32_t id) {
    Node& node = nodes_[id];
    if (node.prev != kNone) nodes_[node.prev].next = node.next;
    else head_[bucketOf(node.key)] = node.next;
    if (node.next != kNone) nodes_[node.next].prev = node.prev;
    node.prev = kAbsent;
}

void EventQueue::update(std::uint32_t id, double time) {
    if (queued(id)) unlink(id);
    else ++count_;
    nodes_[id].key = time;
    std::uint32_t b = bucketOf(time);
    link(id, b);
    if (cachedTop_ == std::int32_t(id)) cachedTop_ = kNone;
    else if (cachedTop_ != kNone && bucketOf(nodes_[cachedTop_].key) == nBuckets_) {
        // The cached top sits at +infinity in the overflow: any finite entry may now win, in any bucket.
        if (b != nBuckets_) cachedTop_ = kNone;
        else if (before(id, std::uint32_t(cachedTop_))) cachedTop_ = std::int32_t(id);
    } else if (cachedTop_ != kNone && b == current_ && before(id, std::uint32_t(cachedTop_))) cachedTop_ = std::int32_t(id);
}

void EventQueue::erase(std::uint32_t id) {
    if (!queued(id)) return;
    unlink(id);
    --count_;
    if (cachedTop_ == std::int32_t(id)) cachedTop_ = kNone;
}

void EventQueue::advanceWindow() {
    // Everything left is in the overflow list: start a new window at its earliest entry and spread it out.
    std::int32_t list = head_[nBuckets_];
    head_[nBuckets_] = kNone;
    double earliest = INFINITY;
    for (std::int32_t k = list; k != kNone; k = nodes_[k].next) earliest = std::min(earliest, nodes_[k].key);
    if (std::isfinite(earliest)) start_ = earliest;
    current_ = 0;
    currentSorted_ = false;
    for (std::int32_t k = list; k != kNone;) {
        std::int32_t following = nodes_[k].next;
        link(std::uint32_t(k), bucketOf(nodes_[k].key));
        k = following;
    }
}

std::uint32_t EventQueue::top() {
    if (cachedTop_ != kNone) return std::uint32_t(cachedTop_);
    if (++periodScans_ >= checkEvery_) retuneIfMistuned();
    while (head_[current_] == kNone) {
        if (current_ + 1 < nBuckets_) {
            ++current_;
            ++periodSkipped_;
            currentSorted_ = false;
            continue;
        }
        advanceWindow();
        if (head_[0] == kNone) {
            // Only entries at +infinity remain (e.g. velocity-only scenes): cached like any top; update()
            // drops the cache as soon as a finite entry arrives.
            std::int32_t best = head_[nBuckets_];
            for (std::int32_t k = nodes_[best].next; k != kNone; k = nodes_[k].next)
                if (before(std::uint32_t(k), std::uint32_t(best))) best = k;
            cachedTop_ = best;
            return std::uint32_t(best);
        }
    }
    std::int32_t best = head_[current_];
    if (!currentSorted_) {
        std::uint32_t length = 1;
        for (std::int32_t k = nodes_[best].next; k != kNone; k = nodes_[k].next, ++length)
            if (before(std::uint32_t(k), std::uint32_t(best))) best = k;
        periodScanned_ += length;
        if (length > 32) sortCurrent();  // the head is then `best`
    } else {
        ++periodScanned_;
    }
    cachedTop_ = best;
    return std::uint32_t(best);
}

void EventQueue::sortCurrent() {
    scratch_.clear();
    for (std::int32_t k = head_[current_]; k != kNone; k = nodes_[k].next) scratch_.push_back(k);
    std::sort(scratch_.begin(), scratch_.end(),
              [this](std::int32_t a, std::int32_t b) { return before(std::uint32_t(a), std::uint32_t(b)); });
    std::int32_t previous = kNone;
    for (std::int32_t k : scratch_) {
        nodes_[k].prev = previous;
        if (previous != kNone) nodes_[previous].next = k;
        previous = k;
    }
    nodes_[previous].next = kNone;
    head_[current_] = scratch_.front();
    currentSorted_ = true;
}

void EventQueue::retuneIfMistuned() {
    const bool crowded = periodScanned_ > kCrowded * periodScans_, sparse = periodSkipped_ > kSparse * periodScans_;
    periodScans_ = periodScanned_ = periodSkipped_ = 0;
    if (!crowded && !sparse) return;
    const double width = widthFromFront();
    if (crowded ? width * kWorthwhile < width_ : width > kWorthwhile * width_) return respread(width);
    // The rule does not help here (events clustered in time, say): look again less and less often.
    checkEvery_ *= 2;
}

double EventQueue::earliestKey() const {
    double earliest = INFINITY;
    for (const Node& node : nodes_)
        if (node.prev != kAbsent) earliest = std::min(earliest, node.key);
    return earliest;
}

double EventQueue::widthFromFront() const {
    // The rule of Scheduler::tuneQueue: a bucket near the front should hold about one entry, and the k-th
    // earliest of the pending entries lies about k bucket widths ahead (k = 1/16 of them).
    const double earliest = earliestKey();
    std::vector<double> ahead;
    ahead.reserve(count_);
    for (const Node& node : nodes_)
        if (node.prev != kAbsent && std::isfinite(node.key)) ahead.push_back(node.key - earliest);
    if (ahead.empty()) return width_;
    const std::size_t k = std::max<std::size_t>(1, ahead.size() / 16);
    std::nth_element(ahead.begin(), ahead.begin() + std::ptrdiff_t(k - 1), ahead.end());
    const double front = ahead[k - 1];
    return front > 0 && std::isfinite(front) ? front / double(k) : width_;
}

void EventQueue::respread(double width) {
    // A new window from the earliest entry on, as advanceWindow() starts one (an update before it, down to
    // the last popped time, goes to the current bucket).
    const double earliest = earliestKey();
    width_ = width;
    invWidth_ = 1.0 / width_;
    start_ = std::isfinite(earliest) ? earliest : start_;
    current_ = 0;
    currentSorted_ = false;
    cachedTop_ = kNone;
    head_.assign(nBuckets_ + 1, kNone);
    for (std::uint32_t id = 0; id < nodes_.size(); ++id)
        if (queued(id)) link(id, bucketOf(nodes_[id].key));
}

}  // namespace ricochet
