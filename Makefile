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
.PHONY: fuzz cross bench-embedded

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

# Fuzzing (issue 17): the parsers' libFuzzer targets (tests/fuzz/fuzz_*.cpp; clang, ASan + UBSan),
# FUZZ_RUNS executions each from the checked-in seed corpus. `make sanitize` (hence make test) builds them too
# and runs 1e4 each as the ctests fuzz.mesh and fuzz.sh.
FUZZ_BUILD := build/fuzz
FUZZ_RUNS ?= 1000000
fuzz: sysdeps
	cmake -S . -B $(FUZZ_BUILD) -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS="-O1" \
	      -DCMAKE_CXX_FLAGS_DEBUG="-g1" -DTSE3GNC_SANITIZE=ON -DTSE3GNC_BUILD_TESTS=ON -DTSE3GNC_BUILD_BENCH=OFF \
	      -DTSE3GNC_INSTALL=OFF -DTSE3GNC_TEST_FILTER='^fuzz_' -DTSE3GNC_FUZZ_RUNS=$(FUZZ_RUNS) >/dev/null
	cmake --build $(FUZZ_BUILD) -j $(JOBS)
	cd $(FUZZ_BUILD) && ctest --output-on-failure -R '^fuzz[.]'

# ARM (issue 17): cross-compile a subset of the C++ suite (CROSS_TESTS, a regex on the test names) for
# CROSS_TRIPLE (aarch64-linux-gnu; arm-linux-gnueabihf for 32-bit) with Debian's g++ cross compiler, gtest
# built from /usr/src/googletest for the target, and run it under qemu-user (TSE3GNC_TEST_SCALE=CROSS_SCALE);
# then the Bennu closed loop (tests/cross/closed_loop_dump.cpp) on x86-64 and on the target, compared bit for
# bit, with the compilers' default floating-point contraction and with -ffp-contract=off.
CROSS_TRIPLE ?= aarch64-linux-gnu
CROSS_TESTS ?= ^test_(so3|se3|lie_accuracy|parsers|no_exceptions|closed_loop)$$
CROSS_SCALE ?= 0.1
CROSS_BUILD := build/cross-$(CROSS_TRIPLE)
CROSS_QEMU = qemu-$(if $(findstring aarch64,$(CROSS_TRIPLE)),aarch64,arm)
CROSS_CMAKE = -DCMAKE_TOOLCHAIN_FILE=$(CURDIR)/cmake/cross-toolchain.cmake -DTSE3GNC_CROSS_TRIPLE=$(CROSS_TRIPLE) \
              -DCMAKE_BUILD_TYPE=Release
CROSS_DUMP = -O2 -std=c++17 -Icpp/include -isystem /usr/include/eigen3 tests/cross/closed_loop_dump.cpp
cross: sysdeps venv
	@if ! command -v $(CROSS_TRIPLE)-g++ >/dev/null || ! command -v $(CROSS_QEMU) >/dev/null; then \
	  echo "== installing g++-$(CROSS_TRIPLE) qemu-user"; export DEBIAN_FRONTEND=noninteractive; \
	  apt-get update -qq && apt-get install -y -qq g++-$(CROSS_TRIPLE) qemu-user; fi
	cmake -S /usr/src/googletest -B $(CROSS_BUILD)/gtest $(CROSS_CMAKE) -DBUILD_GMOCK=OFF \
	      -DCMAKE_INSTALL_PREFIX=$(CURDIR)/$(CROSS_BUILD)/prefix >/dev/null
	nice cmake --build $(CROSS_BUILD)/gtest -j $(JOBS) && cmake --install $(CROSS_BUILD)/gtest >/dev/null
	cmake -S . -B $(CROSS_BUILD)/suite $(CROSS_CMAKE) -DGTest_DIR=$(CURDIR)/$(CROSS_BUILD)/prefix/lib/cmake/GTest \
	      -DTSE3GNC_BUILD_TESTS=ON -DTSE3GNC_BUILD_BENCH=OFF -DTSE3GNC_INSTALL=OFF -DTSE3GNC_BUILD_C=OFF \
	      -DTSE3GNC_TEST_FILTER='$(CROSS_TESTS)' >/dev/null
	nice cmake --build $(CROSS_BUILD)/suite -j $(JOBS)
	cd $(CROSS_BUILD)/suite && TSE3GNC_TEST_SCALE=$(CROSS_SCALE) ctest --output-on-failure -j $(JOBS)
	@echo "== closed loop, x86-64 vs $(CROSS_TRIPLE) (qemu)"
	for fp in default off; do \
	  f=$$([ $$fp = off ] && echo -ffp-contract=off); \
	  nice g++ $(CROSS_DUMP) $$f -o $(CROSS_BUILD)/dump-host-$$fp && \
	  nice $(CROSS_TRIPLE)-g++ $(CROSS_DUMP) $$f -static -o $(CROSS_BUILD)/dump-target-$$fp && \
	  $(CROSS_BUILD)/dump-host-$$fp $(CROSS_BUILD)/host-$$fp.bin && \
	  $(CROSS_QEMU) $(CROSS_BUILD)/dump-target-$$fp $(CROSS_BUILD)/target-$$fp.bin && \
	  $(VPY) tests/cross/compare.py $(CROSS_BUILD)/host-$$fp.bin $(CROSS_BUILD)/target-$$fp.bin "fp-contract $$fp" \
	  || exit 1; \
	done

py-test: py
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
	$(MAKE) --no-print-directory bench-embedded

# Embedded resources (issue 17, docs/embedded.md): the stack frame of each step function (-fstack-usage,
# GCC -O2, no -march), the code size of the C library tse3gnc::c, and step-time distributions over EMB_STEPS
# steps in double and float (cpp/bench/embedded_steps.cpp), with the load average.
EMB_BUILD := build/bench-embedded
EMB_STEPS ?= 100000
bench-embedded: sysdeps
	mkdir -p $(EMB_BUILD)
	nice g++ -O2 -std=c++17 -fstack-usage -Icpp/include -isystem /usr/include/eigen3 -c cpp/bench/embedded_steps.cpp \
	    -o $(EMB_BUILD)/embedded_steps.o
	g++ $(EMB_BUILD)/embedded_steps.o -o $(EMB_BUILD)/embedded_steps
	@echo "== stack frames of the step functions (bytes; -fstack-usage, GCC -O2)"
	@grep -E ':step_' $(EMB_BUILD)/embedded_steps.su | sed -E 's/^.*:(step_[a-z0-9_]+)[[:space:]]+([0-9]+)[[:space:]]+(.*)$$/  \1 \2 \3/'
	cmake -S . -B $(EMB_BUILD)/c -DCMAKE_BUILD_TYPE=Release -DTSE3GNC_BUILD_TESTS=OFF -DTSE3GNC_BUILD_BENCH=OFF >/dev/null
	nice cmake --build $(EMB_BUILD)/c --target tse3gnc_c -j $(JOBS) >/dev/null
	@echo "== code size of the C library (libtse3gnc_c.a, GCC -O2 Release)"; size -t $(EMB_BUILD)/c/libtse3gnc_c.a | tail -1
	@echo "== step times over $(EMB_STEPS) steps ($$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2), load $$(cut -d' ' -f1-3 /proc/loadavg))"
	$(EMB_BUILD)/embedded_steps $(EMB_STEPS)

lint: sysdeps venv
	clang-format --dry-run -Werror $$(git ls-files '*.hpp' '*.cpp')
	$(VENV)/bin/ruff check python tests/python cpp/bench
	$(VENV)/bin/ruff format --check python tests/python cpp/bench

clean:
	rm -rf build
