# The README's two commands: `make demo` (set up, build, run the main job on the simulator) and `make test`.
# Also `make package` (the .deb, docs/install.md), and (docs/testing.md): `make test-sanitized` (the whole suite under ASan+UBSan) and
# `make fuzz [FUZZ_SECONDS=N]` (every libFuzzer target for N seconds).
BUILD ?= build
ASAN_BUILD ?= build-asan
FUZZ_BUILD ?= build-fuzz
JOBS ?= 2
OUT ?= out/demo
FUZZ_SECONDS ?= 60
FUZZ_TARGETS ?=
# ccache (when bootstrap has installed it) shares its cache between clones and worktrees: paths
# below the checkout are hashed relative to it.
export CCACHE_BASEDIR ?= $(CURDIR)

.PHONY: all bootstrap build demo test package build-sanitized test-sanitized build-fuzz fuzz bench clean

all: build

bootstrap:
	@scripts/bootstrap

$(BUILD)/CMakeCache.txt:
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release

build: bootstrap $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(JOBS)

demo: build
	scripts/demo $(BUILD)/weave $(OUT)

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# The .deb (CPack, docs/install.md): $(BUILD)/weave_<version>_amd64.deb.
package: build
	cd $(BUILD) && cpack -G DEB

# The whole suite (geometry, CLI, QEMU firmware tests included) built with gcc's AddressSanitizer
# and UndefinedBehaviorSanitizer; any report fails its test. The ARM firmware images are built
# by arm-none-eabi-gcc and are not sanitized (the host build of the same core is).
$(ASAN_BUILD)/CMakeCache.txt:
	cmake -S . -B $(ASAN_BUILD) -DCMAKE_BUILD_TYPE=Release -DWEAVE_SANITIZE=ON -DWEAVE_BUILD_BENCH=OFF

build-sanitized: bootstrap $(ASAN_BUILD)/CMakeCache.txt
	cmake --build $(ASAN_BUILD) -j $(JOBS)

test-sanitized: build-sanitized
	cd $(ASAN_BUILD) && \
	  ASAN_OPTIONS=halt_on_error=1:abort_on_error=1:detect_leaks=1 \
	  UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
	  ctest --output-on-failure -j $(JOBS)

# The fuzz targets linked with libFuzzer (clang, -fsanitize=fuzzer,address,undefined); only
# the libraries they read with are built.
$(FUZZ_BUILD)/CMakeCache.txt:
	CXX=clang++ cmake -S . -B $(FUZZ_BUILD) -DCMAKE_BUILD_TYPE=Release -DWEAVE_FUZZ=ON \
	  -DWEAVE_BUILD_TESTS=OFF -DWEAVE_BUILD_BENCH=OFF -DWEAVE_FIRMWARE_IMAGES=OFF -DWEAVE_WITH_GPIO=OFF

build-fuzz: bootstrap $(FUZZ_BUILD)/CMakeCache.txt
	cmake --build $(FUZZ_BUILD) -j $(JOBS) --target fuzz_targets

fuzz: build-fuzz
	fuzz/run $(FUZZ_BUILD) $(FUZZ_SECONDS) $(FUZZ_TARGETS)

bench: build
	scripts/bench $(BUILD)

clean:
	rm -rf $(BUILD) $(ASAN_BUILD) $(FUZZ_BUILD) out
