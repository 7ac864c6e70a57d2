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
.PHONY: stubs stubs-check
.PHONY: fuzz cross bench-embedded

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
	$(call timed,venv packages) $(VPY) -m pip install -q "scikit-build-core>=0.10" "pybind11>=2.13" ninja "cmake>=3.20" \
	    numpy matplotlib xarray h5netcdf h5py tqdm "dask[distributed]" "zarr>=3" pytest hypothesis scipy mpmath \
	    ruff mypy pybind11-stubgen "plotly>=6" "selenium>=4.11"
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
# so a rebuild is incremental). MODULE_CXX compiles the module: clang++-14 builds it with about 0.6 of the
# CPU time GCC 12 takes (0.37 for bindings/optical.cpp; GCC spends most of it in overload resolution in the
# templates' front end;
# docs/benchmarks.md, "Test-suite cost, fourth session") and gives the same results (the case-study table
# digit for digit); `make py MODULE_CXX=g++` builds it with GCC.
MODULE_CXX ?= clang++-14
py: sysdeps venv
	@echo "== building and installing the Python package ($(MODULE_CXX))"
	$(call timed,module build) $(VPY) -m pip install -q --no-build-isolation --no-deps -C cmake.define.TSE3GNC_NATIVE=ON \
	  -C cmake.define.CMAKE_CXX_COMPILER=$(MODULE_CXX) .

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
# the test (-fno-sanitize-recover=all; leaks included). With clang a failed UBSan check traps, and ASan
# (handle_sigill=1) reports it as "AddressSanitizer: ILL" with its stack; SAN_TRAP=OFF prints UBSan's own
# message instead, for a closer look (CMakeLists.txt, TSE3GNC_SANITIZE_TRAP). TSE3GNC_TEST_SCALE=SAN_SCALE shortens the few long
# Monte Carlo and soak loops (tests/cpp/test_scale.hpp), which run ~10x slower here; `make cpp-test` runs
# them at full scale. SAN_TESTS (a regex on the test file names, e.g. '^test_(so3|se3)$$') builds a subset.
# SAN_CXX: clang builds this suite with about 2/3 of the CPU time GCC takes (docs/benchmarks.md, "Test-suite
# cost"); `make sanitize SAN_CXX=g++` runs it with GCC's sanitizers (also clean).
# SAN_NICE lowers the build's priority, so that in `make test` the module build and pytest (the longer
# chain) get the CPU first. SAN_GROUPS=ON compiles the test files in groups (cmake/TestGroups.cmake: one
# translation unit and one executable per group, the shared templates instrumented once; about half the CPU
# of one file each); SAN_GROUPS=OFF builds one executable per file.
SAN_GROUPS ?= ON
SAN_TRAP ?= ON
SAN_TESTS ?=
SAN_SCALE ?= 0.05
SAN_CXX ?= clang++-14
SAN_NICE ?= 0
san: sysdeps
	cmake -S . -B $(SAN_BUILD) -DCMAKE_CXX_COMPILER=$(SAN_CXX) -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS="-O1" \
	      -DCMAKE_CXX_FLAGS_DEBUG="-g1" -DTSE3GNC_SANITIZE=ON -DTSE3GNC_BUILD_TESTS=ON -DTSE3GNC_BUILD_BENCH=OFF \
	      -DTSE3GNC_TEST_FILTER='$(SAN_TESTS)' -DTSE3GNC_TEST_GROUPS=$(SAN_GROUPS) \
	      -DTSE3GNC_SANITIZE_TRAP=$(SAN_TRAP) >/dev/null
	$(call timed,sanitized build) nice -n $(SAN_NICE) cmake --build $(SAN_BUILD) -j $(JOBS)

sanitize: san
	$(call timed,sanitized ctest) TSE3GNC_TEST_SCALE=$(SAN_SCALE) ASAN_OPTIONS=detect_leaks=1:handle_sigill=1 \
	  UBSAN_OPTIONS=print_stacktrace=1 ctest --test-dir $(SAN_BUILD) --output-on-failure -j $(JOBS)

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
# bit, with the compilers' default floating-point contraction, with -ffp-contract=off, and with that and
# Eigen's explicit SIMD kernels off (EIGEN_DONT_VECTORIZE: Eigen's NEON pmadd is an FMA whatever the flag).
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
	for fp in default off novec; do \
	  f=$$(case $$fp in off) echo -ffp-contract=off;; novec) echo -ffp-contract=off -DEIGEN_DONT_VECTORIZE;; esac); \
	  nice g++ $(CROSS_DUMP) $$f -o $(CROSS_BUILD)/dump-host-$$fp && \
	  nice $(CROSS_TRIPLE)-g++ $(CROSS_DUMP) $$f -static -o $(CROSS_BUILD)/dump-target-$$fp && \
	  $(CROSS_BUILD)/dump-host-$$fp $(CROSS_BUILD)/host-$$fp.bin && \
	  $(CROSS_QEMU) $(CROSS_BUILD)/dump-target-$$fp $(CROSS_BUILD)/target-$$fp.bin && \
	  $(VPY) tests/cross/compare.py $(CROSS_BUILD)/host-$$fp.bin $(CROSS_BUILD)/target-$$fp.bin "variant $$fp" \
	  || exit 1; \
	done

# TIMED=1 (scripts/time_make_test.sh): each part of `make test` prints its wall and CPU time when it ends.
timed = $(if $(TIMED),TIMEFORMAT="== time of $(1): %R s wall | %U s user | %S s sys"; time ,)

# HYP_SCALE: `make test` runs the hypothesis robustness suite (tests/python/test_robustness_hypothesis.py,
# the longest part of pytest) with 0.05 of its inputs (TSE3GNC_HYPOTHESIS_SCALE: 5e3 instead of 1e5; it was
# 0.2 until issue 14's test-suite budget: ~45 % of pytest's CPU); `make test-full` runs it at full scale, on
# its own so that its input count is asserted.
HYP_SCALE ?= 0.05
PYTEST_ARGS ?=
py-test: py browserdeps
	$(call timed,pytest) TSE3GNC_HYPOTHESIS_SCALE=$(HYP_SCALE) $(VENV)/bin/pytest -q $(PYTEST_ARGS) tests/python

pytest-only: browserdeps
	TSE3GNC_HYPOTHESIS_SCALE=$(HYP_SCALE) $(VENV)/bin/pytest -q $(PYTEST_ARGS) tests/python

py-test-full: py browserdeps
	$(VENV)/bin/pytest -q $(PYTEST_ARGS) --ignore=tests/python/test_robustness_hypothesis.py tests/python
	TSE3GNC_HYPOTHESIS_SCALE=1 $(VENV)/bin/pytest -q tests/python/test_robustness_hypothesis.py

# CI (.ci/run). The C++ suite here is the sanitized one (`make sanitize`: one C++ build instead of two); the
# optimised code runs in pytest through the module, and the optimised C++ suite at full scale is
# `make cpp-test` (in `make test-full`). After sysdeps, two chains run side by side: the venv, the module
# build and pytest; and the sanitized build (which needs no venv; niced, so that the first chain gets the
# CPU first) then its ctest. Each part's output is printed when it ends; either failing fails make test.
# Its cost, part by part: docs/benchmarks.md, "Test-suite cost"; scripts/time_make_test.sh measures it.
test: sysdeps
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
	@grep -E '[ :]step_[a-z0-9_]+\(' $(EMB_BUILD)/embedded_steps.su | \
	  sed -E 's/^.*[ :](step_[a-z0-9_]+)\(.*[[:space:]]([0-9]+)[[:space:]]+([a-z,]+)$$/  \1 \2 \3/'
	@echo "== the largest frames of the functions they call (not inlined; a chain's stack is the sum of its frames)"
	@sort -t"$$(printf '\t')" -k2 -n -r $(EMB_BUILD)/embedded_steps.su | head -10 | \
	  awk -F'\t' '{n=$$1; sub(/\(.*/,"",n); sub(/^.*[ :]/,"",n); print "  " $$2 " " n}'
	cmake -S . -B $(EMB_BUILD)/c -DCMAKE_BUILD_TYPE=Release -DTSE3GNC_BUILD_TESTS=OFF -DTSE3GNC_BUILD_BENCH=OFF >/dev/null
	nice cmake --build $(EMB_BUILD)/c --target tse3gnc_c -j $(JOBS) >/dev/null
	@echo "== code size of the C library (libtse3gnc_c.a, GCC -O2 Release)"; size -t $(EMB_BUILD)/c/libtse3gnc_c.a | tail -1
	@echo "== step times over $(EMB_STEPS) steps ($$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2), load $$(cut -d' ' -f1-3 /proc/loadavg))"
	$(EMB_BUILD)/embedded_steps $(EMB_STEPS)

# Monte Carlo throughput (issue 14 item 3; docs/benchmarks.md): T1 vs T2 efficiency and the whole 1000-run
# `tse3gnc mc bennu --workers 2`, worker processes and threads, with shares, CPU and load (quiet machine).
.PHONY: bench-mc
MC_RUNS ?= 60
MC_CAMPAIGN ?= 1000
bench-mc: py
	PY=$(VPY) scripts/bench_mc.sh $(MC_RUNS) $(MC_CAMPAIGN)

lint: sysdeps venv stubs-check
	clang-format --dry-run -Werror $$(git ls-files '*.hpp' '*.cpp')
	$(VENV)/bin/ruff check python tests/python cpp/bench
	$(VENV)/bin/ruff format --check python tests/python cpp/bench

# Type stubs of the compiled module, generated from it (pybind11-stubgen), never written by hand:
# `make stubs` after changing bindings/, committed; `make lint` regenerates them and fails on a difference.
STUBGEN = $(VPY) -m pybind11_stubgen tse3gnc._core --numpy-array-wrap-with-annotated
stubs: py
	rm -rf python/tse3gnc/_core && $(STUBGEN) -o python
stubs-check: py
	rm -rf build/stubs && $(STUBGEN) -o build/stubs
	diff -ru python/tse3gnc/_core build/stubs/tse3gnc/_core || \
	  { echo "stubs are stale: run make stubs and commit python/tse3gnc/_core"; exit 1; }

clean:
	rm -rf build
