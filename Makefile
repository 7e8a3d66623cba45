# SPDX-License-Identifier: MIT
# The two commands of the README:
#   make demo   install what is missing, build, run the main job
#   make test   install what is missing, build, run every test (ctest)
BUILD ?= build
JOBS ?= 2
CMAKE_ARGS ?=

.PHONY: all deps configure build test demo bench clean

all: build

deps:
	bash scripts/install_deps.sh

configure: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_ARGS)

build: configure
	cmake --build $(BUILD) -j$(JOBS) --target all tests

test: build
	cd $(BUILD) && ctest -j$(JOBS) --output-on-failure --timeout 900

demo: build
	bash scripts/demo.sh $(BUILD)

bench: build
	bash scripts/bench.sh $(BUILD)

clean:
	rm -rf $(BUILD)
