// Timing as in `frenet bench` (docs/bench.md): the median over batches of 64 calls of the
// per-call mean (steady_clock around each batch), after a warm-up.
#pragma once
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

namespace timing {

constexpr int BATCH = 64;

template <class F>
double median_ns(int calls, F&& f) {
  const int warm = std::min(calls, 2000);
  for (int k = 0; k < warm; ++k) f(k);
  const int batches = std::max(1, calls / BATCH);
  std::vector<double> means(batches);
  int k = 0;
  for (int b = 0; b < batches; ++b) {
    auto t0 = std::chrono::steady_clock::now();
    for (int j = 0; j < BATCH; ++j) f(k++);
    auto t1 = std::chrono::steady_clock::now();
    means[b] = std::chrono::duration<double, std::nano>(t1 - t0).count() / BATCH;
  }
  std::sort(means.begin(), means.end());
  return means[batches / 2];
}

inline double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// splitmix64, as frenet_robot::testing::SplitMix64.
struct Rng {
  unsigned long long s;
  explicit Rng(unsigned long long seed) : s(seed) {}
  unsigned long long next() {
    s += 0x9E3779B97F4A7C15ULL;
    unsigned long long z = s;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  double uniform(double lo, double hi) {
    return lo + (hi - lo) * (double)(next() >> 11) * (1.0 / (double)(1ULL << 53));
  }
};

}  // namespace timing
