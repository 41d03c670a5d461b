#pragma once
// Boost 1.74's asio/awaitable.hpp uses std::exchange without including <utility> (fixed in later
// Boost); every rheo file includes Asio through here.
#include <boost/asio.hpp>
#include <utility>
