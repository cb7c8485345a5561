# Two commands on a fresh machine: `make demo` and `make test`. Both create .venv when needed.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

.PHONY: demo test test-all lint docs bench weights eval study clean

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

# The paper-sized synthetic dataset (about 20 s) and the shipped weights (two models, 12 min each).
DATA := data/paper
$(DATA)/dataset.json: | $(STAMP)
	$(BIN)/ahead dataset generate --participants 5 --scenes 40 --trials 5 --seed 0 --out $(DATA)

weights: $(STAMP) $(DATA)/dataset.json
	$(BIN)/ahead train --model decoupled-object --dataset $(DATA) --out weights/ahead-object.pt --set max_minutes=12
	$(BIN)/ahead train --model decoupled-slot --dataset $(DATA) --out weights/ahead-slot.pt --set max_minutes=12
	$(BIN)/ahead export weights/ahead-object.pt --out weights/ahead-object.onnx
	$(BIN)/ahead export weights/ahead-slot.pt --out weights/ahead-slot.onnx

# Table II on our data: 5-fold leave-one-subject-out, thresholds written into the service config.
eval: $(STAMP) $(DATA)/dataset.json
	$(BIN)/ahead eval --dataset $(DATA) --jobs 2 --out runs/eval --write-config configs/default.yaml

# The simulated user study (IV-B): 15 participants x 4 interfaces, report in bench/results/study.
study: $(STAMP)
	$(BIN)/ahead study --participants 15 --trials 6 --jobs 2 --out bench/results/study

clean:
	rm -rf $(VENV) .pytest_cache .mypy_cache .ruff_cache recordings
