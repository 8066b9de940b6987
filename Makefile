# Quaternion Flight: developer entry points.  `make demo` and `make test` work on a
# fresh machine with nothing but a system CPython 3.11: the first run creates the
# pinned virtual environments under .venvs/ (one per Blender version, since a process
# can hold one bpy only; ../shared/blender-api-notes.md section 1). Each venv is
# marked done by a .ready stamp written after its last install succeeded.

VENVS        := .venvs
BPY_VERSIONS := 4.2.23 4.5.15 5.0.1
NUMPY_BPY    := 1.26.4
DEMO_BPY     := 5.0.1
py            = $(VENVS)/$(1)/bin/python
ready         = $(VENVS)/$(1)/.ready
BPY_READY    := $(foreach v,$(BPY_VERSIONS),$(call ready,bpy-$(v)))
export PYTEST_OPTS ?= -q

.PHONY: demo test test-core test-blender test-blender-binary setup build bench sysdeps clean-venvs gltf-runtime

demo: $(call ready,bpy-$(DEMO_BPY))
	$(call py,bpy-$(DEMO_BPY)) -m addon.cli demo --sample gimbal_dive --out out/gimbal_dive

test: test-core test-blender test-blender-binary

setup: $(call ready,core) $(BPY_READY)

sysdeps:
	@bash tools/install_sysdeps.sh

$(call ready,core): requirements/core.txt
	@bash tools/make_venv.sh $(VENVS)/core requirements/core.txt

$(VENVS)/bpy-%/.ready: requirements/blender.txt | sysdeps
	@bash tools/make_venv.sh $(VENVS)/bpy-$* requirements/blender.txt bpy==$* numpy==$(NUMPY_BPY)

$(call ready,bench): requirements/bench.txt | sysdeps
	@bash tools/make_venv.sh $(VENVS)/bench requirements/bench.txt bpy==5.0.1 numpy==$(NUMPY_BPY)

test-core: $(call ready,core)
	$(call py,core) -m pytest $(PYTEST_OPTS) tests/core

# One process per Blender version; every version runs even when an earlier one
# fails, and the target fails if any did.
test-blender: $(BPY_READY) gltf-runtime
	@bash tools/run_blender_tests.sh $(BPY_VERSIONS)

# three.js and the Khronos glTF Validator, pinned, for tests/blender/test_gltf_runtime.py (needs node/npm;
# without node the script says so and those tests skip).
gltf-runtime:
	@bash tools/gltf_runtime/setup.sh

# With BLENDER=/path/to/blender the same tests also run inside the real binary.
test-blender-binary:
	@if [ -n "$(BLENDER)" ]; then bash tools/run_blender_binary_tests.sh "$(BLENDER)"; \
	else echo "BLENDER not set: skipping the real-binary run (set BLENDER=/path/to/blender)"; fi

# dist/quaternion_flight-<version>.zip, built and validated by Blender's extension tool.
build: $(call ready,bpy-$(DEMO_BPY))
	@bash tools/build_extension.sh $(call py,bpy-$(DEMO_BPY))

bench: $(call ready,bench)
	$(call py,bench) bench/bench_sample.py
	$(call py,bench) bench/bench_fcurve_eval.py
	$(call py,bench) bench/bench_bake.py
	$(call py,bench) bench/bench_rotation_keys.py
	$(call py,bench) bench/bench_bones.py
	$(call py,bench) bench/bench_smooth.py
	$(call py,bench) bench/bench_metrics.py
	$(call py,bench) bench/bench_compose.py
	$(call py,bench) bench/bench_gltf.py

clean-venvs:
	rm -rf $(VENVS)
