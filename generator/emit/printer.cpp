#include "emit/printer.hpp"

#include <stdexcept>

namespace mechgen {

void Printer::outdent() {
  if (indentation_ < 2) throw std::logic_error("Printer: outdent without indent");
  indentation_ -= 2;
}

void Printer::print(const std::string& text, const Vars& vars) {
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '$') {
      const size_t end = text.find('$', i + 1);
      if (end == std::string::npos) throw std::logic_error("Printer: unmatched $ in " + text);
      const std::string name = text.substr(i + 1, end - i - 1);
      i = end;
      if (name.empty()) {
        text_ += '$';
        at_line_start_ = false;
        continue;
      }
      const auto value = vars.find(name);
      if (value == vars.end()) throw std::logic_error("Printer: no value for $" + name + "$");
      if (at_line_start_ && !value->second.empty()) text_.append(static_cast<size_t>(indentation_), ' ');
      text_ += value->second;
      if (!value->second.empty()) at_line_start_ = value->second.back() == '\n';
      continue;
    }
    if (c == '\n') {
      text_ += c;
      at_line_start_ = true;
      continue;
    }
    if (at_line_start_) text_.append(static_cast<size_t>(indentation_), ' ');
    at_line_start_ = false;
    text_ += c;
  }
}

}  // namespace mechgen
