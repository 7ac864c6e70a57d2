# make demo | make test | make bench | make lint. Each target installs what it needs first (Debian, as root).
SHELL := /bin/bash
PY ?= python3
VENV := .venv
VPY := $(VENV)/bin/python
JOBS ?= 2
CPP_BUILD := build/cpp
BENCH_BUILD := build/bench-cpp
SAN_BUILD := build/san
# --no-install-recommends: clang-14 recommends llvm-14-dev (LLVM's headers and libraries, not needed);
# llvm-14 is named instead for llvm-symbolizer (symbolized sanitizer reports). python3-venv for `make venv`.
APT_PKGS := libeigen3-dev libgtest-dev libbenchmark-dev clang-format clang-14 libclang-rt-14-dev llvm-14 \
            python3-venv

.PHONY: demo test test-full py-test-full bench bench-cpp lint sysdeps venv cpp cpp-test san sanitize py py-test pytest-only clean

sysdeps:
	@if [ ! -f /usr/include/eigen3/Eigen/Core ] || [ ! -f /usr/include/gtest/gtest.h ] \
	   || ! command -v clang-format >/dev/null || ! command -v clang++-14 >/dev/null \
	   || ! $(PY) -c 'import ensurepip' 2>/dev/null; then \
	  echo "== installing $(APT_PKGS)"; \
	  export DEBIAN_FRONTEND=noninteractive; apt-get update -qq \
	    && apt-get install -y -qq --no-install-recommends $(APT_PKGS); \
	fi

$(VENV)/.stamp: pyproject.toml
	@echo "== python environment in $(VENV)"
	@$(PY) -m venv $(VENV) || { apt-get update -qq && apt-get install -y -qq python3-venv && $(PY) -m venv $(VENV); }
	$(VPY) -m pip install -q --upgrade pip
	$(VPY) -m pip install -q "scikit-build-core>=0.10" "pybind11>=2.13" ninja "cmake>=3.20" \
	    numpy matplotlib xarray h5netcdf h5py tqdm "dask[distributed]" pytest hypothesis scipy mpmath ruff mypy
	@touch $@

venv: $(VENV)/.stamp

# The Python package, built against the venv's numpy/pybind11 (no isolation: the build dir stays valid,
# so a rebuild is incremental).
py: sysdeps venv
	@echo "== building and installing the Python package"
	$(call timed,module build) $(VPY) -m pip install -q --no-build-isolation --no-deps -C cmake.define.TSE3GNC_NATIVE=ON .

cpp: sysdeps venv
	cmake -S . -B $(CPP_BUILD) -DCMAKE_BUILD_TYPE=Release -DTSE3GNC_BUILD_TESTS=ON -DTSE3GNC_BUILD_BENCH=OFF >/dev/null
	cmake --build $(CPP_BUILD) -j $(JOBS)

bench-cpp: sysdeps venv
	cmake -S . -B $(BENCH_BUILD) -DCMAKE_BUILD_TYPE=Release -DTSE3GNC_BUILD_TESTS=OFF -DTSE3GNC_BUILD_BENCH=ON >/dev/null
	cmake --build $(BENCH_BUILD) -j $(JOBS)

cpp-test: cpp
	cd $(CPP_BUILD) && ctest --output-on-failure -j $(JOBS)

# The whole C++ suite under AddressSanitizer + UndefinedBehaviorSanitizer (Debug: Eigen's assertions on; -O1;
# -g1, line tables only, is enough for the reports' stacks and builds much faster than -g). Any report fails
# the test (-fno-sanitize-recover=all; leaks included). TSE3GNC_TEST_SCALE=SAN_SCALE shortens the few long
# Monte Carlo and soak loops (tests/cpp/test_scale.hpp), which run ~10x slower here; `make cpp-test` runs
# them at full scale. SAN_TESTS (a regex on the test file names, e.g. '^test_(so3|se3)$$') builds a subset.
# SAN_CXX: clang builds this suite with about 2/3 of the CPU time GCC takes (docs/benchmarks.md, "Test-suite
# cost"); `make sanitize SAN_CXX=g++` runs it with GCC's sanitizers (also clean).
# SAN_GROUPS: the test files are compiled as that many translation units (test_group1..N, each file in its
# own namespace: cmake/TestGroups.cmake), which shares the instantiation and instrumentation of the common
# code; SAN_GROUPS=0 (the default until a grouped build has passed once: docs/benchmarks.md, "Test-suite
# cost, 2026-12-17") builds one executable per file. SAN_NICE lowers the build's priority, so that in
# `make test` the module build and pytest (the longer chain) get the CPU first.
SAN_TESTS ?=
SAN_SCALE ?= 0.05
SAN_CXX ?= clang++-14
SAN_GROUPS ?= 0
SAN_NICE ?= 0
san: sysdeps
	cmake -S . -B $(SAN_BUILD) -DCMAKE_CXX_COMPILER=$(SAN_CXX) -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS="-O1" \
	      -DCMAKE_CXX_FLAGS_DEBUG="-g1" -DTSE3GNC_SANITIZE=ON -DTSE3GNC_BUILD_TESTS=ON -DTSE3GNC_BUILD_BENCH=OFF \
	      -DTSE3GNC_TEST_FILTER='$(SAN_TESTS)' -DTSE3GNC_TEST_GROUPS=$(SAN_GROUPS) >/dev/null
	$(call timed,sanitized build) nice -n $(SAN_NICE) cmake --build $(SAN_BUILD) -j $(JOBS)

sanitize: san
	$(call timed,sanitized ctest) TSE3GNC_TEST_SCALE=$(SAN_SCALE) ASAN_OPTIONS=detect_leaks=1 \
	  UBSAN_OPTIONS=print_stacktrace=1 ctest --test-dir $(SAN_BUILD) --output-on-failure -j $(JOBS)

# TIMED=1 (scripts/time_make_test.sh): each part of `make test` prints its wall and CPU time when it ends.
timed = $(if $(TIMED),TIMEFORMAT="== time of $(1): %R s wall | %U s user | %S s sys"; time ,)

# HYP_SCALE: `make test` runs the hypothesis robustness suite (tests/python/test_robustness_hypothesis.py,
# the longest part of pytest) with 0.2 of its inputs (TSE3GNC_HYPOTHESIS_SCALE: 2e4 instead of 1e5);
# `make test-full` runs it at full scale, on its own so that its input count is asserted.
HYP_SCALE ?= 0.2
PYTEST_ARGS ?=
py-test: py
	$(call timed,pytest) TSE3GNC_HYPOTHESIS_SCALE=$(HYP_SCALE) $(VENV)/bin/pytest -q $(PYTEST_ARGS) tests/python

pytest-only:
	TSE3GNC_HYPOTHESIS_SCALE=$(HYP_SCALE) $(VENV)/bin/pytest -q $(PYTEST_ARGS) tests/python

py-test-full: py
	$(VENV)/bin/pytest -q $(PYTEST_ARGS) --ignore=tests/python/test_robustness_hypothesis.py tests/python
	TSE3GNC_HYPOTHESIS_SCALE=1 $(VENV)/bin/pytest -q tests/python/test_robustness_hypothesis.py

# CI (.ci/run). The C++ suite here is the sanitized one (`make sanitize`: one C++ build instead of two); the
# optimised code runs in pytest through the module, and the optimised C++ suite at full scale is
# `make cpp-test` (in `make test-full`). After sysdeps and the venv, two chains run side by side: the module
# build then pytest, and the sanitized build (niced, so the first chain, the longer one, gets the CPU
# first) then its ctest. Each part's output is printed when it ends; either failing fails make test.
# Its cost, part by part: docs/benchmarks.md, "Test-suite cost"; scripts/time_make_test.sh measures it.
test: sysdeps venv
	$(MAKE) --no-print-directory -j 2 --output-sync=target SAN_NICE=5 sanitize py-test
	@echo "== make test: C++ suite (ASan + UBSan) and Python suite passed"

# Everything at full scale: the sanitized C++ suite, the optimised C++ suite (`make cpp-test`, Release,
# TSE3GNC_TEST_SCALE unset) and the whole pytest suite, the hypothesis suite at 1e5 inputs.
test-full: sysdeps venv
	$(MAKE) --no-print-directory -j 2 --output-sync=target SAN_NICE=5 sanitize py-test-full
	$(MAKE) --no-print-directory cpp-test
	@echo "== make test-full: sanitized and optimised C++ suites and the full Python suite passed"

demo: py
	$(VENV)/bin/tse3gnc demo --out results

bench: bench-cpp py
	$(VPY) cpp/bench/run_benchmarks.py --build $(BENCH_BUILD) --out build/bench

lint: sysdeps venv
	clang-format --dry-run -Werror $$(git ls-files '*.hpp' '*.cpp')
	$(VENV)/bin/ruff check python tests/python cpp/bench
	$(VENV)/bin/ruff format --check python tests/python cpp/bench

clean:
	rm -rf build
