// The expressions of a model file, checked under the limits: check_expression_text first,
// then GiNaC's parse with every literal and definition a placeholder symbol, rebuilt bottom-up
// (Reader::rebuild, Reader::finish) so that each power and constant is checked before it is
// computed, and the tree size and degree with the definitions substituted are measured.
#include "load/internal.hpp"
#include "load/reader.hpp"

#include <algorithm>
#include <cmath>

namespace mechgen::load_detail {

using GiNaC::numeric;

namespace {

/// A limit of an expression's value, found while rebuilding it.
struct ValueError {
  std::string message;
};

size_t bits(const numeric& integer) { return static_cast<size_t>(GiNaC::abs(integer).int_length()); }

}  // namespace

Reader::Built Reader::finish(const ex& value, size_t size, bool constant, long degree) const {
  if (degree > limits::expression_degree)
    throw ValueError{"an expression has a polynomial degree of at most " + std::to_string(limits::expression_degree) +
                     " with its definitions substituted (this one: " + std::to_string(degree) + ")"};
  if (size > limits::expression_nodes)
    throw ValueError{"an expression has at most " + std::to_string(limits::expression_nodes) +
                     " nodes with its definitions substituted (this one: more)"};
  if (GiNaC::is_a<GiNaC::power>(value) && GiNaC::is_a<numeric>(value.op(1))) {
    const numeric x = GiNaC::ex_to<numeric>(value.op(1));
    if (x.is_rational() && (GiNaC::abs(x.numer()) > limits::power_exponent || x.denom() > limits::power_exponent))
      throw ValueError{"a constant exponent is at most " + std::to_string(limits::power_exponent) +
                       " in magnitude, over a denominator of at most " + std::to_string(limits::power_exponent)};
  }
  if (constant) {
    if (GiNaC::is_a<numeric>(value)) {
      const numeric n = GiNaC::ex_to<numeric>(value);
      if (!n.is_real()) throw ValueError{"a constant is not a real number"};
      if (n.is_rational()) {
        if (bits(n.numer()) > limits::number_bits || bits(n.denom()) > limits::number_bits)
          throw ValueError{"a constant is too large or too small for a double"};
      } else if (!std::isfinite(n.to_double())) {
        throw ValueError{"a constant is too large for a double"};
      }
    } else {
      const ex approx = GiNaC::evalf(value);
      if (!GiNaC::is_a<numeric>(approx) || !GiNaC::ex_to<numeric>(approx).is_real())
        throw ValueError{"a constant is not a real number"};
      if (!std::isfinite(GiNaC::ex_to<numeric>(approx).to_double()))
        throw ValueError{"a constant is too large for a double"};
    }
  }
  return {value, size, constant, degree};
}

Reader::Built Reader::rebuild(const ex& e, const GiNaC::exmap& literals, int depth) const {
  if (depth > 4 * limits::nesting + 64) throw ValueError{"an expression nests too deeply"};
  if (GiNaC::is_a<GiNaC::symbol>(e)) {
    if (const auto it = literals.find(e); it != literals.end()) return finish(it->second, 1, true, 0);
    if (const auto it = definitions_.find(e); it != definitions_.end()) return it->second;
    return {e, 1, false, 1};
  }
  if (e.nops() == 0) return finish(e, 1, true, 0);  // a number the parser made (-1), pi
  if (GiNaC::is_a<GiNaC::power>(e)) {
    const Built base = rebuild(e.op(0), literals, depth + 1);
    const Built exponent = rebuild(e.op(1), literals, depth + 1);
    if (GiNaC::is_a<numeric>(exponent.value)) {
      const numeric x = GiNaC::ex_to<numeric>(exponent.value);
      const bool small = x.is_rational()
                             ? GiNaC::abs(x.numer()) <= limits::power_exponent && x.denom() <= limits::power_exponent
                             : x.is_real() && GiNaC::abs(x) <= limits::power_exponent;
      if (!small)
        throw ValueError{"a constant exponent is at most " + std::to_string(limits::power_exponent) +
                         " in magnitude, over a denominator of at most " + std::to_string(limits::power_exponent)};
    }
    long degree = base.degree + exponent.degree;  // x^y
    if (GiNaC::is_a<numeric>(exponent.value)) {
      const double x = std::fabs(GiNaC::ex_to<numeric>(exponent.value).to_double());  // ≤ 64
      degree = base.degree * static_cast<long>(std::ceil(x));
    }
    return finish(GiNaC::pow(base.value, exponent.value), 1 + base.size + exponent.size,
                  base.constant && exponent.constant, degree);
  }
  struct Children : GiNaC::map_function {
    const Reader& reader;
    const GiNaC::exmap& literals;
    int depth;
    bool product;
    size_t size = 1;
    bool constant = true;
    long degree = 0;
    Children(const Reader& r, const GiNaC::exmap& l, int d, bool p) : reader(r), literals(l), depth(d), product(p) {}
    ex operator()(const ex& child) override {
      const Built b = reader.rebuild(child, literals, depth + 1);
      size = std::min(size + b.size, limits::expression_nodes + 1);
      constant = constant && b.constant;
      degree = std::min(product ? degree + b.degree : std::max(degree, b.degree), 1L << 20);
      return b.value;
    }
  } children(*this, literals, depth, GiNaC::is_a<GiNaC::mul>(e));
  const ex value = e.map(children);
  return finish(value, children.size, children.constant, children.degree);
}

Reader::Built Reader::measured(const YAML::Node& node, const std::string& what) const {
  const std::string text = scalar(node, what);
  const SourceLocation start = text_at(node);
  std::vector<NumberToken> numbers;
  const auto known = [&](std::string_view name) {
    return !begins_with_mechgen(std::string(name)) && symbols_.count(std::string(name)) > 0;
  };
  if (const auto problem = check_expression_text(text, known, &numbers)) {
    SourceLocation where = start;
    where.column += static_cast<int>(problem->offset);
    throw ModelError(where, problem->message + " in " + what, text);
  }
  // GiNaC evaluates while it parses: it sees every literal and definition as a placeholder
  // symbol, so that rebuild() can check each power and constant before it is computed.
  std::string rewritten;
  GiNaC::exmap literals;
  size_t from = 0;
  for (size_t k = 0; k < numbers.size(); ++k) {
    while (literal_symbols_.size() <= k) {
      literal_symbols_.emplace_back("mechgen_n" + std::to_string(literal_symbols_.size()));
      symbols_[literal_symbols_.back().get_name()] = literal_symbols_.back();
    }
    rewritten += text.substr(from, numbers[k].offset - from) + literal_symbols_[k].get_name();
    from = numbers[k].offset + numbers[k].length;
    literals[literal_symbols_[k]] = numeric(text.substr(numbers[k].offset, numbers[k].length).c_str());
  }
  rewritten += text.substr(from);
  try {
    GiNaC::parser parse(symbols_, /*strict=*/true);
    const ex parsed = parse(rewritten);
    return rebuild(parsed, literals, 0);
  } catch (const ValueError& error) {
    throw ModelError(start, error.message + " in " + what, text);
  } catch (const std::exception& error) {
    std::string detail = error.what();
    detail = detail.substr(0, detail.find('\n'));
    if (detail.find("division by zero") != std::string::npos)
      throw ModelError(start, "division by zero in " + what, text);
    const auto colon = detail.find("column 0: ");
    if (colon != std::string::npos) detail = detail.substr(colon + 10);
    throw ModelError(start, "cannot parse " + what + " (" + detail + ")", text);
  }
}
}  // namespace mechgen::load_detail
