#pragma once
// A request's params read with their place: a missing key or a value of the wrong type is a
// request_error (-32602) that says where and what was wrong ("params.textDocument.uri:
// expected a string"), not the JSON library's words.
#include <cstddef>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace sbs::lsp {

/// One value of a message and its path from `params` (keys by '.', array items by [i]).
class param {
 public:
  /// The whole of `root`, called `where` ("params").
  param(const nlohmann::json& root, std::string where) : j_(&root), where_(std::move(where)) {}

  /// Member `key`; throws when this is not an object or `key` is missing.
  param operator[](std::string_view key) const;
  /// Item `i` of an array (i < size()).
  param operator[](std::size_t i) const;
  /// Whether this is an object that has `key` (and it is not null).
  bool has(std::string_view key) const;
  /// The items of an array; throws when this is not one.
  std::size_t size() const;

  std::string string() const;  ///< throws unless a string
  int integer() const;         ///< throws unless a whole number that fits an int
  bool boolean() const;        ///< throws unless true or false
  const nlohmann::json& json() const { return *j_; }
  const std::string& where() const { return where_; }

 private:
  [[noreturn]] void wrong(std::string_view expected) const;
  const nlohmann::json* j_;
  std::string where_;
};

/// A request's `params` as a param.
inline param params_of(const nlohmann::json& params) { return {params, "params"}; }

}  // namespace sbs::lsp
