# Quaternion Flight: a comparison clip rendered on a farm (Open Job Description 2023-09).
#
# Make the prepared file and a filled-in copy of this job with the CLI:
#     blender -b flight.blend --python addon/cli/__main__.py -- render --output shots/clip.mp4 \
#         --prepare farm.blend --job farm_job.yaml
# then check and run it locally (pip install openjd-cli), or submit it to a farm that
# speaks Open Job Description (AWS Deadline Cloud: deadline bundle submit):
#     openjd check farm_job.yaml
#     openjd run farm_job.yaml --step Compose --run-dependencies
#
# RenderPanels renders each panel ("QF Panel Euler", ...) in chunks with plain Blender:
# the workers need no Quaternion Flight. Compose needs Quaternion Flight enabled in the
# worker's Blender (installed as an extension); it lays the panels out and encodes the MP4.
# The panel images go to <Output without .mp4>_panels/<panel>/f_####.png, beside the
# clip (the folder addon.blender.output.clip.panel_dir names).
specificationVersion: 'jobtemplate-2023-09'
name: 'Quaternion Flight comparison clip'
description: >-
  Renders the comparison twins of a Quaternion Flight file as panel image sequences,
  one task per panel and frame chunk, then composes them into one labelled MP4.
parameterDefinitions:
- name: PreparedBlend
  type: PATH
  objectType: FILE
  dataFlow: IN
  description: The .blend saved by `render --prepare`, with one "QF Panel ..." scene per twin.
  userInterface:
    control: CHOOSE_INPUT_FILE
    label: Prepared .blend
    fileFilters:
    - label: Blender files
      patterns: ['*.blend']
  default: prepared.blend
- name: Output
  type: PATH
  objectType: FILE
  dataFlow: OUT
  description: The comparison clip to write (H.264 MP4); the panel images go beside it.
  userInterface:
    control: CHOOSE_OUTPUT_FILE
    label: Output clip
  default: comparison.mp4
- name: FrameStart
  type: INT
  description: First frame of the clip.
  default: 1
- name: FrameEnd
  type: INT
  description: Last frame of the clip (at least the first).
  default: 250
- name: ChunkSize
  type: INT
  description: Frames one task renders.
  minValue: 1
  default: 25
- name: BlenderCommand
  type: STRING
  description: The Blender executable on the workers (a name on PATH or a full path).
  minLength: 1
  default: blender
steps:
- name: RenderPanels
  description: One task per panel and frame chunk, rendered with plain Blender.
  parameterSpace:
    taskParameterDefinitions:
    - name: Panel
      type: STRING
      range: [Euler, Quaternion, Slerp, Squad]
    - name: ChunkStart
      type: INT
      range: '{{Param.FrameStart}}-{{Param.FrameEnd}}:{{Param.ChunkSize}}'
  script:
    actions:
      onRun:
        command: '{{Param.BlenderCommand}}'
        # Blender reads its arguments in order: open the file, pick the panel scene, set
        # the chunk's frames and the output folder (the Python line), render (-a). The
        # values after -- are for that line.
        args:
        - '-b'
        - '{{Param.PreparedBlend}}'
        - '-S'
        - 'QF Panel {{Task.Param.Panel}}'
        - '--python-exit-code'
        - '1'
        - '--python-expr'
        - |-
          import os, sys, bpy
          output, first, size, end = sys.argv[sys.argv.index("--") + 1:][:4]
          sc = bpy.context.scene
          if not sc.get("qflight_panel"):
              raise SystemExit(f"no panel scene {sc.name!r}: is this a file prepared by render --prepare?")
          sc.frame_start, sc.frame_end = int(first), min(int(first) + int(size) - 1, int(end))
          sc.render.filepath = os.path.join(os.path.splitext(output)[0] + "_panels",
                                            sc["qflight_panel"].lower(), "f_")
        - '-a'
        - '--'
        - '{{Param.Output}}'
        - '{{Task.Param.ChunkStart}}'
        - '{{Param.ChunkSize}}'
        - '{{Param.FrameEnd}}'
- name: Compose
  description: Lays the rendered panels out with their labels and encodes the MP4.
  dependencies:
  - dependsOn: RenderPanels
  script:
    actions:
      onRun:
        command: '{{Param.BlenderCommand}}'
        args:
        - '-b'
        - '{{Param.PreparedBlend}}'
        - '--python-exit-code'
        - '1'
        - '--python-expr'
        - |-
          import sys, bpy
          output, first, last = sys.argv[sys.argv.index("--") + 1:][:3]
          if not hasattr(bpy.types, "QFLIGHT_OT_compose_prepared"):
              raise SystemExit("Quaternion Flight is not enabled in this Blender: install the extension")
          try:
              bpy.ops.qflight.compose_prepared(filepath=output, frame_start=int(first), frame_end=int(last))
          except RuntimeError as exc:                   # the operator's one-line report
              raise SystemExit(str(exc).splitlines()[0].removeprefix("Error: "))
        - '--'
        - '{{Param.Output}}'
        - '{{Param.FrameStart}}'
        - '{{Param.FrameEnd}}'
