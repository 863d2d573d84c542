# hfgrid: this Makefile only wraps the set-up script, cmake and ctest.
#   make run    install missing Debian packages, build, run the main demo
#   make test   the same set-up, then the whole test suite   (SANITIZE=1: under ASan + UBSan)
#   make bench  the Google Benchmark cases
#   make sweep  the quick settling/resolution sweep (testbench/sweeps/quick.json) -> out/sweep/
SHELL := /bin/bash
JOBS ?= $(shell nproc)
ifeq ($(SANITIZE),1)
BUILD_DIR ?= build-sanitize
CMAKE_FLAGS += -DHFGRID_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHFGRID_BUILD_BENCHMARKS=OFF
export ASAN_OPTIONS := detect_leaks=1:abort_on_error=0
export LSAN_OPTIONS := suppressions=$(CURDIR)/testbench/sanitize/lsan.supp:print_suppressions=0
export UBSAN_OPTIONS := print_stacktrace=1:halt_on_error=1:suppressions=$(CURDIR)/testbench/sanitize/ubsan.supp
else
BUILD_DIR ?= build
CMAKE_FLAGS += -DCMAKE_BUILD_TYPE=Release
endif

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
	@cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS) --timeout 600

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

format:
	@git ls-files '*.cpp' '*.h' | xargs clang-format -i

clean:
	@rm -rf build build-sanitize
