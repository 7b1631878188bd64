# hpn's two set-up commands (README.md):
#   make demo   install what is missing, build the tool (Release), run the main job on arm7
#   make test   install what is missing, build (Release), run the default test suite
# and a few more:
#   make sanitize   the test suite under AddressSanitizer + UndefinedBehaviorSanitizer
#   make bench      build and run the Google Benchmark programs (Release)
#   make bench-report  the benchmarks beside their peer programs, into docs/benchmarks.md
#   make long       the tests labelled `long`, which the default run skips
#   make notebooks  run every notebook at its default size into notebooks_report/, the ladder's
#                   studies also on arm7 subtle and droid-like (notebooks_report/<world>/), with an index
#   make notebooks-py  the Python notebooks (notebooks_py/, need PyTorch) into notebooks_report/
#   make fuzz       build the libFuzzer targets (clang 16, ASan + UBSan) into build-fuzz/ and run
#                   each for FUZZ_SECONDS; crash inputs are kept in fuzz/regressions/<target>/
BUILD_DIR ?= build
SANITIZE_DIR ?= build-sanitize
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=

NOTEBOOKS_DIR ?= notebooks_report
# The harder arm7 worlds the ladder's studies also run on (empty: the default world only): droid-like
# is --preset droid-like, any other name --habit-preset NAME.
NOTEBOOK_WORLDS ?= subtle droid-like
FUZZ_DIR ?= build-fuzz
FUZZ_SECONDS ?= 60

.PHONY: all deps configure build demo test sanitize bench bench-report long notebooks notebooks-py install clean fuzz

all: build

deps:
	@bash scripts/install_deps.sh

configure: deps
	@cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS) > $(BUILD_DIR).configure.log 2>&1 \
	  || { cat $(BUILD_DIR).configure.log; exit 1; }

build: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS)

# The main job needs only the tool (and the libraries it links): tests, benchmarks and
# notebooks are built by their own targets.
demo: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS) --target hpn_tool
	@$(BUILD_DIR)/tool/hpn demo

test: build
	@cd $(BUILD_DIR) && ctest -j $(JOBS) --output-on-failure --label-exclude long

notebooks: build
	@mkdir -p $(NOTEBOOKS_DIR)
	@printf '# hpn notebooks\n\nEach study as a report (prose, tables, SVG figures) with its report.json; rerun with `make notebooks`.\n\n' > $(NOTEBOOKS_DIR)/index.md.tmp
	@for n in $$(grep -vx ladder $(BUILD_DIR)/notebooks_cpp/notebooks.txt); do \
	  $(BUILD_DIR)/notebooks_cpp/$$n --out $(NOTEBOOKS_DIR)/$$n || exit 1; \
	  printf -- '- [%s](%s/report.md)\n' $$n $$n >> $(NOTEBOOKS_DIR)/index.md.tmp; \
	done
	@for w in $(NOTEBOOK_WORLDS); do \
	  for n in $$(cat $(BUILD_DIR)/notebooks_cpp/world_notebooks.txt); do \
	    case $$w in droid-like) difficulty="--preset $$w";; *) difficulty="--habit-preset $$w";; esac; \
	    $(BUILD_DIR)/notebooks_cpp/$$n $$difficulty --out $(NOTEBOOKS_DIR)/$$w/$$n || exit 1; \
	    printf -- '- [%s on arm7 %s](%s/%s/report.md)\n' $$n $$w $$w $$n >> $(NOTEBOOKS_DIR)/index.md.tmp; \
	  done; \
	done
	@$(BUILD_DIR)/notebooks_cpp/ladder --out $(NOTEBOOKS_DIR)/ladder
	@printf -- '- [ladder](ladder/report.md)\n' >> $(NOTEBOOKS_DIR)/index.md.tmp
	@mv $(NOTEBOOKS_DIR)/index.md.tmp $(NOTEBOOKS_DIR)/index.md
	@echo "wrote $(NOTEBOOKS_DIR)/index.md"

notebooks-py: build
	@for n in notebooks_py/*.py; do \
	  PYTHONPATH=$(BUILD_DIR)/python /usr/bin/python3 $$n --seeds 0,1,2 --out $(NOTEBOOKS_DIR)/py_$$(basename $$n .py) || exit 1; \
	done

long: build
	@cd $(BUILD_DIR) && ctest -j $(JOBS) --output-on-failure --label-regex long

sanitize: deps
	@cmake -S . -B $(SANITIZE_DIR) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHPN_SANITIZE=ON \
	  -DHPN_BUILD_BENCHMARKS=OFF $(CMAKE_FLAGS) > $(SANITIZE_DIR).configure.log 2>&1 \
	  || { cat $(SANITIZE_DIR).configure.log; exit 1; }
	@cmake --build $(SANITIZE_DIR) -j $(JOBS)
	@cd $(SANITIZE_DIR) && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
	  ctest -j $(JOBS) --output-on-failure --label-exclude "long|install"

# One fuzzer at a time (ctest without -j), each for FUZZ_SECONDS; libhdf5 and the other
# dependencies are the system's, uninstrumented. Static libraries: simplest for libFuzzer.
# Fails if a fuzzer exits badly or left a new input in fuzz/regressions/.
fuzz:
	@bash scripts/install_deps.sh --with-fuzz
	@cmake -S . -B $(FUZZ_DIR) -DCMAKE_BUILD_TYPE=RelWithDebInfo \
	  -DCMAKE_C_COMPILER=clang-16 -DCMAKE_CXX_COMPILER=clang++-16 -DHPN_FUZZ=ON \
	  -DHPN_BUILD_TESTS=OFF -DHPN_BUILD_BENCHMARKS=OFF -DHPN_BUILD_NOTEBOOKS=OFF \
	  -DBUILD_SHARED_LIBS=OFF -DHPN_FUZZ_SECONDS=$(FUZZ_SECONDS) $(CMAKE_FLAGS) \
	  > $(FUZZ_DIR).configure.log 2>&1 || { cat $(FUZZ_DIR).configure.log; exit 1; }
	@cmake --build $(FUZZ_DIR) -j $(JOBS) --target hpn_fuzzers
	@touch $(FUZZ_DIR)/fuzz.stamp
	@(cd $(FUZZ_DIR) && ctest --output-on-failure --label-regex '^fuzz$$'); status=$$?; \
	  new=$$(find fuzz/regressions -type f -newer $(FUZZ_DIR)/fuzz.stamp); \
	  if [ -n "$$new" ]; then \
	    echo "make fuzz: new findings (fix hpn and keep them, or move libhdf5's own to fuzz/known_library_crashes/):"; \
	    echo "$$new"; exit 1; \
	  fi; \
	  echo "make fuzz: no new findings"; exit $$status

bench: build
	@for b in $(BUILD_DIR)/bench/*_benchmark; do echo "== $$b"; $$b; done

# hpn's benchmarks and its peer programs (bench/peers/) in one sitting: docs/benchmarks.md
# and docs/figures/benchmarks.svg. Peers need python3-torch, python3-pot, python3-scipy
# (scripts/install_deps.sh --with-peers) and, for torchcfm, TORCHCFM_SRC.
bench-report: build
	@bash scripts/install_deps.sh --with-peers
	@/usr/bin/python3 scripts/bench_report.py --build-dir $(BUILD_DIR) --out docs/benchmarks.md

install: build
	@cmake --install $(BUILD_DIR)

clean:
	@rm -rf $(BUILD_DIR) $(SANITIZE_DIR) $(BUILD_DIR).configure.log $(SANITIZE_DIR).configure.log
