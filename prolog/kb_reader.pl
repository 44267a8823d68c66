:- module(kb_reader,
          [ check_kb/2,                 % +File, -Problems
            check_kb/3,                 % +File, -Problems, -Meta
            check_kb/5,                 % +File, -Abs, -Problems, -Rules, -Metas
            lint_kb/5,                  % +File, +Options, -Problems, -Notes, -Meta
            kb_terms/2,                 % +File, -Terms
            exact_file/2,               % +File, -Abs
            zone/1,                     % ?Zone
            quadrant/1,                 % ?Quadrant
            message_string/2            % +Message, -String
          ]).
:- use_module(library(apply), [exclude/3, foldl/4, maplist/2, maplist/3]).
:- use_module(library(error), [must_be/2]).
:- use_module(library(lists), [append/2, append/3, member/2, nextto/3, nth1/3]).
:- use_module(library(pairs), [group_pairs_by_key/2]).

% Libraries are imported with use_module/2 rather than autoload/2: the
% reader runs inside the hook user:prolog_load_file/2 of instinctive.pl,
% within load_files/2, and autoloading a library from there would
% re-enter the hook.

/** <module> KB reader and checker for qlkb

This module reads a KB file of the instinctive level (prolog/instinctive.pl)
as data and lists everything wrong with it; the instinctive level stores
and consults only what it accepts.  It runs nothing in a file and never
throws for anything in one.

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

Structure of a valid KB: every rule has exactly one zone condition and
at most one condition of each other kind; a `not_safe` rule may test a
target quadrant, an obstacle quadrant, both or neither; rules of the
other zones test no quadrant.  Every state -- each of the 16 not-safe
states (target quadrant x obstacle quadrant) and each of the zones
`safe`, `victory` and `collision` -- must be matched by at least one
rule (a gap is a problem; a state whose rules all fix the target
direction is a note of lint_kb/5).  A state matched by several rules is
allowed: instinctive.pl decides by the highest CF, then the most
conditions, then file order; lint_kb/5 reports such overlaps as notes.
The strict check (lint_kb/5 with strict(true),
`qlkb lint --strict`, which every learned KB passes) demands the shape
the learner writes: a `not_safe` rule tests both quadrants and every
state has exactly one rule.  `kb_meta(format, 1)` and `kb_meta(goal, G)`
(G an atom) must be present.  Files are limited to 1 MB and 10000 terms.

Also refused: a path that is not a regular file (checked before it is
opened), invalid UTF-8 (strictly: overlong forms, surrogates, code points
above U+10FFFF), terms nested more than 100 levels deep, and atoms or
strings holding control characters, escape sequences or bidirectional
formatting characters.
*/

                 /*******************************
                 *          VOCABULARY          *
                 *******************************/

%!  zone(?Zone) is nondet.
%
%   Zone is a zone of the percept: safe, not_safe, victory or collision.

zone(safe).
zone(not_safe).
zone(victory).
zone(collision).

%!  quadrant(?Quadrant) is nondet.
%
%   Quadrant is one of r1 (north-east) to r4 (south-east), counted
%   anticlockwise.

quadrant(r1).
quadrant(r2).
quadrant(r3).
quadrant(r4).

%   The vocabulary of the other abstractions (kb_meta sectors, rings,
%   motion, second_obstacle; docs/kb-format.md): eight sectors s1 (east
%   to north-east) to s8, counted anticlockwise; the rings of the
%   closest obstacle's distance; its motion; `none` for no second
%   obstacle within the not-safe radius; the side of the goal's
%   direction the closest obstacle lies on.

sector(s1).
sector(s2).
sector(s3).
sector(s4).
sector(s5).
sector(s6).
sector(s7).
sector(s8).

ring_name(near).
ring_name(middle).
ring_name(far).

motion_name(approaching).
motion_name(receding).
motion_name(static).

side_name(left).
side_name(right).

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

%!  check_kb(+File, -Abs, -Problems, -Rules, -Metas) is det.
%
%   Rules is a list of rule(Line, Id, Conditions, Conclusion, CF, Key)
%   and Metas a list of meta(Line, Key, Value), both in file order.
%   They are only meaningful if Problems is [].

check_kb(File, Abs, Problems, Rules, Metas) :-
    check_kb_(File, false, Abs, Problems, _Notes, Rules, Metas).

%!  lint_kb(+File, +Options, -Problems, -Notes, -Meta) is det.
%
%   As check_kb/3, and Notes is a list of problem(Line, Message) that
%   are information, not problems: each state matched by more than one
%   rule, with those rules in decision order, on the line of the
%   second of them.  Options:
%
%     - strict(Bool): if `true`, demand the shape the learner writes
%       (every not_safe rule tests both quadrants, every state has
%       exactly one rule): an overlap is then a problem, not a note.
%       Default `false`.

lint_kb(File, Options, Problems, Notes, Meta) :-
    must_be(list, Options),
    (   memberchk(strict(Strict0), Options)
    ->  must_be(boolean, Strict0),
        Strict = Strict0
    ;   Strict = false
    ),
    check_kb_(File, Strict, _Abs, Problems, Notes, _Rules, Metas),
    findall(meta(Key, Value, Line), member(meta(Line, Key, Value), Metas), Meta).

check_kb_(File, Strict, Abs, Problems, Notes, Rules, Metas) :-
    must_be(nonvar, File),
    kb_file_text(File, Abs, Text, FileProblems),
    (   var(Text)
    ->  Items = [],
        Complete = false
    ;   text_items(Text, Items, Complete)
    ),
    items_entries(Items, Rules, Metas, TermProblems),
    (   Complete == true
    ->  kb_structure_problems(Strict, Rules, Metas, StructureProblems, Notes0)
    ;   StructureProblems = [],         % coverage of a partial read is moot
        Notes0 = []
    ),
    append([FileProblems, TermProblems, StructureProblems], Problems0),
    sort(1, @=<, Problems0, Problems),
    sort(1, @=<, Notes0, Notes).

%!  kb_terms(+File, -Terms) is det.
%
%   Terms is the list of term(Line, Term) of the terms File holds, read
%   as data exactly as check_kb/2 reads them (nothing is run); empty if
%   the file cannot be read.  For a caller that only needs to know what
%   kind of file it is (the REPL's consult/1 of a KB).

kb_terms(File, Terms) :-
    must_be(nonvar, File),
    kb_file_text(File, _Abs, Text, _),
    (   var(Text)
    ->  Terms = []
    ;   text_items(Text, Items, _),
        findall(term(Line, Term), member(term(Line, Term, _, _), Items), Terms)
    ).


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

%!  exact_file(+File, -Abs) is semidet.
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
        ( catch(( thread_create(text_items_to(Text, Queue), Id, [c_stack(CStack)]),
                  thread_join(Id, Status)
                ),
                Error,
                Status = exception(Error)),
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
form_kind(target-sector, S, Kind) :-
    !,
    vocabulary_kind(S, sector, target_sector(S), Kind).
form_kind(obstacle-sector, S, Kind) :-
    !,
    vocabulary_kind(S, sector, obstacle_sector(S), Kind).
form_kind(obstacle-ring, R, Kind) :-
    !,
    vocabulary_kind(R, ring, ring(R), Kind).
form_kind(obstacle-motion, M, Kind) :-
    !,
    vocabulary_kind(M, motion, motion(M), Kind).
form_kind(obstacle-side, D, Kind) :-
    !,
    vocabulary_kind(D, side, side(D), Kind).
form_kind(obstacle2-quadrant, Q, Kind) :-
    !,
    vocabulary_kind(Q, quadrant_or_none, second(quadrant, Q), Kind).
form_kind(obstacle2-sector, S, Kind) :-
    !,
    vocabulary_kind(S, sector_or_none, second(sector, S), Kind).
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
known(sector, S) :- sector(S).
known(ring, R) :- ring_name(R).
known(motion, M) :- motion_name(M).
known(side, D) :- side_name(D).
known(quadrant_or_none, Q) :- ( Q == none -> true ; quadrant(Q) ).
known(sector_or_none, S) :- ( S == none -> true ; sector(S) ).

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
    ;   { Form == target-sector ; Form == obstacle-sector }
    ->  problem("unknown sector in condition ~w; sectors are ~w", [Text, "s1, ..., s8"])
    ;   { Form == obstacle-ring }
    ->  problem("unknown ring in condition ~w; rings are ~w", [Text, "near, middle, far"])
    ;   { Form == obstacle-motion }
    ->  problem("unknown motion in condition ~w; motions are ~w", [Text, "approaching, receding, static"])
    ;   { Form == obstacle-side }
    ->  problem("unknown side in condition ~w; sides are ~w", [Text, "left, right"])
    ;   { Form == obstacle2-quadrant ; Form == obstacle2-sector }
    ->  problem("unknown second obstacle in condition ~w; it is a quadrant (r1..r4) or a sector (s1..s8) as the KB's sectors, or none",
                [Text])
    ;   problem("malformed condition ~w; expected robot(zone, Z), target(quadrant, Q), obstacle(quadrant, Q) or target(direction, D) (or, in a KB of another abstraction, target(sector, S), obstacle(sector, S), obstacle(ring, R), obstacle(motion, M), obstacle2(quadrant|sector, V), obstacle(side, D))",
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
      findall(D, member(direction(D), Kinds), Ds),
      findall(K, ( member(K, Kinds), other_feature_kind(K, _) ), Others),
      findall(F, ( member(K, Others), other_feature_kind(K, F) ), Features0),
      (   TQs == [] -> Features1 = Features0 ; Features1 = [target|Features0] ),
      (   OQs == [] -> Features = Features1 ; Features = [obstacle|Features1] )
    },
    at_most_one(TQs, "target(quadrant, Q)"),
    at_most_one(OQs, "obstacle(quadrant, Q)"),
    at_most_one(Ds, "target(direction, D)"),
    other_features_at_most_once(Features),
    { findall(S, member(target_sector(S), Kinds), TSs),
      findall(S, member(obstacle_sector(S), Kinds), OSs),
      append(TQs, TSs, TKeys),
      append(OQs, OSs, OKeys)
    },
    (   { Zones = [Zone] }
    ->  zone_structure(Zone, TKeys, OKeys, TQs, OQs, Others, Key0),
        { (   (   TQs = [_,_|_] ; OQs = [_,_|_] ; Ds = [_,_|_]
              ;   msort(Features, All), sort(Features, Distinct), All \== Distinct
              )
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

%   zone_structure(+Zone, +TKeys, +OKeys, +TQs, +OQs, +Others, -Key)//
%
%   Key is key(Zone, TQ, OQ), TQ and OQ the target's and the obstacle's
%   quadrant or sector a not_safe rule tests (TKeys, OKeys), `any` for
%   one it does not test.

zone_structure(not_safe, TKeys, OKeys, _, _, _, key(not_safe, TQ, OQ)) -->
    !,
    { first_or_any(TKeys, TQ),
      first_or_any(OKeys, OQ)
    }.
zone_structure(collision, TKeys, OKeys, _, _, _, key(collision, TQ, OQ)) -->
    % per state, as not_safe, in a KB that learned its collision band
    % (kb_meta(collision_band, learn)); collision_shape//2 refuses a
    % collision rule that tests a state feature in any other KB
    !,
    { first_or_any(TKeys, TQ),
      first_or_any(OKeys, OQ)
    }.
zone_structure(Zone, _, _, TQs, OQs, Others, Key) -->
    (   { TQs == [], OQs == [], Others == [] }
    ->  { Key = key(Zone, any, any) }
    ;   { Key = none },
        problem("a ~w rule must not test quadrants, sectors, rings, motion, a second obstacle or a side; only not_safe rules are per state",
                [Zone])
    ).

%   other_feature_kind(+Kind, -Feature) is semidet.
%
%   Kind is a condition of the other abstractions' vocabulary.

other_feature_kind(target_sector(_), target).
other_feature_kind(obstacle_sector(_), obstacle).
other_feature_kind(ring(_), ring).
other_feature_kind(motion(_), motion).
other_feature_kind(second(_, _), second).
other_feature_kind(side(_), side).

other_features_at_most_once(Features) -->
    { msort(Features, Sorted),
      findall(F, ( nextto(F, F1, Sorted), F == F1 ), Twice0),
      sort(Twice0, Twice)
    },
    twice_problems(Twice).

twice_problems([]) --> [].
twice_problems([F|Fs]) -->
    (   { memberchk(F, [target, obstacle]) }
    ->  problem("more than one ~w quadrant or sector condition", [F])
    ;   problem("more than one ~w condition", [F])
    ),
    twice_problems(Fs).

first_or_any([X|_], X) :- !.
first_or_any([], any).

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

%   kb_structure_problems(+Strict, +Rules, +Metas, -Problems, -Notes) is det.

kb_structure_problems(Strict, Rules, Metas, Problems, Notes) :-
    phrase(( duplicate_rule_ids(Rules),
             duplicate_meta_keys(Metas),
             required_meta(Metas)
           ),
           Problems0),
    kb_abstraction(Metas, Abs, AbsProblems),
    (   AbsProblems \== []
    ->  append(Problems0, AbsProblems, Problems),    % the states are unknown: no coverage
        Notes = []
    ;   phrase(vocabulary_fit(Abs, Rules), FitProblems),
        kb_collision_band(Metas, Abs, Band, BandProblems),
        phrase(collision_shape(Band, Rules), ShapeProblems),
        (   Abs == abstraction(4, 1, false, false, false)
        ->  phrase(strict_shape(Strict, Rules), Problems1),
            findall(State, kb_state(State, _), States)
        ;   abstraction_coverage(Strict, Abs, not_safe, Rules, Problems1a, Notes1a),
            (   Band == learn
            ->  abstraction_coverage(Strict, Abs, collision, Rules, Problems1b, Notes1b),
                append(Problems1a, Problems1b, Problems1),
                append(Notes1a, Notes1b, Notes1),
                PerState = [not_safe, collision]
            ;   Problems1 = Problems1a,
                Notes1 = Notes1a,
                PerState = [not_safe]
            ),
            findall(State, ( kb_state(State, _), State = key(Z, _, _), \+ memberchk(Z, PerState) ), States)
        ),
        foldl(state_coverage(Strict, Rules), States, Problems2-Notes2, []-[]),
        append([Problems0, FitProblems, BandProblems, ShapeProblems, Problems1, Problems2], Problems),
        (   var(Notes1) -> Notes = Notes2 ; append(Notes1, Notes2, Notes) )
    ).

%   kb_collision_band(+Metas, +Abstraction, -Band, -Problems) is det.
%
%   Band is `learn` if the KB records kb_meta(collision_band, learn)
%   (its collision band is learned: per-state collision rules, like the
%   not_safe ones), else `stop` (the paper: one collision rule).  The
%   paper's abstraction keeps its 19 rules: `learn` there is a problem.

kb_collision_band(Metas, Abs, Band, Problems) :-
    (   memberchk(meta(Line, collision_band, Value), Metas)
    ->  (   Value == learn
        ->  (   Abs == abstraction(4, 1, false, false, false)
            ->  Band = stop,
                phrase(line_problem(Line, "kb_meta(collision_band, learn) needs another abstraction than the paper's", []),
                       Problems)
            ;   Band = learn,
                Problems = []
            )
        ;   Value == stop
        ->  Band = stop,
            Problems = []
        ;   Band = stop,
            phrase(line_problem(Line, "kb_meta collision_band must be stop or learn, got ~q", [Value]), Problems)
        )
    ;   Band = stop,
        Problems = []
    ).

%   collision_shape(+Band, +Rules)//
%
%   Unless the collision band is learned, a collision rule must not test
%   a state feature (quadrants, sectors, rings, motion, second obstacle).

collision_shape(learn, _) -->
    !,
    [].
collision_shape(stop, Rules) -->
    { findall(Line,
              ( member(rule(Line, _, Conds, _, _, key(collision, _, _)), Rules),
                member(C, Conds),
                \+ C = robot(zone, _),
                \+ C = target(direction, _)
              ),
              Lines0),
      sort(Lines0, Lines)
    },
    collision_shape_lines(Lines).

collision_shape_lines([]) --> [].
collision_shape_lines([Line|Lines]) -->
    line_problem(Line, "a collision rule must not test quadrants, sectors, rings, motion or a second obstacle; only not_safe rules are per state (and collision rules in a KB with kb_meta(collision_band, learn))", []),
    collision_shape_lines(Lines).


                 /*******************************
                 *   THE KB'S STATE ABSTRACTION *
                 *******************************/

%   kb_abstraction(+Metas, -Abstraction, -Problems) is det.
%
%   Abstraction is abstraction(Sectors, Rings, Motion, Second, Side),
%   the state abstraction a KB records in kb_meta(sectors, 4|8),
%   kb_meta(rings, 1..3), kb_meta(motion, true|false),
%   kb_meta(second_obstacle, true|false) and kb_meta(side, true|false);
%   a missing fact is the paper's value (4, 1, false, false, false: 16
%   not-safe states).  Problems are the
%   values that are none of these, on their lines.

kb_abstraction(Metas, abstraction(Sectors, Rings, Motion, Second, Side), Problems) :-
    phrase(( abstraction_meta(Metas, sectors, [4, 8], 4, Sectors),
             abstraction_meta(Metas, rings, [1, 2, 3], 1, Rings),
             abstraction_meta(Metas, motion, [true, false], false, Motion),
             abstraction_meta(Metas, second_obstacle, [true, false], false, Second),
             abstraction_meta(Metas, side, [true, false], false, Side)
           ),
           Problems).

abstraction_meta(Metas, Key, Allowed, Default, Value) -->
    (   { memberchk(meta(Line, Key, Value0), Metas) }
    ->  (   { memberchk(Value0, Allowed) }
        ->  { Value = Value0 }
        ;   { Value = Default,
              atomic_list_concat(Allowed, ', ', AllowedText)
            },
            line_problem(Line, "kb_meta ~w must be one of ~w, got ~q", [Key, AllowedText, Value0])
        )
    ;   { Value = Default }
    ).

%   abstraction_feature(+Abstraction, ?Feature, -Object, -Attribute, -Values)
%
%   The features of the not-safe state of Abstraction, in the learner's
%   order (qlkb.learning.abstraction): a condition on Feature is
%   Object(Attribute, V) with V in Values.  A feature with one value is
%   not a feature (no ring with one ring, no motion when it is off).

abstraction_feature(abstraction(S, _, _, _, _), target, target, A, Vs) :-
    sector_vocabulary(S, A, Vs).
abstraction_feature(abstraction(S, _, _, _, _), obstacle, obstacle, A, Vs) :-
    sector_vocabulary(S, A, Vs).
abstraction_feature(abstraction(_, R, _, _, _), ring, obstacle, ring, Vs) :-
    ring_vocabulary(R, Vs).
abstraction_feature(abstraction(_, _, true, _, _), motion, obstacle, motion, Vs) :-
    findall(M, motion_name(M), Vs).
abstraction_feature(abstraction(S, _, _, true, _), second, obstacle2, A, Vs) :-
    sector_vocabulary(S, A, Vs0),
    append(Vs0, [none], Vs).
abstraction_feature(abstraction(_, _, _, _, true), side, obstacle, side, Vs) :-
    findall(D, side_name(D), Vs).

sector_vocabulary(4, quadrant, Qs) :- findall(Q, quadrant(Q), Qs).
sector_vocabulary(8, sector, Ss) :- findall(S, sector(S), Ss).

ring_vocabulary(2, [near, far]).
ring_vocabulary(3, [near, middle, far]).

%   condition_feature(@Condition, -Feature) is semidet.
%
%   The state feature a condition tests.

condition_feature(C, F) :-
    compound(C),
    C =.. [Object, Attribute, _],
    atom(Attribute),
    condition_feature_(Object, Attribute, F).

condition_feature_(target, quadrant, target).
condition_feature_(target, sector, target).
condition_feature_(obstacle, quadrant, obstacle).
condition_feature_(obstacle, sector, obstacle).
condition_feature_(obstacle, ring, ring).
condition_feature_(obstacle, motion, motion).
condition_feature_(obstacle, side, side).
condition_feature_(obstacle2, quadrant, second).
condition_feature_(obstacle2, sector, second).

%   vocabulary_fit(+Abstraction, +Rules)//
%
%   A problem for every condition on a state feature that the KB's
%   abstraction does not have, or with a value it does not have (e.g.
%   target(quadrant, r1) in a KB of 8 sectors, obstacle(ring, middle)
%   with 2 rings).

vocabulary_fit(Abs, Rules) -->
    { findall(Line-C,
              ( member(rule(Line, _, Conds, _, _, Key), Rules),
                Key \== none,
                member(C, Conds),
                condition_feature(C, F),
                \+ ( abstraction_feature(Abs, F, Object, Attribute, Values),
                     C =.. [Object, Attribute, V],
                     memberchk(V, Values) )
              ),
              Misfits),
      abstraction_conditions_text(Abs, Allowed)
    },
    misfit_problems(Misfits, Abs, Allowed).

misfit_problems([], _, _) --> [].
misfit_problems([Line-C|Misfits], Abs, Allowed) -->
    { Abs = abstraction(S, R, M, Q, D) },
    line_problem(Line, "condition ~W does not fit the KB's abstraction (kb_meta sectors ~w, rings ~w, motion ~w, second_obstacle ~w, side ~w), whose state conditions are ~w",
                 [C, [quoted(true), spacing(next_argument)], S, R, M, Q, D, Allowed]),
    misfit_problems(Misfits, Abs, Allowed).

abstraction_conditions_text(Abs, Text) :-
    findall(T, ( abstraction_feature(Abs, _, Object, Attribute, Values),
                 atomic_list_concat(Values, '|', VText),
                 format(string(T), "~w(~w, ~w)", [Object, Attribute, VText]) ),
            Ts),
    atomic_list_concat(Ts, ', ', Text).

%   abstraction_coverage(+Strict, +Abstraction, +Zone, +Rules, -Problems, -Notes)
%
%   Coverage of the states in Zone (not_safe, or collision in a KB that
%   learned its collision band) of an abstraction other than the
%   paper's (whose 16 states state_coverage/5 checks one by one).  A
%   not_safe rule matches the cube of states that agree with its
%   conditions on the state features (a feature it does not test is
%   free).  Two rules whose cubes meet overlap: a problem in strict
%   mode, else a note, on the later rule's line.  A state no rule
%   matches is a gap, a problem; the states are enumerated only when
%   the cubes do not add up to a partition (so checking a merged KB of
%   thousands of states stays quick), and the first ones are named.

abstraction_coverage(Strict, Abs, Zone, Rules, Problems, Notes) :-
    findall(F-Vs, abstraction_feature(Abs, F, _, _, Vs), Features),
    findall(cube(Line, Id, Cube),
            ( member(rule(Line, Id, Conds, _, _, key(Zone, _, _)), Rules),
              rule_cube(Features, Conds, Cube)
            ),
            Cubes),
    meeting_cubes(Cubes, Overlaps),
    zone_states_text(Zone, What),
    (   Strict == true
    ->  format(string(F1), "~w states are matched by more than one rule: ~~q (line ~~d) and ~~q (line ~~d) overlap", [What]),
        phrase(overlap_messages(Overlaps, F1), OverlapProblems),
        Notes = []
    ;   OverlapProblems = [],
        format(string(F2), "~~q (line ~~d) and ~~q (line ~~d) match some ~w states both; the engine decides by CF, conditions, file order", [What]),
        phrase(overlap_messages(Overlaps, F2), Notes)
    ),
    foldl(cube_size_sum(Features), Cubes, 0, Covered),
    foldl(feature_count, Features, 1, N),
    (   Overlaps == [],
        Covered =:= N
    ->  GapProblems = []
    ;   gap_states(Features, Cubes, Gaps),
        phrase(gap_message(Gaps, N, What), GapProblems)
    ),
    append(OverlapProblems, GapProblems, Problems).

zone_states_text(not_safe, "not-safe").
zone_states_text(collision, "collision-band").

%   meeting_cubes(+Cubes, -Overlaps) is det.
%
%   Overlaps are overlap(Line2, Id1, Line1, Id2) for every pair of cubes
%   that meet, the first one earlier in Cubes, in the order of the pairs
%   (by the first, then by the second).  Two cubes that fix the first
%   feature to different values never meet, so only the pairs within a
%   value of it, and with the cubes that leave it free, are compared.

meeting_cubes(Cubes, Overlaps) :-
    findall(V-(N-C), ( nth1(N, Cubes, C), C = cube(_, _, [V|_]) ), Pairs0),
    msort(Pairs0, Pairs),
    group_pairs_by_key(Pairs, Groups),
    (   memberchk(any-Free, Groups)
    ->  true
    ;   Free = []
    ),
    findall(N1-N2-overlap(L2, I1, L1, I2),
            ( member(V-Group, Groups),
              (   member(N1-C1, Group),
                  member(N2-C2, Group),
                  N1 < N2
              ;   V \== any,
                  member(Na-Ca, Group),
                  member(Nb-Cb, Free),
                  (   Na < Nb
                  ->  N1-C1 = Na-Ca, N2-C2 = Nb-Cb
                  ;   N1-C1 = Nb-Cb, N2-C2 = Na-Ca
                  )
              ),
              C1 = cube(L1, I1, F1),
              C2 = cube(L2, I2, F2),
              cubes_meet(F1, F2)
            ),
            Keyed),
    msort(Keyed, Sorted),
    findall(O, member(_-_-O, Sorted), Overlaps).

rule_cube([], _, []).
rule_cube([F-_|Features], Conds, [V|Cube]) :-
    (   member(C, Conds),
        condition_feature(C, F)
    ->  arg(2, C, V)
    ;   V = any
    ),
    rule_cube(Features, Conds, Cube).

cubes_meet([], []).
cubes_meet([A|As], [B|Bs]) :-
    ( A == any ; B == any ; A == B ),
    !,
    cubes_meet(As, Bs).

cube_size_sum(Features, cube(_, _, Cube), S0, S) :-
    foldl(free_size, Features, Cube, 1, Size),
    S is S0 + Size.

free_size(_-Vs, V, P0, P) :-
    (   V == any
    ->  length(Vs, K),
        P is P0 * K
    ;   P = P0
    ).

feature_count(_-Vs, P0, P) :-
    length(Vs, K),
    P is P0 * K.

gap_states(Features, Cubes, Gaps) :-
    findall(State,
            ( state_values(Features, State),
              \+ ( member(cube(_, _, Cube), Cubes),
                   cubes_meet(Cube, State) )
            ),
            Gaps).

state_values([], []).
state_values([_-Vs|Features], [V|State]) :-
    member(V, Vs),
    state_values(Features, State).

first_gaps([], _, []) :- !.
first_gaps(_, 0, []) :- !.
first_gaps([G|Gs], N, [G|Show]) :-
    N1 is N - 1,
    first_gaps(Gs, N1, Show).

%   At most this many overlapping pairs are named, then their count.
max_overlaps_named(20).

overlap_messages(Overlaps, Format) -->
    { max_overlaps_named(Max) },
    overlap_messages(Overlaps, Format, Max).

overlap_messages([], _, _) --> !.
overlap_messages(Os, _, 0) -->
    !,
    { length(Os, K),
      Os = [overlap(L2, _, _, _)|_]
    },
    line_problem(L2, "and ~D more overlapping pairs of rules", [K]).
overlap_messages([overlap(L2, I1, L1, I2)|Os], Format, Max) -->
    line_problem(L2, Format, [I1, L1, I2, L2]),
    { Max1 is Max - 1 },
    overlap_messages(Os, Format, Max1).

gap_message([], _, _) --> !.
gap_message(Gaps, N, What) -->
    { length(Gaps, K),
      first_gaps(Gaps, 3, Show),
      findall(T, ( member(G, Show), atomic_list_concat(G, ' ', T0), format(string(T), "(~w)", [T0]) ), Ts),
      atomic_list_concat(Ts, ', ', Text)
    },
    line_problem(0, "no rule for ~D of the ~D ~w states, e.g. ~w", [K, N, What, Text]).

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

%   strict_shape(+Strict, +Rules)//
%
%   In strict mode, a not_safe rule must test both quadrants, as the
%   learner writes them.

strict_shape(false, _) -->
    [].
strict_shape(true, Rules) -->
    { findall(Line,
              ( member(rule(Line, _, _, _, _, key(not_safe, TQ, OQ)), Rules),
                \+ ( TQ \== any, OQ \== any )
              ),
              Lines)
    },
    strict_shape_lines(Lines).

strict_shape_lines([]) --> [].
strict_shape_lines([Line|Lines]) -->
    line_problem(Line, "a not_safe rule must test target(quadrant, Q) and obstacle(quadrant, Q)", []),
    strict_shape_lines(Lines).

%   kb_state(?State, -What) is nondet.
%
%   The states every KB must cover, in order: the 16 not-safe states as
%   key(not_safe, TQ, OQ), then the zones safe, victory and collision as
%   key(Zone, any, any); What names the state in messages.

kb_state(key(not_safe, TQ, OQ), What) :-
    quadrant(TQ),
    quadrant(OQ),
    format(string(What), "not-safe state target ~w, obstacle ~w", [TQ, OQ]).
kb_state(key(Zone, any, any), What) :-
    single_rule_zone(Zone),
    format(string(What), "zone ~w", [Zone]).

%   state_coverage(+Strict, +Rules, +State, +Acc0, -Acc)
%
%   Acc is Problems-Notes, difference lists.  A state no rule covers is
%   a problem; one whose rules all fix the target direction, a note.  A
%   state matched by more than one rule is a problem in strict mode and a
%   note otherwise.

state_coverage(Strict, Rules, State, Ps0-Ns0, Ps-Ns) :-
    kb_state(State, What),
    !,
    findall(rule(Line, Id, Conds, CF),
            ( member(rule(Line, Id, Conds, _, CF, Key), Rules),
              key_covers(Key, State)
            ),
            Matching),
    phrase(gap_problems(Matching, What), Ps0, Ps1),
    phrase(direction_note(Matching, What), Ns0, Ns1),
    (   Matching = [_, _|_]
    ->  (   Strict == true
        ->  Matching = [rule(Line0, Id0, _, _)|More],
            phrase(extra_rules(More, Line0-Id0, What), Ps1, Ps),
            Ns = Ns1
        ;   Ps = Ps1,
            phrase(overlap_note(Matching, What), Ns1, Ns)
        )
    ;   Ps = Ps1,
        Ns = Ns1
    ).

key_covers(key(Zone, TQ, OQ), key(Zone, STQ, SOQ)) :-
    quadrant_covers(TQ, STQ),
    quadrant_covers(OQ, SOQ).

quadrant_covers(any, _) :- !.
quadrant_covers(Q, Q).

gap_problems([], What) -->
    !,
    line_problem(0, "no rule for ~w", [What]).
gap_problems(_, _) -->
    [].

%   direction_note(+Matching, +What)//
%
%   A note if every rule that matches the state fixes the target
%   direction: for the other directions no rule fires (the instinctive
%   level answers no decision there, and the cognitive level holds).

direction_note(Matching, What) -->
    (   { Matching = [rule(Line, Id, _, _)|_],
          \+ ( member(rule(_, _, Conds, _), Matching),
               \+ fixed_direction(Conds, _) ),
          findall(D, ( member(rule(_, _, Conds, _), Matching), fixed_direction(Conds, D) ), Ds0),
          sort(Ds0, Ds),
          atomic_list_concat(Ds, ', ', DText)
        }
    ->  line_problem(Line, "~w is matched only when the target direction is ~w (~q, line ~d): for the other directions no rule fires",
                     [What, DText, Id, Line])
    ;   []
    ).

fixed_direction(Conds, D) :-
    member(C, Conds),
    compound(C),
    C = target(direction, D),
    atom(D),
    !.

%   overlap_note(+Matching, +What)//
%
%   One note, on the line of the second matching rule in file order,
%   listing the rules in decision order (as instinctive.pl ranks them).

overlap_note(Matching, What) -->
    { Matching = [_, rule(Line, _, _, _)|_],
      length(Matching, N),
      findall(k(NegCF, NegSpec, L)-R,
              ( member(R, Matching),
                R = rule(L, _, Conds, CF),
                (   number(CF)
                ->  NegCF is -float(CF)
                ;   NegCF = 0.0                 % a problem already
                ),
                length(Conds, Spec),
                NegSpec is -Spec
              ),
              Keyed),
      keysort(Keyed, Sorted),
      findall(Text,
              ( member(_-rule(L, Id, Conds, CF), Sorted),
                length(Conds, Spec),
                (   Spec =:= 1
                ->  Noun = condition
                ;   Noun = conditions
                ),
                format(string(Text), "~q (line ~d, CF ~w, ~d ~w)", [Id, L, CF, Spec, Noun])
              ),
              Texts),
      atomic_list_concat(Texts, ', ', List),
      Sorted = [_-rule(_, Winner, WConds, _)|_],
      (   fixed_direction(WConds, D)
      ->  format(string(Decides), "~q decides when the target direction is ~w", [Winner, D])
      ;   format(string(Decides), "~q decides", [Winner])
      )
    },
    line_problem(Line, "~w is matched by ~d rules, in decision order (highest CF, then more conditions, then file order): ~w; ~w",
                 [What, N, List, Decides]).

extra_rules([], _, _) --> [].
extra_rules([rule(Line, Id, _, _)|More], Line0-Id0, What) -->
    line_problem(Line, "~w has more than one rule: ~q (line ~d) and ~q (line ~d)",
                 [What, Id0, Line0, Id, Line]),
    extra_rules(More, Line0-Id0, What).


                 /*******************************
                 *           MESSAGES           *
                 *******************************/

%!  message_string(+Message, -String) is det.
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


                 /*******************************
                 *           HELPERS            *
                 *******************************/

problem_list(Line, Format, Args, [problem(Line, Msg)]) :-
    format(string(Msg), Format, Args).
