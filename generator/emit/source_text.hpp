// Model text on its way into emitted source: every string of a model file that reaches a
// generated file goes through one of these, so that no model text can become code.
#pragma once

#include <string>

namespace mechgen {

/// `text` made safe inside a // or /* */ comment of C and C++: one line (control characters,
/// newlines included, become spaces), no "*/" or "/*", no backslash (a line splice at the end of a
/// // comment), no "??" (a trigraph in C99).
std::string comment_text(const std::string& text);

/// The contents of a C/C++ string literal (without the quotes) that reads back as `text`:
/// backslashes, quotes and control characters escaped, "??" broken up.
std::string string_literal_text(const std::string& text);

}  // namespace mechgen
