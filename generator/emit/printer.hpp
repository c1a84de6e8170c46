// A small text printer in the manner of protobuf's io::Printer: named $var$ substitution
// and scoped indentation, so that the emitter never concatenates code or counts braces.
#pragma once

#include <map>
#include <string>

namespace mechgen {

class Printer {
 public:
  using Vars = std::map<std::string, std::string>;

  /// Appends `text`, replacing every $name$ by vars[name] ("$$" is a literal "$"), and
  /// indenting each new line by the current indentation. Unknown names are a logic error.
  void print(const std::string& text, const Vars& vars = {});

  void indent() { indentation_ += 2; }
  void outdent();

  /// Indents for the lifetime of the object.
  class Scope {
   public:
    explicit Scope(Printer& printer) : printer_(printer) { printer_.indent(); }
    ~Scope() { printer_.outdent(); }
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

   private:
    Printer& printer_;
  };

  const std::string& text() const { return text_; }

 private:
  std::string text_;
  int indentation_ = 0;
  bool at_line_start_ = true;
};

}  // namespace mechgen
