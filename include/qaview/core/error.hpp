#pragma once
/// @file
/// Typed errors thrown by qaview. Every loader throws one of these with a
/// message that names the file and the field, key, line or feature at fault,
/// so that a user can fix the input without reading the code.

#include <stdexcept>
#include <string>

namespace qaview {

/// Base of every error qaview throws on purpose. Catch this to handle them all.
class Error : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// A file could not be read or written (missing, unreadable, no space, ...).
class IoError : public Error {
public:
  IoError(std::string path, const std::string& what) : Error(path + ": " + what), path_(std::move(path)) {}
  /// The file at fault.
  const std::string& path() const noexcept { return path_; }

private:
  std::string path_;
};

/// Input whose content is malformed or out of range.
/// The message has the form `file: where: what`, e.g.
/// `map.yaml: key 'resolution': must be > 0 (got -1)`.
class FormatError : public Error {
public:
  FormatError(std::string path, std::string where, const std::string& what)
      : Error(path + ": " + where + ": " + what), path_(std::move(path)), where_(std::move(where)) {}
  /// The file at fault (may be a pseudo-name such as `<string>`).
  const std::string& path() const noexcept { return path_; }
  /// The field, key, line or feature at fault, e.g. `line 12` or `features[3]`.
  const std::string& where() const noexcept { return where_; }

private:
  std::string path_;
  std::string where_;
};

/// An options struct or argument holds a value out of range.
/// The message names the parameter, e.g. `GibbsOptions::sweeps: must be > 0`.
class InvalidArgument : public Error {
public:
  InvalidArgument(std::string parameter, const std::string& what)
      : Error(parameter + ": " + what), parameter_(std::move(parameter)) {}
  /// The parameter at fault.
  const std::string& parameter() const noexcept { return parameter_; }

private:
  std::string parameter_;
};

/// A long computation was cancelled through its cancel flag.
class Cancelled : public Error {
public:
  Cancelled() : Error("cancelled") {}
};

}  // namespace qaview
