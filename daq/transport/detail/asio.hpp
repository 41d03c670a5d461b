#pragma once
// Boost 1.74's asio/awaitable.hpp uses std::exchange without including <utility> (fixed in later
// Boost); every rheo file includes Asio through here.
// clang-format off: the order is the point (sorting put Asio first and broke the build)
#include <utility>
#include <boost/asio.hpp>
// clang-format on
