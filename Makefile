# Two entry points for a fresh Debian 12 machine: `make demo` and `make test`; `make fuzz`
# for the fuzz targets; `make docs` for the API reference.
# Both install the Debian packages (scripts/install-deps), configure and build.
BUILD ?= build
JOBS ?= 2
CMAKE_ARGS ?=
LAUNCHER := $(shell command -v ccache >/dev/null 2>&1 && echo -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)

.PHONY: deps configure build demo test docs sanitize fuzz-build fuzz fuzz-ci clean

deps:
	scripts/install-deps

configure: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(LAUNCHER) $(CMAKE_ARGS)

build: configure
	cmake --build $(BUILD) -j$(JOBS)

demo: build
	cd $(BUILD) && ./examples/01_hexagon_grasp

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j$(JOBS)

# The API reference (Doxygen, docs/Doxyfile) in $(BUILD)/docs/html; fails on any Doxygen
# warning, so a broken doc comment in a public header fails CI.
docs: deps
	mkdir -p $(BUILD)/docs
	(cat docs/Doxyfile; echo "OUTPUT_DIRECTORY = $(BUILD)/docs") | doxygen -
	@echo "API reference: $(BUILD)/docs/html/index.html"

# The same suite under AddressSanitizer and UndefinedBehaviorSanitizer.
sanitize:
	$(MAKE) test BUILD=build-sanitize CMAKE_ARGS="-DVISTASK_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo -DVISTASK_BUILD_BENCHMARKS=OFF"

# libFuzzer targets (tests/fuzz), built by clang with ASan and UBSan in build-fuzz, each run
# for FUZZ_SECONDS on a copy of its seed corpus (scripts/run-fuzz). fuzz-ci: 10 s each, a
# minute in all.
FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 60

fuzz-build: deps
	cmake -S . -B $(FUZZ_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
	  -DVISTASK_FUZZ=ON $(LAUNCHER)
	cmake --build $(FUZZ_BUILD) -j$(JOBS) --target fuzz_targets

fuzz: fuzz-build
	scripts/run-fuzz $(FUZZ_BUILD) $(FUZZ_SECONDS)

fuzz-ci:
	$(MAKE) fuzz FUZZ_SECONDS=10

clean:
	rm -rf $(BUILD) build-sanitize $(FUZZ_BUILD)
