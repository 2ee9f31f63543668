#pragma once
// Errors raised at file and configuration boundaries ("file:field: reason").

#include <stdexcept>
#include <string>

namespace ink {

/// An error in a file or a configuration. what() reads "file:field: reason".
class Error : public std::runtime_error {
 public:
  Error(std::string file, std::string field, std::string reason)
      : std::runtime_error(compose(file, field, reason)),
        file_(std::move(file)),
        field_(std::move(field)),
        reason_(std::move(reason)) {}

  const std::string& file() const { return file_; }
  const std::string& field() const { return field_; }
  const std::string& reason() const { return reason_; }

 private:
  static std::string compose(const std::string& f, const std::string& k, const std::string& r) {
    std::string s = f.empty() ? "<memory>" : f;
    if (!k.empty()) s += ":" + k;
    return s + ": " + r;
  }
  std::string file_, field_, reason_;
};

}  // namespace ink
