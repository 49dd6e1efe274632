/// \file errors.h
/// \brief The exceptions fitconnect throws. Algorithmic outcomes (outliers, open ends) are data in
/// Result, never exceptions.
#pragma once

#include <stdexcept>
#include <string>

namespace fitconnect {

/// Bad data or a bad argument: the message names the source (file and line where known) and why.
class InvalidInput : public std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

/// A file could not be opened, read or written. The message names the file and the reason.
class IoError : public std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A limit the caller set was reached (Options::max_operations): the run stopped early and
/// produced no result. The message says which limit and how to raise it.
class LimitExceeded : public std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A broken internal guarantee (degree > 2, a one-sided link, a curve that is not simple): a bug in
/// fitconnect, never a property of the input. Thrown instead of returning silent garbage.
class InternalError : public std::logic_error {
  using std::logic_error::logic_error;
};

}  // namespace fitconnect
