// The Reader (private to load/): turns the YAML nodes of one model file into a Model,
// remembering the file for every location. reader.cpp reads the document and its top-level
// sections, reader_sections.cpp the lists and mappings of model pieces, and
// reader_expressions.cpp every expression, rebuilt and measured under the limits.
#pragma once

#include "load/loader.hpp"

#include <yaml-cpp/yaml.h>

#include <map>
#include <set>
#include <string>
#include <vector>

namespace mechgen::load_detail {

using GiNaC::ex;

/// Turns YAML nodes into model pieces, remembering the file for every location.
class Reader {
 public:
  /// What a parameter and a coordinate share in the file.
  struct NamedNumber {
    std::string name, text, unit, doc;
    GiNaC::numeric value;
    SourceLocation where;
  };
  Reader(std::string path, std::string text) : path_(std::move(path)), text_(std::move(text)) {}

  Model read();

 private:
  SourceLocation at(const YAML::Node& node) const {
    const YAML::Mark mark = node.Mark();
    return {path_, mark.line + 1, mark.column + 1};
  }
  /// Where the text of a scalar starts: after the quote of a quoted scalar.
  SourceLocation text_at(const YAML::Node& node) const {
    SourceLocation where = at(node);
    if (node.IsScalar() && node.Tag() == "!") ++where.column;
    return where;
  }
  [[noreturn]] void fail(const YAML::Node& node, const std::string& message,
                         const std::string& text = "") const {
    throw ModelError(at(node), message, text);
  }
  std::string scalar(const YAML::Node& node, const std::string& what) const {
    if (!node.IsDefined() || node.IsNull()) fail(node, "missing " + what);
    if (!node.IsScalar()) fail(node, what + " must be a single value");
    return node.Scalar();
  }
  const YAML::Node required(const YAML::Node& map, const std::string& key,
                            const std::string& context) const {
    const YAML::Node node = map[key];
    if (!node.IsDefined() || node.IsNull()) fail(map, context + " has no '" + key + "'");
    return node;
  }
  void check_keys(const YAML::Node& map, const std::set<std::string>& allowed,
                  const std::string& context) const;
  void check_structure(const YAML::Node& root) const;
  void check_count(const YAML::Node& collection, size_t limit, const std::string& what) const;
  std::string plain_name(const YAML::Node& node, const std::string& what) const;
  void declare(const YAML::Node& node, const std::string& name, const ex& value);
  ex expression(const YAML::Node& node, const std::string& what) const { return measured(node, what).value; }

  /// An expression rebuilt from GiNaC's parse of its text with every literal and definition
  /// still a placeholder symbol: the tree size it has with the definitions substituted
  /// (counted without expanding) and whether it is free of parameters and coordinates.
  struct Built {
    ex value;
    size_t size = 1;
    bool constant = false;
    long degree = 0;  ///< total polynomial degree in the symbols, a function call counting its argument's
  };
  Built rebuild(const ex& e, const GiNaC::exmap& literals, int depth) const;
  Built finish(const ex& value, size_t size, bool constant, long degree) const;
  /// An expression of the model file, checked (check_expression_text, then rebuild()).
  Built measured(const YAML::Node& node, const std::string& what) const;

  void read_parameters(const YAML::Node& list, Model& model);
  void read_coordinates(const YAML::Node& list, std::vector<Coordinate>& out);
  void read_definitions(const YAML::Node& map);
  std::vector<ex> vector3(const YAML::Node& value, const std::string& what,
                          const std::string& offending = "") const;
  GiNaC::matrix matrix3(const YAML::Node& value, const std::string& what) const;
  GiNaC::matrix rotation(const YAML::Node& value, const std::string& what) const;
  void read_frames(const YAML::Node& map, Model& model);
  void read_points(const YAML::Node& map, Model& model);
  NamedNumber read_named_number(const YAML::Node& item, const std::string& what, const std::string& number_key) const;
  void read_constraints(const YAML::Node& list, Model& model);
  void read_point_pair(const YAML::Node& pair, const std::string& usage, const Model& model,
                       Constraint& constraint) const;
  void read_bodies(const YAML::Node& list, Model& model);
  void read_references(const YAML::Node& map, Model& model);
  void read_sensitivities(const YAML::Node& map, Model& model) const;
  void check_closure_depends(const Model& model) const;

  // the top-level sections, in the order read() reads them (reader.cpp)
  YAML::Node read_document() const;
  void read_symbols(YAML::Node& root, Model& model);
  void read_geometry(YAML::Node& root, Model& model);
  void read_options(YAML::Node& root, Model& model);
  void read_kinematics_settings(YAML::Node& root, Model& model);
  void read_forward_kinematics(const YAML::Node& fk, Model& model) const;

  std::string path_, text_;
  mutable GiNaC::symtab symbols_;  ///< names → parameter/coordinate symbols and definition placeholders
  std::set<std::string> names_;
  std::map<std::string, SourceLocation> declared_at_;
  /// definition placeholders → their values; literal placeholders, reused by every expression
  std::map<ex, Built, GiNaC::ex_is_less> definitions_;
  mutable std::vector<GiNaC::symbol> literal_symbols_;  ///< mechgen_n<k>, also in symbols_
  std::string link_model_ = "lumped";  ///< the default for links without their own model
};

}  // namespace mechgen::load_detail
