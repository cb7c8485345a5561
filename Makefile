# Two commands on a fresh machine: `make demo` and `make test`. Both create .venv when needed.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

.PHONY: demo test test-all lint docs bench soak weights fusion heldout eval study study-families web clean

$(STAMP): pyproject.toml
	@test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	# torch first, pinned: the local CPU build. Anything else pulls a multi-GB CUDA build.
	$(BIN)/python -m pip install --quiet torch==2.13.0
	$(BIN)/python -m pip install --quiet -e '.[test]'
	@touch $(STAMP)

demo: $(STAMP)
	$(BIN)/ahead demo

test: $(STAMP)
	$(BIN)/python -m pytest -q

test-all: $(STAMP)
	$(BIN)/python -m pytest -q -m ''

lint: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .
	$(BIN)/mypy

docs: $(STAMP)
	$(BIN)/ahead protocol-docs

bench: $(STAMP)
	$(BIN)/python bench/pipeline.py
	$(BIN)/python bench/dataset.py
	$(BIN)/python bench/inference.py
	$(BIN)/python bench/sim.py
	$(BIN)/python bench/controller.py
	$(BIN)/python bench/servo.py
	$(BIN)/python bench/hold.py
	$(BIN)/python bench/flood.py
	$(BIN)/python bench/stall.py
	$(BIN)/python bench/perception.py

# One hour at 90 Hz with the learned model and the simulated arm: RSS and latency over time.
soak: $(STAMP)
	$(BIN)/python bench/soak.py --minutes 60

# Datasets: the paper-sized one (p1-p5, 60 Hz; LOSO), the broad training mix, a validation set for
# the controller thresholds and the held-out test sets (docs/data.md). Seeds never overlap.
GEN   := $(BIN)/ahead dataset generate --trials 5
DATA  := data/paper
BROAD := data/broad
VAL   := data/val
TEST  := data/test
$(DATA)/dataset.json: | $(STAMP)
	$(GEN) --participants 5 --scenes 40 --seed 0 --out $(DATA)
$(BROAD)/dataset.json: | $(STAMP)
	$(GEN) --participants broad:1-96 --scenes 7 --mix broad --seed 11 --out $(BROAD)
$(VAL)/dataset.json: | $(STAMP)
	$(GEN) --participants broad:6001-6008 --scenes 6 --mix broad --seed 6000 --out $(VAL)
$(TEST)/heldout/dataset.json: | $(STAMP)
	$(GEN) --participants broad:5001-5008 --scenes 6 --mix broad --seed 5000 --out $(TEST)/heldout
	$(GEN) --participants random:5101-5108 --scenes 6 --seed 5100 --out $(TEST)/others
	$(GEN) --participants random:5201-5206 --scenes 6 --seed 5200 --rate 90 --out $(TEST)/rate90
	$(GEN) --participants random:5201-5206 --scenes 6 --seed 5200 --rate 20 --out $(TEST)/rate20
	$(GEN) --participants random:5301-5306 --scenes 3 --seed 5300 --layout box --out $(TEST)/dense-box
	$(GEN) --participants random:5311-5316 --scenes 3 --seed 5310 --layout tray --out $(TEST)/dense-tray
	$(GEN) --participants random:5321-5326 --scenes 3 --seed 5320 --layout shelf --out $(TEST)/dense-shelf
	$(GEN) --participants random:5401-5406 --scenes 6 --seed 5400 --rigid-hand --out $(TEST)/rigid
	$(GEN) --participants drop:7501-7506 --scenes 6 --seed 7500 --out $(TEST)/fam-drop
	$(GEN) --participants controller:7511-7516 --scenes 6 --seed 7510 --out $(TEST)/fam-controller
	$(GEN) --participants packing:7521-7526 --scenes 6 --seed 7520 --out $(TEST)/fam-packing
	$(GEN) --participants mind:7531-7536 --scenes 6 --seed 7530 --out $(TEST)/fam-mind
	$(GEN) --participants hesitant:7541-7546 --scenes 6 --seed 7540 --out $(TEST)/fam-hesitant
	$(GEN) --participants gaze:7551-7556 --scenes 6 --seed 7550 --out $(TEST)/fam-gaze
	$(GEN) --participants realistic:7561-7566 --scenes 6 --seed 7560 --out $(TEST)/fam-realistic
# The fam-* sets: held-out families of people with real people's habits, never trained on (docs/data.md,
# docs/operator.md "Realism traits"), 6 people x 6 scenes x 5 trials each, each family with its own
# session conditions (controller: rigid hand at 20-30 Hz; packing: box and tray cells; ...).
FAMILIES := drop controller packing mind hesitant gaze realistic

# The shipped models (weights/README.md): the goal baseline's parameters, then the relational object
# and slot models on the broad mix (30 min each at most, side by side on two cores; resumable with
# `ahead train ... --resume weights/ahead-object.resume.pt`), calibrated, exported.
weights: $(STAMP) $(BROAD)/dataset.json
	$(BIN)/ahead goal fit --dataset $(BROAD) --out weights/goal.json
	$(BIN)/ahead train --model relational-object --config configs/train-relational.yaml --out weights/ahead-object.pt & \
	$(BIN)/ahead train --model relational-slot --config configs/train-relational.yaml --out weights/ahead-slot.pt; wait
	$(BIN)/ahead export weights/ahead-object.pt --out weights/ahead-object.onnx
	$(BIN)/ahead export weights/ahead-slot.pt --out weights/ahead-slot.onnx

# Every held-out set, Nearest / goal / the shipped models alone (`model`) / as served, through the
# fusion gate (`ahead`); thresholds from the validation set into the service config
# (bench/results/heldout/report.md). The paper's Decoupled model (weights/paper-*) is scored with
# `--learned paper=weights/paper-object.pt,weights/paper-slot.pt` (slow on a CPU: GATv2 per window).
SETS := $(foreach s,heldout others rate90 rate20 dense-box dense-tray dense-shelf rigid $(FAMILIES:%=fam-%),--set $(s)=$(TEST)/$(s))
comma := ,
empty :=
space := $(empty) $(empty)
FAMS := $(subst $(space),$(comma),$(FAMILIES:%=fam-%))
heldout: $(STAMP) $(VAL)/dataset.json $(TEST)/heldout/dataset.json
	$(BIN)/ahead heldout --set val=$(VAL) $(SETS) --dense dense-box,dense-tray,dense-shelf,fam-packing \
		--learned model=weights/ahead-object.pt,weights/ahead-slot.pt \
		--fused ahead=weights/ahead-object.pt,weights/ahead-slot.pt,weights/fusion.json --primary ahead \
		--families $(FAMS) \
		--out bench/results/heldout --write-config configs/default.yaml --thresholds-from val

# The fusion gate of the shipped models with the goal cues (docs/model.md "Fusion"): fitted on 80 people no
# model trained on: the validation set, another population's (data/val-others), and 32 more of each
# population in the broad conditions (data/fit/*: rates, hands and layouts drawn per scene).
VAL_OTHERS := data/val-others
FIT := data/fit
$(VAL_OTHERS)/dataset.json: | $(STAMP)
	$(GEN) --participants random:6101-6108 --scenes 6 --seed 6100 --out $(VAL_OTHERS)
$(FIT)/broad/dataset.json: | $(STAMP)
	$(GEN) --participants broad:6201-6232 --scenes 6 --mix broad --seed 6200 --out $(FIT)/broad
$(FIT)/others/dataset.json: | $(STAMP)
	$(GEN) --participants random:6301-6332 --scenes 6 --mix broad --seed 6300 --out $(FIT)/others
fusion: $(STAMP) $(VAL)/dataset.json $(VAL_OTHERS)/dataset.json $(FIT)/broad/dataset.json $(FIT)/others/dataset.json
	$(BIN)/ahead fusion fit --dataset $(VAL) --dataset $(VAL_OTHERS) --dataset $(FIT)/broad --dataset $(FIT)/others \
		--learned weights/ahead-object.pt,weights/ahead-slot.pt --out weights/fusion.json

# Table II on our data: 5-fold leave-one-subject-out of p1-p5 (bench/results/eval).
eval: $(STAMP) $(DATA)/dataset.json
	$(BIN)/ahead eval --dataset $(DATA) --jobs 2 --out runs/eval

# The simulated user study (IV-B): 15 participants x 4 interfaces, report in bench/results/study.
study: $(STAMP)
	$(BIN)/ahead study --participants 15 --trials 6 --jobs 2 --out bench/results/study

# The same study with people of each held-out family (wrong commits per family, issue 22): ~50 min.
FAMILIES := drop controller packing mind hesitant gaze realistic
study-families: $(STAMP)
	for f in $(FAMILIES); do \
		$(BIN)/ahead study --population $$f --participants 6 --trials 6 --jobs 2 \
			--out bench/results/study-families/$$f || exit 1; \
	done

# The browser client (web/, three.js): bundle it into the package (ahead/web/dist, committed, so users need
# no Node) and run its unit tests. Needs Node 20 and npm.
web:
	cd web && npm ci && npm run build
	node --test web/test/

clean:
	rm -rf $(VENV) .pytest_cache .mypy_cache .ruff_cache recordings
