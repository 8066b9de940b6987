# Quaternion Flight: developer entry points.  `make demo` and `make test` work on a
# fresh machine with nothing but a system CPython 3.11: the first run creates the
# pinned virtual environments under .venvs/ (one per Blender version, since a process
# can hold one bpy only; ../shared/blender-api-notes.md section 1).

PYTHON ?= python3.11
VENVS  := .venvs
BPY_VERSIONS := 4.2.23 4.5.15 5.0.1
NUMPY_BPY := 1.26.4
CORE_PY := $(VENVS)/core/bin/python
BPY_PY   = $(VENVS)/bpy-$(1)/bin/python
PYTEST_OPTS ?= -q

.PHONY: demo test test-core test-blender test-blender-binary setup build validate bench clean-venvs sysdeps

demo: $(CORE_PY)
	$(CORE_PY) -m addon.demo

test: test-core test-blender test-blender-binary

setup: $(CORE_PY) $(foreach v,$(BPY_VERSIONS),$(call BPY_PY,$(v)))

sysdeps:
	@bash tools/install_sysdeps.sh

$(CORE_PY): requirements/core.txt
	@bash tools/make_venv.sh $(VENVS)/core requirements/core.txt

$(VENVS)/bpy-%/bin/python: requirements/blender.txt sysdeps
	@bash tools/make_venv.sh $(VENVS)/bpy-$* requirements/blender.txt bpy==$* numpy==$(NUMPY_BPY)

test-core: $(CORE_PY)
	$(CORE_PY) -m pytest $(PYTEST_OPTS) tests/core

# One process per Blender version; every version runs even when an earlier one
# fails, and the target fails if any did.
test-blender: $(foreach v,$(BPY_VERSIONS),$(call BPY_PY,$(v)))
	@bash tools/run_blender_tests.sh $(BPY_VERSIONS)

# With BLENDER=/path/to/blender the same tests also run inside the real binary.
test-blender-binary:
	@if [ -n "$(BLENDER)" ]; then bash tools/run_blender_binary_tests.sh "$(BLENDER)"; \
	else echo "BLENDER not set: skipping the real-binary run (set BLENDER=/path/to/blender)"; fi

build: $(call BPY_PY,5.0.1)
	@bash tools/build_extension.sh $(call BPY_PY,5.0.1)

bench: $(VENVS)/bench/bin/python
	$(VENVS)/bench/bin/python bench/bench_sample.py

clean-venvs:
	rm -rf $(VENVS)

$(VENVS)/bench/bin/python: requirements/bench.txt requirements/blender.txt
	@bash tools/make_venv.sh $(VENVS)/bench requirements/bench.txt bpy==5.0.1 numpy==$(NUMPY_BPY)
