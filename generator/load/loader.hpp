// The loader: a model file (YAML + expressions) → a Model with source locations.
//
// Every problem is reported as a ModelError carrying file:line:column and the offending
// text; nothing is derived from a model that did not load completely.
#pragma once

#include "model/model.hpp"

#include <cstddef>
#include <functional>
#include <optional>
#include <new>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace mechgen {

/// What the loader accepts at most: every model file beyond one of these is a located
/// ModelError, so that no later stage (GiNaC, derivation, the C++ compiler) meets input it
/// cannot finish with. docs/model-format.md ("Limits") gives the reason for each value.
namespace limits {
inline constexpr std::size_t file_bytes = 1 << 20;        ///< the largest real model is 5 KB
inline constexpr std::size_t yaml_nodes = 200000;         ///< scalars + collections, aliases counted each time
inline constexpr std::size_t parameters = 1000;           ///< real models: 8 to ~50
inline constexpr std::size_t definitions = 1000;
inline constexpr std::size_t frames = 1000;
inline constexpr std::size_t points = 1000;
inline constexpr std::size_t bodies = 1000;
inline constexpr std::size_t constraints = 100;           ///< each is ≥ 1 closure equation
inline constexpr std::size_t actuated = 100;              ///< real models: 3 to 6
inline constexpr std::size_t dependent = 100;             ///< real models: 3 to 20
inline constexpr std::size_t name_chars = 64;             ///< a C identifier's significant length
inline constexpr std::size_t expression_chars = 4096;     ///< the longest real one is ~100
inline constexpr int nesting = 32;                        ///< ( ) and function calls
inline constexpr int sign_run = 3;                        ///< consecutive unary + / -
inline constexpr std::size_t literal_digits = 40;         ///< more than double's 17 + a margin
inline constexpr long literal_exponent = 400;             ///< double's range is 1e-324 .. 1e308
inline constexpr long power_exponent = 64;                ///< |n| of a constant exponent x^n
inline constexpr std::size_t number_bits = 1100;          ///< an exact constant's numerator/denominator
inline constexpr std::size_t expression_nodes = 5000;     ///< tree size after substituting definitions
inline constexpr long expression_degree = 32;             ///< polynomial degree, the same (derivation expands)
inline constexpr int max_iterations = 1000;               ///< forward_kinematics.max_iterations
}  // namespace limits

/// A problem in the text of one expression, at a byte offset into it.
struct ExpressionTextError {
  std::size_t offset = 0;
  std::string message;
  std::string token;  ///< the offending token
};

/// A numeric literal of an expression: where it is in the text.
struct NumberToken {
  std::size_t offset = 0, length = 0;
};

/// The lexical pre-check every expression passes before GiNaC parses it (no recursion, linear
/// time): the characters, the lengths of the text, names and literals, the nesting depth,
/// runs of signs, operator/operand order, every name known (`is_known`) or `pi`, every call
/// a function of the table with its number of arguments, and exponents: a literal exponent
/// at most limits::power_exponent in magnitude, no `a^b^c` and no `^` inside an exponent.
/// Returns the first problem; `numbers` (if given) receives the literals.
std::optional<ExpressionTextError> check_expression_text(
    std::string_view text, const std::function<bool(std::string_view)>& is_known,
    std::vector<NumberToken>* numbers = nullptr);

/// Why `name` may not name a parameter, coordinate or definition ("" when it may): C and C++
/// keywords and alternative tokens, the macros a kernel's headers may define, names with a
/// leading `_` or a `__`, names beginning with mechgen (any case), and the generated code's
/// own local names (one list in names.cpp, kept in step with generator/emit/).
std::string reserved_name_reason(const std::string& name);

/// Why `name` may not name a model ("" when it may): a lower-case C identifier of at most
/// limits::name_chars characters that is no reserved name, kernel name or generated file name.
std::string model_name_reason(const std::string& name);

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

/// Where an error that a later stage finds in the model is reported: at its constraints (the
/// closure every derived quantity comes from), or at the top of the file.
SourceLocation stage_location(const Model& model);

/// The text of the model file's line at stage_location (trimmed), shown as the offending text
/// of an error a later stage finds.
std::string stage_text(const Model& model);

/// Runs a stage of the pipeline on `model`. An exception from inside it that carries no location
/// of its own (GiNaC's "division by zero" on a degenerate model, say) becomes a ModelError at
/// stage_location, so that every model error starts with FILE:LINE:COL; running out of memory
/// stays what it is.
template <typename Stage>
auto located(const Model& model, const std::string& stage, Stage&& run) -> decltype(run()) {
  try {
    return run();
  } catch (const ModelError&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& error) {
    throw ModelError(stage_location(model), "cannot " + stage + " this model (" + error.what() + ")", stage_text(model));
  }
}

/// Reads and checks a model file; throws ModelError (or std::runtime_error when unreadable).
Model load_model(const std::string& path);

/// Parses a model from text; `path` is used in locations only.
Model parse_model(const std::string& text, const std::string& path);

/// A decimal or integer literal ("0.218", "-3", "1e-10", "3/4") as an exact rational: at most
/// limits::literal_digits digits, an exponent within ±limits::literal_exponent, and a value
/// that is 0 or a finite double not below the smallest subnormal. `why` says what is wrong.
bool parse_exact_number(const std::string& text, GiNaC::numeric& value, std::string* why = nullptr);

}  // namespace mechgen
