# The Grad-CAPS reproducibility suite.
#   make setup       pinned native dependencies from PyPI into .deps/ (idempotent)
#   make test        set-up + every Rust test + the smoke profile of every experiment  (what CI runs)
#   make reproduce   every experiment's full profile, then the report  (PROFILE=smoke for the quick one)
#   make report      tables, figures and reports/README.md from existing results
#   make bench       criterion benches + `bench-suite bench learner` (PyTorch beside it after `make bench-setup`)
SHELL := /bin/bash
PROFILE ?=
JOBS ?= $(shell nproc)
CARGO ?= cargo
TARGET_DIR := $(or $(CARGO_TARGET_DIR),target)
BIN := $(TARGET_DIR)/release/bench-suite
EXPERIMENTS := $(sort $(wildcard experiments/*.yaml))
PROFILE_FLAG := $(if $(PROFILE),--profile $(PROFILE),)
SMOKE_DIR := $(TARGET_DIR)/make-test-smoke

.PHONY: setup build test unit-tests smoke reproduce report bench bench-setup

setup:
	@bash scripts/setup.sh

build: setup
	$(CARGO) build --release --workspace --bins

unit-tests: build
	$(CARGO) test --release --workspace

# A fresh results folder every time, so the smoke runs really run.
smoke: build
	rm -rf $(SMOKE_DIR)
	@for f in $(EXPERIMENTS); do \
	  echo "== smoke: $$f"; \
	  $(BIN) run $$f --profile smoke --jobs $(JOBS) --results $(SMOKE_DIR)/results --quiet --skip-unavailable || exit 1; \
	done
	$(BIN) report --results $(SMOKE_DIR)/results --out $(SMOKE_DIR)/reports
	@test -s $(SMOKE_DIR)/reports/tables/wave_reward.tex && test -s $(SMOKE_DIR)/reports/figures/wave_tracking.png
	@echo "smoke: tables and figures written under $(SMOKE_DIR)/reports"

test: unit-tests smoke

reproduce: build
	@for f in $(EXPERIMENTS); do \
	  echo "== reproduce: $$f $(PROFILE_FLAG)"; \
	  $(BIN) run $$f $(PROFILE_FLAG) --jobs $(JOBS) --skip-unavailable || exit 1; \
	done
	$(BIN) report $(PROFILE_FLAG)

report: build
	$(BIN) report $(PROFILE_FLAG)

# The PyTorch reference of the learner benchmark: torch 2.13.0 (the libtorch
# version tch binds) with its CPU and CUDA wheels, ≈ 4.7 GB, in .venv-bench/.
bench-setup:
	@test -x .venv-bench/bin/python || python3 -m venv .venv-bench
	.venv-bench/bin/python -m pip install --disable-pip-version-check -q torch==2.13.0

bench: build
	$(BIN) bench learner --save
	$(CARGO) bench -p bench-suite --bench regularisers
