// `sbs generate-docs` (hidden, run by the build): man pages sbs(1), sbs-SUBCOMMAND(1) and bash
// and zsh completions from the CLI11 app itself, so the help texts are written once (in each
// subcommand's file); sbs(5) from the language page (docs/language.md) turned into roff.
#include <algorithm>
#include <filesystem>
#include <memory>
#include <regex>
#include <sstream>

#include <fmt/core.h>

#include "command.hpp"
#include "files.hpp"
#include "overwrite_guard.hpp"
#include "lang/file_reader.hpp"
#include "studio/session.hpp"

namespace sbs::cli {
namespace {

namespace fs = std::filesystem;

struct docgen_options {
  std::string man_dir, bash, zsh, language_md, version;
  /// Where the pages' reader finds the shipped files and the docs (cmake passes the prefix's).
  std::string data_dir = "/usr/share/sbs", doc_dir = "/usr/share/doc/sbs";
};

/// The installed places the pages name instead of the clone's (set from the options).
struct install_dirs {
  std::string data, doc;
};

/// Roff text: backslashes and hyphens escaped, no line starting with a control character.
std::string roff(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '\\') o += "\\e";
    else if (c == '-') o += "\\-";
    else o += c;
  }
  if (!o.empty() && (o[0] == '.' || o[0] == '\'')) o = "\\&" + o;
  return o;
}

/// Markdown's inline marks as roff fonts: `code` and **strong** bold, [text](url) as text.
std::string roff_inline(const std::string& s) {
  std::string t = std::regex_replace(s, std::regex(R"(\[([^\]]*)\]\([^)]*\))"), "$1");
  std::string o = roff(t);
  o = std::regex_replace(o, std::regex(R"(\*\*([^*]+)\*\*)"), "\\fB$1\\fR");
  o = std::regex_replace(o, std::regex(R"(`([^`]+)`)"), "\\fB$1\\fR");
  return o;
}

/// The value's placeholder in a synopsis: the type CLI11 prints, without its check ("INT");
/// a set of choices as the set ("{S1,S2,S3,S4,all}").
std::string metavar(const CLI::Option& op) {
  std::string t = op.get_type_name();
  if (auto brace = t.find(":{"); brace != std::string::npos && t.back() == '}') return t.substr(brace + 1);
  t = t.substr(0, t.find(':'));
  return t.empty() ? "VALUE" : t;
}

/// A flag's names as a person reads them: "-h, --help".
std::string flag_names(const CLI::Option& op) {
  return std::regex_replace(op.get_name(false, true), std::regex(","), ", ");
}

/// A command's footer (its --help ends with it) as man sections: paragraphs are the
/// DESCRIPTION; a line "Examples:", "Output:" or "Files:" opens EXAMPLES, OUTPUT or FILES,
/// its indented lines (an example's command, a column's meaning) kept as they are; in FILES a
/// line "--flag: what it writes" is an item under the flag's name.
std::string man_footer(const std::string& footer) {
  static const std::regex file_item(R"(^(--[a-z-]+(?: [A-Z]+)?): (.*)$)");
  std::string o;
  std::istringstream in(footer);
  bool verbatim = false, files = false;
  for (std::string line; std::getline(in, line);) {
    std::smatch item;
    if (line == "Examples:" || line == "Output:" || line == "Files:") {
      if (verbatim) o += ".fi\n.RE\n";
      verbatim = false;
      files = line == "Files:";
      o += line == "Examples:" ? ".SH EXAMPLES\n" : line == "Output:" ? ".SH OUTPUT\n" : ".SH FILES\n";
    } else if (files && std::regex_match(line, item, file_item)) {
      o += fmt::format(".TP\n\\fB{}\\fR\n{}\n", roff(item[1]), roff_inline(item[2]));
    } else if (line.rfind("  ", 0) == 0) {
      if (!verbatim) o += ".RS 4\n.nf\n";
      verbatim = true;
      o += roff(line.substr(2)) + "\n";
    } else {
      if (verbatim) o += ".fi\n.RE\n" + std::string(line.empty() ? "" : ".PP\n");  // text after an example
      verbatim = false;
      o += line.empty() ? ".PP\n" : roff_inline(line) + "\n";
    }
  }
  if (verbatim) o += ".fi\n.RE\n";
  return o;
}

std::vector<const CLI::App*> commands(const CLI::App& app) {
  return app.get_subcommands([](const CLI::App* s) { return !s->get_group().empty(); });
}

std::vector<const CLI::Option*> options_of(const CLI::App& cmd) {
  return cmd.get_options([](const CLI::Option* o) { return !o->get_group().empty(); });
}

std::string header(const std::string& name, int section, const std::string& version) {
  std::string up = name;
  for (auto& c : up) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  // .nh: no hyphenation, a name broken at its hyphen ("eight-ro- bots") cannot be copied; .ad l:
  // ragged right, unhyphenated lines justified gape. Not in sbs(5): its narrow table cells need
  // hyphenation to break long words.
  return fmt::format(".TH {} {} \"\" \"sbs {}\" \"sbs manual\"\n{}", roff(up), section, version,
                     section == 1 ? ".nh\n.ad l\n" : "");
}

// As README.md's "Exit codes" says them.
const char* exit_status =
    ".SH EXIT STATUS\n.TP\n0\nsuccess; also a run stopped by Ctrl\\-C or SIGTERM (the motors stopped, "
    "every output written)\n.TP\n1\nthe input has errors (or warnings with \\fB\\-\\-werror\\fR), a run "
    "failed its task, or an output could not be written (no partial file is left); also a batch "
    "(experiment, compare, improve) stopped by Ctrl\\-C or SIGTERM: it writes none of its files\n"
    ".TP\n2\nwrong usage, found before any work: an unknown flag, a number out of range, a missing or "
    "unreadable input, an output that is an input\n";

std::string as_installed(const std::string& s, const install_dirs& d);

std::string man_command(const CLI::App& cmd, const std::string& version, const install_dirs& dirs) {
  std::string name = "sbs-" + cmd.get_name();
  std::string o = header(name, 1, version);
  o += fmt::format(".SH NAME\n{} \\- {}\n", roff(name), roff(cmd.get_description()));
  o += fmt::format(".SH SYNOPSIS\n.B sbs {}\n", roff(cmd.get_name()));
  std::string opts;
  for (const auto* op : options_of(cmd)) {
    if (op->get_positional()) {
      std::string n = op->get_name();
      o += op->get_required() ? fmt::format("\\fI{}\\fR{}\n", roff(n), op->get_expected_max() > 1 ? "..." : "")
                              : fmt::format("[\\fI{}\\fR]\n", roff(n));
    } else {
      std::string flag = op->get_lnames().empty() ? op->get_name() : "--" + op->get_lnames()[0];
      bool value = op->get_expected_max() != 0;
      o += value ? fmt::format("[\\fB{}\\fR \\fI{}\\fR]\n", roff(flag), roff(metavar(*op)))
                 : fmt::format("[\\fB{}\\fR]\n", roff(flag));
    }
    std::string label = op->get_positional() ? "\\fI" + roff(op->get_name()) + "\\fR"
                                             : "\\fB" + roff(flag_names(*op)) + "\\fR";
    if (!op->get_positional() && op->get_expected_max() != 0 && !op->get_type_name().empty())
      label += " \\fI" + roff(metavar(*op)) + "\\fR";
    const std::string required = op->get_required() && !op->get_positional() ? " (required)" : "";
    opts += fmt::format(".TP\n{}\n{}{}\n", label, roff_inline(as_installed(op->get_description(), dirs)), required);
  }
  // The footer's description, examples and output; without one, the NAME line said it all.
  const std::string footer = man_footer(as_installed(cmd.get_footer(), dirs));
  const auto first = std::min({footer.find(".SH EXAMPLES"), footer.find(".SH OUTPUT"), footer.find(".SH FILES")});
  if (first != 0 && !footer.empty()) o += ".SH DESCRIPTION\n" + footer.substr(0, first);
  o += ".SH OPTIONS\n" + opts;
  if (first != std::string::npos) o += footer.substr(first);
  o += exit_status;
  o += ".SH SEE ALSO\n\\fBsbs\\fR(1), \\fBsbs\\fR(5)\n";
  return o;
}

std::string man_sbs(const CLI::App& app, const std::string& version, const install_dirs& dirs) {
  std::string o = header("sbs", 1, version);
  o += fmt::format(".SH NAME\nsbs \\- {}\n", roff(app.get_description().substr(app.get_description().find(':') + 2)));
  o += ".SH SYNOPSIS\n.B sbs\n\\fICOMMAND\\fR [\\fIOPTIONS\\fR]\n.br\n.B sbs \\-\\-version\n";
  o += ".SH DESCRIPTION\nOne executable: check, lint, format, explain and run rule files (\\fBsbs\\fR(5)) "
       "on the simulator or a Khepera, and run the paper's experiments. Each command has its own "
       "page, \\fBsbs\\-COMMAND\\fR(1), and its \\fB\\-\\-help\\fR.\n";
  o += ".SH COMMANDS\n";
  for (const auto* c : commands(app))
    o += fmt::format(".TP\n\\fBsbs {}\\fR\n{} (\\fBsbs\\-{}\\fR(1))\n", roff(c->get_name()), roff(c->get_description()),
                     roff(c->get_name()));
  o += exit_status;
  o += fmt::format(".SH FILES\n.TP\n\\fI{0}/rules/\\fR\nthe shipped rule files (yamada\\-saito.sbs: the paper's robots; "
                   "README.md: each construct with a command to try)\n"
                   ".TP\n\\fI{0}/scenarios/\\fR\nthe shipped scenarios (s1.toml .. s4\\-to\\-s3.toml)\n"
                   ".TP\n\\fI{0}/robots/\\fR\nthe shipped robot models (khepera.toml, e\\-puck.toml; also built in)\n"
                   ".TP\n\\fI{1}/\\fR\nthe documentation (README.md, tutorial.md, experiments.md, ...)\n",
                   roff(dirs.data), roff(dirs.doc));
  o += ".SH ENVIRONMENT\n.TP\n\\fBSBS_DATA_DIR\\fR\na folder whose \\fIscenarios\\fR, \\fIrules\\fR and "
       "\\fIrobots\\fR subfolders are searched for names before the shipped ones\n.TP\n\\fBSBS_SCENARIOS\\fR\na folder of "
       "scenarios searched first\n";
  o += ".SH SEE ALSO\n\\fBsbs\\fR(5)";
  for (const auto* c : commands(app)) o += fmt::format(", \\fBsbs\\-{}\\fR(1)", roff(c->get_name()));
  o += "\n";
  return o;
}

/// A Markdown table (its rows, header first, the `| --- |` line left out) as a tbl table:
/// boxed, the header bold, each cell a text block that wraps, ragged right (a narrow cell
/// cannot be justified without troff's "cannot adjust line" warnings).
std::string roff_table(const std::vector<std::vector<std::string>>& rows) {
  if (rows.empty()) return {};
  std::size_t n = 0;
  for (const auto& r : rows) n = std::max(n, r.size());
  std::string o = ".na\n.TS\nallbox tab(|);\n";
  for (std::size_t i = 0; i < n; ++i) o += i ? " lb" : "lb";
  o += "\n";
  for (std::size_t i = 0; i < n; ++i) o += i ? " lx" : "lx";
  o += ".\n";
  for (const auto& r : rows) {
    for (std::size_t i = 0; i < n; ++i) o += (i ? "|" : "") + std::string("T{\n") + roff_inline(i < r.size() ? r[i] : "") + "\nT}";
    o += "\n";
  }
  return o + ".TE\n.ad\n";
}

/// A Markdown table row's cells, trimmed: "| a | b |" -> {"a", "b"}.
std::vector<std::string> table_cells(const std::string& line) {
  std::vector<std::string> cells;
  std::string t = line.substr(1);
  if (!t.empty() && t.back() == '|') t.pop_back();
  std::size_t a = 0;
  for (;;) {
    std::size_t b = t.find('|', a);
    std::string c = t.substr(a, b == std::string::npos ? std::string::npos : b - a);
    c.erase(0, c.find_first_not_of(' '));
    c.erase(c.find_last_not_of(' ') + 1);
    cells.push_back(c);
    if (b == std::string::npos) break;
    a = b + 1;
  }
  return cells;
}

/// A path of the clone as installed: rules/X, sim/scenarios/X, robots/X under the data dir,
/// a page of docs/ and README.md under the doc dir; "" for a file only the source tree has.
std::string installed_path(const std::string& p, const install_dirs& d) {
  for (auto [from, to] : {std::pair<std::string, std::string>{"rules/", d.data + "/rules/"},
                          {"sim/scenarios/", d.data + "/scenarios/"}, {"robots/", d.data + "/robots/"},
                          {"docs/", d.doc + "/"}})
    if (p.starts_with(from)) return to + p.substr(from.size());
  return p == "README.md" ? d.doc + "/README.md" : "";
}

/// The page is read where sbs is installed: the commands as a user types them (sbs, not
/// build/sbs) and the clone's rules/, sim/scenarios/, robots/ and docs/ where they are installed.
std::string as_installed(const std::string& s, const install_dirs& d) {
  std::string o = std::regex_replace(s, std::regex(R"((^|[^\w/.-])build/sbs\b)"), "$1sbs");
  static const std::regex path(R"((^|[^\w/.-])((rules|sim/scenarios|robots|docs)/[\w./*-]*))");
  std::string r;
  auto last = o.cbegin();
  for (std::sregex_iterator it(o.begin(), o.end(), path), end; it != end; ++it) {
    r.append(last, (*it)[2].first);
    r += installed_path((*it)[2].str(), d);
    last = (*it)[2].second;
  }
  return r.append(last, o.cend());
}

/// A Markdown link of docs/language.md as the installed page names it: [text](target) with a
/// relative target -> the installed file ("tutorial.md" -> DOC/tutorial.md; text that is not a
/// file name is kept before it), an anchor or a URL -> its text. A target not installed is an
/// error: the page would send its reader to a file they do not have.
std::string installed_links(const std::string& line, const install_dirs& d) {
  static const std::regex link(R"(\[([^\]]*)\]\(([^)]*)\))");
  std::string r;
  auto last = line.cbegin();
  for (std::sregex_iterator it(line.begin(), line.end(), link), end; it != end; ++it) {
    r.append(last, (*it)[0].first);
    last = (*it)[0].second;
    const std::string text = (*it)[1], target = (*it)[2];
    if (target.starts_with("#") || target.find("://") != std::string::npos) {
      r += text;
      continue;
    }
    std::string file = fs::path("docs/" + target.substr(0, target.find('#'))).lexically_normal().generic_string();
    std::string to = installed_path(file, d);
    if (to.empty()) throw std::runtime_error("the language page links to `" + file + "`, which is not installed");
    r += text.ends_with(fs::path(file).filename().string()) ? "`" + to + "`" : text + " (`" + to + "`)";
  }
  return r.append(last, line.cend());
}

/// sbs(5) from the language page: headings, paragraphs, lists, code blocks and tables (as tbl
/// tables); a paragraph's lines are joined first, so `code` across a line end is one span.
std::string man_language(const std::string& md, const std::string& version, const install_dirs& dirs) {
  std::string o = header("sbs", 5, version);
  o += ".SH NAME\nsbs \\- the rule language of situated behavior sets (.sbs files)\n";
  std::istringstream in(md);
  std::string line, para;
  std::vector<std::vector<std::string>> table;
  bool code = false, first_heading = true, skip = false;
  auto flush = [&] {
    if (!para.empty()) o += roff_inline(para) + "\n";
    para.clear();
    o += roff_table(table);
    table.clear();
  };
  while (std::getline(in, line)) {
    // An HTML comment is no text; "source tree only" leaves its paragraph out (it names the code).
    if (!code && line.starts_with("<!--") && line.ends_with("-->")) {
      skip = line.find("source tree only") != std::string::npos;
      continue;
    }
    if (skip) {
      skip = !line.empty();
      if (skip) continue;
    }
    line = as_installed(code ? line : installed_links(line, dirs), dirs);
    if (line.rfind("```", 0) == 0) {
      flush();
      o += code ? ".fi\n.RE\n" : ".RS 4\n.nf\n";
      code = !code;
    } else if (code) {
      o += roff(line) + "\n";
    } else if (line.rfind("|", 0) == 0) {
      if (!para.empty()) { o += roff_inline(para) + "\n"; para.clear(); }
      auto cells = table_cells(line);
      bool rule = std::all_of(cells.begin(), cells.end(), [](const std::string& c) {
        return !c.empty() && c.find_first_not_of("-: ") == std::string::npos;
      });
      if (!rule) table.push_back(std::move(cells));
    } else if (line.rfind("# ", 0) == 0) {
      flush();
      if (first_heading) o += ".SH DESCRIPTION\n";
      first_heading = false;
    } else if (line.rfind("## ", 0) == 0) {
      flush();
      std::string h = line.substr(3);
      for (auto& c : h) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
      o += ".SH " + roff_inline(h) + "\n";
    } else if (line.rfind("### ", 0) == 0) {
      flush();
      o += ".SS " + roff_inline(line.substr(4)) + "\n";
    } else if (line.rfind("- ", 0) == 0) {
      flush();
      o += ".IP \\(bu 2\n";
      para = line.substr(2);
    } else if (line.empty()) {
      flush();
      o += ".PP\n";
    } else {
      if (!table.empty()) flush();
      std::size_t i = line.find_first_not_of(' ');
      para += (para.empty() ? "" : " ") + line.substr(i);
    }
  }
  flush();
  if (code) o += ".fi\n.RE\n";
  o += ".SH SEE ALSO\n\\fBsbs\\fR(1), \\fBsbs\\-check\\fR(1), \\fBsbs\\-lint\\fR(1)\n";
  return o;
}

std::string words(const std::vector<std::string>& v) {
  std::string o;
  for (const auto& w : v) o += (o.empty() ? "" : " ") + w;
  return o;
}

std::vector<std::string> flags_of(const CLI::App& cmd) {
  std::vector<std::string> f;
  for (const auto* op : options_of(cmd)) {
    for (const auto& l : op->get_lnames()) f.push_back("--" + l);
    for (const auto& s : op->get_snames()) f.push_back("-" + s);
  }
  return f;
}

/// The shipped scenarios' names ("s1", "eight-robots/s2", ...), as --scenario takes them.
std::vector<std::string> scenario_names() {
  std::vector<std::string> names;
  for (const auto& e : studio::list_scenarios(find_scenario_dir(""))) names.push_back(e.name);
  return names;
}

/// What a flag's value completes to: its choices (a CLI11 set), the shipped scenarios or robot
/// models (and files), else files. `files`: "" any file, a glob ("*.toml", "*.sbs"), "-" none.
struct value_completion {
  std::vector<std::string> words;
  std::string files;
};
value_completion values_of(const CLI::Option& op, const std::vector<std::string>& scenarios) {
  const std::string t = op.get_type_name();
  if (auto brace = t.find(":{"); brace != std::string::npos && t.back() == '}') {
    value_completion v{{}, "-"};
    std::string inner = t.substr(brace + 2, t.size() - brace - 3);
    for (std::size_t a = 0, b; a <= inner.size(); a = b + 1) {
      b = inner.find(',', a);
      if (b == std::string::npos) b = inner.size();
      v.words.push_back(inner.substr(a, b - a));
    }
    return v;
  }
  const auto names = op.get_lnames();
  const std::string flag = names.empty() ? "" : names[0];
  if (flag == "scenario") return {scenarios, "*.toml"};
  if (flag == "model") return {{"khepera", "e-puck"}, "*.toml"};
  if (op.get_positional() && (op.get_name() == "FILE" || op.get_description().find(".sbs") != std::string::npos))
    return {{}, "*.sbs"};
  return {{}, ""};
}

std::string bash_completion(const CLI::App& app) {
  const auto scenarios = scenario_names();
  std::vector<std::string> names;
  for (const auto* c : commands(app)) names.push_back(c->get_name());
  std::string o = "# bash completion for sbs (generated by sbs generate-docs from the help texts)\n"
                  "_sbs() {\n  local cur=${COMP_WORDS[COMP_CWORD]} cmd=${COMP_WORDS[1]}\n"
                  "  if ((COMP_CWORD == 1)); then\n";
  o += fmt::format("    COMPREPLY=($(compgen -W '{} --help --version' -- \"$cur\"))\n    return\n  fi\n",
                   words(names));
  // A flag's value: its choices, the shipped names, files of its kind; FILE: .sbs files.
  auto reply = [](const value_completion& v) {
    std::string r = "COMPREPLY=(";
    if (!v.words.empty()) r += "$(compgen -W '" + words(v.words) + "' -- \"$cur\") ";
    if (v.files.empty()) r += "$(compgen -f -- \"$cur\")";
    else if (v.files != "-") r += "$(compgen -f -X '!" + v.files + "' -- \"$cur\") $(compgen -d -- \"$cur\")";
    return r + ")";
  };
  o += "  local prev=${COMP_WORDS[COMP_CWORD-1]}\n  case \"$cmd $prev\" in\n";
  for (const auto* c : commands(app))
    for (const auto* op : options_of(*c)) {
      if (op->get_positional() || op->get_expected_max() == 0) continue;
      auto v = values_of(*op, scenarios);
      if (v.words.empty() && v.files.empty()) continue;
      for (const auto& l : op->get_lnames()) o += fmt::format("    \"{} --{}\") {}; return ;;\n", c->get_name(), l, reply(v));
    }
  o += "  esac\n";
  o += "  local flags files\n  case $cmd in\n";
  for (const auto* c : commands(app)) {
    std::string files;
    for (const auto* op : options_of(*c))
      if (op->get_positional() && values_of(*op, scenarios).files == "*.sbs") files = "*.sbs";
    o += fmt::format("    {}) flags='{}' files='{}' ;;\n", c->get_name(), words(flags_of(*c)), files);
  }
  o += "  esac\n  if [[ $cur == -* ]]; then\n    COMPREPLY=($(compgen -W \"$flags\" -- \"$cur\"))\n"
       "  elif [[ -n $files ]]; then\n    COMPREPLY=($(compgen -f -X \"!$files\" -- \"$cur\") $(compgen -d -- \"$cur\"))\n"
       "  else\n    COMPREPLY=($(compgen -f -- \"$cur\"))\n  fi\n}\ncomplete -o filenames -F _sbs sbs\n";
  return o;
}

std::string zsh_quote(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '\'') o += "'\\''";
    else if (c == '[' || c == ']' || c == ':') o += std::string("\\") + c;
    else o += c;
  }
  return o;
}

std::string zsh_completion(const CLI::App& app) {
  const auto scenarios = scenario_names();
  // A value's completer: (a b c) for choices, else files of its kind (with the names).
  auto action = [](const value_completion& v) {
    if (!v.words.empty() && v.files == "-") return "(" + words(v.words) + ")";
    if (!v.words.empty()) return "{_values value " + words(v.words) + "; _files -g \"" + v.files + "\"}";
    return v.files.empty() ? std::string("_files") : "_files -g \"" + v.files + "\"";
  };
  std::string o = "#compdef sbs\n# zsh completion for sbs (generated by sbs generate-docs from the help texts)\n";
  for (const auto* c : commands(app)) {
    o += fmt::format("_sbs_{}() {{\n  _arguments", c->get_name());
    for (const auto* op : options_of(*c)) {
      if (op->get_positional()) {
        o += fmt::format(" \\\n    '{}:{}:{}'", op->get_expected_max() > 1 ? "*" : "", zsh_quote(op->get_name()),
                         action(values_of(*op, scenarios)));
        continue;
      }
      bool takes_value = op->get_expected_max() != 0;
      for (const auto& l : op->get_lnames())
        o += fmt::format(" \\\n    '--{}[{}]{}'", l, zsh_quote(op->get_description()),
                         takes_value ? ":" + zsh_quote(metavar(*op)) + ":" + action(values_of(*op, scenarios)) : "");
      for (const auto& s : op->get_snames())
        o += fmt::format(" \\\n    '-{}[{}]{}'", s, zsh_quote(op->get_description()), takes_value ? ":value:_files" : "");
    }
    o += "\n}\n";
  }
  o += "_sbs() {\n  local -a commands\n  commands=(\n";
  for (const auto* c : commands(app)) o += fmt::format("    '{}:{}'\n", c->get_name(), zsh_quote(c->get_description()));
  o += "  )\n  if ((CURRENT == 2)); then\n    _describe command commands\n  else\n"
       "    local f=_sbs_${words[2]}\n    ((CURRENT--)); shift words\n    (($+functions[$f])) && $f\n  fi\n}\n"
       "_sbs \"$@\"\n";
  return o;
}

// The shared writer (lang/output_file.hpp): output_error names the file and the OS reason.
void write(const fs::path& p, const std::string& text) { write_output_file(p.string(), text); }

int run_docgen(const CLI::App& app, const docgen_options& o) {
  try {
    if (!o.man_dir.empty()) {
      fs::create_directories(fs::path(o.man_dir) / "man1");
      const install_dirs dirs{o.data_dir, o.doc_dir};
      write(fs::path(o.man_dir) / "man1/sbs.1", man_sbs(app, o.version, dirs));
      for (const auto* c : commands(app))
        write(fs::path(o.man_dir) / "man1" / ("sbs-" + c->get_name() + ".1"), man_command(*c, o.version, dirs));
      if (!o.language_md.empty()) {
        std::string why;
        auto text = read_whole_file(o.language_md, why, max_rules_bytes);
        if (!text) throw std::runtime_error("cannot read '" + o.language_md + "': " + why);
        fs::create_directories(fs::path(o.man_dir) / "man5");
        write(fs::path(o.man_dir) / "man5/sbs.5", man_language(*text, o.version, dirs));
      }
    }
    if (!o.bash.empty()) write(o.bash, bash_completion(app));
    if (!o.zsh.empty()) write(o.zsh, zsh_completion(app));
  } catch (const output_error& e) {  // a failed write (README: exit 1)
    fmt::print(stderr, "sbs generate-docs: error: {}\n", e.what());
    return exit_failure;
  } catch (const std::exception& e) {
    fmt::print(stderr, "sbs generate-docs: {}\n", e.what());
    return exit_usage;
  }
  return exit_ok;
}

const command_registration docgen_command{"generate-docs", [](CLI::App& app, int& result) {
  auto* cmd = app.add_subcommand("generate-docs", "man pages and shell completions from these help texts");
  cmd->group("");  // hidden: the build runs it
  auto o = std::make_shared<docgen_options>();
  add_output_option(cmd, "--man-dir", o->man_dir, "write man1/sbs.1, man1/sbs-COMMAND.1 (and man5/sbs.5) here", "DIR");
  cmd->add_option("--language", o->language_md, "the language page (docs/language.md) for sbs(5)");
  add_output_option(cmd, "--bash", o->bash, "write the bash completion here");
  add_output_option(cmd, "--zsh", o->zsh, "write the zsh completion here");
  cmd->add_option("--version-text", o->version, "the version the pages carry");
  cmd->add_option("--data-dir", o->data_dir, "where the pages say the shipped rules, scenarios and models are (default /usr/share/sbs)");
  cmd->add_option("--doc-dir", o->doc_dir, "where the pages say the docs are (default /usr/share/doc/sbs)");
  register_input(cmd, "--language", &o->language_md, "the language page");
  register_output_dir(cmd, "--man-dir", &o->man_dir, [](const fs::path& name) {  // man1/sbs*.1, man5/sbs.5
    const std::string n = name.generic_string();
    return n == "man5/sbs.5" || (n.starts_with("man1/sbs") && n.ends_with(".1") && n.find('/', 5) == std::string::npos);
  });
  const CLI::App* root = &app;
  cmd->callback([&result, o, root, cmd] { result = refuse_overwriting_inputs(cmd) ? run_docgen(*root, *o) : exit_usage; });
}};

}  // namespace
}  // namespace sbs::cli
