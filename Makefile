# The quick start: `make demo` (install what is missing, build, run the String demo) and
# `make test` (every test, then again under AddressSanitizer + UndefinedBehaviorSanitizer).
JOBS ?= $(shell nproc)
PHASE := build/release/apps/phase/phase

.PHONY: all deps build demo test test-release test-asan bench fuzz format format-check clean
FUZZ_SECONDS ?= 60

all: build

deps:
	@bash scripts/install-deps.sh

build: deps
	cmake --preset release >/dev/null
	cmake --build --preset release -j $(JOBS)

demo: build
	$(PHASE) run string --out out/string
	@echo "demo: the String demo's frames are in out/string/states.csv, its energy in out/string/energy.csv"
	$(PHASE) render string --out out/string/string.mp4 >/dev/null
	@echo "demo: the String demo rendered: out/string/string.mp4"

test: test-release test-asan

test-release: build
	ctest --preset release

test-asan: deps
	cmake --preset asan >/dev/null
	cmake --build --preset asan -j $(JOBS)
	ctest --preset asan

bench: build
	build/release/bench/phase_bench_string --benchmark_min_time=0.5
	build/release/bench/phase_bench_work_precision out/bench/work_precision.dat
	gnuplot -e "data='out/bench/work_precision.dat'; png='out/bench/work_precision.png'" bench/work_precision.gp
	build/release/bench/phase_bench_cloth
	@echo "bench: work-precision plot in out/bench/work_precision.png"

# The scene parser under libFuzzer for FUZZ_SECONDS, seeded with the shipped scenes and the
# malformed examples of the tests.
fuzz: deps
	cmake --preset fuzz >/dev/null
	cmake --build --preset fuzz -j $(JOBS)
	rm -rf build/fuzz/corpus && mkdir -p build/fuzz/corpus
	cp scenes/*.toml tests/scene/errors/*.toml build/fuzz/corpus/
	build/fuzz/phase_scene_fuzzer -max_total_time=$(FUZZ_SECONDS) -max_len=4096 \
	  -rss_limit_mb=4096 -timeout=20 -print_final_stats=1 build/fuzz/corpus

format:
	git ls-files '*.cpp' '*.hpp' | xargs clang-format -i

format-check:
	git ls-files '*.cpp' '*.hpp' | xargs clang-format --dry-run -Werror

clean:
	rm -rf build out
