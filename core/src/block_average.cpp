#include "ricochet/block_average.hpp"

#include <algorithm>
#include <cmath>

namespace ricochet {

void BlockAverage::closeBlock() {
    blocks_.push_back(current_);
    std::fill(current_.begin(), current_.end(), 0.0);
}

void BlockAverage::clear() {
    blocks_.clear();
    std::fill(current_.begin(), current_.end(), 0.0);
}

std::vector<double> BlockAverage::totals(std::size_t firstBlock) const {
    std::vector<double> sum = current_;
    for (std::size_t b = firstBlock; b < blocks_.size(); ++b)
        for (std::size_t k = 0; k < sum.size(); ++k) sum[k] += blocks_[b][k];
    return sum;
}

BlockAverage::Estimate BlockAverage::estimate(const Derive& derive, std::size_t firstBlock) const {
    Estimate out;
    out.value = derive(totals(firstBlock));
    out.error.assign(out.value.size(), NAN);
    constexpr std::size_t kMinBlocks = 16;
    std::vector<std::vector<double>> level(blocks_.begin() + std::ptrdiff_t(std::min(firstBlock, blocks_.size())),
                                           blocks_.end());
    bool first = true;
    // Level 0 always counts if it has at least 4 blocks; coarser levels count while they keep kMinBlocks.
    while (level.size() >= (first ? 4 : kMinBlocks)) {
        std::vector<std::vector<double>> derived;
        for (const auto& b : level) derived.push_back(derive(b));
        const double n = double(derived.size());
        for (std::size_t q = 0; q < out.value.size(); ++q) {
            double mean = 0, square = 0;
            for (const auto& d : derived) mean += d[q];
            mean /= n;
            for (const auto& d : derived) square += (d[q] - mean) * (d[q] - mean);
            double error = std::sqrt(square / (n * (n - 1)));
            if (first || error > out.error[q] || std::isnan(out.error[q])) out.error[q] = error;
        }
        first = false;
        std::vector<std::vector<double>> merged;
        for (std::size_t k = 0; k + 1 < level.size(); k += 2) {
            std::vector<double> m = level[k];
            for (std::size_t s = 0; s < m.size(); ++s) m[s] += level[k + 1][s];
            merged.push_back(std::move(m));
        }
        level = std::move(merged);
    }
    return out;
}

}  // namespace ricochet
