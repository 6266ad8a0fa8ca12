#include "params.hpp"

#include <cstdint>
#include <limits>

#include "features.hpp"

namespace sbs::lsp {
namespace {

constexpr int invalid_params = -32602;

// What a JSON value is, in the words of the message: "a number", "null".
std::string kind_of(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null: return "null";
    case nlohmann::json::value_t::object: return "an object";
    case nlohmann::json::value_t::array: return "an array";
    case nlohmann::json::value_t::string: return "a string";
    case nlohmann::json::value_t::boolean: return "a boolean";
    case nlohmann::json::value_t::number_float: return "a number with a fraction";
    case nlohmann::json::value_t::number_integer:
    case nlohmann::json::value_t::number_unsigned: return "a number";
    default: return "something else";
  }
}

}  // namespace

void param::wrong(std::string_view expected) const {
  throw request_error(invalid_params, where_ + ": expected " + std::string(expected) + ", got " + kind_of(*j_));
}

param param::operator[](std::string_view key) const {
  if (!j_->is_object()) wrong("an object");
  auto it = j_->find(key);
  if (it == j_->end()) throw request_error(invalid_params, where_ + "." + std::string(key) + ": missing");
  return {*it, where_ + "." + std::string(key)};
}

param param::operator[](std::size_t i) const {
  return {j_->at(i), where_ + "[" + std::to_string(i) + "]"};
}

bool param::has(std::string_view key) const {
  if (!j_->is_object()) return false;
  auto it = j_->find(key);
  return it != j_->end() && !it->is_null();
}

std::size_t param::size() const {
  if (!j_->is_array()) wrong("an array");
  return j_->size();
}

std::string param::string() const {
  if (!j_->is_string()) wrong("a string");
  return j_->get<std::string>();
}

int param::integer() const {
  if (!j_->is_number_integer()) wrong("a whole number");
  if (j_->is_number_unsigned() ? j_->get<std::uint64_t>() > static_cast<std::uint64_t>(std::numeric_limits<int>::max())
                               : j_->get<std::int64_t>() < std::numeric_limits<int>::min() ||
                                     j_->get<std::int64_t>() > std::numeric_limits<int>::max())
    throw request_error(invalid_params, where_ + ": " + j_->dump() + " is out of range");
  return j_->get<int>();
}

bool param::boolean() const {
  if (!j_->is_boolean()) wrong("true or false");
  return j_->get<bool>();
}

}  // namespace sbs::lsp
