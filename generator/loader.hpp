// The loader: a model file (YAML + expressions) → a Model with source locations.
//
// Every problem is reported as a ModelError carrying file:line:column and the offending
// text; nothing is derived from a model that did not load completely.
#pragma once

#include "model.hpp"

#include <stdexcept>
#include <string>

namespace mechgen {

/// A defect in a model file, located at the YAML node (or the character) that caused it.
class ModelError : public std::runtime_error {
 public:
  ModelError(SourceLocation where, const std::string& message, const std::string& offending_text);
  const SourceLocation& where() const { return where_; }
  /// "file:line:column: error: message: 'text'" — the form compilers use, so editors jump to it.
  std::string formatted() const;

 private:
  SourceLocation where_;
  std::string offending_text_;
};

/// Reads and checks a model file; throws ModelError (or std::runtime_error when unreadable).
Model load_model(const std::string& path);

/// Parses a model from text; `path` is used in locations only.
Model parse_model(const std::string& text, const std::string& path);

/// A decimal or integer literal ("0.218", "-3", "1e-10", "3/4") as an exact rational.
bool parse_exact_number(const std::string& text, GiNaC::numeric& value);

}  // namespace mechgen
