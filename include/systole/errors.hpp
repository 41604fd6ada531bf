// The exception hierarchy of systole. Library code never exits or aborts on
// bad input: it throws one of these, with a message that names the offending
// file, line and element. The CLI maps them to exit codes (README).
#pragma once
#include <stdexcept>
#include <string>

namespace systole {

/// Base of every error systole throws on purpose.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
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
