#pragma once
// The PEGTL grammar of the .sbs language (docs/language.md). Rules only: the error messages keyed
// on these rules live in grammar_errors.hpp, the actions that build the AST in parser.cpp.
//
// Error recovery is part of the grammar: every line-level construct (an item of a section)
// is tried under try_catch, and on a syntax error the parser skips the rest of the line and
// goes on, so that one run reports every error of a file. A section whose header is broken
// is skipped up to the next line that starts with a section keyword.
#include <tao/pegtl.hpp>

namespace sbs::grammar {

namespace pegtl = tao::pegtl;
using namespace pegtl;  // the rule templates: seq, sor, star, must, ...

// ---- lexical ----------------------------------------------------------------------------

/// `#` to the end of the line (the line break is not part of it).
struct comment : seq<one<'#'>, star<not_one<'\n'>>> {};
/// Whitespace and comments between tokens, newlines included.
struct sep : star<sor<space, comment>> {};

struct ident_char : sor<alnum, one<'_'>> {};
/// `[A-Za-z][A-Za-z0-9_]*(-[A-Za-z0-9_]+)*`: `T->X` stops before `->`.
struct identifier : seq<alpha, star<ident_char>, star<one<'-'>, plus<ident_char>>> {};
/// What may not follow a keyword for it to be one: `not-x` is an identifier.
struct ident_tail : sor<ident_char, seq<one<'-'>, ident_char>> {};

template <class Str>
struct keyword : seq<Str, not_at<ident_tail>> {};
struct kw_sensors : keyword<TAO_PEGTL_STRING("sensors")> {};
struct kw_states : keyword<TAO_PEGTL_STRING("states")> {};
struct kw_actions : keyword<TAO_PEGTL_STRING("actions")> {};
struct kw_recognizer : keyword<TAO_PEGTL_STRING("recognizer")> {};
struct kw_situations : keyword<TAO_PEGTL_STRING("situations")> {};
struct kw_sbs : keyword<TAO_PEGTL_STRING("sbs")> {};
struct kw_extends : keyword<TAO_PEGTL_STRING("extends")> {};
struct kw_if : keyword<TAO_PEGTL_STRING("if")> {};
struct kw_then : keyword<TAO_PEGTL_STRING("then")> {};
struct kw_and : keyword<TAO_PEGTL_STRING("and")> {};
struct kw_or : keyword<TAO_PEGTL_STRING("or")> {};
struct kw_not : keyword<TAO_PEGTL_STRING("not")> {};
struct kw_default : keyword<TAO_PEGTL_STRING("default")> {};
struct kw_initial : keyword<TAO_PEGTL_STRING("initial")> {};
struct kw_never : keyword<TAO_PEGTL_STRING("never")> {};
struct kw_for : keyword<TAO_PEGTL_STRING("for")> {};

struct any_keyword : sor<kw_sensors, kw_states, kw_actions, kw_recognizer, kw_situations, kw_sbs,
                         kw_extends, kw_if, kw_then, kw_and, kw_or, kw_not, kw_default,
                         kw_initial, kw_never, kw_for> {};
/// The keywords that open a section: where recovery resumes.
struct section_keyword
    : sor<kw_sensors, kw_states, kw_actions, kw_recognizer, kw_situations, kw_sbs, kw_default> {};

/// A name: an identifier that is not a keyword. Each use has its own rule (below) so that the
/// parser's actions and the error messages know what the name is.
struct name : seq<not_at<any_keyword>, identifier> {};

/// Decimal number, optional sign and fraction: `300`, `-20`, `0.5`.
struct number : seq<opt<one<'+', '-'>>, plus<digit>, opt<one<'.'>, plus<digit>>> {};
/// What a unit is spelled with: `ms/s`, `msec`, `mm/sec` are read whole and judged as one.
struct unit_char : sor<ident_char, one<'/', '%'>, seq<one<'-'>, ident_char>> {};
struct unit_word : seq<sor<alpha, one<'%'>>, star<unit_char>> {};
/// A word after a number on its line is the number's unit, unless it is a keyword or starts
/// the next item (`t_T = 10  push-cycles = 5` on one line).
struct unit_attempt : seq<not_at<any_keyword>, unit_word, not_at<star<blank>, one<'=', ':'>>> {};
/// One unit, spelled out in full (grammar_errors.hpp lists them from this rule).
template <char... Cs>
struct unit_spelling : seq<string<Cs...>, not_at<unit_char>> {};
struct unit : sor<unit_spelling<'s'>, unit_spelling<'m', 's'>, unit_spelling<'m', 'm'>,
                  unit_spelling<'m', 'm', '/', 's'>, unit_spelling<'d', 'e', 'g'>,
                  unit_spelling<'%'>> {};
/// A number, then optionally (on the same line) a unit; bare = a count or a raw reading.
/// A unit word that is not a unit is an error at the word (`unknown unit 'msec'`).
struct quantity
    : seq<number, opt<star<blank>, at<unit_attempt>, must<unit>>, not_at<ident_char>> {};

struct escaped_char : one<'"', '\\'> {};
struct escape : seq<one<'\\'>, must<escaped_char>> {};
struct string_close : one<'"'> {};
/// `"..."` on one line, with `\"` and `\\`.
struct string_lit : seq<one<'"'>, star<sor<escape, not_one<'"', '\\', '\r', '\n'>>>,
                        must<string_close>> {};

struct lbrace : one<'{'> {};
struct rbrace : one<'}'> {};
struct lparen : one<'('> {};
struct rparen : one<')'> {};
struct equals : one<'='> {};
struct colon : one<':'> {};
struct comma : one<','> {};
struct arrow : TAO_PEGTL_STRING("->") {};

// ---- expressions ------------------------------------------------------------------------

struct expr;
struct expr_name : name {};
struct factor;
struct not_factor : seq<kw_not, sep, must<factor>> {};
struct paren_close : rparen {};
struct paren : seq<lparen, sep, must<expr>, sep, must<paren_close>> {};
/// `not factor / '(' expr ')' / NAME`; its nesting depth is limited by the parser's control.
struct factor : sor<not_factor, paren, expr_name> {};
struct and_tail : seq<kw_and, sep, must<factor>> {};
struct term : seq<factor, star<sep, and_tail>> {};
struct or_tail : seq<kw_or, sep, must<term>> {};
struct expr : seq<term, star<sep, or_tail>> {};

// ---- line-level constructs and their recovery --------------------------------------------

/// Rest of the line, at least one byte: skips a broken item (stops before a '}').
/// Comments in the skipped text are still kept.
struct recover_item : sor<eol, plus<sor<comment, seq<not_at<eol>, not_at<rbrace>, any>>>> {};
/// Where an item loop ends without a '}': the next section or the end of the file.
struct missing_rbrace : at<sor<section_keyword, eof>> {};
struct section_close : sor<rbrace, missing_rbrace> {};
/// Zero or more items, each tried alone: an error in one is reported and the line skipped.
template <class Item>
struct items : star<not_at<sor<rbrace, section_keyword, eof>>,
                    sor<try_catch<must<Item>>, recover_item>, sep> {};

// sensors { forward = 1 2 3 4 ... }
struct group_name : name {};
struct group_equals : equals {};
struct sensor_index : seq<plus<digit>, not_at<sor<ident_char, one<'.'>>>> {};
struct sensor_list : seq<sensor_index, star<star<blank>, sensor_index>> {};
struct group_item : seq<group_name, sep, must<group_equals>, sep, must<sensor_list>> {};
struct sensors_open : lbrace {};
struct sensors_section
    : seq<kw_sensors, sep, must<sensors_open>, sep, items<group_item>, section_close> {};

// states { forward-object = object(forward)  never forward-robot and not forward-object }
struct state_name : name {};
struct state_equals : equals {};
struct percept_kind : name {};
struct percept_group : name {};
struct percept_close : rparen {};
struct percept : seq<percept_kind, opt<sep, lparen, sep, must<percept_group>, sep,
                                       must<percept_close>>> {};
struct state_decl : seq<state_name, sep, must<state_equals>, sep, must<percept>> {};
struct never_start : kw_never {};
struct never_decl : seq<never_start, sep, must<expr>> {};
struct state_item : sor<never_decl, state_decl> {};
struct states_open : lbrace {};
struct states_section
    : seq<kw_states, sep, must<states_open>, sep, items<state_item>, section_close> {};

// actions { go-ahead = drive(60 mm/s, 60 mm/s)  side-push = turn(90 deg) then ... }
struct action_name : name {};
struct action_equals : equals {};
struct primitive_name : name {};
struct arg_quantity : quantity {};
struct arg_name : name {};
struct arg : sor<arg_quantity, arg_name> {};
struct args : seq<arg, star<sep, comma, sep, must<arg>>> {};
struct step_open : lparen {};
struct step_close : rparen {};
struct duration : quantity {};
struct step_for : seq<kw_for, sep, must<duration>> {};
struct step : seq<primitive_name, sep, must<step_open>, sep, opt<args>, sep, must<step_close>,
                  opt<sep, step_for>> {};
struct then_step : seq<kw_then, sep, must<step>> {};
struct action_item
    : seq<action_name, sep, must<action_equals>, sep, must<step>, star<sep, then_step>> {};
struct actions_open : lbrace {};
struct actions_section
    : seq<kw_actions, sep, must<actions_open>, sep, items<action_item>, section_close> {};

// recognizer { cycle = 100 ms  t_M = 300 s  t_T = 10 }
struct param_name : name {};
struct param_equals : equals {};
struct param_number : quantity {};
struct param_word : name {};  // push-group = forward
struct param_value : sor<param_number, param_word> {};
struct param_item : seq<param_name, sep, must<param_equals>, sep, must<param_value>> {};
struct recognizer_open : lbrace {};
struct recognizer_section
    : seq<kw_recognizer, sep, must<recognizer_open>, sep, items<param_item>, section_close> {};

// situations { S1 = not M and T -> SBS-1 "single robot, easy task"  initial S4 }
struct situation_name : name {};
struct situation_equals : equals {};
struct situation_arrow : arrow {};
struct situation_set : name {};
struct situation_description : string_lit {};
struct situation_decl : seq<situation_name, sep, must<situation_equals>, sep, must<expr>, sep,
                            must<situation_arrow>, sep, must<situation_set>,
                            opt<sep, situation_description>> {};
struct initial_name : name {};
struct initial_decl : seq<kw_initial, sep, must<initial_name>> {};
struct situation_item : sor<initial_decl, situation_decl> {};
struct situations_open : lbrace {};
struct situations_section : seq<kw_situations, sep, must<situations_open>, sep,
                                items<situation_item>, section_close> {};

// sbs SBS-2 "distributed box-pushing" extends SBS-1 { B-6: if a and b then c "why" }
struct behavior_id : name {};
struct behavior_colon : colon {};
struct behavior_if : kw_if {};
struct behavior_then : kw_then {};
struct behavior_action : name {};
struct behavior_description : string_lit {};
struct behavior : seq<behavior_id, sep, must<behavior_colon>, sep, must<behavior_if>, sep,
                      must<expr>, sep, must<behavior_then>, sep, must<behavior_action>,
                      opt<sep, behavior_description>> {};
struct sbs_name : name {};
struct sbs_description : string_lit {};
struct sbs_parent : name {};
struct sbs_open : lbrace {};
struct sbs_section : seq<kw_sbs, sep, must<sbs_name>, opt<sep, sbs_description>,
                         opt<sep, kw_extends, sep, must<sbs_parent>>, sep, must<sbs_open>, sep,
                         items<behavior>, section_close> {};

// default go-ahead
struct default_action : name {};
struct default_section : seq<kw_default, sep, must<default_action>> {};

// ---- the file ---------------------------------------------------------------------------

struct section : sor<sensors_section, states_section, actions_section, recognizer_section,
                     situations_section, sbs_section, default_section> {};
/// A whole line (at least one byte unless at the end).
struct skip_line : sor<eol, seq<plus<sor<comment, seq<not_at<eol>, any>>>, opt<eol>>> {};
/// After a broken section: skip to the next line that starts with a section keyword.
struct recover_section
    : seq<skip_line, star<not_at<star<blank>, section_keyword>, not_at<eof>, skip_line>> {};
/// A UTF-8 byte order mark, which some editors write at a file's start: skipped.
struct byte_order_mark : TAO_PEGTL_STRING("\xEF\xBB\xBF") {};
struct file : seq<opt<byte_order_mark>, sep,
                  star<not_at<eof>, sor<try_catch<must<section>>, recover_section>, sep>, eof> {};

}  // namespace sbs::grammar
