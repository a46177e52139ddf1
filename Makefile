# Quick start (see README.md):
#   make demo   installs what is missing, builds, runs the embedded default scene
#   make test   installs what is missing, builds, runs the test suite
BUILD ?= build
JOBS ?= $(shell nproc)

.PHONY: setup build demo test validate bench reference-data clean

setup:
	@bash scripts/setup_deps.sh

build: setup
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release
	cmake --build $(BUILD) -j $(JOBS)

demo: build
	$(BUILD)/bin/sphlub run --out $(BUILD)/demo

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS) --timeout 1500

validate: build
	$(BUILD)/bin/sphlub validate --json $(BUILD)/validation.json --out $(BUILD)/validation

bench: build
	for b in $(BUILD)/bin/bench_*; do $$b --benchmark_min_time=0.2; done

reference-data: build
	bash scripts/make_reference_data.sh $(BUILD)

clean:
	rm -rf $(BUILD)
