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

.PHONY: all demo test kbs install clean

all: test

$(STAMP): pyproject.toml scripts/bootstrap.sh
	@scripts/bootstrap.sh
	@touch $@

install: $(STAMP)

demo: $(STAMP)
	@mkdir -p $(OUT)
	$(QLKB) train --episodes 20000 --seed 1 --out $(OUT)/demo_goto_ball.pl
	$(QLKB) lint $(OUT)/demo_goto_ball.pl
	$(QLKB) show --rules $(OUT)/demo_goto_ball.pl

test: $(STAMP)
	$(PY) -m pytest

kbs: $(STAMP)
	$(QLKB) train --quiet --task goto_ball --episodes $(KB_EPISODES) --checkpoints $(KB_CHECKPOINTS) \
		--seed $(KB_SEED) --out 'kbs/goto_ball_{episodes}.pl' --qtable 'kbs/goto_ball_{episodes}.qtable.json'
	$(QLKB) train --quiet --task escape --episodes $(KB_EPISODES) --seed $(KB_SEED) \
		--out 'kbs/escape_{episodes}.pl' --qtable 'kbs/escape_{episodes}.qtable.json'
	$(QLKB) train --quiet --task goto_ball --episodes $(KB_EPISODES) --seed $(KB_SEED) \
		--learning-rate 1 --exit-update end \
		--out 'kbs/paper_goto_ball_{episodes}.pl' --qtable 'kbs/paper_goto_ball_{episodes}.qtable.json'

clean:
	rm -rf $(OUT) .pytest_cache .hypothesis
