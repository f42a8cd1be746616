# The Grad-CAPS reproducibility suite.
#   make setup       pinned native dependencies from PyPI into .deps/ (idempotent)
#   make test        rustfmt and clippy checks + set-up + every Rust test + the smoke profile of every experiment
#                    + parity with dm_control/gymnasium when .venv-parity exists  (what CI runs)
#   make parity      the MuJoCo tasks step for step against the references (after `make parity-setup`)
#   make reproduce   every experiment's full profile, then the report  (PROFILE=smoke for the quick one)
#   make report      tables, figures, reports/README.md and reports/report.tex from existing results
#   make report-pdf  reports/report.pdf from report.tex (after `make tex-setup`: Debian's texlive)
#   make rliable-check  our bootstrap statistics against rliable's on fixed arrays
#   make slurm-roundtrip  the wave smoke profile as a job array on a real single-node Slurm
#                    (scripts/slurm.sh installs and starts it), byte for byte against a local run
#   make bench       criterion benches + `bench-suite bench learner`, `bench train` and `bench env`
#                    (PyTorch beside the learners and training after `make bench-setup`, Python envs after `make parity-setup`)
SHELL := /bin/bash
PROFILE ?=
JOBS ?= $(shell nproc)
CARGO ?= cargo
TARGET_DIR := $(or $(CARGO_TARGET_DIR),target)
BIN := $(TARGET_DIR)/release/bench-suite
EXPERIMENTS := $(sort $(wildcard experiments/*.yaml))
PROFILE_FLAG := $(if $(PROFILE),--profile $(PROFILE),)
SMOKE_DIR := $(TARGET_DIR)/make-test-smoke
# Each step of `make test` says how long it took (CI's log shows where the time goes).
TIMED := bash scripts/timed.sh

.PHONY: setup build test unit-tests smoke fmt-check clippy reproduce report bench bench-setup parity parity-setup parity-if-present slurm-roundtrip rliable-check rliable-setup report-pdf tex-setup
PARITY_PY := .venv-parity/bin/python
PARITY_PINS := dm-control==1.0.50 mujoco==3.17.0 gymnasium[mujoco,box2d]==1.4.0

setup:
	@bash scripts/setup.sh

build: setup
	$(CARGO) build --release --bins

unit-tests: build
	$(TIMED) cargo-test $(CARGO) test --release

# A fresh results folder every time, so the smoke runs really run.
smoke: build
	rm -rf $(SMOKE_DIR)
	@for f in $(EXPERIMENTS); do \
	  echo "== smoke: $$f"; \
	  $(TIMED) "smoke $$f" $(BIN) run $$f --profile smoke --jobs $(JOBS) --results $(SMOKE_DIR)/results --quiet || exit 1; \
	done
	$(TIMED) smoke-report $(BIN) report --results $(SMOKE_DIR)/results --out $(SMOKE_DIR)/reports
	@for f in tables/wave_reward.tex figures/wave_tracking.png tables/dmc_reward.tex tables/dmc_fluctuation.tex tables/gym_reward.tex figures/dmc_profiles.png figures/dmc_aggregates.png figures/dmc_learning_curves_d4pg.png; do \
	  test -s $(SMOKE_DIR)/reports/$$f || { echo "smoke: $$f was not written"; exit 1; }; done
	@echo "smoke: tables and figures written under $(SMOKE_DIR)/reports"
	@if command -v pdflatex >/dev/null; then $(TIMED) smoke-report-pdf bash scripts/report-pdf.sh $(SMOKE_DIR)/reports; else echo "report-pdf: skipped (no pdflatex; 'make tex-setup' installs it)"; fi

# Formatting (rustfmt.toml): checked first, it costs a second.
fmt-check:
	$(TIMED) fmt-check $(CARGO) fmt --all -- --check

# Every lint of clippy's default set is an error, in every target (tests and benches too).
clippy: setup
	$(TIMED) clippy $(CARGO) clippy --release --all-targets -- -D warnings

test: fmt-check clippy unit-tests smoke parity-if-present

# The references the MuJoCo tasks are checked against, from PyPI (≈ 530 MB), in .venv-parity/.
parity-setup:
	@test -x $(PARITY_PY) || python3 -m venv .venv-parity
	@if [ "$$(cat .venv-parity/.pins 2>/dev/null)" != "$(PARITY_PINS)" ]; then \
	  $(PARITY_PY) -m pip install --disable-pip-version-check -q $(PARITY_PINS) && echo "$(PARITY_PINS)" > .venv-parity/.pins; \
	else echo "parity-setup: .venv-parity is up to date"; fi

# Every MuJoCo task step for step against dm_control / gymnasium (see scripts/parity.py).
parity: build
	@test -x $(PARITY_PY) || { echo "parity: run 'make parity-setup' first"; exit 1; }
	$(TIMED) parity $(PARITY_PY) scripts/parity.py --bin $(BIN)

# `make test` checks parity where the reference venv exists (.ci/run makes it).
parity-if-present: build
	@if [ -x $(PARITY_PY) ]; then $(MAKE) --no-print-directory parity; else echo "parity: skipped (no .venv-parity; 'make parity-setup' makes it)"; fi

# Our rliable statistics against rliable 1.2.0 itself (makes .venv-rliable/ from PyPI, ≈ 0.5 GB).
rliable-check: build
	python3 scripts/rliable_check.py --bin $(BIN)
	python3 scripts/export_check.py --bin $(BIN)

# .venv-rliable/ alone (CI makes it beside the build).
rliable-setup:
	python3 scripts/rliable_check.py --setup-only

# Installs Debian's slurm-wlm and munge if missing (root or sudo), so CI calls it, not `make test`.
slurm-roundtrip: build
	BIN=$(BIN) LOCAL_RESULTS=$(SMOKE_DIR)/results bash scripts/slurm-roundtrip.sh

reproduce: build
	@for f in $(EXPERIMENTS); do \
	  echo "== reproduce: $$f $(PROFILE_FLAG)"; \
	  $(BIN) run $$f $(PROFILE_FLAG) --jobs $(JOBS) || exit 1; \
	done
	$(MAKE) --no-print-directory report

# The report, and the results as tidy tables (reports/data/: the Parquet files are
# committed, the CSV files ignored).
report: build
	$(BIN) report $(PROFILE_FLAG)
	$(if $(PROFILE),,$(BIN) export reports/results --out reports/data)

# reports/report.pdf from reports/report.tex (every table and figure), checked complete.
report-pdf:
	bash scripts/report-pdf.sh $(if $(PROFILE),reports/$(PROFILE),reports)

# Debian's texlive for report-pdf (Debian 12: 2022.20230122-3, ≈ 40 s); root or sudo.
tex-setup:
	@{ command -v pdflatex >/dev/null && kpsewhich lmodern.sty >/dev/null; } || $(if $(filter 0,$(shell id -u)),,sudo) env DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends texlive-latex-base texlive-latex-recommended lmodern >/dev/null
	@pdflatex --version | head -1

# The PyTorch reference of the learner benchmark: torch 2.13.0 (the libtorch
# version tch binds) with its CPU and CUDA wheels, ≈ 4.7 GB, in .venv-bench/.
bench-setup:
	@test -x .venv-bench/bin/python || python3 -m venv .venv-bench
	.venv-bench/bin/python -m pip install --disable-pip-version-check -q torch==2.13.0 dm-control==1.0.50 mujoco==3.17.0

bench: build
	$(BIN) bench learner --save
	$(BIN) bench train
	$(BIN) bench env
	$(CARGO) bench -p bench-suite --bench regularisers
	$(CARGO) bench -p envs --bench step
