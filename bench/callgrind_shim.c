/*  callgrind_shim.c -- two foreign predicates for bench/replay_instructions.sh

    cg_on/0 and cg_off/0 switch valgrind's callgrind collection on and off
    (its client requests; outside valgrind they do nothing), so that the
    replay counts the instructions of batch:tick_all/4 alone, not those
    of reading the recorded file.  bench/replay_instructions.sh compiles
    it into a temporary directory and bench/replay_ticks.pl loads it when
    the environment variable QLKB_REPLAY_SHIM names it.
*/

#include <SWI-Prolog.h>
#include <valgrind/callgrind.h>

static foreign_t
cg_on(void)
{ CALLGRIND_START_INSTRUMENTATION;
  CALLGRIND_TOGGLE_COLLECT;
  PL_succeed;
}

static foreign_t
cg_off(void)
{ CALLGRIND_TOGGLE_COLLECT;
  PL_succeed;
}

install_t
install_callgrind_shim(void)
{ PL_register_foreign("cg_on", 0, cg_on, 0);
  PL_register_foreign("cg_off", 0, cg_off, 0);
}
