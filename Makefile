# make demo | make test | make bench | make lint. Each target installs what it needs first (Debian, as root).
SHELL := /bin/bash
PY ?= python3
VENV := .venv
VPY := $(VENV)/bin/python
JOBS ?= 2
CPP_BUILD := build/cpp
BENCH_BUILD := build/bench-cpp
SAN_BUILD := build/san
APT_PKGS := libeigen3-dev libgtest-dev libbenchmark-dev clang-format

.PHONY: demo test bench bench-cpp lint sysdeps venv cpp cpp-test sanitize py py-test clean

sysdeps:
	@if [ ! -f /usr/include/eigen3/Eigen/Core ] || [ ! -f /usr/include/gtest/gtest.h ] \
	   || ! command -v clang-format >/dev/null; then \
	  echo "== installing $(APT_PKGS)"; \
	  export DEBIAN_FRONTEND=noninteractive; apt-get update -qq && apt-get install -y -qq $(APT_PKGS); \
	fi

$(VENV)/.stamp: pyproject.toml
	@echo "== python environment in $(VENV)"
	@$(PY) -m venv $(VENV) || { apt-get update -qq && apt-get install -y -qq python3-venv && $(PY) -m venv $(VENV); }
	$(VPY) -m pip install -q --upgrade pip
	$(VPY) -m pip install -q "scikit-build-core>=0.10" "pybind11>=2.13" ninja "cmake>=3.20"
	$(VPY) -m pip install -q numpy matplotlib xarray h5netcdf h5py tqdm "dask[distributed]" \
	    pytest hypothesis scipy mpmath ruff mypy
	@touch $@

venv: $(VENV)/.stamp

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

# AddressSanitizer + UndefinedBehaviorSanitizer on the C++ suite. SAN_TESTS selects the test files (about
# 100 s of CPU each to build under ASan); the two long closed-loop/health soak tests are left out by default.
SAN_TESTS ?= ^test_(so3|se3|ukf|tse3_filter|closed_loop|control|gravity|polyhedron|spherical_harmonics|integrators|wrench|srp|guidance|ekf)$$
sanitize: sysdeps venv
	cmake -S . -B $(SAN_BUILD) -DCMAKE_BUILD_TYPE=Debug -DTSE3GNC_SANITIZE=ON -DTSE3GNC_BUILD_TESTS=ON \
	      -DTSE3GNC_BUILD_BENCH=OFF -DCMAKE_CXX_FLAGS="-O1" -DTSE3GNC_TEST_FILTER='$(SAN_TESTS)' >/dev/null
	cmake --build $(SAN_BUILD) -j $(JOBS)
	cd $(SAN_BUILD) && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 ctest --output-on-failure -j $(JOBS)

py-test: py
	$(VENV)/bin/pytest -q tests/python

test: cpp-test py-test
	@echo "== make test: C++ and Python suites passed"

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
