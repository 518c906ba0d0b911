#include "serve/connection_gate.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/epoll.h>
#include <sys/eventfd.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <mutex>
#include <thread>
#include <unordered_map>
#include <vector>

#include "qaview/core/error.hpp"

namespace qaview::serve::detail {

namespace {

using Clock = std::chrono::steady_clock;

Clock::duration seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

int millis_until(Clock::time_point t) {
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(t - Clock::now()).count();
  return static_cast<int>(std::clamp<long long>(ms, 0, 1000 * 1000));
}

/// The address and port of a socket address.
void address_of(const sockaddr_storage& a, std::string& ip, int& port) {
  char text[INET6_ADDRSTRLEN] = {};
  if (a.ss_family == AF_INET6) {
    const auto& v6 = reinterpret_cast<const sockaddr_in6&>(a);
    inet_ntop(AF_INET6, &v6.sin6_addr, text, sizeof text);
    port = ntohs(v6.sin6_port);
  } else {
    const auto& v4 = reinterpret_cast<const sockaddr_in&>(a);
    inet_ntop(AF_INET, &v4.sin_addr, text, sizeof text);
    port = ntohs(v4.sin_port);
  }
  ip = text;
}

/// Writes a short response without waiting (best effort: the socket is about to close).
void write_now(int fd, const char* response) {
  [[maybe_unused]] const auto n = ::send(fd, response, std::strlen(response), MSG_NOSIGNAL | MSG_DONTWAIT);
}

constexpr const char* kBusy =
    "HTTP/1.1 503 Service Unavailable\r\nContent-Type: application/json\r\nRetry-After: 1\r\nConnection: "
    "close\r\nContent-Length: 61\r\n\r\n{\"error\": \"too many connections; try again in a second\"}    \n";
constexpr const char* kHeadTooLong =
    "HTTP/1.1 431 Request Header Fields Too Large\r\nContent-Type: application/json\r\nConnection: "
    "close\r\nContent-Length: 44\r\n\r\n{\"error\": \"the request head is too long\"}\n";
constexpr const char* kHeadTooSlow =
    "HTTP/1.1 408 Request Timeout\r\nContent-Type: application/json\r\nConnection: close\r\nContent-Length: "
    "44\r\n\r\n{\"error\": \"the request head came too slowly\"}";

/// Where a connection is.
enum class Phase {
  Head,      ///< at the gate, waiting for a complete request head
  Worker,    ///< at a worker
  Draining,  ///< answered and closed for writing; the rest of its body is read and dropped
};

struct Connection {
  int fd = -1;
  std::string client;
  int client_port = 0;
  std::string local;
  int local_port = 0;
  std::vector<char> buffer;  // read, not yet consumed by httplib
  std::size_t offset = 0;
  Clock::time_point deadline;
  bool seen_byte = false;  // a byte of the current head arrived
  bool close = false;      // close after this response
  bool failed = false;     // a read ran past its deadline or failed
  Phase phase = Phase::Head;
  std::size_t drained = 0;
  std::size_t budget = 0;  // bytes the current request may still read

  std::size_t buffered() const { return buffer.size() - offset; }
  void compact() {
    if (offset == 0) return;
    buffer.erase(buffer.begin(), buffer.begin() + static_cast<std::ptrdiff_t>(offset));
    offset = 0;
  }
  /// A complete request head is buffered (ends with an empty line; bare LFs as httplib takes them).
  bool head_complete() const {
    const std::string_view b(buffer.data() + offset, buffered());
    return b.find("\n\r\n") != std::string_view::npos || b.find("\n\n") != std::string_view::npos;
  }
};

thread_local Connection* t_current = nullptr;

/// httplib's stream over a connection: reads from the gate's buffer first, then the socket,
/// each read bounded by the connection's deadline; writes bounded by the write timeout.
class ConnectionStream final : public httplib::Stream {
public:
  ConnectionStream(Connection& c, double write_timeout_s) : c_(c), write_timeout_(seconds(write_timeout_s)) {}

  bool is_readable() const override {
    if (c_.buffered() > 0) return true;
    pollfd p{c_.fd, POLLIN, 0};
    return ::poll(&p, 1, millis_until(c_.deadline)) > 0;
  }
  bool is_writable() const override {
    pollfd p{c_.fd, POLLOUT, 0};
    if (::poll(&p, 1, millis_until(Clock::now() + write_timeout_)) <= 0 || (p.revents & (POLLERR | POLLHUP)))
      return false;
    pollfd r{c_.fd, POLLIN, 0};
    if (::poll(&r, 1, 0) <= 0) return true;
    char byte;
    return ::recv(c_.fd, &byte, 1, MSG_PEEK | MSG_DONTWAIT) > 0;  // 0: the client closed
  }
  ssize_t read(char* ptr, std::size_t size) override {
    if (c_.buffered() == 0) {
      c_.buffer.clear();
      c_.offset = 0;
      for (;;) {
        if (Clock::now() >= c_.deadline) {
          c_.failed = true;
          return -1;
        }
        pollfd p{c_.fd, POLLIN, 0};
        const int ready = ::poll(&p, 1, std::max(1, millis_until(c_.deadline)));
        if (ready < 0 && errno != EINTR) return fail();
        if (ready <= 0) continue;
        char chunk[4096];
        const ssize_t n = ::recv(c_.fd, chunk, sizeof chunk, MSG_DONTWAIT);
        if (n == 0) {
          c_.close = true;
          return 0;
        }
        if (n < 0) {
          if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) continue;
          return fail();
        }
        c_.buffer.assign(chunk, chunk + n);
        break;
      }
    }
    if (c_.budget == 0) return fail();
    const std::size_t n = std::min({size, c_.buffered(), c_.budget});
    c_.budget -= n;
    std::memcpy(ptr, c_.buffer.data() + c_.offset, n);
    c_.offset += n;
    return static_cast<ssize_t>(n);
  }
  ssize_t write(const char* ptr, std::size_t size) override {
    // After a request httplib could not parse (400, 414, 416, 431) the rest of the connection
    // cannot be trusted to start a request: close it after this answer.
    if (size >= 12 && std::memcmp(ptr, "HTTP/1.1 4", 10) == 0 && ptr[9] == '4' &&
        (std::memcmp(ptr + 9, "400", 3) == 0 || std::memcmp(ptr + 9, "414", 3) == 0 ||
         std::memcmp(ptr + 9, "416", 3) == 0 || std::memcmp(ptr + 9, "431", 3) == 0))
      c_.close = true;
    std::size_t sent = 0;
    const auto deadline = Clock::now() + write_timeout_;
    while (sent < size) {
      const ssize_t n = ::send(c_.fd, ptr + sent, size - sent, MSG_NOSIGNAL | MSG_DONTWAIT);
      if (n > 0) {
        sent += static_cast<std::size_t>(n);
        continue;
      }
      if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) return fail();
      if (Clock::now() >= deadline) return fail();
      pollfd p{c_.fd, POLLOUT, 0};
      ::poll(&p, 1, std::max(1, millis_until(deadline)));
    }
    return static_cast<ssize_t>(sent);
  }
  void get_remote_ip_and_port(std::string& ip, int& port) const override {
    ip = c_.client;
    port = c_.client_port;
  }
  void get_local_ip_and_port(std::string& ip, int& port) const override {
    ip = c_.local;
    port = c_.local_port;
  }
  socket_t socket() const override { return c_.fd; }

private:
  ssize_t fail() {
    c_.failed = true;
    return -1;
  }
  Connection& c_;
  Clock::duration write_timeout_;
};

}  // namespace

struct GatedServer::Impl {
  GatedServer& server;
  GateOptions options;
  std::size_t max_connections = 0;
  int listen_fd = -1;
  int epoll_fd = -1;
  int wake_fd = -1;
  std::atomic<bool> running{false};
  std::thread gate;
  std::vector<std::thread> workers;

  // Connections at the gate (the gate thread's alone).
  std::unordered_map<int, std::unique_ptr<Connection>> at_gate;

  std::mutex mutex;  // guards the members below
  std::condition_variable ready_cv;
  std::deque<std::unique_ptr<Connection>> ready;     // complete heads waiting for a worker
  std::deque<std::unique_ptr<Connection>> returned;  // back from a worker (kept alive, or to drain)
  std::unordered_map<std::string, std::size_t> per_client;
  std::size_t open = 0;

  explicit Impl(GatedServer& s) : server(s) {}

  void run_gate();
  void accept_all();
  void read_head(Connection& c);
  void dispatch(int fd);
  void take_returned();
  void sweep();
  void close_at_gate(int fd, const char* response = nullptr);
  void release(Connection& c);
  void work();
  void hand_back(std::unique_ptr<Connection> c);
};

void GatedServer::Impl::release(Connection& c) {
  if (c.fd >= 0) ::close(c.fd);
  c.fd = -1;
  std::lock_guard lock(mutex);
  --open;
  if (auto it = per_client.find(c.client); it != per_client.end() && --it->second == 0) per_client.erase(it);
}

void GatedServer::Impl::close_at_gate(int fd, const char* response) {
  const auto it = at_gate.find(fd);
  if (it == at_gate.end()) return;
  if (response) write_now(fd, response);
  ::epoll_ctl(epoll_fd, EPOLL_CTL_DEL, fd, nullptr);
  release(*it->second);
  at_gate.erase(it);
}

void GatedServer::Impl::accept_all() {
  for (;;) {
    sockaddr_storage peer{};
    socklen_t n = sizeof peer;
    const int fd = ::accept4(listen_fd, reinterpret_cast<sockaddr*>(&peer), &n, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) return;  // EAGAIN, or out of descriptors (the next round tries again)
    auto c = std::make_unique<Connection>();
    c->fd = fd;
    address_of(peer, c->client, c->client_port);
    bool refused = false;
    {
      std::lock_guard lock(mutex);
      std::size_t& mine = per_client[c->client];
      refused = open >= max_connections || (options.max_per_client > 0 && mine >= options.max_per_client);
      if (!refused) {
        ++open;
        ++mine;
      } else if (mine == 0) {
        per_client.erase(c->client);
      }
    }
    if (refused) {
      write_now(fd, kBusy);
      ::close(fd);
      continue;
    }
    sockaddr_storage local{};
    socklen_t m = sizeof local;
    if (::getsockname(fd, reinterpret_cast<sockaddr*>(&local), &m) == 0) address_of(local, c->local, c->local_port);
    int yes = 1;  // headers and body go in two writes: Nagle + delayed ACK would add 40 ms
    ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &yes, sizeof yes);
    c->deadline = Clock::now() + seconds(options.head_timeout_s);
    c->seen_byte = true;  // a new connection has its head timeout from now on
    epoll_event e{};
    e.events = EPOLLIN | EPOLLRDHUP;
    e.data.fd = fd;
    ::epoll_ctl(epoll_fd, EPOLL_CTL_ADD, fd, &e);
    at_gate.emplace(fd, std::move(c));
  }
}

void GatedServer::Impl::read_head(Connection& c) {
  const int fd = c.fd;
  for (;;) {
    char chunk[4096];
    const ssize_t n = ::recv(fd, chunk, sizeof chunk, MSG_DONTWAIT);
    if (n == 0 || (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)) {
      close_at_gate(fd);  // the client closed, or the connection broke
      return;
    }
    if (n < 0) break;
    if (c.phase == Phase::Draining) {
      c.drained += static_cast<std::size_t>(n);
      if (c.drained > 4 * 1024 * 1024) {
        close_at_gate(fd);
        return;
      }
      continue;
    }
    if (!c.seen_byte) {  // the first byte after a kept-alive response: the head's time starts
      c.seen_byte = true;
      c.deadline = Clock::now() + seconds(options.head_timeout_s);
    }
    c.compact();
    c.buffer.insert(c.buffer.end(), chunk, chunk + n);
    if (c.head_complete()) {
      dispatch(fd);
      return;
    }
    if (c.buffered() > options.max_head_bytes) {
      close_at_gate(fd, kHeadTooLong);
      return;
    }
  }
}

void GatedServer::Impl::dispatch(int fd) {
  auto it = at_gate.find(fd);
  ::epoll_ctl(epoll_fd, EPOLL_CTL_DEL, fd, nullptr);
  std::unique_ptr<Connection> c = std::move(it->second);
  at_gate.erase(it);
  c->phase = Phase::Worker;
  c->deadline = Clock::now() + seconds(options.body_timeout_s);
  c->budget = options.max_request_bytes;
  {
    std::lock_guard lock(mutex);
    ready.push_back(std::move(c));
  }
  ready_cv.notify_one();
}

void GatedServer::Impl::take_returned() {
  std::deque<std::unique_ptr<Connection>> back;
  {
    std::lock_guard lock(mutex);
    back.swap(returned);
  }
  for (auto& c : back) {
    const int fd = c->fd;
    if (c->phase == Phase::Head && c->head_complete()) {  // a pipelined request
      at_gate.emplace(fd, std::move(c));
      dispatch(fd);
      continue;
    }
    epoll_event e{};
    e.events = EPOLLIN | EPOLLRDHUP;
    e.data.fd = fd;
    ::epoll_ctl(epoll_fd, EPOLL_CTL_ADD, fd, &e);
    Connection& ref = *c;
    at_gate.emplace(fd, std::move(c));
    if (ref.phase == Phase::Head && ref.buffered() > 0) read_head(ref);  // part of the next head came along
  }
}

void GatedServer::Impl::sweep() {
  const auto now = Clock::now();
  std::vector<std::pair<int, const char*>> expired;
  for (const auto& [fd, c] : at_gate)
    if (c->deadline <= now)
      expired.emplace_back(fd, c->phase == Phase::Head && c->seen_byte && c->buffered() > 0 ? kHeadTooSlow : nullptr);
  for (const auto& [fd, response] : expired) close_at_gate(fd, response);
}

void GatedServer::Impl::run_gate() {
  std::vector<epoll_event> events(256);
  auto next_sweep = Clock::now();
  while (running) {
    const int n = ::epoll_wait(epoll_fd, events.data(), static_cast<int>(events.size()), 50);
    for (int i = 0; i < n; ++i) {
      const int fd = events[static_cast<std::size_t>(i)].data.fd;
      if (fd == listen_fd) {
        accept_all();
      } else if (fd == wake_fd) {
        std::uint64_t count = 0;
        [[maybe_unused]] const auto r = ::read(wake_fd, &count, sizeof count);
        take_returned();
      } else if (const auto it = at_gate.find(fd); it != at_gate.end()) {
        read_head(*it->second);
      }
    }
    if (Clock::now() >= next_sweep) {
      sweep();
      next_sweep = Clock::now() + std::chrono::milliseconds(50);
    }
  }
  std::vector<int> fds;
  for (const auto& [fd, c] : at_gate) fds.push_back(fd);
  for (const int fd : fds) close_at_gate(fd);
  take_returned();
  fds.clear();
  for (const auto& [fd, c] : at_gate) fds.push_back(fd);
  for (const int fd : fds) close_at_gate(fd);
}

void GatedServer::Impl::hand_back(std::unique_ptr<Connection> c) {
  {
    std::lock_guard lock(mutex);
    returned.push_back(std::move(c));
  }
  const std::uint64_t one = 1;
  [[maybe_unused]] const auto r = ::write(wake_fd, &one, sizeof one);
}

void GatedServer::Impl::work() {
  for (;;) {
    std::unique_ptr<Connection> c;
    {
      std::unique_lock lock(mutex);
      ready_cv.wait(lock, [&] { return !ready.empty() || !running; });
      if (!running) return;
      c = std::move(ready.front());
      ready.pop_front();
    }
    ConnectionStream stream(*c, options.write_timeout_s);
    t_current = c.get();
    bool closed = false;
    const bool ok = server.serve_request(stream, closed);
    t_current = nullptr;
    if (!running || !ok || closed || c->failed) {
      release(*c);
    } else if (c->close) {
      // Answered before its body was read: stop writing, drop what it still sends for a moment
      // (closing at once could reset the connection before the client reads the answer).
      ::shutdown(c->fd, SHUT_WR);
      c->phase = Phase::Draining;
      c->deadline = Clock::now() + std::chrono::seconds(1);
      hand_back(std::move(c));
    } else {
      c->phase = Phase::Head;
      c->seen_byte = false;
      c->deadline = Clock::now() + seconds(options.keep_alive_s);
      hand_back(std::move(c));
    }
  }
}

GatedServer::GatedServer() : impl_(std::make_unique<Impl>(*this)) {}

GatedServer::~GatedServer() {
  stop_gate();
  if (impl_->listen_fd >= 0) ::close(impl_->listen_fd);
  if (impl_->epoll_fd >= 0) ::close(impl_->epoll_fd);
  if (impl_->wake_fd >= 0) ::close(impl_->wake_fd);
}

int GatedServer::bind_and_listen(const GateOptions& options) {
  Impl& m = *impl_;
  m.options = options;
  // Every connection is a descriptor: stay below the process's limit.
  rlimit limit{};
  m.max_connections = options.max_connections;
  if (::getrlimit(RLIMIT_NOFILE, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY)
    m.max_connections = std::min<std::size_t>(m.max_connections, limit.rlim_cur > 128 ? limit.rlim_cur - 64 : 64);
  const std::string where = options.bind + ":" + std::to_string(options.port);
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_PASSIVE;
  addrinfo* found = nullptr;
  if (const int e = ::getaddrinfo(options.bind.c_str(), std::to_string(options.port).c_str(), &hints, &found); e != 0)
    throw IoError(where, std::string("cannot resolve the address: ") + gai_strerror(e));
  std::string why = "no address";
  for (addrinfo* a = found; a && m.listen_fd < 0; a = a->ai_next) {
    const int fd = ::socket(a->ai_family, a->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, a->ai_protocol);
    if (fd < 0) continue;
    int yes = 1;
    ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
    if (::bind(fd, a->ai_addr, a->ai_addrlen) == 0 && ::listen(fd, options.backlog) == 0) {
      m.listen_fd = fd;
    } else {
      why = std::strerror(errno);
      ::close(fd);
    }
  }
  ::freeaddrinfo(found);
  if (m.listen_fd < 0) throw IoError(where, "cannot bind: " + why);
  sockaddr_storage bound{};
  socklen_t n = sizeof bound;
  ::getsockname(m.listen_fd, reinterpret_cast<sockaddr*>(&bound), &n);
  std::string ip;
  int port = 0;
  address_of(bound, ip, port);
  return port;
}

void GatedServer::start() {
  Impl& m = *impl_;
  m.epoll_fd = ::epoll_create1(EPOLL_CLOEXEC);
  m.wake_fd = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (m.epoll_fd < 0 || m.wake_fd < 0) throw IoError("epoll", std::strerror(errno));
  for (const int fd : {m.listen_fd, m.wake_fd}) {
    epoll_event e{};
    e.events = EPOLLIN;
    e.data.fd = fd;
    ::epoll_ctl(m.epoll_fd, EPOLL_CTL_ADD, fd, &e);
  }
  svr_sock_ = m.listen_fd;  // httplib's streamed responses go on while this is valid
  m.running = true;
  for (int i = 0; i < m.options.workers; ++i) m.workers.emplace_back([&m] { m.work(); });
  m.gate = std::thread([&m] { m.run_gate(); });
}

void GatedServer::stop_gate() {
  Impl& m = *impl_;
  {
    std::lock_guard lock(m.mutex);
    if (!m.running) return;
    m.running = false;
  }
  svr_sock_ = INVALID_SOCKET;
  m.ready_cv.notify_all();
  const std::uint64_t one = 1;
  [[maybe_unused]] const auto r = ::write(m.wake_fd, &one, sizeof one);
  for (auto& w : m.workers) w.join();
  m.workers.clear();
  if (m.gate.joinable()) m.gate.join();
  std::deque<std::unique_ptr<Connection>> left;
  {
    std::lock_guard lock(m.mutex);
    left.swap(m.ready);
  }
  {
    std::lock_guard lock(m.mutex);
    for (auto& c : m.returned) left.push_back(std::move(c));
    m.returned.clear();
  }
  for (auto& c : left) m.release(*c);
}

void GatedServer::close_after_response() {
  if (t_current) t_current->close = true;
}

std::size_t GatedServer::open_connections() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->open;
}

bool GatedServer::serve_request(httplib::Stream& stream, bool& connection_closed) {
  return process_request(stream, !impl_->running, connection_closed, nullptr);
}

}  // namespace qaview::serve::detail
