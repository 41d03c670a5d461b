#pragma once
#include <cstddef>
#include <stdexcept>
#include <string>

namespace rheo {

// Where in an input a problem was found. Every field that is known is named in the message, so
// that the person who wrote the file can go straight to it.
struct InputLocation {
  std::string file;      // path as the user gave it
  std::size_t line = 0;  // 1-based; 0 = not line-oriented (a TOML key, a whole file)
  std::string field;     // column name, TOML key path, or command-line option
};

// Bad input: a file, a field or an option that does not hold what was expected.
// what() reads "FILE:LINE: column 'Fn_N': expected a finite number, got 'abc'".
class InputError : public std::runtime_error {
 public:
  InputError(InputLocation where, const std::string& problem);
  const InputLocation& where() const noexcept { return where_; }
  const std::string& problem() const noexcept { return problem_; }

 private:
  InputLocation where_;
  std::string problem_;
};

std::string format_location(const InputLocation& where);

}  // namespace rheo
