#pragma once
// The load of the serve load test and benchmark: `clients` people on loopback, each holding the
// event stream of "its" question and polling that question's status and the robot's on a
// connection of its own (kept alive) every `poll_interval`, until stop(). What they saw comes
// back as LoadFigures: every status request's time, the requests without an answer (lost), and
// the streams that ended with their `end` event.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "event_stream.hpp"

namespace qaview::test {

struct LoadFigures {
  std::vector<double> status_ms;  ///< every status request (GET /api/questions/{id}, /api/robot), ms
  int requests = 0;               ///< status requests made
  int lost = 0;                   ///< of which no HTTP answer
  int bad = 0;                    ///< of which not 200 with a JSON body
  int streams = 0;                ///< event streams opened
  int streams_ended = 0;          ///< of which ended with their `end` event
  int events = 0;                 ///< events received in all

  /// The `q` quantile of status_ms (0 for none).
  double quantile(double q) const {
    if (status_ms.empty()) return 0;
    std::vector<double> v = status_ms;
    std::sort(v.begin(), v.end());
    return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5)];
  }
};

class LoadClients {
public:
  /// `question_of(k)`: the id client k follows, std::nullopt while it does not exist yet.
  LoadClients(int port, int clients, std::chrono::milliseconds poll_interval,
              std::function<std::optional<std::uint64_t>(int)> question_of)
      : port_(port), interval_(poll_interval), question_of_(std::move(question_of)) {
    for (int k = 0; k < clients; ++k) {
      threads_.emplace_back([this, k] { stream(k); });
      threads_.emplace_back([this, k] { poll(k); });
    }
  }
  ~LoadClients() { stop(); }

  /// Ends the polling; the streams end with their questions (or the server). Joins every thread.
  LoadFigures stop() {
    stopping_ = true;
    for (auto& t : threads_)
      if (t.joinable()) t.join();
    return figures_;
  }

  /// Ends only the polling (the streams go on until their questions or the server end).
  void stop_polling() { stopping_ = true; }

private:
  httplib::Client client() const {
    httplib::Client c("127.0.0.1", port_);
    c.set_connection_timeout(30, 0);
    c.set_read_timeout(30, 0);
    c.set_write_timeout(30, 0);
    c.set_tcp_nodelay(true);
    c.set_default_headers(session_headers());
    return c;
  }

  std::optional<std::uint64_t> wait_for_question(int k) {
    while (!stopping_) {
      if (auto id = question_of_(k)) return id;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return std::nullopt;
  }

  void stream(int k) {
    const auto id = wait_for_question(k);
    if (!id) return;
    auto c = client();
    int events = 0;
    const bool ended = read_event_stream(c, *id, [&](const std::string&) { ++events; });
    std::lock_guard lock(mutex_);
    ++figures_.streams;
    figures_.streams_ended += ended ? 1 : 0;
    figures_.events += events;
  }

  void poll(int k) {
    auto c = client();
    c.set_keep_alive(true);
    std::vector<double> times;
    int requests = 0, lost = 0, bad = 0;
    // Spread the clients over the interval.
    std::this_thread::sleep_for(interval_ * (k % 16) / 16);
    for (int i = 0; !stopping_; ++i) {
      const auto id = question_of_(k);
      const std::string path = i % 2 == 0 && id ? "/api/questions/" + std::to_string(*id) : "/api/robot";
      const auto start = std::chrono::steady_clock::now();
      const auto r = c.Get(path.c_str());
      times.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
      ++requests;
      if (!r)
        ++lost;
      else if (r->status != 200 || nlohmann::json::parse(r->body, nullptr, false).is_discarded())
        ++bad;
      std::this_thread::sleep_for(interval_);
    }
    std::lock_guard lock(mutex_);
    figures_.status_ms.insert(figures_.status_ms.end(), times.begin(), times.end());
    figures_.requests += requests;
    figures_.lost += lost;
    figures_.bad += bad;
  }

  int port_;
  std::chrono::milliseconds interval_;
  std::function<std::optional<std::uint64_t>(int)> question_of_;
  std::atomic<bool> stopping_{false};
  std::mutex mutex_;
  LoadFigures figures_;
  std::vector<std::thread> threads_;
};

}  // namespace qaview::test
