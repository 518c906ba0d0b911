#pragma once
// Per-client token buckets (private to serve): each client may do `burst` things at once and
// then `per_minute` a minute. Thread-safe; holds at most kMaxClients buckets (full ones go first).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>
#include <string>
#include <unordered_map>

namespace qaview::serve::detail {

class RateLimiter {
public:
  /// `per_minute` <= 0: no limit.
  RateLimiter(double per_minute, double burst) : rate_(per_minute / 60.0), burst_(std::max(1.0, burst)) {}

  /// Takes one token of `client`: 0 when allowed, else the whole seconds until one is available.
  int take(const std::string& client) {
    if (rate_ <= 0) return 0;
    std::lock_guard lock(mutex_);
    const double now = std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
    if (buckets_.size() >= kMaxClients) forget_full(now);
    auto [it, added] = buckets_.try_emplace(client, Bucket{burst_, now});
    Bucket& b = it->second;
    b.tokens = std::min(burst_, b.tokens + (now - b.last) * rate_);
    b.last = now;
    if (b.tokens >= 1) {
      b.tokens -= 1;
      return 0;
    }
    return std::max(1, static_cast<int>(std::ceil((1 - b.tokens) / rate_)));
  }

private:
  static constexpr std::size_t kMaxClients = 10000;
  struct Bucket {
    double tokens;
    double last;
  };
  void forget_full(double now) {
    for (auto it = buckets_.begin(); it != buckets_.end();)
      it = it->second.tokens + (now - it->second.last) * rate_ >= burst_ ? buckets_.erase(it) : std::next(it);
    if (buckets_.size() >= kMaxClients) buckets_.clear();  // every one busy: start afresh rather than grow
  }
  double rate_;
  double burst_;
  std::mutex mutex_;
  std::unordered_map<std::string, Bucket> buckets_;
};

}  // namespace qaview::serve::detail
