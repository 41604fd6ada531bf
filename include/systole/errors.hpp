// The exception hierarchy of systole. Library code never exits or aborts on
// bad input: it throws one of these, with a message that names the offending
// file, line and element. The CLI maps them to exit codes (README).
#pragma once
#include <stdexcept>
#include <string>
#include <string_view>

namespace systole {

/// A user's text for a message: quoted, and cut to about 80 characters (an
/// error must not echo a 100 KB argument or a million-digit number).
inline std::string quote_input(std::string_view text) {
  if (text.size() <= 80) return "\"" + std::string(text) + "\"";
  return "\"" + std::string(text.substr(0, 60)) + "...\" (" + std::to_string(text.size()) + " characters)";
}

/// Base of every error systole throws on purpose.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The command was asked for something contradictory or unsafe (an output
/// that would overwrite an input, two options that exclude each other, an
/// argument out of range). Nothing was computed or written. Exit 2.
class UsageError : public Error {
 public:
  using Error::Error;
};

/// The input (file, parameter, surface) is malformed or unsuitable. Exit 3.
class InvalidInput : public Error {
 public:
  using Error::Error;
};

/// A file could not be opened, read or written. Exit 3 for inputs.
class IoError : public Error {
 public:
  using Error::Error;
};

/// A numeric or resource limit was reached (precision cap, undecidable tie,
/// exponent out of range). Exit 4.
class NumericLimit : public Error {
 public:
  using Error::Error;
};

/// An algorithm needs a closed / orientable / manifold surface and was given
/// something else. It is invalid input for that algorithm. Exit 3.
class UnsupportedSurface : public InvalidInput {
 public:
  using InvalidInput::InvalidInput;
};

}  // namespace systole

/// Checks of a caller's arguments: throws InvalidInput(message) when `cond`
/// is false. The message names the element (an id, a value).
#define SYSTOLE_CHECK_ARGUMENT(cond, message)            \
  do {                                                   \
    if (!(cond)) throw ::systole::InvalidInput(message); \
  } while (false)

/// Invariants of systole's own structures: throws std::logic_error (a bug,
/// exit 1) naming the check, its file and line, and `message` (element ids).
#define SYSTOLE_ASSERT(cond, message)                                                                                                 \
  do {                                                                                                                                \
    if (!(cond))                                                                                                                      \
      throw std::logic_error(std::string(__FILE__) + ":" + std::to_string(__LINE__) + ": " #cond " failed: " + std::string(message)); \
  } while (false)

/// The same for checks too expensive for release builds (NDEBUG): those
/// are compiled out there, and the condition is not evaluated.
#ifdef NDEBUG
#define SYSTOLE_DEBUG_ASSERT(cond, message) \
  do {                                      \
  } while (false)
#else
#define SYSTOLE_DEBUG_ASSERT(cond, message) SYSTOLE_ASSERT(cond, message)
#endif
