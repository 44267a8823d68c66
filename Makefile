# qlkb: the two commands a new user needs are `make demo` and `make test`; both install what
# is missing first (scripts/bootstrap.sh).
VENV  := .venv
PY    := $(VENV)/bin/python
QLKB  := $(VENV)/bin/qlkb
STAMP := $(VENV)/.qlkb-installed
OUT   := out

# The shipped KBs: one goto_ball training run of 500,000 episodes, written at each checkpoint
# (with its Q-tables, for the raw Q-table baseline), the escape KB of the cognitive level, and
# the paper's learner (learning rate 1, exit valued by its reward alone) for comparison. A learned
# KB has exactly one rule per state: `lint --strict` checks that shape (overlaps are errors).
# kbs/abstractions/: KBs of other state abstractions (issue 12, `make abstractions`), their rules
# merged into a partition of the states (`lint --strict` checks it too).
KB_EPISODES    := 500000
KB_CHECKPOINTS := 10000,25000,50000,100000,250000
KB_SEED        := 1

.PHONY: all demo test lint kbs bench attack install clean suites suite-files mutate results schemas abstractions

all: test

$(STAMP): pyproject.toml scripts/bootstrap.sh scripts/check_extras.py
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

# The suite on TEST_WORKERS processes (pytest-xdist; CI has 2 cores): about 75 s instead of 120 s.
# TEST_WORKERS=0 runs it in this process, as a plain `pytest` does.
TEST_WORKERS ?= 2

test: $(STAMP)
	$(PY) -m pytest -n $(TEST_WORKERS)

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
	@mkdir -p kbs/abstractions
	$(QLKB) train --quiet --task goto_ball --episodes 500000 --seed 1 --sectors 8 \
		--out kbs/abstractions/goto_ball_s8_500000.pl
	$(QLKB) train --quiet --task goto_ball --episodes 2000000 --seed 1 --rings 2 --motion \
		--train-obstacles 8 --train-moving 4 --train-speed-max 0.45 --out kbs/abstractions/goto_ball_r2_motion_2000000.pl
	$(QLKB) train --quiet --task goto_ball --episodes 2000000 --seed 1 --epsilon 0.5 --sectors 8 --rings 2 \
		--train-obstacles 8 --train-moving 4 --train-speed-max 0.45 --out kbs/abstractions/goto_ball_s8_r2_2000000.pl
	$(QLKB) train --quiet --task goto_ball --episodes 3000000 --seed 1 --sectors 8 --rings 2 --motion \
		--train-obstacles 8 --train-moving 4 --train-speed-max 0.45 --out kbs/abstractions/goto_ball_s8_r2_motion_3000000.pl
	$(QLKB) train --quiet --task goto_ball --episodes 2000000 --seed 1 --epsilon 0.5 --side \
		--train-obstacles 12 --train-moving 6 --train-speed-max 0.45 --collision-band learn \
		--out kbs/abstractions/goto_ball_side_band_2000000.pl
	$(QLKB) train --quiet --task goto_ball --episodes 3000000 --seed 2 --epsilon 0.5 --side --second-obstacle \
		--train-obstacles 12 --train-moving 6 --train-speed-max 0.45 --collision-band learn \
		--out kbs/abstractions/goto_ball_side_q2_band_3000000.pl
	$(QLKB) train --quiet --task goto_ball --episodes 2000000 --seed 1 --epsilon 0.5 --side --motion --rings 2 \
		--rad-nz 0.45 --train-obstacles 12 --train-moving 6 --train-speed-max 0.45 --collision-band learn \
		--out kbs/abstractions/goto_ball_side_motion_r2_nz45_band_2000000.pl
	$(QLKB) lint --strict kbs/*.pl kbs/abstractions/*.pl

# Speed: every figure against its target and against the pure-Python reference (docs/performance.md);
# then the soak: `qlkb serve` under mixed good and hostile traffic (docs/protocol.md).
SOAK_MINUTES := 10

bench: $(STAMP)
	@echo "== bench/run.py: training, KB and simulation speed against their targets and the pure-Python reference"
	$(PY) bench/run.py
	@echo "== bench/latency.py: one decision in process (decide/5, cognitive tick) and a round trip over loopback UDP"
	$(PY) bench/latency.py
	@echo "== bench/training.py: training speed of the paper's abstraction and of larger ones"
	$(PY) bench/training.py
	@echo "== bench/batch.py: the agent in lockstep batches of 256, the cost of an agent-tick inside Prolog and around it"
	$(PY) bench/batch.py --agents 256 --scenarios 1024
	$(PY) bench/batch.py --agents 256 --scenarios 1024 --obstacles 0
	@echo "== bench/record_ticks.py, bench/replay_ticks.pl: the same batches' ticks replayed in plain swipl (no Python), with a hash of their commands"
	$(PY) bench/record_ticks.py --agents 256 --scenarios 1024 --out $(OUT)/ticks.txt
	swipl bench/replay_ticks.pl $(OUT)/ticks.txt
	@echo "== bench/replay_instructions.sh: the instructions of 128 episodes' ticks (callgrind; not timed, so steady on a busy machine)"
	$(PY) bench/record_ticks.py --agents 64 --scenarios 128 --out $(OUT)/ticks128.txt
	@if command -v valgrind >/dev/null && command -v cc >/dev/null; then bench/replay_instructions.sh $(OUT)/ticks128.txt; \
	else echo "skipped: needs valgrind and a C compiler (Debian: apt-get install valgrind gcc)"; fi
	@echo "== bench/lookups.pl: what the cognitive level's lookups of settings, counters and the agenda cost"
	swipl bench/lookups.pl
	@echo "== bench/soak.py: $(SOAK_MINUTES) min of good and hostile UDP traffic against qlkb serve (RSS drift, decisions, faults)"
	$(PY) bench/soak.py --minutes $(SOAK_MINUTES)

# Hostile inputs (docs/testing.md, "Hostile inputs"): the bad inputs of issue 9 rebuilt (KBs through
# every command, scenario and mission files, CLI values, SIGINT, special files as outputs, UDP floods,
# fuzz, forged sources, lying servers), each in a child process with a timeout; a table of outcomes by
# item; fails on any crash, hang, traceback, violated check or refusal that does not name its input.
# About 4 minutes on 2 cores; not part of `make test` nor of `make bench`.
attack: $(STAMP)
	nice -n 10 $(PY) bench/attack.py

# The benchmark suites (docs/results.md, "Hard worlds"): the shipped hard suite regenerated (byte
# for byte), then the agent, the KB alone and the baselines on it, on the dense grid and on the
# paper's grid; the section between the suites markers of docs/results.md is rewritten from the
# results. The paper grid's per-scenario records (21,000) go to $(OUT)/, the others beside their JSON.
SUITE_EVAL := nice -n 10 $(QLKB) evaluate --kbs kbs/goto_ball_500000.pl --controllers agent,kb \
	--baselines potential_field,orca,orca_compass,greedy

# The JSON Schemas of scenario and mission files and of the UDP datagrams (schemas/, for editors),
# made from the key tables and bounds qlkb's own checks use (qlkb/schemas.py).
schemas: $(STAMP)
	$(PY) -m qlkb.schemas

suite-files: $(STAMP)
	$(QLKB) scenario --family all --out-dir suites/hard

suites: suite-files
	@mkdir -p $(OUT)
	$(SUITE_EVAL) --scenario-files suites/hard --out docs/results/suite_hard.json --plot docs/results/suite_hard.png
	$(SUITE_EVAL) --scenarios 100 --obstacles 12,16,20 --obstacle-speed-max 0.45 --clearance 0.2 --seed 5 \
		--out docs/results/dense_grid.json --plot docs/results/dense_grid.png
	$(SUITE_EVAL) --scenarios 500 --obstacles 3-9 --out docs/results/paper_grid.json \
		--records $(OUT)/paper_grid.records.jsonl
	$(PY) -m qlkb.experiments.suites docs/results.md docs/results/suite_hard.json docs/results/dense_grid.json \
		docs/results/paper_grid.json $(OUT)/paper_grid.records.jsonl

# Every other figure and results file of docs/results.md and docs/bodies.md, by the commands shown
# there; each command's printed table goes to $(OUT)/results/NAME.txt, and scripts/fill_results.py
# pastes the evaluate tables (and their times) beside their commands.
RESULTS_DIR := $(OUT)/results

results: SHELL := /bin/bash
results: .SHELLFLAGS := -o pipefail -c
results: $(STAMP)
	@mkdir -p $(RESULTS_DIR)
	$(QLKB) evaluate --kbs 'kbs/goto_ball_*.pl' --scenarios 500 --obstacles 3-9 \
		--out docs/results/evaluation.json --plot docs/results/figure6.png | tee $(RESULTS_DIR)/figure6.txt
	$(QLKB) evaluate --kbs kbs/goto_ball_500000.pl kbs/paper_goto_ball_500000.pl --controllers agent,kb \
		--baselines '' --scenarios 500 --obstacles 3-9 \
		--out docs/results/before_after.json --plot docs/results/before_after.png | tee $(RESULTS_DIR)/before_after.txt
	$(QLKB) simulate --kb kbs/goto_ball_500000.pl --controller kb --obstacles 5 --dynamic 2 --seed 1,5,98 \
		--plot docs/results/oscillation_kb.png | tee $(RESULTS_DIR)/oscillation_kb.txt
	$(QLKB) simulate --kb kbs/goto_ball_500000.pl --obstacles 5 --dynamic 2 --seed 1,5,98 \
		--plot docs/results/oscillation_agent.png | tee $(RESULTS_DIR)/oscillation_agent.txt
	$(QLKB) evaluate --kbs 'kbs/goto_ball_*.pl' kbs/paper_goto_ball_500000.pl --controllers kb \
		--baselines greedy --scenarios 500 --obstacles 3-9 \
		--out docs/results/kb_alone.json --plot docs/results/figure6_kb_alone.png | tee $(RESULTS_DIR)/kb_alone.txt
	$(QLKB) simulate --kb kbs/goto_ball_500000.pl --obstacles 8 --dynamic 4 --seed 28 \
		--plot docs/results/figure4.png --timeline docs/results/figure7.png | tee $(RESULTS_DIR)/figure4.txt
	$(QLKB) evaluate --kbs kbs/goto_ball_500000.pl --body omni,humanoid --scenarios 200 --obstacles 3-9 \
		--max-time 240 --baselines '' --out docs/results/bodies.json | tee $(RESULTS_DIR)/bodies.txt
	$(PY) scripts/fill_results.py

# The state abstractions compared (docs/results.md, "Learned knowledge that carries more of the
# load"): each KB of scripts/abstractions.py trained again (and checked against kbs/ byte for byte),
# then alone and under the cognitive level, beside the potential field and ORCA, on the paper's
# grid, the dense grid and suites/hard; docs/results/abstractions.json and .png, and the tables
# between the abstractions markers of docs/results.md.
abstractions: $(STAMP)
	nice -n 10 $(PY) scripts/abstractions.py --workers 2 --doc docs/results.md

# Mutation testing (docs/testing.md; not part of `make test` nor of CI): cosmic-ray over the key
# Python modules, each mutant tested by that module's own test files, then one flipped comparison
# at a time in prolog/instinctive.pl and prolog/cognitive.pl against plunit. Prints the scores and
# every surviving mutant; results in out/mutate/. Takes about an hour on 2 cores.
mutate: $(STAMP)
	nice -n 15 $(PY) scripts/mutate.py
	nice -n 15 $(PY) scripts/mutate_prolog.py

clean:
	rm -rf $(OUT) .pytest_cache .hypothesis
