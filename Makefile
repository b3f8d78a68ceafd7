# A thin front to CMake for the README's commands.  Each target installs any
# missing Debian packages first (.ci/install-deps), then configures, builds
# and runs through the presets of CMakePresets.json.
.PHONY: all deps build demo test install format format-check sanitize sanitize-clang valgrind coverage fuzz vectors mutations paper paper-full bench accuracy clean

FUZZ_SECONDS ?= 60
PREFIX ?= /usr/local
FORMATTED = $(shell git ls-files 'src/*.c' 'src/*.h' 'src/*.h.in' 'tests/*.c' 'tests/*.h' 'fuzz/*.c' 'fuzz/*.h' 2>/dev/null)

all: build

deps:
	@.ci/install-deps

build: deps
	@cmake --preset default >/dev/null
	@cmake --build --preset default >/dev/null

# Runs the embedded default scene (spec/MODEL.md defaults) and prints its trace.
demo: build
	./build/frictris run

# The whole test suite (unit, property, reference, cli, install, fuzz replay).
test: build
	ctest --preset default

# The libraries, headers, CMake and pkg-config files, vectors and the program
# into PREFIX (default /usr/local), from the default (static) build; for
# shared libraries configure with -DBUILD_SHARED_LIBS=ON (README, "Install").
install: build
	cmake --install build --prefix $(PREFIX)

# The style of .clang-format: format rewrites the files, format-check (CI)
# fails on any difference.
format:
	clang-format -i $(FORMATTED)

format-check:
	@.ci/install-deps clang-format
	clang-format --dry-run --Werror $(FORMATTED)

# The whole test suite under ASan + UBSan, with gcc and with clang.
sanitize: deps
	cmake --preset asan >/dev/null
	cmake --build --preset asan >/dev/null
	ctest --preset asan

sanitize-clang:
	@.ci/install-deps clang libclang-rt-14-dev
	cmake --preset asan-clang >/dev/null
	cmake --build --preset asan-clang >/dev/null
	ctest --preset asan-clang

# Short runs of the program under valgrind memcheck: no errors, no leaks.
valgrind: build
	@.ci/install-deps valgrind
	.ci/valgrind build/frictris

# gcc --coverage, the whole suite, an lcov/genhtml report of src/ and a
# one-line summary; fails below coverage/thresholds.
coverage:
	@.ci/install-deps lcov
	coverage/run.sh

# A libFuzzer campaign of FUZZ_SECONDS per target (clang), merging new
# interesting inputs into fuzz/corpus/.
fuzz:
	@.ci/install-deps clang libclang-rt-14-dev
	cmake --preset fuzz >/dev/null
	cmake --build --preset fuzz >/dev/null
	fuzz/campaign.sh build-fuzz $(FUZZ_SECONDS)

# The paper's nine figures and numbers (spec/ANALYSIS.md): the quick preset
# (under a minute on 2 cores) into paper-quick/, the full one (the paper's
# sizes and taps, about 6 minutes) into paper-full/; both resume.
paper: build
	./build/frictris paper --out paper-quick

paper-full: build
	./build/frictris paper --full --out paper-full

# Speed and memory of the engines and precision modes (spec/reports/bench/
# keeps a dated copy): a Markdown report into build/bench.md (~10 minutes).
bench: build
	./build/tests/frictris_bench --program ./build/frictris | tee build/bench.md

# Statistical accuracy against compute (seeds x taps, L = 40 and 100) into
# build/accuracy.md; the sweeps stay in build/accuracy/ (~15 minutes, resumes).
accuracy: build
	tests/accuracy.sh $(CURDIR)/build/frictris $(CURDIR)/build/accuracy | tee build/accuracy.md

# Rewrites spec/vectors/ and its SHA256SUMS from the reference path: only for
# a deliberate change of behaviour (say why in the commit message); then the
# tables of spec/vectors/README.md made from the vectors.
vectors: build
	cmake -DFRICTRIS=$(CURDIR)/build/frictris -DVECTORS=$(CURDIR)/spec/vectors -DMODE=update -P tests/vectors.cmake
	cmake -DVECTORS=$(CURDIR)/spec/vectors -DMODE=update -P tests/vectors_readme.cmake

# Does each of 37 changes (15 single-rule changes, 14 misreadings, each
# caught by at least 5 trajectories, and 8 in the fast engine alone) make the
# vectors or the fast engine's tests fail?  (~2 minutes on 2 cores)
mutations: deps
	tests/mutations.sh

clean:
	rm -rf build build-asan build-asan-clang build-coverage build-fuzz paper-quick paper-tiny
