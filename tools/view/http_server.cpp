#include "view/http_server.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "common/error.h"

namespace magdot::view {
namespace {

namespace beast = boost::beast;
namespace http = beast::http;
namespace fs = std::filesystem;
using tcp = boost::asio::ip::tcp;
using Request = http::request<http::string_body>;

// Waits until `fd` has something to read, up to `ms`; false on timeout.
bool readable(int fd, int ms) {
  pollfd p{fd, POLLIN, 0};
  return ::poll(&p, 1, ms) > 0;
}

const char* content_type(const std::string& path) {
  static const std::map<std::string, const char*> types = {
      {".html", "text/html; charset=utf-8"}, {".js", "text/javascript; charset=utf-8"},
      {".css", "text/css; charset=utf-8"},   {".png", "image/png"},
      {".svg", "image/svg+xml"},             {".json", "application/json"}};
  auto it = types.find(fs::path(path).extension().string());
  return it == types.end() ? "application/octet-stream" : it->second;
}

}  // namespace

HttpServer::HttpServer(const std::string& bind, unsigned short port, std::string web_dir, Hello hello)
    : web_dir_(std::move(web_dir)), hello_(std::move(hello)) {
  if (!fs::exists(web_dir_ + "/index.html")) fail(web_dir_, 0, "--web", "no index.html: the page's files are not there");
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  if (::inet_pton(AF_INET, bind.c_str(), &a.sin_addr) != 1) fail("", 0, "--bind", "'" + bind + "' is not an IPv4 address");
  listen_fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  const int one = 1;
  ::setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  if (::bind(listen_fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 || ::listen(listen_fd_, 16) != 0) {
    const std::string why = std::strerror(errno);
    ::close(listen_fd_);
    fail("", 0, "--bind", "cannot listen on " + bind + ":" + std::to_string(port) + ": " + why);
  }
  socklen_t n = sizeof a;
  ::getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&a), &n);
  port_ = ntohs(a.sin_port);
  acceptor_ = std::thread([this] { accept_loop(); });
}

HttpServer::~HttpServer() { stop(); }

void HttpServer::stop() {
  if (stopping_.exchange(true)) return;
  {
    std::lock_guard<std::mutex> l(m_);
    for (auto& p : pages_) p->cv.notify_all();
  }
  if (acceptor_.joinable()) acceptor_.join();
  std::vector<std::thread> threads;
  {
    std::lock_guard<std::mutex> l(m_);
    threads.swap(threads_);
  }
  for (auto& t : threads) t.join();
  ::close(listen_fd_);
}

int HttpServer::pages() const {
  std::lock_guard<std::mutex> l(m_);
  return static_cast<int>(pages_.size());
}

void HttpServer::broadcast(const std::string& text) {
  std::lock_guard<std::mutex> l(m_);
  for (auto& p : pages_) {
    std::lock_guard<std::mutex> pl(p->m);
    if (p->q.size() >= kMaxQueued) p->q.pop_front(), ++dropped_;
    p->q.push_back(text);
    p->cv.notify_one();
  }
}

void HttpServer::accept_loop() {
  while (!stopping_) {
    if (!readable(listen_fd_, 200)) continue;
    const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC);
    if (fd < 0) continue;
    std::lock_guard<std::mutex> l(m_);
    threads_.emplace_back([this, fd] { serve(fd); });
  }
}

// One connection: HTTP requests for the page's files until it closes, or
// the upgrade to the page's WebSocket.
void HttpServer::serve(int fd) {
  boost::asio::io_context ioc;
  tcp::socket socket(ioc, tcp::v4(), fd);
  beast::flat_buffer buffer;
  try {
    while (!stopping_) {
      if (!readable(fd, 500)) continue;
      Request req;
      beast::error_code ec;
      http::read(socket, buffer, req, ec);
      if (ec) break;  // closed, or not HTTP
      ++requests_;
      if (beast::websocket::is_upgrade(req) && req.target() == "/ws") {
        beast::websocket::stream<tcp::socket> ws(std::move(socket));
        ws.accept(req);
        auto page = std::make_shared<Page>();
        for (auto& m : hello_()) page->q.push_back(std::move(m));
        {
          std::lock_guard<std::mutex> l(m_);
          pages_.push_back(page);
        }
        ws.text(true);
        while (!stopping_) {
          std::string msg;
          {
            std::unique_lock<std::mutex> l(page->m);
            page->cv.wait_for(l, std::chrono::milliseconds(500), [&] { return !page->q.empty() || stopping_; });
            if (page->q.empty()) continue;
            msg = std::move(page->q.front());
            page->q.pop_front();
          }
          ws.write(boost::asio::buffer(msg), ec);
          if (ec) break;  // the page went
        }
        if (!ec) ws.close(beast::websocket::close_code::going_away, ec);
        std::lock_guard<std::mutex> l(m_);
        pages_.erase(std::remove(pages_.begin(), pages_.end(), page), pages_.end());
        return;
      }
      std::string target(req.target());
      target = target.substr(0, target.find('?'));
      if (target == "/") target = "/index.html";
      http::response<http::string_body> res;
      res.version(req.version());
      res.keep_alive(req.keep_alive());
      res.set(http::field::server, "magdot-view");
      res.set(http::field::cache_control, "no-store");
      const fs::path file = fs::path(web_dir_) / target.substr(1);
      std::ifstream in(file, std::ios::binary);
      if (req.method() != http::verb::get || target.find("..") != std::string::npos || !in ||
          !fs::is_regular_file(file)) {
        res.result(http::status::not_found);
        res.set(http::field::content_type, "text/plain");
        res.body() = "not found\n";
      } else {
        std::ostringstream body;
        body << in.rdbuf();
        res.result(http::status::ok);
        res.set(http::field::content_type, content_type(file.string()));
        res.body() = body.str();
      }
      res.prepare_payload();
      http::write(socket, res, ec);
      if (ec || !req.keep_alive()) break;
    }
  } catch (const std::exception&) {
    // A connection that breaks mid-request or mid-handshake ends here alone.
  }
}

}  // namespace magdot::view
