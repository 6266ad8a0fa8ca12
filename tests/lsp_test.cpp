// `sbs lsp` driven over pipes the way an editor drives it: a whole session on the paper's file,
// then every robustness case of docs/lsp.md. Deadlines only guard against hangs; no verdict depends
// on how fast the machine is.
#include <doctest/doctest.h>

#include <cstdio>
#include <fstream>
#include <atomic>
#include <regex>
#include <set>
#include <thread>

#include "lang/lint.hpp"
#include "lang_test_util.hpp"
#include "lsp_client.hpp"

using sbs::test::json;
using sbs::test::lsp_client;

namespace {

std::string sbs_path() { return std::string(SBS_BINARY_DIR) + "/sbs"; }
const std::string uri = "file:///tmp/lsp-test/yamada-saito.sbs";

json at(int line, int character) {
  return {{"textDocument", {{"uri", uri}}}, {"position", {{"line", line}, {"character", character}}}};
}

// 0-based line and byte column of the n-th occurrence of `what` on the line containing `marker`.
std::pair<int, int> find_in_line(const std::string& text, const std::string& marker, const std::string& what) {
  int line = 0;
  std::size_t start = 0;
  while (true) {
    auto nl = text.find('\n', start);
    auto l = text.substr(start, nl == std::string::npos ? std::string::npos : nl - start);
    if (l.find(marker) != std::string::npos) return {line, static_cast<int>(l.find(what))};
    if (nl == std::string::npos) break;
    start = nl + 1;
    ++line;
  }
  FAIL("marker not found: " << marker);
  return {-1, -1};
}

// Applies LSP text edits (byte = character on ASCII text) to `text`, last first.
std::string apply_edits(std::string text, json edits) {
  auto offset = [&](const json& p) {
    std::size_t at = 0;
    for (int l = 0; l < p["line"].get<int>(); ++l) at = text.find('\n', at) + 1;
    return at + p["character"].get<std::size_t>();
  };
  std::vector<std::tuple<std::size_t, std::size_t, std::string>> es;
  for (auto& e : edits) es.emplace_back(offset(e["range"]["start"]), offset(e["range"]["end"]), e["newText"]);
  std::sort(es.rbegin(), es.rend());
  for (auto& [a, b, t] : es) text.replace(a, b - a, t);
  return text;
}

std::string run_sbs_fmt(const std::string& text) {
  std::string path = std::string(SBS_BINARY_DIR) + "/lsp_test_fmt.sbs";
  std::ofstream(path, std::ios::binary) << text;
  REQUIRE(std::system((sbs_path() + " fmt " + path + " 2>/dev/null").c_str()) == 0);
  auto out = sbs::test::read_text(path);
  std::remove(path.c_str());
  return out;
}

}  // namespace

TEST_CASE("a whole editing session on the paper's file") {
  auto paper = sbs::test::read_text(sbs::test::paper_path());
  // The error: B-4's action misspelt.
  std::string text = std::regex_replace(paper, std::regex("then push-straight\n"), "then push-straigt\n",
                                        std::regex_constants::format_first_only);
  REQUIRE(text != paper);
  lsp_client c(sbs_path());
  auto init = c.initialize();
  auto& caps = init["result"]["capabilities"];
  CHECK(caps["positionEncoding"] == "utf-16");
  CHECK(caps["textDocumentSync"]["change"] == 2);
  CHECK(caps["renameProvider"]["prepareProvider"] == true);

  c.open(uri, text);
  auto diags = c.diagnostics(uri, 1)["diagnostics"];
  REQUIRE(diags.size() == 1);  // an error: lint's analyses wait until the file checks
  auto [bl, bc] = find_in_line(text, "B-4:", "push-straigt");
  CHECK(diags[0]["code"] == "unknown-name");
  CHECK(diags[0]["severity"] == 1);
  CHECK(diags[0]["source"] == "sbs");
  CHECK(diags[0]["range"] == json({{"start", {{"line", bl}, {"character", bc}}},
                                   {"end", {{"line", bl}, {"character", bc + 12}}}}));
  CHECK(diags[0]["message"].get<std::string>().find("did you mean `push-straight`") != std::string::npos);

  // The quick fix of the did-you-mean.
  auto fixes = c.response(c.request("textDocument/codeAction",
      {{"textDocument", {{"uri", uri}}}, {"range", diags[0]["range"]}, {"context", {{"diagnostics", diags}}}}));
  REQUIRE(fixes["result"].size() >= 1);
  auto fix = fixes["result"][0]["edit"]["changes"][uri];
  CHECK(apply_edits(text, fix) == paper);

  // Hover: a state's percept and threshold, an action's steps, a behavior's standing.
  auto [sl, sc] = find_in_line(text, "B-3:", "forward-object");
  auto h = c.response(c.request("textDocument/hover", at(sl, sc + 3)))["result"];
  std::string hv = h["contents"]["value"];
  CHECK(hv.find("forward-object") != std::string::npos);
  CHECK(hv.find("object-threshold") != std::string::npos);
  CHECK(hv.find("sensors 1 2 3 4") != std::string::npos);
  CHECK(h["range"]["start"] == json({{"line", sl}, {"character", sc}}));

  // Definition: from B-3's action to its declaration.
  auto [al, ac] = find_in_line(text, "B-3:", "push-clockwise");
  auto [dl, dc] = find_in_line(text, "push-clockwise        =", "push-clockwise");
  auto def = c.response(c.request("textDocument/definition", at(al, ac)))["result"];
  CHECK(def["uri"] == uri);
  CHECK(def["range"]["start"] == json({{"line", dl}, {"character", dc}}));
  // ... and from `extends SBS-1` to the set.
  auto [el, ec] = find_in_line(text, "sbs SBS-2", "SBS-1");
  auto [sl1, sc1] = find_in_line(text, "sbs SBS-1", "SBS-1");
  CHECK(c.response(c.request("textDocument/definition", at(el, ec)))["result"]["range"]["start"] ==
        json({{"line", sl1}, {"character", sc1}}));

  // Completion: actions after `then`, states and operators in the IF part.
  auto [tl, tc] = find_in_line(text, "B-3:", "then");
  auto items = c.response(c.request("textDocument/completion", at(tl, tc + 5)))["result"]["items"];
  std::set<std::string> labels;
  for (auto& i : items) labels.insert(i["label"]);
  CHECK(labels.count("push-clockwise"));
  CHECK(labels.count("go-ahead"));
  CHECK_FALSE(labels.count("forward-object"));
  items = c.response(c.request("textDocument/completion", at(sl, sc)))["result"]["items"];
  labels.clear();
  for (auto& i : items) labels.insert(i["label"]);
  CHECK(labels.count("left-light"));
  CHECK(labels.count("not"));
  CHECK_FALSE(labels.count("go-ahead"));

  // Fix the error by an incremental change: now every `sbs lint` finding is there.
  c.notify("textDocument/didChange",
           {{"textDocument", {{"uri", uri}, {"version", 2}}},
            {"contentChanges", {{{"range", diags[0]["range"]}, {"text", "push-straight"}}}}});
  diags = c.diagnostics(uri, 2)["diagnostics"];
  auto expected = sbs::lint_source(paper, "yamada-saito.sbs").diagnostics;
  REQUIRE(diags.size() == expected.size());
  REQUIRE(expected.size() > 5);
  bool related = false;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    CHECK(diags[i]["code"] == expected[i].code);
    CHECK(diags[i]["range"]["start"]["line"] == expected[i].pos.line - 1);
    CHECK(diags[i]["range"]["start"]["character"] == expected[i].pos.column - 1);
    CHECK(diags[i]["severity"] == (expected[i].severity == sbs::severity::error ? 1 : expected[i].severity == sbs::severity::warning ? 2 : 3));
    if (!expected[i].notes.empty()) {
      REQUIRE(diags[i].contains("relatedInformation"));
      CHECK(diags[i]["relatedInformation"].size() == expected[i].notes.size());
      CHECK(diags[i]["relatedInformation"][0]["location"]["range"]["start"]["line"] == expected[i].notes[0].pos.line - 1);
      related = true;
    }
  }
  CHECK(related);

  // Hover on a behavior of a file that checks: sets, rank, wins, dead or not.
  auto [b14l, b14c] = find_in_line(paper, "B-14:", "B-14");
  hv = c.response(c.request("textDocument/hover", at(b14l, b14c)))["result"]["contents"]["value"];
  CHECK(hv.find("`SBS-3`: rank") != std::string::npos);
  CHECK(hv.find("**dead**") != std::string::npos);  // lint's dead-rule B-14
  auto [b3l, b3c] = find_in_line(paper, "B-3:", "B-3");
  hv = c.response(c.request("textDocument/hover", at(b3l, b3c)))["result"]["contents"]["value"];
  CHECK(hv.find("`SBS-2`: rank") != std::string::npos);
  CHECK(hv.find("live") != std::string::npos);
  // A recognizer parameter: value, unit, default.
  auto [pl, pc] = find_in_line(paper, "  t_M   = 300 s", "t_M");
  hv = c.response(c.request("textDocument/hover", at(pl, pc)))["result"]["contents"]["value"];
  CHECK(hv.find("300 s") != std::string::npos);
  CHECK(hv.find("default") != std::string::npos);

  // A coverage-gap cube becomes a behavior at the end of its set.
  auto gap = std::find_if(diags.begin(), diags.end(), [](auto& d) { return d["code"] == "coverage-gap"; });
  REQUIRE(gap != diags.end());
  auto acts = c.response(c.request("textDocument/codeAction",
      {{"textDocument", {{"uri", uri}}}, {"range", (*gap)["range"]}, {"context", {{"diagnostics", json::array({*gap})}}}}))["result"];
  REQUIRE(acts.size() >= 1);
  auto added = apply_edits(paper, acts[0]["edit"]["changes"][uri]);
  CHECK(added.find("  B-20: if not forward-object and left-object then go-ahead\n}") != std::string::npos);
  auto after = sbs::lint_source(added, "x.sbs");
  CHECK_FALSE(sbs::has_errors(after.diagnostics));
  CHECK(after.coverage[0].uncovered < sbs::lint_source(paper, "x.sbs").coverage[0].uncovered);

  // References: every use of `following`.
  auto [fl, fc] = find_in_line(paper, "B-10:", "following");
  auto refs = c.response(c.request("textDocument/references",
      {{"textDocument", {{"uri", uri}}}, {"position", {{"line", fl}, {"character", fc}}},
       {"context", {{"includeDeclaration", true}}}}))["result"];
  CHECK(refs.size() == 5);  // its declaration, B-10, B-13, B-16, B-17

  // Document symbols: the sets with their behaviors.
  auto syms = c.response(c.request("textDocument/documentSymbol", {{"textDocument", {{"uri", uri}}}}))["result"];
  bool sbs1 = false;
  for (auto& s : syms)
    if (s["name"] == "SBS-1") {
      sbs1 = true;
      REQUIRE(s["children"].size() == 5);
      CHECK(s["children"][2]["name"] == "B-3");
    }
  CHECK(sbs1);

  // Formatting = `sbs fmt`, on a messy version of the file.
  std::string messy = std::regex_replace(paper, std::regex("  B-1: if"), "B-1:   if");
  messy = std::regex_replace(messy, std::regex("forward = 1 2 3 4"), "forward=1   2 3 4");
  REQUIRE(messy != paper);
  c.notify("textDocument/didChange",
           {{"textDocument", {{"uri", uri}, {"version", 3}}}, {"contentChanges", {{{"text", messy}}}}});
  auto edits = c.response(c.request("textDocument/formatting",
      {{"textDocument", {{"uri", uri}}}, {"options", {{"tabSize", 2}, {"insertSpaces", true}}}}))["result"];
  REQUIRE(edits.size() == 1);
  CHECK(apply_edits(messy, edits) == run_sbs_fmt(messy));
  c.notify("textDocument/didChange",
           {{"textDocument", {{"uri", uri}, {"version", 4}}}, {"contentChanges", {{{"text", paper}}}}});

  // Rename a state at every use; refused when the name is taken or not an identifier.
  auto [rl, rc] = find_in_line(paper, "B-7:", "back-object");
  auto prep = c.response(c.request("textDocument/prepareRename", at(rl, rc + 2)))["result"];
  CHECK(prep["placeholder"] == "back-object");
  auto params = at(rl, rc);
  params["newName"] = "rear-object";
  auto ren = c.response(c.request("textDocument/rename", params))["result"]["changes"][uri];
  CHECK(ren.size() == 2);  // declaration and B-7
  auto renamed = apply_edits(paper, ren);
  CHECK(renamed == std::regex_replace(paper, std::regex("back-object "), "rear-object "));
  params["newName"] = "left-object";
  CHECK(c.response(c.request("textDocument/rename", params))["error"]["code"] == -32803);
  params["newName"] = "not";
  CHECK(c.response(c.request("textDocument/rename", params))["error"]["code"] == -32803);
  params["newName"] = "bad--name";
  CHECK(c.response(c.request("textDocument/rename", params))["error"]["code"] == -32803);

  // Closing clears the diagnostics.
  c.notify("textDocument/didClose", {{"textDocument", {{"uri", uri}}}});
  while (c.diagnostics(uri)["diagnostics"].size() != 0) {}

  CHECK(c.response(c.request("shutdown"))["result"].is_null());
  c.notify("exit");
  CHECK(c.wait_exit() == 0);
}

TEST_CASE("push-group: completion offers the groups; rename of the group follows it") {
  std::string text = sbs::test::read_text(sbs::test::paper_path());
  text.replace(text.find("  right   = 5\n"), 14, "  right   = 5\n  front = 1 2 3 4\n");
  text.replace(text.find("  cycle = 100 ms\n"), 17, "  cycle = 100 ms\n  push-group = front\n");
  lsp_client c(sbs_path());
  c.initialize();
  c.open(uri, text);
  auto [pl, pc] = find_in_line(text, "push-group =", "front");
  auto items = c.response(c.request("textDocument/completion", at(pl, pc)))["result"]["items"];
  std::set<std::string> labels;
  for (auto& i : items) labels.insert(i["label"]);
  CHECK(labels.count("front"));
  CHECK(labels.count("back"));
  CHECK_FALSE(labels.count("cycle"));
  auto [gl, gc] = find_in_line(text, "  front = 1 2 3 4", "front");
  auto edit = c.response(c.request("textDocument/rename",
      {{"textDocument", {{"uri", uri}}}, {"position", {{"line", gl}, {"character", gc}}}, {"newName", "nose"}}));
  auto renamed = apply_edits(text, edit["result"]["changes"][uri]);
  CHECK(renamed.find("  nose = 1 2 3 4\n") != std::string::npos);
  CHECK(renamed.find("push-group = nose\n") != std::string::npos);
  c.response(c.request("shutdown"));
  c.notify("exit");
  CHECK(c.wait_exit() == 0);
}

TEST_CASE("positions count in the negotiated unit on lines with non-ASCII text") {
  // One line: a description with non-ASCII before the misspelt state.
  std::string text = sbs::test::read_text(sbs::test::paper_path()) +
                     "\nsbs SBS-9 \"über-set \xF0\x9F\xA4\x96\" extends SBS-1 { B-30: if forward-objet then stop }\n";
  auto [line, byte] = find_in_line(text, "sbs SBS-9", "forward-objet");
  for (bool utf8 : {false, true}) {
    lsp_client c(sbs_path());
    auto init = c.initialize(utf8);
    CHECK(init["result"]["capabilities"]["positionEncoding"] == (utf8 ? "utf-8" : "utf-16"));
    c.open(uri, text);
    auto diags = c.diagnostics(uri, 1)["diagnostics"];
    REQUIRE(diags.size() >= 1);
    // ü is 2 bytes / 1 UTF-16 unit, the robot emoji 4 bytes / 2 units.
    int expected = utf8 ? byte : byte - 1 - 2;
    CHECK(diags[0]["range"]["start"] == json({{"line", line}, {"character", expected}}));
    CHECK(diags[0]["range"]["end"]["character"] == expected + 13);
    // And the other way: a hover at that position finds the name.
    auto h = c.response(c.request("textDocument/hover", at(line, expected + 1)));
    CHECK(h["result"]["range"]["start"]["character"] == expected);
    c.response(c.request("shutdown"));
    c.notify("exit");
    CHECK(c.wait_exit() == 0);
  }
}

TEST_CASE("bad input gets the protocol's answer and the server goes on") {
  lsp_client c(sbs_path());
  // Before initialize: -32002.
  CHECK(c.response(c.request("textDocument/hover", at(0, 0)))["error"]["code"] == -32002);
  c.initialize();
  // Malformed JSON: -32700 with id null.
  c.write_raw(lsp_client::frame("{\"jsonrpc\": \"2.0\", \"id\": 7, \"method\": "));
  CHECK(c.response_to(nullptr)["error"]["code"] == -32700);
  // JSON nested a million deep (it would overflow a recursive parser's stack): -32700.
  c.write_raw(lsp_client::frame(std::string(1000000, '[') + std::string(1000000, ']')));
  CHECK(c.response_to(nullptr)["error"]["code"] == -32700);
  // A broken header (misspelt, then not a number, then a line without a colon) is skipped.
  c.write_raw("Content-Lenght: 20\r\n\r\n{\"jsonrpc\": \"2.0\"}  ");
  c.write_raw("Content-Length: twelve\r\n\r\n{}");
  c.write_raw("garbage\r\n\r\n");
  // Not a request: -32600.
  c.write_raw(lsp_client::frame("[1, 2, 3]"));
  CHECK(c.response_to(nullptr)["error"]["code"] == -32600);
  // Unknown request: -32601; unknown notification: ignored.
  c.notify("$/unknownNotification", {{"x", 1}});
  c.notify("workspace/whatever");
  CHECK(c.response(c.request("sbs/nonsense"))["error"]["code"] == -32601);
  // Bad parameters: -32602.
  CHECK(c.response(c.request("textDocument/hover", {{"textDocument", {{"uri", uri}}}}))["error"]["code"] == -32602);
  CHECK(c.response(c.request("textDocument/hover", {{"textDocument", 5}}))["error"]["code"] == -32602);
  CHECK(c.response(c.request("textDocument/hover", at(0, 0)))["error"]["code"] == -32602);  // not open
  c.notify("textDocument/didChange", {{"textDocument", {{"uri", "file:///nowhere.sbs"}}}, {"contentChanges", 3}});
  // Still serving: a real request is answered.
  c.open(uri, "default go\n");
  auto d = c.diagnostics(uri, 1)["diagnostics"];
  CHECK(d.size() >= 1);
  // A 50 MB document: diagnosed (the parser's size limit), then the server goes on.
  std::string big(50u << 20, ' ');
  for (std::size_t i = 0; i + 12 < big.size(); i += 4096) big.replace(i, 12, "# a comment\n");
  c.open("file:///big.sbs", big);
  auto bd = c.diagnostics("file:///big.sbs", 1)["diagnostics"];
  REQUIRE(bd.size() == 1);
  CHECK(bd[0]["message"].get<std::string>().find("too large") != std::string::npos);
  json one_char = {{"start", {{"line", 0}, {"character", 0}}}, {"end", {{"line", 0}, {"character", 1}}}};
  json change = {{"range", one_char}, {"text", "#"}};
  c.notify("textDocument/didChange", {{"textDocument", {{"uri", "file:///big.sbs"}, {"version", 2}}},
                                      {"contentChanges", json::array({change})}});
  CHECK(c.diagnostics("file:///big.sbs", 2)["diagnostics"].size() == 1);
  c.notify("textDocument/didClose", {{"textDocument", {{"uri", "file:///big.sbs"}}}});
  CHECK(c.response(c.request("textDocument/documentSymbol", {{"textDocument", {{"uri", uri}}}}))["result"].size() == 1);
  // After shutdown, requests are refused; exit then exits 0.
  c.response(c.request("shutdown"));
  CHECK(c.response(c.request("textDocument/hover", at(0, 0)))["error"]["code"] == -32600);
  c.notify("exit");
  CHECK(c.wait_exit() == 0);
}

TEST_CASE("bad parameters are answered with the place and what was wrong, not the JSON library's words") {
  lsp_client c(sbs_path());
  c.initialize();
  auto paper = sbs::test::read_text(sbs::test::paper_path());
  c.open(uri, paper);
  auto [rl, rc] = find_in_line(paper, "B-7:", "back-object");  // a state: renamable, has references
  const json here = {{"line", rl}, {"character", rc}};
  auto message = [&](const std::string& method, const json& params) {
    auto r = c.response(c.request(method, params));
    CHECK(r["error"]["code"] == -32602);
    auto m = r["error"]["message"].get<std::string>();
    CHECK(m.find("json.exception") == std::string::npos);
    return m;
  };
  CHECK(message("textDocument/hover", {{"textDocument", {{"uri", 5}}}, {"position", {{"line", 0}, {"character", 0}}}}) ==
        "params.textDocument.uri: expected a string, got a number");
  CHECK(message("textDocument/hover", {{"textDocument", 5}}) == "params.textDocument: expected an object, got a number");
  CHECK(message("textDocument/hover", {{"position", {{"line", 0}, {"character", 0}}}}) == "params.textDocument: missing");
  CHECK(message("textDocument/hover", {{"textDocument", {{"uri", uri}}}}) == "params.position: missing");
  CHECK(message("textDocument/hover", {{"textDocument", {{"uri", uri}}}, {"position", {{"line", "0"}, {"character", 0}}}}) ==
        "params.position.line: expected a whole number, got a string");
  CHECK(message("textDocument/hover", {{"textDocument", {{"uri", uri}}}, {"position", {{"line", 0}, {"character", 1e12}}}}) ==
        "params.position.character: expected a whole number, got a number with a fraction");
  CHECK(message("textDocument/hover", {{"textDocument", {{"uri", uri}}}, {"position", {{"line", 0}, {"character", 1ll << 40}}}}) ==
        "params.position.character: 1099511627776 is out of range");
  CHECK(message("textDocument/rename", {{"textDocument", {{"uri", uri}}}, {"position", here}, {"newName", true}}) ==
        "params.newName: expected a string, got a boolean");
  CHECK(message("textDocument/references", {{"textDocument", {{"uri", uri}}}, {"position", here},
                                            {"context", {{"includeDeclaration", "yes"}}}}) ==
        "params.context.includeDeclaration: expected true or false, got a string");
  CHECK(message("textDocument/codeAction", {{"textDocument", {{"uri", uri}}}, {"range", {{"start", {{"line", 0}}}}}}) ==
        "params.range.start.character: missing");
  c.response(c.request("shutdown"));
  c.notify("exit");
  CHECK(c.wait_exit() == 0);
}

TEST_CASE("a frame announcing 600 MB is refused at once with an error; the next request is answered") {
  lsp_client c(sbs_path());
  c.initialize();
  // Only the header: a server that waited for (or discarded) the 600 MB would never answer.
  c.write_raw("Content-Length: 600000000\r\n\r\n");
  auto refused = c.response_to(nullptr);
  CHECK(refused["error"]["code"] == -32600);
  CHECK(refused["error"]["message"].get<std::string>().find("600000000") != std::string::npos);
  // Resynchronised on the next Content-Length: a request right after it gets its answer.
  int id = c.request("shutdown");
  CHECK(c.response(id).contains("result"));
  c.notify("exit");
  CHECK(c.wait_exit() == 0);
}

TEST_CASE("exit without shutdown exits 1; the end of input ends the server") {
  {
    lsp_client c(sbs_path());
    c.initialize();
    c.notify("exit");
    CHECK(c.wait_exit() == 1);
  }
  {
    lsp_client c(sbs_path());
    c.initialize();
    c.close_stdin();
    CHECK(c.wait_exit() == 1);
  }
  {
    lsp_client c(sbs_path());  // exit before initialize is still an exit
    c.notify("exit");
    CHECK(c.wait_exit() == 1);
  }
}

namespace {
long rss_kib(int pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  return -1;
}
}  // namespace

TEST_CASE("a client that does not read: the server's memory stays bounded and nothing is lost") {
  lsp_client c(sbs_path());
  c.initialize();
  std::string big = sbs::test::big_rule_file(16, 250);
  c.open(uri, big);
  c.diagnostics(uri, 1);
  // Each answer is ~50 KB of symbols; 1200 of them unread would be 60 MB if queued without
  // bound, and their requests do not fit in a pipe, so the client's writes must block.
  const int n = 1200;
  long size = c.response(c.request("textDocument/documentSymbol", {{"textDocument", {{"uri", uri}}}})).dump().size();
  REQUIRE(size > 40000);
  long before = rss_kib(c.pid());
  std::atomic<int> sent{0};
  std::thread writer([&] {
    for (int i = 0; i < n; ++i) {
      c.request("textDocument/documentSymbol", {{"textDocument", {{"uri", uri}}}});
      ++sent;
    }
  });
  // Wait while the writer makes progress; it stalls once the pipes and the server's queue are
  // full (or finishes, if the machine drains faster than we think: the bound holds either way).
  int last = -1;
  while (sent < n && sent != last) {
    last = sent;
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
  long during = rss_kib(c.pid());
  MESSAGE("server RSS before " << before << " KiB, while unread " << during << " KiB; requests sent " << sent << " of " << n);
  CHECK(sent < n);  // the server stopped reading: back-pressure reached the client
  CHECK(during - before < 64L * size / 1024 * 3 + 16 * 1024);  // the bounded queue, not n answers
  // Now read: every answer arrives, in order.
  int first = 0;
  for (int i = 0; i < n; ++i) {
    auto m = c.next();
    REQUIRE(m);
    if (m->contains("method")) { --i; continue; }
    if (i == 0) first = (*m)["id"];
    CHECK((*m)["id"] == first + i);
  }
  writer.join();
  c.response(c.request("shutdown"));
  c.notify("exit");
  CHECK(c.wait_exit() == 0);
}
