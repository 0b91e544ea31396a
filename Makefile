# The quick start: `make demo` (install what is missing, build, run the String demo) and
# `make test` (every test, then again under AddressSanitizer + UndefinedBehaviorSanitizer).
# Each target installs only the Debian packages its purpose needs (scripts/install-deps.sh)
# and configures the build with only the parts it needs: the demo builds no tests and no
# benchmarks, so it needs neither GoogleTest nor the benchmark peers.
JOBS ?= $(shell nproc)
PHASE := build/release/apps/phase/phase
FUZZ_SECONDS ?= 60

.PHONY: all build demo test test-release test-asan bench bench-build fuzz fresh-check \
        format format-check clean

all: build

build:
	@bash scripts/install-deps.sh demo
	cmake --preset release -DPHASE_BUILD_TESTS=OFF -DPHASE_BUILD_BENCH=OFF >/dev/null
	cmake --build --preset release -j $(JOBS)

demo: build
	$(PHASE) run string --out out/string
	@echo "demo: the String demo's frames are in out/string/states.csv, its energy in out/string/energy.csv"
	$(PHASE) render string --out out/string/string.mp4 >/dev/null
	@echo "demo: the String demo rendered: out/string/string.mp4"

test: test-release test-asan

test-release:
	@bash scripts/install-deps.sh test
	cmake --preset release -DPHASE_BUILD_TESTS=ON >/dev/null
	cmake --build --preset release -j $(JOBS)
	ctest --preset release

test-asan:
	@bash scripts/install-deps.sh test
	cmake --preset asan >/dev/null
	cmake --build --preset asan -j $(JOBS)
	ctest --preset asan

bench-build:
	@bash scripts/install-deps.sh bench
	cmake --preset release -DPHASE_BUILD_BENCH=ON >/dev/null
	cmake --build --preset release -j $(JOBS)

bench: bench-build
	build/release/bench/phase_bench_string --benchmark_min_time=0.5
	build/release/bench/phase_bench_work_precision out/bench/work_precision.dat
	gnuplot -e "data='out/bench/work_precision.dat'; png='out/bench/work_precision.png'" bench/work_precision.gp
	build/release/bench/phase_bench_cloth
	mkdir -p out/bench
	build/release/bench/phase_bench_stiff out/bench/stiff.dat
	build/release/bench/phase_stiff_verdict out/bench/stiff.dat
	gnuplot -e "data='out/bench/stiff.dat'; png='out/bench/stiff_work_precision.png'" bench/stiff_work_precision.gp
	@echo "bench: work-precision plots in out/bench/work_precision.png, out/bench/stiff_work_precision.png"

# The scene parser under libFuzzer for FUZZ_SECONDS, seeded with the shipped scenes and the
# malformed examples of the tests.
fuzz:
	@bash scripts/install-deps.sh fuzz
	cmake --preset fuzz >/dev/null
	cmake --build --preset fuzz -j $(JOBS)
	rm -rf build/fuzz/corpus && mkdir -p build/fuzz/corpus
	cp scenes/*.toml tests/scene/errors/*.toml build/fuzz/corpus/
	# The large scenes are smaller ones at sizes the parser does not care about; flag-large's
	# mutants took ~2 s each to build and made the fuzzer run 60 times fewer inputs.
	rm build/fuzz/corpus/*-large.toml
	build/fuzz/phase_scene_fuzzer -max_total_time=$(FUZZ_SECONDS) -max_len=4096 \
	  -rss_limit_mb=4096 -timeout=20 -print_final_stats=1 build/fuzz/corpus

# The quick start on a bare Debian 12 root (debootstrap + chroot); see the script's header.
fresh-check:
	bash scripts/fresh-check.sh

format:
	git ls-files '*.cpp' '*.hpp' | xargs clang-format -i

format-check:
	@bash scripts/install-deps.sh format
	git ls-files '*.cpp' '*.hpp' | xargs clang-format --dry-run -Werror

clean:
	rm -rf build out
