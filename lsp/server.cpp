#include "server.hpp"

#include <signal.h>

#include <atomic>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <thread>

#include "features.hpp"
#include "framing.hpp"
#include "params.hpp"

namespace sbs::lsp {

namespace {

// JSON-RPC and LSP error codes.
enum error_code : int {
  parse_error = -32700,
  invalid_request = -32600,
  method_not_found = -32601,
  invalid_params = -32602,
  internal_error = -32603,
  server_not_initialized = -32002,
};

void log(const std::string& s) { std::fprintf(stderr, "sbs lsp: %s\n", s.c_str()); }

// Deepest nesting of arrays and objects in a JSON text (strings skipped). nlohmann's parser
// and destructor recurse, so a frame of a million '[' would overflow the stack: such a frame is
// refused before it is parsed (LSP messages nest less than ten deep).
constexpr int max_json_depth = 256;
bool too_deep(const std::string& body) {
  int depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < body.size(); ++i) {
    char c = body[i];
    if (in_string) {
      if (c == '\\') ++i;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > max_json_depth) return true;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return false;
}

std::string dump(const json& j) { return j.dump(-1, ' ', false, json::error_handler_t::replace); }

// One open document. `generation` counts texts, so the worker knows when its result is stale.
struct document {
  std::shared_ptr<const text_snapshot> text;
  int version = 0;
  std::uint64_t generation = 0;
  std::shared_ptr<const analysis> analysed;       ///< for `generation`, made on demand
  std::uint64_t lint_generation = 0;
  std::shared_ptr<const lint_result> lint;        ///< the worker's, for `lint_generation`
};

class server {
 public:
  server(int in, int out, const server_options& o)
      : options_(o), reader_(in, o.max_frame_bytes), writer_(new frame_writer(out, o.output_queue)) {}

  int run() {
    std::thread worker([this] { diagnose_loop(); });
    std::string body;
    while (!exiting_) {
      auto r = reader_.next(body);
      if (r == frame_reader::result::eof) break;
      if (r == frame_reader::result::broken) {
        log("skipped a frame: " + body);
        continue;
      }
      if (r == frame_reader::result::too_large) {  // said to the client too: its request is lost
        log("refused a frame: " + body);
        fail(nullptr, invalid_request, body);
        continue;
      }
      handle_frame(body);
    }
    {
      std::lock_guard lk(mu_);
      stop_worker_ = true;
      if (running_cancel_) running_cancel_->store(true);
    }
    cv_.notify_all();
    worker.join();
    if (writer_->drain_and_stop(options_.exit_drain_s)) delete writer_;
    // else: the writer thread is blocked on a client that never reads; it dies with the process
    return shutdown_ ? 0 : 1;
  }

 private:
  void respond(const json& id, json result) {
    writer_->send(dump({{"jsonrpc", "2.0"}, {"id", id}, {"result", std::move(result)}}));
  }
  void fail(const json& id, int code, const std::string& message) {
    writer_->send(dump({{"jsonrpc", "2.0"}, {"id", id}, {"error", {{"code", code}, {"message", message}}}}));
  }

  void handle_frame(const std::string& body) {
    if (too_deep(body)) {
      fail(nullptr, parse_error, "JSON nested deeper than " + std::to_string(max_json_depth));
      return;
    }
    json msg = json::parse(body, nullptr, false);
    if (msg.is_discarded()) {
      fail(nullptr, parse_error, "malformed JSON");
      return;
    }
    if (!msg.is_object() || !msg.contains("method") || !msg["method"].is_string()) {
      if (msg.is_object() && msg.contains("id") && !msg.contains("method")) return;  // a response to us: none expected
      json id = msg.is_object() && msg.contains("id") ? msg["id"] : json(nullptr);
      fail(id, invalid_request, "not a JSON-RPC request or notification");
      return;
    }
    std::string method = msg["method"];
    bool is_request = msg.contains("id");
    json id = is_request ? msg["id"] : json(nullptr);
    if (is_request && !(id.is_number_integer() || id.is_string())) {
      fail(nullptr, invalid_request, "the id must be a number or a string");
      return;
    }
    json params = msg.contains("params") ? msg["params"] : json::object();
    if (method == "exit") {
      exiting_ = true;
      return;
    }
    if (!initialized_ && method != "initialize") {
      if (is_request) fail(id, server_not_initialized, "the server is not initialized yet");
      return;
    }
    if (shutdown_) {
      if (is_request) fail(id, invalid_request, "the server is shutting down");
      return;
    }
    try {
      if (is_request) {
        auto result = request(method, params);
        if (result.second) respond(id, std::move(result.first));
        else fail(id, method_not_found, "unknown method " + method);
      } else {
        notification(method, params);
      }
    } catch (const request_error& e) {
      if (is_request) fail(id, e.code, e.what());
      else log(method + ": " + e.what());
    } catch (const json::exception& e) {  // a shape no param check caught: said without the library's tag
      std::string what = e.what();
      if (what.rfind("[json.exception.", 0) == 0 && what.find("] ") != std::string::npos) what.erase(0, what.find("] ") + 2);
      if (is_request) fail(id, invalid_params, "bad parameters of " + method + ": " + what);
      else log(method + ": bad parameters: " + what);
    } catch (const std::exception& e) {
      if (is_request) fail(id, internal_error, e.what());
      else log(method + ": " + e.what());
    }
  }

  std::pair<json, bool> request(const std::string& method, const json& params) {
    if (method == "initialize") return {initialize(params), true};
    if (method == "shutdown") {
      shutdown_ = true;
      return {nullptr, true};
    }
    static const std::map<std::string, std::function<json(const document_view&, const json&)>> on_doc{
        {"textDocument/hover", hover},
        {"textDocument/definition", definition},
        {"textDocument/references", references},
        {"textDocument/documentSymbol", document_symbols},
        {"textDocument/completion", completion},
        {"textDocument/formatting", formatting},
        {"textDocument/prepareRename", prepare_rename},
        {"textDocument/rename", rename},
        {"textDocument/codeAction", code_actions},
    };
    auto it = on_doc.find(method);
    if (it == on_doc.end()) return {nullptr, false};
    auto uri = params_of(params)["textDocument"]["uri"].string();
    std::shared_ptr<const text_snapshot> text;
    std::shared_ptr<const analysis> a;
    std::shared_ptr<const lint_result> lint;
    {
      std::lock_guard lk(mu_);
      auto d = docs_.find(uri);
      if (d == docs_.end()) throw request_error(invalid_params, "document not open: " + uri);
      text = d->second.text;
      if (!d->second.analysed) d->second.analysed = analyse(text->text(), file_of_uri(uri));
      a = d->second.analysed;
      if (d->second.lint_generation == d->second.generation) lint = d->second.lint;
    }
    return {it->second(document_view{uri, *text, *a, encoding_, lint}, params), true};
  }

  json initialize(const json& params) {
    if (initialized_) throw request_error(invalid_request, "initialize was already called");
    encoding_ = position_encoding::utf16;
    if (params.contains("capabilities") && params["capabilities"].contains("general") &&
        params["capabilities"]["general"].contains("positionEncodings"))
      for (auto& e : params["capabilities"]["general"]["positionEncodings"])
        if (e == "utf-8") encoding_ = position_encoding::utf8;
    initialized_ = true;
    return {{"capabilities",
             {{"positionEncoding", encoding_ == position_encoding::utf8 ? "utf-8" : "utf-16"},
              {"textDocumentSync", {{"openClose", true}, {"change", 2}}},
              {"hoverProvider", true},
              {"definitionProvider", true},
              {"referencesProvider", true},
              {"documentSymbolProvider", true},
              {"completionProvider", {{"triggerCharacters", {" ", "(", ">"}}}},
              {"documentFormattingProvider", true},
              {"renameProvider", {{"prepareProvider", true}}},
              {"codeActionProvider", {{"codeActionKinds", {"quickfix"}}}}}},
            {"serverInfo", {{"name", "sbs"}}}};
  }

  void set_text(const std::string& uri, std::string text, int version) {
    auto snap = std::make_shared<const text_snapshot>(std::move(text));
    std::lock_guard lk(mu_);
    auto& d = docs_[uri];
    d.text = std::move(snap);
    d.version = version;
    d.generation = ++generations_;
    d.analysed.reset();
    if (std::find(dirty_.begin(), dirty_.end(), uri) == dirty_.end()) dirty_.push_back(uri);
    // The analysis of this document's older text is of no use now: stop it (its result would
    // be dropped as stale anyway) so the worker gets to the new text at once.
    if (running_cancel_ && running_uri_ == uri) running_cancel_->store(true);
    cv_.notify_all();
  }

  void notification(const std::string& method, const json& params) {
    const param p = params_of(params);
    if (method == "textDocument/didOpen") {
      auto td = p["textDocument"];
      set_text(td["uri"].string(), td["text"].string(), td.has("version") ? td["version"].integer() : 0);
    } else if (method == "textDocument/didChange") {
      auto uri = p["textDocument"]["uri"].string();
      int version = p["textDocument"].has("version") ? p["textDocument"]["version"].integer() : 0;
      std::shared_ptr<const text_snapshot> snap;
      {
        std::lock_guard lk(mu_);
        auto d = docs_.find(uri);
        if (d == docs_.end()) throw request_error(invalid_params, "didChange of a document not open: " + uri);
        snap = d->second.text;
      }
      std::string text = snap->text();
      auto changes = p["contentChanges"];
      for (std::size_t i = 0; i < changes.size(); ++i) {
        auto c = changes[i];
        if (!c.has("range")) {
          text = c["text"].string();
        } else {
          auto r = c["range"];
          apply_change(text, *snap, {r["start"]["line"].integer(), r["start"]["character"].integer()},
                       {r["end"]["line"].integer(), r["end"]["character"].integer()}, c["text"].string(), encoding_);
        }
        if (i + 1 < changes.size()) snap = std::make_shared<const text_snapshot>(text);
      }
      set_text(uri, std::move(text), version);
    } else if (method == "textDocument/didClose") {
      auto uri = p["textDocument"]["uri"].string();
      {
        std::lock_guard lk(mu_);
        docs_.erase(uri);
        dirty_.erase(std::remove(dirty_.begin(), dirty_.end(), uri), dirty_.end());
        if (running_cancel_ && running_uri_ == uri) running_cancel_->store(true);
      }
      writer_->publish(uri, dump({{"jsonrpc", "2.0"},
                                  {"method", "textDocument/publishDiagnostics"},
                                  {"params", {{"uri", uri}, {"diagnostics", json::array()}}}}));
    }
    // initialized, $/cancelRequest, $/setTrace, didSave, unknown ones: nothing to do
  }

  // The worker: lints the newest text of each changed document, publishes if still newest.
  void diagnose_loop() {
    std::unique_lock lk(mu_);
    while (true) {
      cv_.wait(lk, [&] { return stop_worker_ || !dirty_.empty(); });
      if (stop_worker_) return;
      std::string uri = dirty_.front();
      dirty_.pop_front();
      auto& d = docs_[uri];
      auto text = d.text;
      auto generation = d.generation;
      int version = d.version;
      auto enc = encoding_;
      auto cancel = std::make_shared<std::atomic<bool>>(false);
      running_cancel_ = cancel;
      running_uri_ = uri;
      lk.unlock();
      std::shared_ptr<const lint_result> result;
      std::string message;
      try {
        lint_options opt;
        opt.cancel = cancel.get();
        result = std::make_shared<const lint_result>(lint_source(text->text(), file_of_uri(uri), opt));
        message = diagnostics_message(*result, *text, uri, enc, version);
      } catch (const lint_bdd::cancelled&) {  // a newer text came: it is queued already
        lk.lock();
        running_cancel_.reset();
        continue;
      } catch (const std::exception& e) {  // e.g. out of memory: this text goes undiagnosed
        log("lint of " + uri + " failed: " + e.what());
        lk.lock();
        running_cancel_.reset();
        continue;
      }
      lk.lock();
      running_cancel_.reset();
      auto it = docs_.find(uri);
      if (it == docs_.end() || it->second.generation != generation) continue;  // stale: newer text queued
      it->second.lint = result;
      it->second.lint_generation = generation;
      writer_->publish(uri, std::move(message));
    }
  }

  server_options options_;
  frame_reader reader_;
  frame_writer* writer_;  ///< owned; leaked on purpose when stuck on a client that never reads
  position_encoding encoding_ = position_encoding::utf16;
  bool initialized_ = false, shutdown_ = false, exiting_ = false;

  std::mutex mu_;  ///< guards docs_, dirty_, stop_worker_
  std::condition_variable cv_;
  std::map<std::string, document> docs_;
  std::deque<std::string> dirty_;
  std::uint64_t generations_ = 0;
  bool stop_worker_ = false;
  /// The worker's analysis under way: set its flag to stop it (lint_options::cancel).
  std::shared_ptr<std::atomic<bool>> running_cancel_;
  std::string running_uri_;
};

}  // namespace

int serve(int in_fd, int out_fd, const server_options& options) {
  ::signal(SIGPIPE, SIG_IGN);  // a client gone is a failed write, not a dead server
  server s(in_fd, out_fd, options);
  return s.run();
}

}  // namespace sbs::lsp
