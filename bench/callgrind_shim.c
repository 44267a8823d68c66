/*  callgrind_shim.c -- foreign predicates for bench/replay_instructions.sh

    cg_on/0 and cg_off/0 switch valgrind's callgrind collection on and off
    (its client requests; outside valgrind they do nothing), so that the
    replay counts the instructions of batch:tick_all/4 alone, not those
    of reading the recorded file.  cg_pause/0 and cg_resume/0 leave out
    a call inside the ticks (bench/replay_instructions.sh --without):
    cg_pause/0 stops the count if it runs and remembers whether it did,
    cg_resume/0 restores what the matching cg_pause/0 found, so that
    pauses nest (callgrind's own request only toggles).
    bench/replay_instructions.sh compiles this file into a temporary
    directory and bench/replay_ticks.pl loads it when the environment
    variable QLKB_REPLAY_SHIM names it.
*/

#include <SWI-Prolog.h>
#include <valgrind/callgrind.h>

#define MAX_PAUSES 4096

static int collecting = 0;
static int paused[MAX_PAUSES];          /* what each open cg_pause/0 found */
static int depth = 0;

static foreign_t
cg_on(void)
{ if ( !collecting )
  { CALLGRIND_START_INSTRUMENTATION;
    CALLGRIND_TOGGLE_COLLECT;
    collecting = 1;
  }
  PL_succeed;
}

static foreign_t
cg_off(void)
{ if ( collecting )
  { CALLGRIND_TOGGLE_COLLECT;
    collecting = 0;
  }
  PL_succeed;
}

static foreign_t
cg_pause(void)
{ if ( depth < MAX_PAUSES )
    paused[depth] = collecting;
  depth++;
  return cg_off();
}

static foreign_t
cg_resume(void)
{ if ( depth > 0 )
  { depth--;
    if ( depth < MAX_PAUSES && paused[depth] )
      return cg_on();
  }
  PL_succeed;
}

install_t
install_callgrind_shim(void)
{ PL_register_foreign("cg_on", 0, cg_on, 0);
  PL_register_foreign("cg_off", 0, cg_off, 0);
  PL_register_foreign("cg_pause", 0, cg_pause, 0);
  PL_register_foreign("cg_resume", 0, cg_resume, 0);
}
