# A thin front to CMake for the README's commands.  Each target installs any
# missing Debian packages first (.ci/install-deps), then configures, builds
# and runs through the presets of CMakePresets.json.
.PHONY: all deps build demo test sanitize clean

all: build

deps:
	@.ci/install-deps

build: deps
	cmake --preset default >/dev/null
	cmake --build --preset default

# Runs the embedded default scene (spec/MODEL.md defaults) and prints its trace.
demo: build
	./build/frictris run

# The whole test suite (unit, property, reference, cli).
test: build
	ctest --preset default

# The whole test suite again under ASan + UBSan.
sanitize: deps
	cmake --preset asan >/dev/null
	cmake --build --preset asan
	ctest --preset asan

clean:
	rm -rf build build-asan
