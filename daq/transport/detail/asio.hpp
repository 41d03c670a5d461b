#pragma once
// Boost 1.74's asio/awaitable.hpp uses std::exchange without including <utility> (fixed in later
// Boost); every rheo file includes Asio through here.
// The order is the point: sorted, Asio came first and the build broke.
// clang-format off
#include <utility>
#include <boost/asio.hpp>
// clang-format on
