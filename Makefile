# qlkb: the two commands a new user needs are `make demo` and `make test`; both install what
# is missing first (scripts/bootstrap.sh).
VENV  := .venv
PY    := $(VENV)/bin/python
QLKB  := $(VENV)/bin/qlkb
STAMP := $(VENV)/.qlkb-installed
OUT   := out

# The shipped KBs: one goto_ball training run of 500,000 episodes, written at each checkpoint
# (with its Q-tables, for the raw Q-table baseline), the escape KB of the cognitive level, and
# the paper's learner (learning rate 1, exit valued by its reward alone) for comparison.
KB_EPISODES    := 500000
KB_CHECKPOINTS := 10000,25000,50000,100000,250000
KB_SEED        := 1

.PHONY: all demo test lint kbs bench install clean mutate

all: test

$(STAMP): pyproject.toml scripts/bootstrap.sh
	@scripts/bootstrap.sh
	@touch $@

install: $(STAMP)

# The demo: the shipped 500,000-episode KB drives the robot among 8 obstacles, 4 of them moving,
# with the cognitive level (and its escape KB); the outcome is printed and drawn (Figures 4, 7).
DEMO_SEED := 28

demo: $(STAMP)
	@mkdir -p $(OUT)
	$(QLKB) show kbs/goto_ball_500000.pl
	@echo
	$(QLKB) simulate --kb kbs/goto_ball_500000.pl --obstacles 8 --dynamic 4 --seed $(DEMO_SEED) \
		--plot $(OUT)/demo_field.png --timeline $(OUT)/demo_timeline.png

test: $(STAMP)
	$(PY) -m pytest

lint: $(STAMP)
	$(PY) -m ruff check qlkb tests bench

kbs: $(STAMP)
	$(QLKB) train --quiet --task goto_ball --episodes $(KB_EPISODES) --checkpoints $(KB_CHECKPOINTS) \
		--seed $(KB_SEED) --out 'kbs/goto_ball_{episodes}.pl' --qtable 'kbs/goto_ball_{episodes}.qtable.json'
	$(QLKB) train --quiet --task escape --episodes $(KB_EPISODES) --seed $(KB_SEED) \
		--out 'kbs/escape_{episodes}.pl' --qtable 'kbs/escape_{episodes}.qtable.json'
	$(QLKB) train --quiet --task goto_ball --episodes $(KB_EPISODES) --seed $(KB_SEED) \
		--learning-rate 1 --exit-update end \
		--out 'kbs/paper_goto_ball_{episodes}.pl' --qtable 'kbs/paper_goto_ball_{episodes}.qtable.json'

# Speed: every figure against its target and against the pure-Python reference (docs/performance.md).
bench: $(STAMP)
	$(PY) bench/run.py
	$(PY) bench/latency.py

# Mutation testing (docs/testing.md; not part of `make test` nor of CI): cosmic-ray over the key
# Python modules, each mutant tested by that module's own test files, then one flipped comparison
# at a time in prolog/instinctive.pl and prolog/cognitive.pl against plunit. Prints the scores and
# every surviving mutant; results in out/mutate/. Takes about an hour on 2 cores.
mutate: $(STAMP)
	nice -n 15 $(PY) scripts/mutate.py
	nice -n 15 $(PY) scripts/mutate_prolog.py

clean:
	rm -rf $(OUT) .pytest_cache .hypothesis
