# The Grad-CAPS reproducibility suite.
#   make setup       pinned native dependencies from PyPI into .deps/ (idempotent)
#   make test        set-up + every Rust test + the smoke profile of every experiment  (what CI runs)
#   make reproduce   every experiment's full profile, then the report  (PROFILE=smoke for the quick one)
#   make report      tables, figures and reports/README.md from existing results
SHELL := /bin/bash
PROFILE ?=
JOBS ?= $(shell nproc)
CARGO ?= cargo
TARGET_DIR := $(or $(CARGO_TARGET_DIR),target)
BIN := $(TARGET_DIR)/release/bench-suite
EXPERIMENTS := $(sort $(wildcard experiments/*.yaml))
PROFILE_FLAG := $(if $(PROFILE),--profile $(PROFILE),)
SMOKE_DIR := $(TARGET_DIR)/make-test-smoke

.PHONY: setup build test unit-tests smoke reproduce report clean-results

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
	  $(BIN) run $$f --profile smoke --jobs $(JOBS) --results $(SMOKE_DIR)/results --quiet || exit 1; \
	done
	$(BIN) report --results $(SMOKE_DIR)/results --out $(SMOKE_DIR)/reports
	@test -s $(SMOKE_DIR)/reports/tables/wave_reward.tex && test -s $(SMOKE_DIR)/reports/figures/wave_tracking.png
	@echo "smoke: tables and figures written under $(SMOKE_DIR)/reports"

test: unit-tests smoke

reproduce: build
	@for f in $(EXPERIMENTS); do \
	  echo "== reproduce: $$f $(PROFILE_FLAG)"; \
	  $(BIN) run $$f $(PROFILE_FLAG) --jobs $(JOBS) || exit 1; \
	done
	$(BIN) report $(PROFILE_FLAG)

report: build
	$(BIN) report $(PROFILE_FLAG)
