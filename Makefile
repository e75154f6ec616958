# Quick start: `make demo` and `make test`. Both install missing Debian packages, configure
# and build first. BUILD_DIR and JOBS may be overridden.
BUILD_DIR ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=RelWithDebInfo

.PHONY: all deps configure build demo test scenarios check-sanitizers fuzz bench clean install

all: build

deps:
	@scripts/install-deps.sh

$(BUILD_DIR)/build.ninja: | deps
	cmake -S . -B $(BUILD_DIR) -G Ninja $(CMAKE_FLAGS)

configure: deps $(BUILD_DIR)/build.ninja

build: configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

demo: build
	@scripts/demo.sh $(BUILD_DIR)

test: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS) --timeout 900 -LE scenario

# The full simulated scenarios (graphs/sim) with the simulator issue's goals, about 10 minutes.
scenarios: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS) --timeout 900 -L scenario

# ASan+UBSan over the whole suite, TSan over the multi-threaded tests (build-asan, build-tsan).
check-sanitizers: deps
	JOBS=$(JOBS) scripts/check-sanitizers.sh all

# libFuzzer (clang) on every parser of outside input, FUZZ_SECONDS (default 300) per target, in
# build-fuzz; `scripts/fuzz.sh ci` is the 30 s run for CI (docs/fuzzing.md).
fuzz: deps
	FUZZ_SECONDS=$(or $(FUZZ_SECONDS),300) JOBS=$(JOBS) scripts/fuzz.sh long

bench: build
	bench/chain_vs_gstreamer.sh $(BUILD_DIR)

install: build
	cmake --install $(BUILD_DIR) --prefix $(or $(PREFIX),/usr/local)

clean:
	rm -rf $(BUILD_DIR)
