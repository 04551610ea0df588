#pragma once
// The viewer's HTTP and WebSocket server (Boost.Beast): the page's files
// from one directory, and /ws, a WebSocket each page opens, to which every
// message is sent as text. Plain threads over blocking sockets with short
// timeouts: a few pages at most, each on its own thread. A page that falls
// behind loses its oldest messages, counted (dropped()).
#include <atomic>
#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace magdot::view {

class HttpServer {
 public:
  // Messages a page gets first, when it connects (the body, a recording).
  using Hello = std::function<std::vector<std::string>()>;
  // Listens on `bind`:`port` (0: any free port). Throws Error naming the
  // address when it cannot.
  HttpServer(const std::string& bind, unsigned short port, std::string web_dir, Hello hello);
  ~HttpServer();
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  unsigned short port() const { return port_; }
  void broadcast(const std::string& text);
  int pages() const;
  long dropped() const { return dropped_; }
  long requests() const { return requests_; }
  void stop();

  // Messages a page may hold unsent before the oldest go.
  static constexpr size_t kMaxQueued = 4096;

 private:
  struct Page {
    std::mutex m;
    std::condition_variable cv;
    std::deque<std::string> q;
    bool gone = false;
  };
  void accept_loop();
  void serve(int fd);

  std::string web_dir_;
  Hello hello_;
  int listen_fd_ = -1;
  unsigned short port_ = 0;
  std::atomic<bool> stopping_{false};
  std::atomic<long> dropped_{0}, requests_{0};
  std::thread acceptor_;
  mutable std::mutex m_;
  std::vector<std::thread> threads_;
  std::vector<std::shared_ptr<Page>> pages_;
};

}  // namespace magdot::view
