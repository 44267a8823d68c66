:- module(instinctive,
          [ check_kb/2,                 % +File, -Problems
            check_kb/3,                 % +File, -Problems, -Meta
            load_kb/1,                  % +File
            load_kb/2,                  % +File, +Name
            load_kb_result/3,           % +File, ?Name, -Result
            load_kb_arguments/0,
            use_kb/1,                   % +Name
            current_kb/1,               % ?Name
            unload_kb/1,                % +Name
            loaded_kb/2,                % ?Name, ?File
            kb_rule/5,                  % ?KB, ?Id, ?Conditions, ?Conclusion, ?CF
            kb_meta/3,                  % ?KB, ?Key, ?Value
            kb_summary/3,               % +KB, -Meta, -Rules
            decide/4,                   % +Facts, -Action, -CF, -RuleId
            decide/5,                   % +KB, +Facts, -Action, -CF, -RuleId
            explain/1,                  % +Facts
            explain/2,                  % +Facts, -Explanation
            explain/3,                  % +KB, +Facts, -Explanation
            why_not/3,                  % +Facts, +RuleId, -Unmet
            why_not/4                   % +KB, +Facts, +RuleId, -Unmet
          ]).
:- use_module(library(aggregate), [aggregate_all/3]).
:- use_module(library(apply), [exclude/3, include/3, maplist/3, maplist/4]).
:- use_module(library(error), [must_be/2, existence_error/2]).
:- use_module(library(lists), [append/2, append/3, member/2]).
:- use_module(library(pairs), [pairs_values/2]).

% Libraries are imported with use_module/2 rather than autoload/2: the
% hook user:prolog_load_file/2 below runs inside load_files/2, and
% autoloading a library from there would re-enter the hook.

/** <module> Instinctive level: certainty-factor rule engine for qlkb

This module is the instinctive level of qlkb.  A Q-learned navigation
policy is written as a knowledge base (KB) of rules with certainty
factors (paper, section 3.4); this module checks such a KB, loads it and
decides which behaviour to run for a percept.

A KB file is *data*.  It is read term by term with read_term/3 and
checked before anything is stored; nothing in it is ever called,
consulted or compiled.  A KB holds only these facts:

    ==
    kb_meta(Key, Value).                   % Key an atom, Value atomic
    rule(Id, Conditions, Conclusion, CF).  % CF a number in [0, 1]
    ==

Conditions is a list of `robot(zone, Z)`, `target(quadrant, Q)`,
`obstacle(quadrant, Q)` and `target(direction, D)` terms, and Conclusion
is `robot(action, A)`.  The vocabulary is:

  - zones: `safe`, `not_safe`, `victory`, `collision`
  - quadrants: `r1`, `r2`, `r3`, `r4`
  - compass actions (also the directions): `north`, `northeast`, `east`,
    `southeast`, `south`, `southwest`, `west`, `northwest`
  - special actions: `success`, `stop`

Only the direction D may be a variable; A may be a variable only if it
also occurs in a condition, as X in

    ==
    rule(rule_17, [robot(zone, safe), target(direction, X)],
         robot(action, X), 0.9000).
    ==

Structure of a valid KB: every rule has exactly one zone condition; a
`not_safe` rule tests exactly one target quadrant and one obstacle
quadrant, and each of the 16 not-safe states (target quadrant x
obstacle quadrant) has exactly one rule; rules of the other zones test
no quadrant, and each of the zones `safe`, `victory` and `collision` has
exactly one rule.  `kb_meta(format, 1)` and `kb_meta(goal, G)` (G an
atom) must be present.  Files are limited to 1 MB and 10000 terms.

A session at the toplevel:

    ==
    $ swipl prolog/instinctive.pl kbs/goto_ball_500000.pl
    % loaded KB goto_ball_500000 (19 rules) from kbs/goto_ball_500000.pl
    ?- decide([robot(zone, not_safe), target(quadrant, r1),
               obstacle(quadrant, r3)], A, CF, R).
    ==

Files named on the command line after this file (or after the
command-line file that loaded it) are loaded with load_kb/1 through the
hook user:prolog_load_file/2, so that a hostile KB is refused instead of
consulted.  Note that SWI-Prolog treats everything after the first
file as arguments of the program: give options such as `-g Goal` and
`-t halt` *before* the files.
*/

:- dynamic
    kb_source_/2,                       % Name, AbsFile
    kb_rule_/5,                         % Name, Id, Conditions, Conclusion, CF
    kb_meta_/3,                         % Name, Key, Value
    kb_meta_line_/3,                    % Name, Key, Line
    kb_ranked_/5,                       % Name, Zone, TQ, OQ, r(Id,Conds,Action,CF)
    kb_candidates_/5,                   % Name, Zone, TQKey, OQKey, [r(...)]
    current_kb_/1.                      % Name

:- multifile
    prolog:message//1,
    user:prolog_load_file/2.


                 /*******************************
                 *          VOCABULARY          *
                 *******************************/

zone(safe).
zone(not_safe).
zone(victory).
zone(collision).

quadrant(r1).
quadrant(r2).
quadrant(r3).
quadrant(r4).

compass_action(north).
compass_action(northeast).
compass_action(east).
compass_action(southeast).
compass_action(south).
compass_action(southwest).
compass_action(west).
compass_action(northwest).

special_action(success).
special_action(stop).

action(A) :- compass_action(A).
action(A) :- special_action(A).

%   Zones that have exactly one rule, as opposed to the per-state
%   not_safe zone.

single_rule_zone(safe).
single_rule_zone(victory).
single_rule_zone(collision).

kb_limit(bytes, 1048576).
kb_limit(terms, 10000).
kb_limit(depth, 100).
kb_limit(c_stack_per_byte, 1024).

%   The only KB format this engine reads.
kb_format(1).


                 /*******************************
                 *           CHECKING           *
                 *******************************/

%!  check_kb(+File, -Problems) is det.
%
%   Check the KB in File without loading it.  Problems is a list of
%   problem(Line, Message) terms sorted by Line, where Line is the
%   line of the offending term (0 for a problem of the whole file) and
%   Message is a string.  Problems is `[]` for a valid KB.  All
%   problems are reported, not just the first, so this can serve as a
%   linter.  Nothing in File is ever run.
%
%   File is the name of a regular file, taken exactly as given: no
%   extension is added and no path alias is expanded.  A FIFO, device or
%   directory is refused without being opened.  This predicate does not
%   throw for anything in the file, including a missing or unreadable
%   file; it only raises an instantiation error if File is unbound.

check_kb(File, Problems) :-
    check_kb(File, _Abs, Problems, _Rules, _Metas).

%!  check_kb(+File, -Problems, -Meta) is det.
%
%   As check_kb/2; Meta is the list of meta(Key, Value, Line) for the
%   kb_meta/2 facts with an atom key, in file order, for a caller that
%   checks the values further (the Python bridge checks the learner's
%   parameters).  Meta is only meaningful if Problems is [].

check_kb(File, Problems, Meta) :-
    check_kb(File, _Abs, Problems, _Rules, Metas),
    findall(meta(Key, Value, Line), member(meta(Line, Key, Value), Metas), Meta).

%   check_kb(+File, -Abs, -Problems, -Rules, -Metas) is det.
%
%   Rules is a list of rule(Line, Id, Conditions, Conclusion, CF, Key)
%   and Metas a list of meta(Line, Key, Value), both in file order.
%   They are only meaningful if Problems is [].

check_kb(File, Abs, Problems, Rules, Metas) :-
    must_be(nonvar, File),
    kb_file_text(File, Abs, Text, FileProblems),
    (   var(Text)
    ->  Items = [],
        Complete = false
    ;   text_items(Text, Items, Complete)
    ),
    items_entries(Items, Rules, Metas, TermProblems),
    (   Complete == true
    ->  kb_structure_problems(Rules, Metas, StructureProblems)
    ;   StructureProblems = []          % coverage of a partial read is moot
    ),
    append([FileProblems, TermProblems, StructureProblems], Problems0),
    sort(1, @=<, Problems0, Problems).


%   kb_file_text(+File, -Abs, -Text, -Problems) is det.
%
%   Text is the content of File as a string, unbound if it cannot be
%   read.  Problems are whole-file problems (line 0) and encoding
%   problems.

kb_file_text(File, Abs, Text, Problems) :-
    (   catch(exists_directory(File), _, fail)
    ->  problem_list(0, "~q is a directory, not a KB file", [File], Problems)
    ;   exact_file(File, Abs0)
    ->  (   exists_file(Abs0)
        ->  Abs = Abs0,
            readable_kb_text(Abs, Text, Problems)
        ;   problem_list(0, "~q is not a regular file (a FIFO, device or socket?); a KB must be one",
                         [File], Problems)
        )
    ;   problem_list(0, "cannot read ~q: no such file", [File], Problems)
    ).

%   exact_file(+File, -Abs) is semidet.
%
%   Abs is the absolute name of the existing file, directory or other
%   file system object File, exactly as given: no extension is added
%   and no path alias (such as library(x)) is expanded, so that the
%   file checked is the file named.

exact_file(File, Abs) :-
    atomic(File),
    catch(absolute_file_name(File, Abs,
                             [ access(exist),
                               extensions(['']),
                               expand(false),
                               file_errors(fail)
                             ]),
          _, fail).

readable_kb_text(Abs, Text, Problems) :-
    kb_limit(bytes, MaxBytes),
    (   \+ access_file(Abs, read)
    ->  problem_list(0, "cannot read ~w: permission denied", [Abs], Problems)
    ;   size_file(Abs, Size),
        Size > MaxBytes
    ->  problem_list(0, "file is larger than 1 MB (~D bytes)", [Size], Problems)
    ;   Limit is MaxBytes + 1,
        catch(setup_call_cleanup(
                  open(Abs, read, In, [type(binary)]),
                  read_string(In, Limit, Bytes),
                  close(In)),
              Error,
              true),
        (   nonvar(Error)
        ->  message_string(Error, Msg),
            problem_list(0, "cannot read ~w: ~w", [Abs, Msg], Problems)
        ;   string_length(Bytes, Length),
            Length > MaxBytes
        ->  problem_list(0, "file is larger than 1 MB", [], Problems)
        ;   bytes_text(Bytes, Text, Problems)
        )
    ).

%   bytes_text(+Bytes, -Text, -Problems) is det.
%
%   Decode the UTF-8 string of bytes.  We decode ourselves rather than
%   using a UTF-8 stream, because a stream prints a warning for each
%   invalid byte; here an invalid byte is a problem, replaced by
%   U+FFFD so that the rest of the file can still be checked.  The
%   decoding is strict (RFC 3629): overlong forms, surrogates and code
%   points above U+10FFFF are invalid too, so that every character of
%   the text is one that SWI-Prolog and Python agree on.

bytes_text(Bytes, Text, Problems) :-
    string_codes(Bytes, Codes0),
    (   Codes0 = [0xEF,0xBB,0xBF|Codes1]        % UTF-8 byte order mark
    ->  true
    ;   Codes1 = Codes0
    ),
    (   ascii_codes(Codes1)
    ->  Codes = Codes1,
        BadLines = []
    ;   utf8_decode(Codes1, 1, Codes, BadLines0),
        sort(BadLines0, BadLines)
    ),
    string_codes(Text, Codes),
    findall(problem(Line, "invalid UTF-8 byte sequence"),
            member(Line, BadLines),
            Problems).

ascii_codes(Codes) :-
    \+ ( member(C, Codes), C > 0x7F ).

%   utf8_decode(+Bytes, +Line, -Codes, -BadLines) is det.
%
%   Codes are the characters of the UTF-8 Bytes, with U+FFFD for each
%   byte that does not start a valid sequence; BadLines the lines of
%   those bytes.

utf8_decode([], _, [], []).
utf8_decode([B|Bs], Line, Codes, BadLines) :-
    (   utf8_char(B, Bs, C, Rest)
    ->  Codes = [C|Codes1],
        (   C == 0'\n
        ->  Line1 is Line + 1
        ;   Line1 = Line
        ),
        BadLines = BadLines1
    ;   Codes = [0xFFFD|Codes1],
        Rest = Bs,
        Line1 = Line,
        BadLines = [Line|BadLines1]
    ),
    utf8_decode(Rest, Line1, Codes1, BadLines1).

utf8_char(B0, Bs, B0, Bs) :-
    B0 < 0x80,
    !.
utf8_char(B0, [B1|Bs], C, Bs) :-
    between(0xC2, 0xDF, B0),
    !,
    utf8_tail(B1, T1),
    C is (B0 /\ 0x1F) << 6 \/ T1.
utf8_char(B0, [B1,B2|Bs], C, Bs) :-
    between(0xE0, 0xEF, B0),
    !,
    utf8_tail(B1, T1),
    utf8_tail(B2, T2),
    C is (B0 /\ 0x0F) << 12 \/ T1 << 6 \/ T2,
    C >= 0x800,
    \+ between(0xD800, 0xDFFF, C).
utf8_char(B0, [B1,B2,B3|Bs], C, Bs) :-
    between(0xF0, 0xF4, B0),
    utf8_tail(B1, T1),
    utf8_tail(B2, T2),
    utf8_tail(B3, T3),
    C is (B0 /\ 0x07) << 18 \/ T1 << 12 \/ T2 << 6 \/ T3,
    between(0x10000, 0x10FFFF, C).

utf8_tail(B, T) :-
    B /\ 0xC0 =:= 0x80,
    T is B /\ 0x3F.


%   text_items(+Text, -Items, -Complete) is det.
%
%   Items is a list of term(Line, Term, VarNames, QuasiQuotations) and
%   problem(Line, Message) for the terms of Text, in order.  Complete
%   is `false` if reading stopped before the end of Text.

%
%   SWI-Prolog's reader recurses on the C stack for every level of
%   brackets, and where Prolog runs embedded without signal handling
%   (pyswip starts it with --nosignals) a C-stack overflow is a
%   segmentation fault instead of an exception.  So the text is read in
%   a thread of its own with a C stack large enough for the deepest
%   term that fits in the file size limit (kb_limit(c_stack_per_byte,
%   _) bytes of stack per byte of file; the reader needs less than 1000
%   bytes of stack per level, and a level takes at least two bytes of
%   text).  A term nested deeper than kb_limit(depth, _) is then
%   refused by read_items/4, so nothing after the read ever sees one.

text_items(Text, Items, Complete) :-
    kb_limit(bytes, MaxBytes),
    kb_limit(c_stack_per_byte, PerByte),
    CStack is MaxBytes * PerByte,
    setup_call_cleanup(
        message_queue_create(Queue),
        ( thread_create(text_items_to(Text, Queue), Id, [c_stack(CStack)]),
          thread_join(Id, Status),
          (   Status == true,
              thread_get_message(Queue, items(Items0, Complete0), [timeout(0)])
          ->  Items = Items0,
              Complete = Complete0
          ;   message_string(Status, Msg0),
              format(string(Msg), "cannot read the file: ~w", [Msg0]),
              Items = [problem(0, Msg)],
              Complete = false
          )
        ),
        message_queue_destroy(Queue)).

text_items_to(Text, Queue) :-
    setup_call_cleanup(
        open_string(Text, In),
        read_items(In, 0, Items, Complete),
        close(In)),
    thread_send_message(Queue, items(Items, Complete)).

read_items(In, Count, Items, Complete) :-
    character_count(In, Start),
    catch(read_term(In, Term,
                    [ term_position(Pos),
                      variable_names(VarNames),
                      quasi_quotations(QQ),
                      syntax_errors(error),
                      double_quotes(string),
                      back_quotes(codes),
                      module(instinctive)
                    ]),
          Error, true),
    Count1 is Count + 1,
    kb_limit(terms, MaxTerms),
    (   nonvar(Error)
    ->  read_error_item(Error, In, Item),
        Items = [Item|More],
        character_count(In, End),
        (   End > Start,
            Error = error(syntax_error(_), _)
        ->  read_items(In, Count1, More, Complete)
        ;   More = [],                          % cannot resynchronise
            Complete = false
        )
    ;   Term == end_of_file,
        at_end_of_stream(In)
    ->  Items = [],
        Complete = true
    ;   stream_position_data(line_count, Pos, Line),
        (   Count1 > MaxTerms
        ->  format(string(Msg),
                   "more than ~D terms; the rest of the file is not read",
                   [MaxTerms]),
            Items = [problem(Line, Msg)],
            Complete = false
        ;   kb_limit(depth, MaxDepth),
            deeper_than(Term, MaxDepth)
        ->  format(string(Msg),
                   "term nested more than ~D levels deep; a KB term is never that deep",
                   [MaxDepth]),
            Items = [problem(Line, Msg)|More],
            read_items(In, Count1, More, Complete)
        ;   Items = [term(Line, Term, VarNames, QQ)|More],
            read_items(In, Count1, More, Complete)
        )
    ).

%   deeper_than(@Term, +Max) is semidet.
%
%   Term has compound terms nested more than Max levels deep, counting
%   the arguments of compounds and the elements of lists (the tail of a
%   list is at the level of the list, so a long list is not deep).  It
%   looks at no more of Term than the first Max levels.

deeper_than(Term, Max) :-
    compound(Term),
    (   Max =< 0
    ->  true
    ;   Max1 is Max - 1,
        (   Term = [_|_]
        ->  list_deeper_than(Term, Max1)
        ;   arg(_, Term, Arg),
            deeper_than(Arg, Max1)
        ->  true
        )
    ).

list_deeper_than([H|T], Max1) :-
    (   deeper_than(H, Max1)
    ->  true
    ;   compound(T),
        T = [_|_]
    ->  list_deeper_than(T, Max1)
    ;   deeper_than(T, Max1)
    ).

read_error_item(error(syntax_error(What), Context), In, problem(Line, Msg)) :-
    !,
    (   error_context_line(Context, Line)
    ->  true
    ;   line_count(In, Line)
    ),
    syntax_error_text(What, Text),
    format(string(Msg), "syntax error: ~w", [Text]).
read_error_item(Error, In, problem(Line, Msg)) :-
    line_count(In, Line),
    message_string(Error, Text),
    format(string(Msg), "cannot read term: ~w", [Text]).

error_context_line(stream(_, Line, _, _), Line).
error_context_line(file(_, Line, _, _), Line).
error_context_line(string(_, _), 1).

%   syntax_error_text(+What, -Text) is det.
%
%   Text describes the syntax error What as SWI-Prolog does, starting
%   in lower case (e.g. "operator expected").

syntax_error_text(What, Text) :-
    message_string(error(syntax_error(What), _), Full),
    (   sub_string(Full, Before, _, After, ": "),
        Before > 0
    ->  sub_string(Full, _, After, 0, Detail)
    ;   Detail = Full
    ),
    (   sub_string(Detail, _, _, _, " ")
    ->  Detail1 = Detail
    ;   split_string(Detail, "_", "", Words),   % e.g. float_overflow
        atomic_list_concat(Words, ' ', Detail1)
    ),
    (   sub_atom(Detail1, 0, 1, Rest, First),
        sub_atom(Detail1, 1, Rest, 0, Tail)
    ->  downcase_atom(First, Lower),
        atomic_list_concat([Lower, Tail], Text0)
    ;   Text0 = Detail1
    ),
    atom_string(Text0, Text).


                 /*******************************
                 *         TERM CHECKS          *
                 *******************************/

%   items_entries(+Items, -Rules, -Metas, -Problems) is det.

items_entries([], [], [], []).
items_entries([Item|Items], Rules, Metas, Problems) :-
    item_entries(Item, Rules, Rules1, Metas, Metas1, Problems, Problems1),
    items_entries(Items, Rules1, Metas1, Problems1).

item_entries(problem(Line, Msg), Rs, Rs, Ms, Ms, [problem(Line, Msg)|Ps], Ps).
item_entries(term(Line, Term, VarNames, QQ), Rs0, Rs, Ms0, Ms, Ps0, Ps) :-
    catch(term_check(Term, QQ, VarNames, Entry, Msgs), Error,
          ( message_string(Error, Text),
            format(string(Msg), "cannot check term: ~w", [Text]),
            Entry = none,
            Msgs = [Msg]
          )),
    entry_lists(Entry, Line, Rs0, Rs, Ms0, Ms),
    line_problems(Msgs, Line, Ps0, Ps).

entry_lists(none, _, Rs, Rs, Ms, Ms).
entry_lists(rule(Id, Conds, Concl, CF, Key), Line,
            [rule(Line, Id, Conds, Concl, CF, Key)|Rs], Rs, Ms, Ms).
entry_lists(meta(Key, Value), Line, Rs, Rs, [meta(Line, Key, Value)|Ms], Ms).

line_problems([], _, Ps, Ps).
line_problems([Msg|Msgs], Line, [problem(Line, Msg)|Ps0], Ps) :-
    line_problems(Msgs, Line, Ps0, Ps).

%   term_check(+Term, +QQ, +VarNames, -Entry, -Messages) is det.
%
%   Entry is none, rule(Id, Conds, Concl, CF, Key) or meta(Key, Value).
%   An entry may come with problems; it is still used for the checks of
%   the whole file (duplicate ids, coverage).

term_check(Term, QQ, VarNames, Entry, Msgs) :-
    (   QQ \== []
    ->  Entry = none,
        Msgs = ["quasi-quotation refused: a KB holds data only"]
    ;   unprintable_text(Term, Text, Code)
    ->  Entry = none,
        escaped_text(Text, Shown),
        format(string(Msg),
               "text ~w holds the unprintable character U+~|~`0t~16R~4+; a KB's atoms and strings must be printable (no control characters, escape sequences or bidirectional overrides)",
               [Shown, Code]),
        Msgs = [Msg]
    ;   term_check(Term, VarNames, Entry, Msgs)
    ).

%   unprintable_text(@Term, -Text, -Code) is semidet.
%
%   Text is the first atom or string in Term (functor names included)
%   that holds a character that must not reach a terminal: Code is that
%   character.  Such text could fake output lines or send escape
%   sequences when a KB is shown.

unprintable_text(Term, Text, Code) :-
    sub_text(Term, Text),
    atom_codes(Text, Codes),
    member(Code, Codes),
    unprintable_code(Code),
    !.

sub_text(Term, Text) :-
    (   atom(Term)
    ;   string(Term)
    ),
    !,
    Text = Term.
sub_text(Term, Text) :-
    compound(Term),
    (   compound_name_arity(Term, Name, _),
        Text = Name
    ;   arg(_, Term, Arg),
        sub_text(Arg, Text)
    ).

%   unprintable_code(+Code) is semidet.
%
%   Code is a C0 or C1 control character, DEL, a line or paragraph
%   separator, or a bidirectional formatting character (embeddings,
%   overrides, isolates and marks).

unprintable_code(C) :- C < 0x20.
unprintable_code(C) :- between(0x7F, 0x9F, C).
unprintable_code(0x061C).
unprintable_code(0x200E).
unprintable_code(0x200F).
unprintable_code(C) :- between(0x2028, 0x202E, C).
unprintable_code(C) :- between(0x2066, 0x2069, C).

%   escaped_text(+Text, -Shown) is det.
%
%   Shown is Text in single quotes with every unprintable character
%   written as \uXXXX, safe to print.

escaped_text(Text, Shown) :-
    atom_codes(Text, Codes),
    phrase(escaped_codes(Codes), Out),
    atom_codes(Inner, Out),
    format(string(Shown), "'~w'", [Inner]).

escaped_codes([]) --> [].
escaped_codes([C|Cs]) -->
    (   { unprintable_code(C) }
    ->  { format(codes(Esc), "\\u~|~`0t~16R~4+", [C]) },
        Esc
    ;   [C]
    ),
    escaped_codes(Cs).

term_check(Term, _, none, [Msg]) :-
    var(Term),
    !,
    Msg = "a clause of another shape (a variable); a KB holds only rule/4 and kb_meta/2 facts".
term_check((:- Goal), VarNames, none, [Msg]) :-
    !,
    term_text(Goal, VarNames, Text),
    format(string(Msg), "directive refused, not run: :- ~w", [Text]).
term_check((?- Goal), VarNames, none, [Msg]) :-
    !,
    term_text(Goal, VarNames, Text),
    format(string(Msg), "directive refused, not run: ?- ~w", [Text]).
term_check((Head :- Body), VarNames, none, [Msg]) :-
    !,
    term_text(Head, VarNames, HeadText),
    term_text(Body, VarNames, BodyText),
    format(string(Msg), "clause with a body refused: ~w :- ~w",
           [HeadText, BodyText]).
term_check(rule(Id, Conds, Concl, CF), VarNames,
           rule(Id, Conds, Concl, CF, Key), Msgs) :-
    !,
    phrase(rule_problems(Id, Conds, Concl, CF, VarNames, Key), Msgs).
term_check(kb_meta(Key, Value), VarNames, Entry, Msgs) :-
    !,
    phrase(meta_problems(Key, Value, VarNames), Msgs),
    (   atom(Key)
    ->  Entry = meta(Key, Value)
    ;   Entry = none
    ).
term_check(Term, VarNames, none, [Msg]) :-
    term_text(Term, VarNames, Text),
    format(string(Msg),
           "a clause of another shape: ~w; a KB holds only rule/4 and kb_meta/2 facts",
           [Text]).

%   term_text(+Term, +VarNames, -Text) is det.
%
%   Text shows Term with the variable names of the file (`_` for
%   anonymous variables), shortened for messages.

term_text(Term, VarNames, Text) :-
    copy_term(Term-VarNames, Shown-ShownNames),
    maplist(bind_variable_name, ShownNames),
    term_variables(Shown, Anonymous),
    maplist(=('$VAR'('_')), Anonymous),
    format(string(Text0), "~W",
           [ Shown,
             [ quoted(true), portray(false), max_depth(12),
               numbervars(true), spacing(next_argument)
             ]
           ]),
    (   string_length(Text0, Length),
        Length > 120
    ->  sub_string(Text0, 0, 117, _, Start),
        string_concat(Start, "...", Text)
    ;   Text = Text0
    ).

bind_variable_name(Name = Var) :-
    (   var(Var)
    ->  Var = '$VAR'(Name)
    ;   true
    ).

%   Problem messages are collected by DCGs as strings.

problem(Format, Args) -->
    { format(string(Msg), Format, Args) },
    [Msg].


%   meta_problems(+Key, +Value, +VarNames)//

meta_problems(Key, Value, VarNames) -->
    (   { atom(Key) }
    ->  []
    ;   { term_text(Key, VarNames, KeyText) },
        problem("kb_meta key must be an atom, got ~w", [KeyText])
    ),
    (   { \+ atomic(Value) }
    ->  { term_text(Value, VarNames, ValueText) },
        problem("kb_meta value must be atomic (number, atom or string), got ~w",
                [ValueText])
    ;   { atom(Key) }
    ->  meta_value_problems(Key, Value)
    ;   []
    ).

meta_value_problems(format, Value) -->
    !,
    (   { kb_format(Value) }
    ->  []
    ;   { kb_format(Format) },
        problem("unsupported KB format ~q; this engine reads format ~q",
                [Value, Format])
    ).
meta_value_problems(goal, Value) -->
    !,
    (   { atom(Value) }
    ->  []
    ;   problem("kb_meta goal must be an atom, got ~q", [Value])
    ).
meta_value_problems(_, _) -->
    [].


%   rule_problems(+Id, +Conds, +Concl, +CF, +VarNames, -Key)//
%
%   Key is key(Zone, TQ, OQ) if the conditions are well formed (TQ and
%   OQ are quadrants or `any`), otherwise `none`.

rule_problems(Id, Conds, Concl, CF, VarNames, Key) -->
    (   { atom(Id) }
    ->  []
    ;   { term_text(Id, VarNames, IdText) },
        problem("rule id must be an atom, got ~w", [IdText])
    ),
    conditions_problems(Conds, VarNames, Key),
    conclusion_problems(Concl, Conds, VarNames),
    (   { number(CF), CF >= 0, CF =< 1 }    % fails for NaN
    ->  []
    ;   { term_text(CF, VarNames, CFText) },
        problem("certainty factor must be a number in [0, 1], got ~w",
                [CFText])
    ).

conditions_problems(Conds, VarNames, Key) -->
    (   { is_list(Conds) }
    ->  { maplist(condition_kind, Conds, Kinds) },
        kinds_problems(Conds, Kinds, VarNames),
        (   { \+ memberchk(malformed, Kinds) }
        ->  structure_problems(Kinds, Key)
        ;   { Key = none }
        )
    ;   { term_text(Conds, VarNames, Text),
          Key = none
        },
        problem("conditions must be a list, got ~w", [Text])
    ).

%   condition_kind(+Condition, -Kind) is det.
%
%   Kind is zone(Z), target_quadrant(Q), obstacle_quadrant(Q),
%   direction(D), or one of malformed, bad(Message-Args).

condition_kind(C, Kind) :-
    (   condition_form(C, Form, Value)
    ->  form_kind(Form, Value, Kind)
    ;   Kind = malformed
    ).

%   condition_form(@Condition, -Form, -Value) is semidet.
%
%   Condition is Object(Attribute, Value) with Object and Attribute
%   atoms; Form is Object-Attribute.  Call with Form unbound and
%   compare it with ==/2, so that robot(_, safe) is never taken for
%   (and bound to) robot(zone, safe).

condition_form(C, Object-Attribute, Value) :-
    compound(C),
    compound_name_arity(C, Object, 2),
    arg(1, C, Attribute),
    atom(Attribute),
    arg(2, C, Value).

form_kind(robot-zone, Z, Kind) :-
    !,
    vocabulary_kind(Z, zone, zone(Z), Kind).
form_kind(target-quadrant, Q, Kind) :-
    !,
    vocabulary_kind(Q, quadrant, target_quadrant(Q), Kind).
form_kind(obstacle-quadrant, Q, Kind) :-
    !,
    vocabulary_kind(Q, quadrant, obstacle_quadrant(Q), Kind).
form_kind(target-direction, D, Kind) :-
    !,
    (   var(D)
    ->  Kind = direction(D)
    ;   vocabulary_kind(D, direction, direction(D), Kind)
    ).
form_kind(_, _, malformed).

vocabulary_kind(Value, Type, Kind0, Kind) :-
    (   atom(Value),
        known(Type, Value)
    ->  Kind = Kind0
    ;   Kind = malformed
    ).

known(zone, Z) :- zone(Z).
known(quadrant, Q) :- quadrant(Q).
known(direction, D) :- compass_action(D).

kinds_problems([], [], _) --> [].
kinds_problems([C|Cs], [K|Ks], VarNames) -->
    (   { K == malformed }
    ->  condition_problem(C, VarNames)
    ;   []
    ),
    kinds_problems(Cs, Ks, VarNames).

condition_problem(C, VarNames) -->
    { term_text(C, VarNames, Text),
      (   condition_form(C, Form, _)
      ->  true
      ;   Form = none
      )
    },
    (   { Form == robot-zone }
    ->  problem("unknown zone in condition ~w; zones are ~w",
                [Text, "safe, not_safe, victory, collision"])
    ;   { Form == target-quadrant ; Form == obstacle-quadrant }
    ->  problem("unknown quadrant in condition ~w; quadrants are ~w",
                [Text, "r1, r2, r3, r4"])
    ;   { Form == target-direction }
    ->  problem("unknown direction in condition ~w; directions are the compass actions",
                [Text])
    ;   problem("malformed condition ~w; expected robot(zone, Z), target(quadrant, Q), obstacle(quadrant, Q) or target(direction, D)",
                [Text])
    ).

%   structure_problems(+Kinds, -Key)//
%
%   The shape of a rule: one zone, at most one of each other condition,
%   quadrants exactly in not_safe rules.

structure_problems(Kinds, Key) -->
    { findall(Z, member(zone(Z), Kinds), Zones),
      findall(Q, member(target_quadrant(Q), Kinds), TQs),
      findall(Q, member(obstacle_quadrant(Q), Kinds), OQs),
      findall(D, member(direction(D), Kinds), Ds)
    },
    at_most_one(TQs, "target(quadrant, Q)"),
    at_most_one(OQs, "obstacle(quadrant, Q)"),
    at_most_one(Ds, "target(direction, D)"),
    (   { Zones = [Zone] }
    ->  zone_structure(Zone, TQs, OQs, Key0),
        { (   TQs = [_,_|_] ; OQs = [_,_|_] ; Ds = [_,_|_]
          ->  Key = none
          ;   Key = Key0
          )
        }
    ;   { Key = none },
        (   { Zones == [] }
        ->  problem("no robot(zone, Z) condition; every rule tests exactly one zone", [])
        ;   problem("more than one robot(zone, Z) condition", [])
        )
    ).

at_most_one([], _) --> !.
at_most_one([_], _) --> !.
at_most_one(_, What) --> problem("more than one ~w condition", [What]).

zone_structure(not_safe, TQs, OQs, Key) -->
    !,
    (   { TQs = [TQ|_], OQs = [OQ|_] }
    ->  { Key = key(not_safe, TQ, OQ) }
    ;   { Key = none },
        problem("a not_safe rule must test target(quadrant, Q) and obstacle(quadrant, Q)", [])
    ).
zone_structure(Zone, TQs, OQs, Key) -->
    (   { TQs == [], OQs == [] }
    ->  { Key = key(Zone, any, any) }
    ;   { Key = none },
        problem("a ~w rule must not test quadrants; only not_safe rules are per state",
                [Zone])
    ).

conclusion_problems(Concl, Conds, VarNames) -->
    (   { condition_form(Concl, Form, A),
          Form == robot-action
        }
    ->  (   { var(A) }
        ->  (   { term_variables(Conds, CondVars),
                  member(V, CondVars), V == A
                }
            ->  []
            ;   { term_text(A, VarNames, Text) },
                problem("conclusion variable ~w is not bound by a condition", [Text])
            )
        ;   { atom(A), action(A) }
        ->  []
        ;   { term_text(A, VarNames, Text) },
            problem("unknown action ~w; actions are the compass actions, success and stop",
                    [Text])
        )
    ;   { term_text(Concl, VarNames, Text) },
        problem("malformed conclusion ~w; expected robot(action, A)", [Text])
    ).


                 /*******************************
                 *       WHOLE-FILE CHECKS      *
                 *******************************/

%   kb_structure_problems(+Rules, +Metas, -Problems) is det.

kb_structure_problems(Rules, Metas, Problems) :-
    phrase(( duplicate_rule_ids(Rules),
             duplicate_meta_keys(Metas),
             required_meta(Metas),
             not_safe_coverage(Rules),
             zone_coverage(Rules)
           ),
           Problems).

line_problem(Line, Format, Args) -->
    { format(string(Msg), Format, Args) },
    [problem(Line, Msg)].

duplicate_rule_ids(Rules) -->
    { findall(Id-Line, ( member(rule(Line, Id, _, _, _, _), Rules), atom(Id) ),
              Pairs)
    },
    duplicates(Pairs, "duplicate rule id ~q (first defined at line ~d)").

duplicate_meta_keys(Metas) -->
    { findall(Key-Line, member(meta(Line, Key, _), Metas), Pairs) },
    duplicates(Pairs, "duplicate kb_meta key ~q (first defined at line ~d)").

%   duplicates(+KeyLinePairs, +Format)//
%
%   A problem on the line of every later occurrence of a key, naming
%   the line of the first.  KeyLinePairs is in file order.

duplicates(Pairs, Format) -->
    { sort(1, @=<, Pairs, ByKey) },             % stable: file order per key
    duplicate_groups(ByKey, Format).

duplicate_groups([], _) --> [].
duplicate_groups([Key-First|Pairs], Format) -->
    later_duplicates(Pairs, Key, First, Format, Rest),
    duplicate_groups(Rest, Format).

later_duplicates([Key0-Line|Pairs], Key, First, Format, Rest) -->
    { Key0 == Key },
    !,
    line_problem(Line, Format, [Key, First]),
    later_duplicates(Pairs, Key, First, Format, Rest).
later_duplicates(Pairs, _, _, _, Pairs) -->
    [].

required_meta(Metas) -->
    (   { memberchk(meta(_, format, _), Metas) }
    ->  []
    ;   { kb_format(Format) },
        line_problem(0, "missing kb_meta(format, ~q)", [Format])
    ),
    (   { memberchk(meta(_, goal, _), Metas) }
    ->  []
    ;   line_problem(0, "missing kb_meta(goal, G)", [])
    ).

not_safe_coverage(Rules) -->
    { findall(TQ-OQ, ( quadrant(TQ), quadrant(OQ) ), States) },
    states_coverage(States, Rules).

states_coverage([], _) --> [].
states_coverage([TQ-OQ|States], Rules) -->
    { findall(Line-Id,
              member(rule(Line, Id, _, _, _, key(not_safe, TQ, OQ)), Rules),
              Covering),
      format(string(State), "not-safe state target ~w, obstacle ~w", [TQ, OQ])
    },
    coverage(Covering, State),
    states_coverage(States, Rules).

zone_coverage(Rules) -->
    { findall(Zone, single_rule_zone(Zone), Zones) },
    zones_coverage(Zones, Rules).

zones_coverage([], _) --> [].
zones_coverage([Zone|Zones], Rules) -->
    { findall(Line-Id,
              member(rule(Line, Id, _, _, _, key(Zone, _, _)), Rules),
              Covering),
      format(string(What), "zone ~w", [Zone])
    },
    coverage(Covering, What),
    zones_coverage(Zones, Rules).

%   coverage(+LineIds, +What)//
%
%   What must be covered by exactly one rule.

coverage([], What) -->
    line_problem(0, "no rule for ~w", [What]).
coverage([_], _) -->
    !.
coverage([Line0-Id0|More], What) -->
    extra_rules(More, Line0-Id0, What).

extra_rules([], _, _) --> [].
extra_rules([Line-Id|More], Line0-Id0, What) -->
    line_problem(Line, "~w has more than one rule: ~q (line ~d) and ~q (line ~d)",
                 [What, Id0, Line0, Id, Line]),
    extra_rules(More, Line0-Id0, What).


                 /*******************************
                 *            LOADING           *
                 *******************************/

%!  load_kb(+File) is det.
%
%   Check and load the KB in File under its default name, and make it
%   the current KB.  The default name is the base name of the file
%   without extension, e.g. `goto_ball_500000` for
%   `kbs/goto_ball_500000.pl`, unless another file's KB has that name:
%   then enough of the file's directories are put in front to make it
%   unique (`old/goto_ball_500000`).  See load_kb/2 for errors.

load_kb(File) :-
    load_kb_(File, _Name).

%!  load_kb(+File, +Name) is det.
%
%   Check the KB in File (see check_kb/2) and, if it has no problems,
%   load it as KB Name, replacing any KB of that name, and make it the
%   current KB.  The replacement is atomic: other threads see either
%   the old or the new KB.
%
%   @error  error(kb_invalid(File, Problems), _) if the KB has
%           problems, with Problems as for check_kb/2.  Nothing is
%           changed then: previously loaded KBs and the current KB
%           remain as they were.  The toplevel prints one line
%           `File:Line: Message` per problem.

load_kb(File, Name) :-
    must_be(atom, Name),
    load_kb_(File, Name).

%   load_kb_(+File, ?Name) is det.
%
%   Load File as Name, or under its default name if Name is unbound
%   (and then bind Name).

load_kb_(File, Name) :-
    check_kb(File, Abs, Problems, Rules, Metas),
    (   Problems == []
    ->  (   var(Name)
        ->  kb_default_name(Abs, Name)
        ;   true
        ),
        store_kb(Name, Abs, Rules, Metas)
    ;   throw(error(kb_invalid(File, Problems), _))
    ).

%!  load_kb_result(+File, ?Name, -Result) is det.
%
%   As load_kb/2, but never throws; meant for the Python bridge.
%   Result is `ok` if the KB was loaded and `invalid(Problems)`
%   otherwise, with Problems a list of problem(Line, Message) as for
%   check_kb/2 (Line an integer, Message a string).  An unexpected
%   error, such as a Name that is not an atom, is reported as a single
%   problem on line 0.  If Name is unbound, the default name of
%   load_kb/1 is used and Name is bound to it.

load_kb_result(File, Name, Result) :-
    catch(load_kb_result_(File, Name), Error, true),
    (   var(Error)
    ->  Result = ok
    ;   Error == '$aborted'
    ->  throw(Error)
    ;   Error = error(kb_invalid(_, Problems), _)
    ->  Result = invalid(Problems)
    ;   message_string(Error, Msg),
        Result = invalid([problem(0, Msg)])
    ).

load_kb_result_(File, Name) :-
    (   var(Name)
    ->  true
    ;   must_be(atom, Name)
    ),
    load_kb_(File, Name).

%   kb_default_name(+AbsFile, -Name) is det.
%
%   Name is the base name of AbsFile without its extension, unless a KB
%   of that name is loaded from another file: then the name is prefixed
%   with as many of the file's directories as make it free (e.g.
%   `old/goto_ball_500000`), and at worst it is AbsFile itself.  So two
%   files never share a name, and loading the same file again keeps
%   its name.

kb_default_name(Abs, Name) :-
    file_base_name(Abs, Base),
    file_name_extension(Stem, _, Base),
    file_directory_name(Abs, Dir),
    free_kb_name(Stem, Dir, Abs, Name).

free_kb_name(Candidate, Dir, Abs, Name) :-
    (   \+ ( kb_source_(Candidate, Other), Other \== Abs )
    ->  Name = Candidate
    ;   file_directory_name(Dir, Up),
        file_base_name(Dir, DirBase),
        Up \== Dir,
        DirBase \== ''
    ->  atomic_list_concat([DirBase, /, Candidate], Candidate1),
        free_kb_name(Candidate1, Up, Abs, Name)
    ;   Name = Abs
    ).

store_kb(Name, Abs, Rules, Metas) :-
    kb_index(Rules, Ranked, Table),
    with_mutex(instinctive_kb_store,
               transaction(store_kb_(Name, Abs, Rules, Metas, Ranked, Table))).

store_kb_(Name, Abs, Rules, Metas, Ranked, Table) :-
    remove_kb(Name),
    assertz(kb_source_(Name, Abs)),
    forall(member(meta(Line, Key, Value), Metas),
           ( assertz(kb_meta_(Name, Key, Value)),
             assertz(kb_meta_line_(Name, Key, Line))
           )),
    forall(( member(rule(_, Id, Conds, Concl, CF0, _), Rules),
             CF is float(CF0)
           ),
           assertz(kb_rule_(Name, Id, Conds, Concl, CF))),
    forall(member(ranked(Zone, TQ, OQ, Rule), Ranked),
           assertz(kb_ranked_(Name, Zone, TQ, OQ, Rule))),
    forall(member(candidates(Zone, TQ, OQ, Rules1), Table),
           assertz(kb_candidates_(Name, Zone, TQ, OQ, Rules1))),
    retractall(current_kb_(_)),
    assertz(current_kb_(Name)).

remove_kb(Name) :-
    retractall(kb_source_(Name, _)),
    retractall(kb_meta_(Name, _, _)),
    retractall(kb_meta_line_(Name, _, _)),
    retractall(kb_rule_(Name, _, _, _, _)),
    retractall(kb_ranked_(Name, _, _, _, _)),
    retractall(kb_candidates_(Name, _, _, _, _)),
    retractall(current_kb_(Name)).

%   kb_index(+Rules, -Ranked, -Table) is det.
%
%   Ranked holds the rules in decision order: highest CF first, ties
%   in KB order, as ranked(Zone, TQ, OQ, r(Id, Conds, Action, CF)),
%   where TQ and OQ are variables for rules that do not test them.
%   Table holds, for every zone and every target and obstacle quadrant
%   key (a quadrant or `none` for a percept without one), the ranked
%   rules that can possibly match such a percept.  CFs are stored as
%   floats.

kb_index(Rules, Ranked, Table) :-
    findall(CF-ranked(Zone, TQ, OQ, r(Id, Conds, Action, CF)),
            ( member(rule(_, Id, Conds, robot(action, Action), CF0,
                          key(Zone, TQ0, OQ0)), Rules),
              CF is float(CF0),
              index_value(TQ0, TQ),
              index_value(OQ0, OQ)
            ),
            Keyed),
    sort(1, @>=, Keyed, Sorted),                % stable: ties keep KB order
    pairs_values(Sorted, Ranked),
    findall(candidates(Zone, TQ, OQ, Candidates),
            ( zone(Zone),
              quadrant_key(TQ),
              quadrant_key(OQ),
              findall(Rule, ( member(ranked(Zone, TQ1, OQ1, Rule), Ranked),
                              key_matches(TQ1, TQ),
                              key_matches(OQ1, OQ)
                            ),
                      Candidates)
            ),
            Table).

index_value(any, _) :- !.
index_value(Q, Q).

quadrant_key(Q) :- quadrant(Q).
quadrant_key(none).

key_matches(RuleQ, _) :-
    var(RuleQ),
    !.
key_matches(Q, Q).

%!  use_kb(+Name) is det.
%
%   Make the loaded KB Name the current KB.
%
%   @error existence_error(knowledge_base, Name) if Name is not loaded.

use_kb(Name) :-
    must_be(atom, Name),
    known_kb(Name),
    with_mutex(instinctive_kb_store,
               transaction(( retractall(current_kb_(_)),
                             assertz(current_kb_(Name))
                           ))).

%!  current_kb(?Name) is semidet.
%
%   Name is the current KB, the one used by decide/4, explain/1,2 and
%   why_not/3.  Fails if no KB is current.

current_kb(Name) :-
    current_kb_(Name0),
    Name = Name0.

%!  unload_kb(+Name) is det.
%
%   Remove the KB Name.  If it was the current KB, no KB is current
%   afterwards.
%
%   @error existence_error(knowledge_base, Name) if Name is not loaded.

unload_kb(Name) :-
    must_be(atom, Name),
    known_kb(Name),
    with_mutex(instinctive_kb_store, transaction(remove_kb(Name))).

%!  loaded_kb(?Name, ?File) is nondet.
%
%   KB Name is loaded from File, an absolute file name.

loaded_kb(Name, File) :-
    kb_source_(Name, File).

%!  kb_rule(?KB, ?Id, ?Conditions, ?Conclusion, ?CF) is nondet.
%
%   The rules of the loaded KBs, in KB (file) order.  Conclusion is
%   robot(action, A), and shares variables with Conditions as in the
%   file.  CF is a float.

kb_rule(KB, Id, Conditions, Conclusion, CF) :-
    kb_rule_(KB, Id, Conditions, Conclusion, CF).

%!  kb_meta(?KB, ?Key, ?Value) is nondet.
%
%   The kb_meta(Key, Value) facts of the loaded KBs, in file order.

kb_meta(KB, Key, Value) :-
    kb_meta_(KB, Key, Value).

known_kb(Name) :-
    (   kb_source_(Name, _)
    ->  true
    ;   existence_error(knowledge_base, Name)
    ).

the_current_kb(Name) :-
    (   current_kb_(Name0)
    ->  Name = Name0
    ;   throw(error(no_current_kb, _))
    ).


                 /*******************************
                 *           DECIDING           *
                 *******************************/

%!  kb_summary(+KB, -Meta, -Rules) is det.
%
%   The loaded KB as flat data, for programs: Meta is the list of
%   meta(Key, Value, Line) in file order, Line the line of the fact in
%   the file; Rules the list of
%   rule(Id, Zone, TargetQuadrant, ObstacleQuadrant, Action, CF) in file
%   order, with `none` for a quadrant the rule does not test and
%   `target_direction` for an action taken from target(direction, X).

kb_summary(KB, Meta, Rules) :-
    known_kb(KB),
    findall(meta(K, V, Line), ( kb_meta(KB, K, V), kb_meta_line_(KB, K, Line) ), Meta),
    findall(rule(Id, Zone, TQ, OQ, Action, CF),
            ( kb_rule(KB, Id, Conds, robot(action, A), CF),
              summary_condition(Conds, robot(zone, Zone), none),
              summary_condition(Conds, target(quadrant, TQ), none),
              summary_condition(Conds, obstacle(quadrant, OQ), none),
              (   var(A)
              ->  Action = target_direction
              ;   Action = A
              )
            ),
            Rules).

summary_condition(Conds, Pattern, Default) :-
    (   member(C, Conds), C = Pattern
    ->  true
    ;   arg(2, Pattern, Default)
    ).

%!  decide(+Facts, -Action, -CF, -RuleId) is semidet.
%
%   As decide/5, using the current KB.
%
%   @error error(no_current_kb, _) if no KB is current.

decide(Facts, Action, CF, RuleId) :-
    the_current_kb(KB),
    decide(KB, Facts, Action, CF, RuleId).

%!  decide(+KB, +Facts, -Action, -CF, -RuleId) is semidet.
%
%   Decide the Action for the percept Facts with the rules of KB.
%   Facts is a list of ground facts such as
%
%       ==
%       [ robot(zone, not_safe), target(quadrant, r1),
%         obstacle(quadrant, r3), target(direction, east) ]
%       ==
%
%   A rule matches if each of its conditions unifies with a member of
%   Facts (so X in `target(direction, X)` is bound to the target
%   direction).  Of the matching rules, the one with the highest CF
%   wins; ties go to the rule that comes first in the KB.  Action is
%   the action of its conclusion, CF its certainty factor (a float) and
%   RuleId its id.  Fails if no rule matches.  Leaves no choicepoint.
%
%   This is the only place where decisions are made; explain/2
%   reports the same winner.
%
%   @error existence_error(knowledge_base, KB) if KB is not loaded.
%   @error type_error(list, Facts) if Facts is not a proper list.

decide(KB, Facts, Action, CF, RuleId) :-
    must_be(list, Facts),
    known_kb(KB),
    once(matching_rule(KB, Facts, r(RuleId0, _, Action0, CF0))),
    Action = Action0,
    CF = CF0,
    RuleId = RuleId0.

%   matching_rule(+KB, +Facts, -Rule) is nondet.
%
%   Rule = r(Id, Conds, Action, CF) is a rule of KB whose conditions
%   hold in Facts (Conds and Action instantiated by the match).  Rules
%   are enumerated in decision order, so the first solution is the
%   decision.

matching_rule(KB, Facts, Rule) :-
    candidate_rule(KB, Facts, Rule),
    Rule = r(_, Conds, _, _),
    once(conditions_hold(Conds, Facts)).

conditions_hold([], _).
conditions_hold([Cond|Conds], Facts) :-
    member(Cond, Facts),
    conditions_hold(Conds, Facts).

%   candidate_rule(+KB, +Facts, -Rule) is nondet.
%
%   The rules that may match Facts, in decision order.  Every rule
%   tests exactly one zone, and not_safe rules one target and one
%   obstacle quadrant, so a percept with one zone and at most one fact
%   for each quadrant selects a short candidate list from the table.
%   Other percepts (several zones, unbound values) scan the ranked
%   rules, narrowed by clause indexing on what is known.

candidate_rule(KB, Facts, Rule) :-
    percept_key(Facts, robot(zone, _), Zone),
    percept_key(Facts, target(quadrant, _), TQ),
    percept_key(Facts, obstacle(quadrant, _), OQ),
    (   ground(Zone-TQ-OQ)
    ->  kb_candidates_(KB, Zone, TQ, OQ, Candidates),
        member(Rule, Candidates)
    ;   kb_ranked_(KB, Zone, TQ, OQ, Rule)
    ).

%   percept_key(+Facts, +Pattern, -Key) is det.
%
%   Key is the value V of Pattern = f(Arg, V) if exactly one fact in
%   Facts unifies with Pattern and V is an atom; `none` if no fact
%   unifies with Pattern; otherwise unbound (unknown).  For quadrants,
%   an atom that is not a quadrant is `none` too: only rules that do not
%   test the quadrant can match.

percept_key(Facts, Pattern, Key) :-
    include(unifiable_fact(Pattern), Facts, Matching),
    (   Matching == []
    ->  Key = none
    ;   Matching = [Fact],
        arg(2, Fact, Value),
        atom(Value)
    ->  (   Pattern = robot(zone, _)
        ->  Key = Value
        ;   quadrant(Value)
        ->  Key = Value
        ;   Key = none
        )
    ;   true
    ).

unifiable_fact(Pattern, Fact) :-
    \+ Pattern \= Fact.


                 /*******************************
                 *          EXPLAINING          *
                 *******************************/

%!  explain(+Facts) is det.
%
%   Print, for the current KB, which rule decide/4 fires for Facts and
%   why: each condition with the percept fact that satisfied it, the
%   CF, the other rules that also matched and lost, and the KB used.
%
%   @error error(no_current_kb, _) if no KB is current.

explain(Facts) :-
    explain(Facts, Explanation),
    phrase(explanation_lines(Explanation), Lines, [nl]),
    print_message_lines(current_output, '', Lines).

%!  explain(+Facts, -Explanation) is det.
%
%   Explanation describes the decision of the current KB for Facts.
%   It is a term
%
%       explanation(KB, Winner, Losers)
%
%   where KB is the name of the KB, Winner is `none` if no rule
%   matches and otherwise a term
%
%       match(RuleId, Action, CF, Support)
%
%   for the rule that decide/4 fires, and Losers is a list of match/4
%   terms for the other matching rules, in decision order (highest CF
%   first, ties in KB order).  Support is a list of
%   met(Condition, Fact), one per condition of the rule in rule order:
%   Condition as written in the KB (it may hold a variable, as
%   `target(direction, _)`) and Fact the member of Facts that
%   satisfied it.  Action and CF are as for decide/5.
%
%   @error error(no_current_kb, _) if no KB is current.

explain(Facts, Explanation) :-
    the_current_kb(KB),
    explain(KB, Facts, Explanation).

%!  explain(+KB, +Facts, -Explanation) is det.
%
%   As explain/2, using KB instead of the current KB.

explain(KB, Facts, explanation(KB, Winner, Losers)) :-
    must_be(list, Facts),
    known_kb(KB),
    findall(Match, rule_match(KB, Facts, Match), Matches),
    (   Matches = [Winner|Losers]
    ->  true
    ;   Winner = none,
        Losers = []
    ).

rule_match(KB, Facts, match(Id, Action, CF, Support)) :-
    matching_rule(KB, Facts, r(Id, Conds, Action, CF)),
    once(kb_rule_(KB, Id, Conds0, _, _)),
    maplist(condition_support, Conds0, Conds, Support).

condition_support(Condition, Fact, met(Condition, Fact)).

%!  why_not(+Facts, +RuleId, -Unmet) is det.
%
%   Unmet is the list of conditions of rule RuleId of the current KB
%   that no member of Facts satisfies, in rule order.  Each condition
%   is tested on its own.  Unmet is `[]` if the rule matches (which
%   does not mean that it fires: see explain/2).
%
%   @error error(no_current_kb, _) if no KB is current.
%   @error existence_error(kb_rule, RuleId) if the KB has no such rule.

why_not(Facts, RuleId, Unmet) :-
    the_current_kb(KB),
    why_not(KB, Facts, RuleId, Unmet).

%!  why_not(+KB, +Facts, +RuleId, -Unmet) is det.
%
%   As why_not/3, using KB instead of the current KB.

why_not(KB, Facts, RuleId, Unmet) :-
    must_be(list, Facts),
    known_kb(KB),
    (   kb_rule_(KB, RuleId, Conds, _, _)
    ->  exclude(condition_met(Facts), Conds, Unmet)
    ;   existence_error(kb_rule, RuleId)
    ).

condition_met(Facts, Cond) :-
    \+ \+ memberchk(Cond, Facts).


                 /*******************************
                 *      COMMAND-LINE HOOK       *
                 *******************************/

%   user:prolog_load_file(+Spec, +Options)
%
%   Plain `swipl prolog/instinctive.pl kbs/x.pl` consults kbs/x.pl,
%   which would run a hostile KB's directives.  This hook loads files
%   that are named on the command line after this file (or after the
%   command-line file that loaded this file) with load_kb/1 instead,
%   printing a banner or the problems, and succeeds so that they are
%   not consulted.  It does not act on any other load.

user:prolog_load_file(Spec, _Options) :-
    strip_module(Spec, _, File),
    command_line_kb(File, Abs),
    !,
    load_command_line_kb(File, Abs).

command_line_kb(File, Abs) :-
    ground(File),
    command_line_kb_files(KBFiles),
    argument_file(File, Abs),
    memberchk(Abs, KBFiles).

%   argument_file(+Arg, -Abs) is semidet.
%
%   Abs is the file a command-line argument names: the file exactly as
%   given if there is one (also a FIFO or device, which load_kb/1 then
%   refuses), else the Prolog file SWI-Prolog would consult for it
%   (e.g. x.pl for x).  With both `x` and `x.pl` present, `x` is the
%   KB, as everywhere else in qlkb.

argument_file(Arg, Abs) :-
    (   exact_file(Arg, Abs0)
    ->  Abs = Abs0
    ;   catch(absolute_file_name(Arg, Abs,
                                 [ file_type(prolog),
                                   access(exist),
                                   file_errors(fail)
                                 ]),
              _, fail)
    ).

%   command_line_kb_files(-Files) is semidet.
%
%   Files are the absolute names of the files on the command line after
%   this file or after the command-line file that loaded it.  Fails if
%   there are none, which is the common case (e.g. a library load).

command_line_kb_files(Files) :-
    current_prolog_flag(os_argv, Argv),
    module_property(instinctive, file(Self)),
    load_ancestors(Self, Loaders),
    argv_files(Argv, ArgFiles),
    append(_, [Loader|Files], ArgFiles),
    memberchk(Loader, Loaders),
    !,
    Files \== [].

%   load_ancestors(+File, -Files) is det.
%
%   Files is File and the files that (transitively) loaded it.

load_ancestors(File, Files) :-
    load_ancestors([File], [], Files).

load_ancestors([], Seen, Seen).
load_ancestors([File|Queue], Seen, Files) :-
    (   memberchk(File, Seen)
    ->  load_ancestors(Queue, Seen, Files)
    ;   findall(Parent,
                source_file_property(File, load_context(_, Parent:_, _)),
                Parents),
        append(Queue, Parents, Queue1),
        load_ancestors(Queue1, [File|Seen], Files)
    ).

%   argv_files(+Argv, -Files) is det.
%
%   Absolute names of the command-line arguments that are existing
%   Prolog files.

argv_files([], []).
argv_files([Arg|Args], Files) :-
    (   argument_file(Arg, Abs)
    ->  Files = [Abs|Files1]
    ;   Files = Files1
    ),
    argv_files(Args, Files1).

%!  load_kb_arguments is det.
%
%   Load every program argument (the arguments after `--`, flag argv)
%   as a KB file, exactly as named, printing a banner or the problems
%   for each.  This is how `qlkb repl` hands its KBs to swipl:
%
%       ==
%       swipl -g instinctive:load_kb_arguments prolog/instinctive.pl -- KB...
%       ==
%
%   SWI-Prolog itself only loads command-line files that end in .pl;
%   after `--` it loads none, so each KB is loaded as data here, by its
%   exact name, whatever its extension.

load_kb_arguments :-
    current_prolog_flag(argv, Args),
    forall(member(Arg, Args), load_command_line_kb(Arg, Arg)).

load_command_line_kb(File, Abs) :-
    catch(load_kb_(Abs, Name), Error, true),
    (   var(Error)
    ->  aggregate_all(count, kb_rule_(Name, _, _, _, _), Count),
        print_message(informational, instinctive(kb_loaded(Name, Count, File)))
    ;   print_message(error, Error)
    ).


                 /*******************************
                 *           MESSAGES           *
                 *******************************/

%   message_string(+Message, -String) is det.
%
%   String is the text that print_message/2 would print for Message,
%   on one line, for use in a problem.

message_string(Message, String) :-
    (   catch(message_to_codes_(Message, Codes), _, fail)
    ->  split_string(Codes, "\n", " \t", Parts0),
        exclude(==(""), Parts0, Parts),
        atomic_list_concat(Parts, ' ', Atom),
        atom_string(Atom, String)
    ;   format(string(String), "~q", [Message])
    ).

%   There is no public predicate to render a message as text in
%   SWI-Prolog 9.0; translate_message//1 is the one print_message/2
%   uses.  If it is not there, message_string/2 falls back to ~q.

message_to_codes_(Error, Codes) :-
    '$messages':translate_message(Error, Lines, []),
    with_output_to(codes(Codes),
                   print_message_lines(current_output, '', Lines)).

prolog:message(error(kb_invalid(File, Problems), _)) -->
    problem_lines(Problems, File).
prolog:message(error(no_current_kb, _)) -->
    [ 'No current KB; load one with load_kb/1 or select one with use_kb/1' ].
prolog:message(instinctive(kb_loaded(Name, Count, File))) -->
    [ 'loaded KB ~w (~D rules) from ~w'-[Name, Count, File] ].

problem_lines([], _) -->
    [].
problem_lines([problem(Line, Msg)|Problems], File) -->
    [ '~w:~d: ~w'-[File, Line, Msg] ],
    (   { Problems == [] }
    ->  []
    ;   [ nl ],
        problem_lines(Problems, File)
    ).

explanation_lines(explanation(KB, none, _)) -->
    !,
    kb_line(KB),
    [ nl, 'No rule matches.' ].
explanation_lines(explanation(KB, Winner, Losers)) -->
    kb_line(KB),
    [ nl ],
    { Winner = match(_, _, WinnerCF, _) },
    match_lines(Winner, 'fired'),
    (   { Losers == [] }
    ->  [ nl, 'No other rule matched.' ]
    ;   [ nl, 'Also matched, and lost:' ],
        loser_lines(Losers, WinnerCF)
    ).

kb_line(KB) -->
    { (   kb_source_(KB, File)
      ->  true
      ;   File = '?'
      )
    },
    [ 'KB ~w (~w)'-[KB, File] ].

match_lines(match(Id, Action, CF, Support), Verb) -->
    [ 'Rule ~w ~w: robot(action, ~q) with CF ~4f'-[Id, Verb, Action, CF] ],
    support_lines(Support).

support_lines([]) -->
    [].
support_lines([met(Condition, Fact)|Support]) -->
    { copy_term(Condition, Shown),
      numbervars(Shown, 0, _),
      Options = [quoted(true), numbervars(true), spacing(next_argument)]
    },
    [ nl, '    ~W  satisfied by  ~W'-[Shown, Options, Fact, Options] ],
    support_lines(Support).

loser_lines([], _) -->
    [].
loser_lines([match(Id, Action, CF, _)|Losers], WinnerCF) -->
    { (   CF < WinnerCF
      ->  Why = 'lower CF'
      ;   Why = 'same CF, later in the KB'
      )
    },
    [ nl, '  ~w: robot(action, ~q) with CF ~4f (~w)'-[Id, Action, CF, Why] ],
    loser_lines(Losers, WinnerCF).


                 /*******************************
                 *           HELPERS            *
                 *******************************/

problem_list(Line, Format, Args, [problem(Line, Msg)]) :-
    format(string(Msg), Format, Args).
