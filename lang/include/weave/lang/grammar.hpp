// The PEGTL grammar of weave-script (.weave recipes): rules only; actions and messages live in lang/src/parse.cpp.
#pragma once

#include <tao/pegtl.hpp>

namespace weave::lang::grammar {

namespace pegtl = tao::pegtl;

// ---- lexical ----------------------------------------------------------------
struct comment : pegtl::seq<pegtl::one<'#'>, pegtl::star<pegtl::not_one<'\n'>>> {};
struct blank : pegtl::one<' ', '\t', '\r'> {};
/// Spaces within one line.
struct sp : pegtl::star<blank> {};
/// Spaces, new lines and comments (between statements, inside brackets).
struct ws : pegtl::star<pegtl::sor<blank, pegtl::one<'\n'>, comment>> {};
struct ident_first : pegtl::ranges<'a', 'z', 'A', 'Z', '_'> {};
struct ident_other : pegtl::ranges<'a', 'z', 'A', 'Z', '0', '9', '_'> {};
struct identifier : pegtl::seq<ident_first, pegtl::star<ident_other>> {};

template <typename Word>
struct keyword : pegtl::seq<Word, pegtl::not_at<ident_other>> {};
struct kw_import : keyword<TAO_PEGTL_STRING("import")> {};
struct kw_machine : keyword<TAO_PEGTL_STRING("machine")> {};
struct kw_material : keyword<TAO_PEGTL_STRING("material")> {};
struct kw_piece : keyword<TAO_PEGTL_STRING("piece")> {};
struct kw_builtin : keyword<TAO_PEGTL_STRING("builtin")> {};
struct kw_surface : keyword<TAO_PEGTL_STRING("surface")> {};
struct kw_source : keyword<TAO_PEGTL_STRING("source")> {};
struct kw_warp : keyword<TAO_PEGTL_STRING("warp")> {};
struct kw_inlay : keyword<TAO_PEGTL_STRING("inlay")> {};
struct kw_after : keyword<TAO_PEGTL_STRING("after")> {};
struct kw_rows : keyword<TAO_PEGTL_STRING("rows")> {};
struct kw_dart : keyword<TAO_PEGTL_STRING("dart")> {};
struct kw_from : keyword<TAO_PEGTL_STRING("from")> {};
struct kw_to : keyword<TAO_PEGTL_STRING("to")> {};
struct kw_boundary : keyword<TAO_PEGTL_STRING("boundary")> {};
struct kw_every : keyword<TAO_PEGTL_STRING("every")> {};
struct kw_by : keyword<TAO_PEGTL_STRING("by")> {};

/// Words that end a value, so they are never read as a unit.
struct reserved_word : pegtl::sor<kw_by, kw_to, kw_from, kw_after, kw_rows, kw_every> {};
/// A top-level keyword starting a line (a block that lacks its `}` stops here).
struct declaration_keyword
    : pegtl::seq<pegtl::sor<kw_import, kw_machine, kw_material, kw_piece, kw_builtin>, sp, pegtl::not_at<pegtl::one<'='>>> {};

// ---- literals ---------------------------------------------------------------
struct digits : pegtl::plus<pegtl::digit> {};
struct fraction : pegtl::seq<pegtl::one<'.'>, digits> {};
struct exponent : pegtl::seq<pegtl::one<'e', 'E'>, pegtl::opt<pegtl::one<'+', '-'>>, digits> {};
struct number : pegtl::seq<pegtl::opt<pegtl::one<'-'>>, digits, pegtl::opt<fraction>, pegtl::opt<exponent>> {};
struct unit : pegtl::seq<pegtl::not_at<reserved_word>, identifier> {};

struct string_char : pegtl::not_one<'"', '\n'> {};
struct string_tail : pegtl::seq<pegtl::star<string_char>, pegtl::one<'"'>> {};
struct string_literal : pegtl::seq<pegtl::one<'"'>, pegtl::must<string_tail>> {};

// ---- values -----------------------------------------------------------------
struct value;

struct list_open : pegtl::one<'['> {};
struct list_close : pegtl::one<']'> {};
struct list_element : pegtl::seq<value> {};
struct next_list_element : pegtl::seq<value> {};
struct list_items : pegtl::seq<list_element, ws, pegtl::star<pegtl::one<','>, ws, pegtl::must<next_list_element>, ws>> {};
struct list : pegtl::seq<list_open, ws, pegtl::opt<list_items>, ws, pegtl::must<list_close>> {};
struct list_value : pegtl::seq<list, pegtl::opt<sp, unit>> {};

struct number_value : pegtl::seq<number, pegtl::opt<sp, unit>> {};

struct call_open : pegtl::seq<identifier, sp, pegtl::one<'('>> {};
struct call_close : pegtl::one<')'> {};
struct arg_head : pegtl::seq<identifier, sp, pegtl::one<'='>> {};
struct arg_value : pegtl::seq<value> {};
struct positional_arg : pegtl::seq<value> {};
struct argument : pegtl::sor<pegtl::seq<arg_head, ws, pegtl::must<arg_value>>, positional_arg> {};
struct next_argument : pegtl::sor<pegtl::seq<arg_head, ws, pegtl::must<arg_value>>, positional_arg> {};
struct call_args : pegtl::seq<argument, ws, pegtl::star<pegtl::one<','>, ws, pegtl::must<next_argument>, ws>> {};
struct call : pegtl::seq<call_open, ws, pegtl::opt<call_args>, ws, pegtl::must<call_close>> {};

struct name_value : identifier {};
struct term : pegtl::sor<string_literal, list_value, number_value, call, name_value> {};
struct pair_second : pegtl::seq<term> {};
struct pair_tail : pegtl::seq<sp, kw_by, sp, pegtl::must<pair_second>> {};
struct value : pegtl::seq<term, pegtl::opt<pair_tail>> {};

// ---- statements -------------------------------------------------------------
struct end_of_statement
    : pegtl::seq<sp, pegtl::opt<comment>, pegtl::sor<pegtl::one<';'>, pegtl::one<'\n'>, pegtl::eof, pegtl::at<pegtl::one<'}'>>>> {};

struct assign_key : identifier {};
struct assign_equals : pegtl::one<'='> {};
struct assigned_value : pegtl::seq<value> {};
struct assignment
    : pegtl::seq<assign_key, sp, pegtl::must<assign_equals>, sp, pegtl::must<assigned_value>, pegtl::must<end_of_statement>> {};

struct two_dots : pegtl::string<'.', '.'> {};
struct select_first : digits {};
struct range_end : digits {};
struct select_item : pegtl::seq<select_first, pegtl::opt<sp, two_dots, sp, pegtl::must<range_end>>> {};
struct next_select_item : pegtl::seq<select_item> {};
struct every_count : digits {};
struct every_from : kw_from {};
struct every_origin : identifier {};
struct every_selector : pegtl::seq<kw_every, sp, pegtl::must<every_count>, sp, pegtl::must<every_from>, sp, pegtl::must<every_origin>> {};
struct select_list : pegtl::seq<select_item, ws, pegtl::star<pegtl::one<','>, ws, pegtl::must<next_select_item>, ws>> {};
struct selector_body : pegtl::sor<every_selector, select_list> {};
struct selector_open : pegtl::seq<kw_warp, sp, pegtl::one<'['>> {};
struct selector_close : pegtl::one<']'> {};
struct warp_select : pegtl::seq<selector_open, ws, pegtl::must<selector_body>, ws, pegtl::must<selector_close>, sp,
                                pegtl::must<assign_equals>, sp, pegtl::must<assigned_value>, pegtl::must<end_of_statement>> {};

struct inlay_material : identifier {};
struct inlay_after : kw_after {};
struct inlay_rows : kw_rows {};
struct row_list : pegtl::seq<select_item, sp, pegtl::star<pegtl::one<','>, sp, pegtl::must<next_select_item>, sp>> {};
struct inlay_head : kw_inlay {};
struct inlay_stmt : pegtl::seq<inlay_head, sp, pegtl::must<inlay_material>, sp, pegtl::must<inlay_after>, sp,
                               pegtl::must<inlay_rows>, sp, pegtl::must<row_list>, pegtl::must<end_of_statement>> {};

struct dart_head : kw_dart {};
struct dart_from : kw_from {};
struct dart_point : pegtl::seq<value> {};
struct dart_to : kw_to {};
struct dart_boundary : kw_boundary {};
struct dart_to_point : pegtl::seq<value> {};
struct dart_target : pegtl::sor<dart_boundary, dart_to_point> {};
struct dart_stmt : pegtl::seq<dart_head, sp, pegtl::must<dart_from>, sp, pegtl::must<dart_point>, sp, pegtl::must<dart_to>, sp,
                              pegtl::must<dart_target>, pegtl::must<end_of_statement>> {};

/// Raised when a line in a block starts with something that cannot start a statement.
struct bad_statement : pegtl::any {};
/// A statement; a recovery point: an error inside one is reported and parsing goes on at the next line.
struct statement : pegtl::sor<inlay_stmt, dart_stmt, warp_select, assignment, pegtl::raise<bad_statement>> {};

struct block_open : pegtl::one<'{'> {};
struct block_close : pegtl::one<'}'> {};
struct body_item : pegtl::seq<pegtl::not_at<pegtl::sor<pegtl::one<'}'>, pegtl::eof, declaration_keyword>>, statement> {};
struct body : pegtl::seq<block_open, ws, pegtl::star<body_item, ws>, pegtl::must<block_close>> {};
struct machine_body : pegtl::seq<body> {};
struct material_body : pegtl::seq<body> {};
struct piece_body : pegtl::seq<body> {};

// ---- declarations -----------------------------------------------------------
struct import_path : string_literal {};
struct import_decl : pegtl::seq<kw_import, sp, pegtl::must<import_path>, pegtl::must<end_of_statement>> {};

struct base_name : identifier {};
struct base_clause : pegtl::seq<pegtl::one<':'>, sp, pegtl::must<base_name>> {};

struct machine_name : identifier {};
struct machine_decl : pegtl::seq<kw_machine, sp, pegtl::must<machine_name>, sp,
                                 pegtl::sor<pegtl::seq<base_clause, sp, pegtl::must<machine_body>>, body,
                                            pegtl::must<end_of_statement>>> {};

struct material_name : identifier {};
struct material_decl : pegtl::seq<kw_material, sp, pegtl::must<material_name>, sp, pegtl::opt<base_clause>, sp,
                                  pegtl::must<material_body>> {};

struct piece_name : identifier {};
struct piece_decl : pegtl::seq<kw_piece, sp, pegtl::must<piece_name>, sp, pegtl::must<piece_body>> {};

struct builtin_kind : pegtl::sor<kw_surface, kw_source> {};
struct builtin_name : identifier {};
struct params_open : pegtl::one<'('> {};
struct params_close : pegtl::one<')'> {};
struct param_name : identifier {};
struct param_colon : pegtl::one<':'> {};
struct param_type : identifier {};
struct param_value : pegtl::seq<value> {};
struct param_default : pegtl::seq<pegtl::one<'='>, sp, pegtl::must<param_value>> {};
struct param : pegtl::seq<param_name, sp, pegtl::must<param_colon>, sp, pegtl::must<param_type>, sp, pegtl::opt<param_default>> {};
struct next_param : pegtl::seq<param> {};
struct param_list : pegtl::seq<param, ws, pegtl::star<pegtl::one<','>, ws, pegtl::must<next_param>, ws>> {};
struct builtin_decl : pegtl::seq<kw_builtin, sp, pegtl::must<builtin_kind>, sp, pegtl::must<builtin_name>, sp, pegtl::must<params_open>,
                                 ws, pegtl::opt<param_list>, ws, pegtl::must<params_close>, pegtl::must<end_of_statement>> {};

/// Raised when a top-level line starts with something that is not a declaration.
struct unknown_declaration : pegtl::any {};
/// A declaration; a recovery point: an error inside one is reported and parsing goes on at the next declaration.
struct declaration
    : pegtl::sor<import_decl, machine_decl, material_decl, piece_decl, builtin_decl, pegtl::raise<unknown_declaration>> {};

struct byte_order_mark : TAO_PEGTL_STRING("\xEF\xBB\xBF") {};
struct file : pegtl::seq<pegtl::opt<byte_order_mark>, ws, pegtl::star<pegtl::not_at<pegtl::eof>, declaration, ws>, pegtl::eof> {};

}  // namespace weave::lang::grammar
