# hfgrid: this Makefile only wraps the set-up script, cmake and ctest.
#   make run    install missing Debian packages, build, run the main demo
#   make test   the same set-up, then the whole test suite   (SANITIZE=1: under ASan + UBSan;
#               TSAN=1: the threaded tests under ThreadSanitizer)
#   make bench  the Google Benchmark cases
#   make sweep  the quick settling/resolution sweep (testbench/sweeps/quick.json) -> out/sweep/
#   make fuzz   the libFuzzer targets (clang, build-fuzz/), FUZZ_SECONDS each (docs/fuzzing.md)
SHELL := /bin/bash
JOBS ?= $(shell nproc)
ifeq ($(SANITIZE),1)
BUILD_DIR ?= build-sanitize
CMAKE_FLAGS += -DHFGRID_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHFGRID_BUILD_BENCHMARKS=OFF
export ASAN_OPTIONS := detect_leaks=1:abort_on_error=0
export LSAN_OPTIONS := suppressions=$(CURDIR)/testbench/sanitize/lsan.supp:print_suppressions=0
export UBSAN_OPTIONS := print_stacktrace=1:halt_on_error=1:suppressions=$(CURDIR)/testbench/sanitize/ubsan.supp
else ifeq ($(TSAN),1)
# ThreadSanitizer on the tests labelled tsan (the threads hfgrid starts itself; OpenMP off)
BUILD_DIR ?= build-tsan
CMAKE_FLAGS += -DHFGRID_TSAN=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHFGRID_BUILD_BENCHMARKS=OFF
export TSAN_OPTIONS := halt_on_error=1:second_deadlock_stack=1:suppressions=$(CURDIR)/testbench/sanitize/tsan.supp
# CHOLMOD and OpenBLAS run their own OpenMP/pthread teams in libraries TSan cannot instrument
# (their barriers look like races): one thread each.
export OPENBLAS_NUM_THREADS := 1
export OMP_NUM_THREADS := 1
export OMP_THREAD_LIMIT := 1
# the cosim sweep runs SystemC coroutines, which TSan does not follow (out of scope)
CTEST_SELECT := -L tsan -E "CliSweep.CosimValidity"
else
BUILD_DIR ?= build
CMAKE_FLAGS += -DCMAKE_BUILD_TYPE=Release -DHFGRID_BUILD_BENCHMARKS=ON
endif

# make run / make test build every component: a missing package is a configure error here, not a
# smaller build (docs/packaging.md lists the components and their packages).
CMAKE_FLAGS += -DHFGRID_WITH_SYSTEMC=ON -DHFGRID_WITH_SUNDIALS=ON -DHFGRID_WITH_COSIM=ON -DHFGRID_WITH_MPI=ON -DHFGRID_WITH_PYTHON=ON

.PHONY: deps configure build run test bench accept sweep clean format
deps:
	@bash scripts/install-deps.sh

configure: deps
	@cmake -S . -B $(BUILD_DIR) $(CMAKE_FLAGS) > $(BUILD_DIR).configure.log 2>&1 || (cat $(BUILD_DIR).configure.log; exit 1)

build: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS)

run: build
	@bash scripts/demo.sh $(BUILD_DIR)

test: build
	@cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS) --timeout 600 $(CTEST_SELECT)

bench: build
	@bash scripts/bench.sh $(BUILD_DIR)

# make accept: the planner's acceptance run (docs/planner.md), every scenario of the four MovingAI street maps for
# k = 0, 0.5 and 1 (one field pair per scenario, the three weights planned on it). Results:
# $(BUILD_DIR)/accept/<map>.json (per query) and $(BUILD_DIR)/accept/summary.txt; see docs/planner.md.
ACCEPT_MAPS := Berlin_1_256 Boston_2_256 Denver_2_256 Milan_2_256
ACCEPT_DATA ?= $(CURDIR)/../shared/data/maps/movingai
accept: build
	@mkdir -p $(BUILD_DIR)/accept && rm -f $(BUILD_DIR)/accept/summary.txt
	@status=0; for m in $(ACCEPT_MAPS); do \
	  $(BUILD_DIR)/bin/hfgrid plan --map $(ACCEPT_DATA)/$$m.map --scen $(ACCEPT_DATA)/$$m.map.scen \
	    --bc mixed --k 0 --k 0.5 --k 1 --verify --json > $(BUILD_DIR)/accept/$$m.json 2> $(BUILD_DIR)/accept/$$m.log || status=1; \
	  grep '^plan --scen' $(BUILD_DIR)/accept/$$m.log | tee -a $(BUILD_DIR)/accept/summary.txt; \
	done; exit $$status

# make sweep: the quick default sweep of docs/sweeps.md with the built hfgrid, resumed if
# out/sweep/quick.csv exists (delete it for a fresh run); CSV, PNG plots and growth exponents in out/sweep/.
SWEEP_CONFIG ?= testbench/sweeps/quick.json
sweep: build
	@mkdir -p out/sweep
	@$(BUILD_DIR)/bin/hfgrid sweep $(SWEEP_CONFIG) --out out/sweep/$(basename $(notdir $(SWEEP_CONFIG))).csv \
	  --plots out/sweep --jobs $(JOBS)

# make fuzz: the libFuzzer targets of testbench/fuzz (docs/fuzzing.md), built with clang in
# $(FUZZ_DIR) (-DHFGRID_FUZZ=ON: ASan + UBSan + coverage), only what they need. Each target in
# FUZZ_TARGETS runs FUZZ_SECONDS on $(FUZZ_DIR)/corpus/<target>, a copy of its seeds that keeps
# what earlier runs found (the repository's corpus is never written); crashes, hangs and inputs
# over the memory limits go to $(FUZZ_DIR)/artifacts/<target>/, with the run's log. TMPDIR is
# $(FUZZ_DIR)/tmp/<target>/, emptied before each run, so the private folders of crashed runs do
# not pile up in /tmp. Exit status 1 when any target found something.
# E.g. make fuzz FUZZ_SECONDS=1800 FUZZ_TARGETS=fuzz_png
FUZZ_DIR ?= build-fuzz
FUZZ_SECONDS ?= 60
FUZZ_MAX_LEN ?= 65536
FUZZ_TARGETS ?= fuzz_movingai_map fuzz_scen fuzz_ros_map fuzz_pgm fuzz_png fuzz_npy fuzz_sweep_config \
  fuzz_sweep_csv fuzz_arm_boxes fuzz_apb_bus
.PHONY: fuzz
fuzz: deps
	@CC=clang CXX=clang++ cmake -S . -B $(FUZZ_DIR) -DHFGRID_FUZZ=ON -DHFGRID_BUILD_BENCHMARKS=OFF \
	  -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g" "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O1 -g" \
	  > $(FUZZ_DIR).configure.log 2>&1 || (cat $(FUZZ_DIR).configure.log; exit 1)
	@cmake --build $(FUZZ_DIR) -j $(JOBS) --target $(FUZZ_TARGETS)
	@status=0; for t in $(FUZZ_TARGETS); do \
	  corpus=$(FUZZ_DIR)/corpus/$$t; art=$(FUZZ_DIR)/artifacts/$$t; tmp=$(abspath $(FUZZ_DIR))/tmp/$$t; \
	  rm -rf $$tmp; mkdir -p $$corpus $$art $$tmp; \
	  cp -n testbench/fuzz/corpus/$$t/* $$corpus/; \
	  dict=; if [ -f testbench/fuzz/dict/$$t.dict ]; then dict=-dict=testbench/fuzz/dict/$$t.dict; fi; \
	  echo "fuzz: $$t, $(FUZZ_SECONDS) s, log $$art/fuzz.log"; \
	  TMPDIR=$$tmp UBSAN_OPTIONS=print_stacktrace=1 $(FUZZ_DIR)/testbench/fuzz/$$t $$dict -max_total_time=$(FUZZ_SECONDS) \
	    -max_len=$(FUZZ_MAX_LEN) -rss_limit_mb=2048 -malloc_limit_mb=1024 -timeout=10 -print_final_stats=1 \
	    -artifact_prefix=$$art/ $$corpus > $$art/fuzz.log 2>&1 || { status=1; echo "fuzz: $$t FOUND A BUG:"; \
	    grep -E -m 5 'ERROR|SUMMARY|check failed|Test unit written' $$art/fuzz.log; }; \
	  echo "fuzz: $$t: $$(awk '/^stat::number_of_executed_units:/ {print $$2}' $$art/fuzz.log) executions," \
	    "$$(awk '/^stat::new_units_added:/ {print $$2}' $$art/fuzz.log) new corpus entries," \
	    "corpus $$(ls $$corpus | wc -l) files, artifacts: $$(ls $$art | grep -v -c '^fuzz.log$$')"; \
	done; exit $$status

format:
	@git ls-files '*.cpp' '*.h' | xargs clang-format -i

clean:
	@rm -rf build build-sanitize build-tsan
