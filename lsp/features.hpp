#pragma once
// The LSP requests on one document, as functions of its text and lang/'s analyses: each takes
// the request's params and gives the result (docs/lsp.md, "Capabilities"). No protocol state here.
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "document.hpp"
#include "lang/checker.hpp"
#include "lang/lint.hpp"
#include "lang/name_index.hpp"
#include "lang/parser.hpp"

namespace sbs::lsp {

using json = nlohmann::json;

/// A request whose params are wrong (the -32602 answer), or one refused (-32803).
struct request_error : std::runtime_error {
  request_error(int code, const std::string& what) : std::runtime_error(what), code(code) {}
  int code;
};

/// What the handlers read about one text: the syntax tree, the checked model, the names.
struct analysis {
  parse_result parsed;
  sbs::model model;
  sbs::diagnostics check_diagnostics;
  bool checked = false;  ///< no syntax or checker error: the model is complete
  name_index names;
};

/// Parses and checks `text` (no lint): cheap, done on demand for each new text.
std::shared_ptr<const analysis> analyse(const std::string& text, const std::string& file);

/// One document as the handlers see it.
struct document_view {
  const std::string& uri;
  const text_snapshot& text;
  const analysis& a;
  position_encoding encoding;
  /// lint of this very text, if the diagnostics worker already has it (else computed).
  std::shared_ptr<const lint_result> lint;
};

/// `textDocument/publishDiagnostics` params for a lint result on `text`.
json diagnostics_params(const lint_result& r, const text_snapshot& text, const std::string& uri,
                        position_encoding e, int version);
/// The whole `textDocument/publishDiagnostics` notification for those params, as the text
/// nlohmann's dump() gives (sorted keys), written directly: a 1000-behavior file has tens of
/// thousands of related notes, and building them as json objects took longer than linting.
std::string diagnostics_message(const lint_result& r, const text_snapshot& text, const std::string& uri,
                                position_encoding e, int version);

json hover(const document_view& d, const json& params);
json definition(const document_view& d, const json& params);
json references(const document_view& d, const json& params);
json document_symbols(const document_view& d, const json& params);
json completion(const document_view& d, const json& params);
json formatting(const document_view& d, const json& params);
json prepare_rename(const document_view& d, const json& params);
json rename(const document_view& d, const json& params);
json code_actions(const document_view& d, const json& params);

/// The file name lang/ is given for a document URI (`file:///a/b.sbs` -> `/a/b.sbs`).
std::string file_of_uri(const std::string& uri);

}  // namespace sbs::lsp
