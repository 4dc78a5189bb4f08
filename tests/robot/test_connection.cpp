// The TCP layer of the link on loopback: frames cross, a closed peer is noticed, a peer that
// sends garbage is dropped with the decoder's reason.
#include <gtest/gtest.h>
#include <sys/socket.h>

#include <chrono>

#include "vigor/controller_link/connection.hpp"

namespace vigor::controller_link {
namespace {

using namespace std::chrono_literals;

struct Pair {
  Connection server, client;
};

Pair connect_pair() {
  Socket listener = listen_tcp("127.0.0.1", 0);
  const uint16_t port = bound_port(listener);
  EXPECT_GT(port, 0);
  Socket c = connect_tcp("127.0.0.1", port, 1000ms);
  Socket s = accept_tcp(listener, 1000ms);
  EXPECT_TRUE(s.valid());
  return {Connection(std::move(s), "client"), Connection(std::move(c), "server")};
}

std::vector<Message> receive_until(Connection& c, size_t count) {
  std::vector<Message> all;
  for (int i = 0; i < 100 && all.size() < count && c.open(); ++i) {
    auto got = c.receive(20ms);
    all.insert(all.end(), got.begin(), got.end());
  }
  return all;
}

TEST(LinkConnection, FramesCrossWithOwnSequences) {
  auto [server, client] = connect_pair();
  EXPECT_EQ(server.send(State{}), 1u);
  EXPECT_EQ(server.send(State{}), 2u);
  const auto got = receive_until(client, 2);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[1].sequence, 2u);
  Command c;
  c.state_sequence = got[1].sequence;
  EXPECT_EQ(client.send(c), 1u);
  const auto back = receive_until(server, 1);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(std::get<Command>(back[0].payload).state_sequence, 2u);
}

TEST(LinkConnection, NoticesAClosedPeer) {
  auto [server, client] = connect_pair();
  client.close("test");
  for (int i = 0; i < 50 && server.open(); ++i) server.receive(10ms);
  EXPECT_FALSE(server.open());
  EXPECT_EQ(server.error(), "peer closed the connection");
  EXPECT_EQ(server.send(State{}), 0u);
}

TEST(LinkConnection, DropsAPeerThatSendsGarbage) {
  Socket listener = listen_tcp("127.0.0.1", 0);
  Socket raw = connect_tcp("127.0.0.1", bound_port(listener), 1000ms);
  Connection server(accept_tcp(listener, 1000ms), "raw");
  const char junk[] = "GET / HTTP/1.1\r\nHost: x\r\n\r\n";
  ASSERT_GT(::send(raw.fd(), junk, sizeof junk, MSG_NOSIGNAL), 0);
  for (int i = 0; i < 50 && server.open(); ++i) server.receive(10ms);
  EXPECT_FALSE(server.open());
  EXPECT_NE(server.error().find("protocol error: bad magic"), std::string::npos) << server.error();
}

TEST(LinkConnection, ConnectToAClosedPortThrows) {
  uint16_t port = 0;
  {
    Socket listener = listen_tcp("127.0.0.1", 0);
    port = bound_port(listener);
  }
  EXPECT_THROW(connect_tcp("127.0.0.1", port, 500ms), std::runtime_error);
}

}  // namespace
}  // namespace vigor::controller_link
