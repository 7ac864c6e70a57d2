# make demo | make test | make bench | make lint. Each target installs what it needs first (Debian, as root).
SHELL := /bin/bash
PY ?= python3
VENV := .venv
VPY := $(VENV)/bin/python
JOBS ?= 2
CPP_BUILD := build/cpp
BENCH_BUILD := build/bench-cpp
SAN_BUILD := build/san
APT_PKGS := libeigen3-dev libgtest-dev libbenchmark-dev clang-format clang-14 libclang-rt-14-dev

.PHONY: demo test bench bench-cpp lint sysdeps venv cpp cpp-test san sanitize py py-test pytest-only clean

sysdeps:
	@if [ ! -f /usr/include/eigen3/Eigen/Core ] || [ ! -f /usr/include/gtest/gtest.h ] \
	   || ! command -v clang-format >/dev/null || ! command -v clang++-14 >/dev/null; then \
	  echo "== installing $(APT_PKGS)"; \
	  export DEBIAN_FRONTEND=noninteractive; apt-get update -qq && apt-get install -y -qq $(APT_PKGS); \
	fi

$(VENV)/.stamp: pyproject.toml
	@echo "== python environment in $(VENV)"
	@$(PY) -m venv $(VENV) || { apt-get update -qq && apt-get install -y -qq python3-venv && $(PY) -m venv $(VENV); }
	$(VPY) -m pip install -q --upgrade pip
	$(VPY) -m pip install -q "scikit-build-core>=0.10" "pybind11>=2.13" ninja "cmake>=3.20"
	$(VPY) -m pip install -q numpy matplotlib xarray h5netcdf h5py tqdm "dask[distributed]" "zarr>=3" \
	    pytest hypothesis scipy mpmath ruff mypy
	$(VPY) -m pip install -q "plotly>=6" "selenium>=4.11"
	@touch $@

venv: $(VENV)/.stamp

# The browser test of the HTML views (tests/python/test_view_browser.py): Debian's chromium and its driver.
.PHONY: browserdeps
browserdeps:
	@if ! command -v chromium >/dev/null || ! command -v chromedriver >/dev/null; then \
	  echo "== installing chromium chromium-driver"; export DEBIAN_FRONTEND=noninteractive; \
	  apt-get update -qq && apt-get install -y -qq -o DPkg::Lock::Timeout=600 chromium chromium-driver; \
	fi

# The Python package, built against the venv's numpy/pybind11 (no isolation: the build dir stays valid,
# so a rebuild is incremental).
py: sysdeps venv
	@echo "== building and installing the Python package"
	$(VPY) -m pip install -q --no-build-isolation --no-deps -C cmake.define.TSE3GNC_NATIVE=ON .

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
SAN_TESTS ?=
SAN_SCALE ?= 0.05
SAN_CXX ?= clang++-14
san: sysdeps
	cmake -S . -B $(SAN_BUILD) -DCMAKE_CXX_COMPILER=$(SAN_CXX) -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS="-O1" \
	      -DCMAKE_CXX_FLAGS_DEBUG="-g1" -DTSE3GNC_SANITIZE=ON -DTSE3GNC_BUILD_TESTS=ON -DTSE3GNC_BUILD_BENCH=OFF \
	      -DTSE3GNC_TEST_FILTER='$(SAN_TESTS)' >/dev/null
	cmake --build $(SAN_BUILD) -j $(JOBS)

sanitize: san
	cd $(SAN_BUILD) && TSE3GNC_TEST_SCALE=$(SAN_SCALE) ASAN_OPTIONS=detect_leaks=1 \
	  UBSAN_OPTIONS=print_stacktrace=1 ctest --output-on-failure -j $(JOBS)

py-test: py browserdeps
	$(VENV)/bin/pytest -q tests/python

pytest-only: browserdeps
	$(VENV)/bin/pytest -q tests/python

# CI (.ci/run). The C++ suite here is the sanitized one (`make sanitize`: one C++ build instead of two); the
# optimised code runs in pytest through the module, and the optimised C++ suite at full scale is
# `make cpp-test`. The module is built first; then pytest (one process) runs next to the sanitized build and
# its ctest (two jobs each), so both cores stay busy; each part's output is printed when it ends, and either
# failing fails make test.
test: py
	$(MAKE) --no-print-directory -j 2 --output-sync=target sanitize pytest-only
	@echo "== make test: C++ suite (ASan + UBSan) and Python suite passed"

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
