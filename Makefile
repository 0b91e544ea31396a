# The quick start: `make demo` (install what is missing, build, run the String demo) and
# `make test` (every test, then again under AddressSanitizer + UndefinedBehaviorSanitizer).
JOBS ?= $(shell nproc)
PHASE := build/release/apps/phase/phase

.PHONY: all deps build demo test test-release test-asan bench format format-check clean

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

format:
	git ls-files '*.cpp' '*.hpp' | xargs clang-format -i

format-check:
	git ls-files '*.cpp' '*.hpp' | xargs clang-format --dry-run -Werror

clean:
	rm -rf build out
