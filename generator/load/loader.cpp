// The load stage's entry points: load_model and parse_model (which hand the text to the
// Reader, reader.hpp), ModelError and its compiler-style message, and the Model's small
// look-ups. The pieces: numbers.cpp, expression_text.cpp, names.cpp, reader*.cpp.
#include "load/loader.hpp"

#include "load/reader.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

namespace mechgen {

ModelError::ModelError(SourceLocation where, const std::string& message,
                       const std::string& offending_text)
    : std::runtime_error(message), where_(std::move(where)), offending_text_(offending_text) {}

std::string to_string(const SourceLocation& where) {
  return where.file + ":" + std::to_string(where.line) + ":" + std::to_string(where.column);
}

std::string ModelError::formatted() const {
  std::ostringstream out;
  out << to_string(where_) << ": error: " << what();
  // a hostile file's offending text may be 50 000 characters, or hold control bytes
  if (!offending_text_.empty()) {
    std::string shown;
    for (char c : offending_text_.substr(0, 80))
      shown += (c == '\n' || c == '\r' || c == '\t') ? ' ' : (static_cast<unsigned char>(c) < 32 || c == 127) ? '?' : c;
    out << ": '" << shown << (offending_text_.size() > 80 ? "..." : "") << "'";
  }
  return out.str();
}

const Frame* Model::find_frame(const std::string& name) const {
  for (const Frame& f : frames)
    if (f.name == name) return &f;
  return nullptr;
}

size_t Model::closure_equations() const {
  size_t n = 0;
  for (const Constraint& c : constraints) n += c.kind == Constraint::Kind::coincident ? 3 : 1;
  return n;
}

std::vector<std::string> Model::groups() const {
  std::vector<std::string> result;
  for (const Body& b : bodies)
    if (!b.group.empty() && std::find(result.begin(), result.end(), b.group) == result.end())
      result.push_back(b.group);
  return result;
}

const Point* Model::find_point(const std::string& name) const {
  for (const Point& p : points)
    if (p.name == name) return &p;
  return nullptr;
}

SourceLocation stage_location(const Model& model) {
  if (!model.constraints.empty()) return model.constraints.front().where;
  return {model.file, 1, 1};
}

std::string stage_text(const Model& model) {
  const SourceLocation where = stage_location(model);
  size_t begin = 0;
  for (int line = 1; line < where.line && begin != std::string::npos; ++line) {
    begin = model.file_content.find('\n', begin);
    if (begin != std::string::npos) ++begin;
  }
  if (begin == std::string::npos || begin >= model.file_content.size()) return "";
  const size_t end = std::min(model.file_content.find('\n', begin), model.file_content.size());
  std::string text = model.file_content.substr(begin, end - begin);
  const size_t first = text.find_first_not_of(" \t-");
  const size_t last = text.find_last_not_of(" \t\r");
  return first == std::string::npos ? "" : text.substr(first, last - first + 1);
}

Model parse_model(const std::string& text, const std::string& path) {
  return load_detail::Reader(path, text).read();
}

Model load_model(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  // no "error:" in the text: the command line adds its own prefix ("mechgen: error: ")
  if (!file) throw std::runtime_error("cannot read the model file " + path + ": " + std::strerror(errno));
  std::ostringstream content;
  content << file.rdbuf();
  return parse_model(content.str(), path);
}

}  // namespace mechgen
