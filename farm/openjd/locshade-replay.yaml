# Open Job Description job template: a locshade-replay shot rendered in
# chunks of frames, then assembled (docs/farm.md). This is what AWS Deadline
# Cloud's submitter takes (deadline bundle submit with this folder as the job
# bundle, or the template uploaded in the console); `openjd run` runs it
# locally through the same session runtime a worker uses.
#
# The worker needs `locshade-replay` on PATH (and a Vulkan driver: Mesa's
# lavapipe on a CPU worker); it reads LogFile and SceneFile (with the scene's
# buffers and textures beside it) and writes OutputDir, all on storage the
# farm maps (PATH parameters). Every step is the CLI's own command: a chunk
# on a worker and a run on a laptop are the same command.
specificationVersion: jobtemplate-2023-09
extensions:
  - TASK_CHUNKING
name: locshade-replay
description: Replays a locshade stroke log against a glTF animation in chunks of frames, then checks and merges the chunks and writes the optional edited-scene export once.
parameterDefinitions:
  - name: LogFile
    type: PATH
    objectType: FILE
    dataFlow: IN
    userInterface:
      control: CHOOSE_INPUT_FILE
      label: Stroke log
      fileFilters:
        - label: Stroke log (JSON)
          patterns: ["*.json"]
    description: The stroke log (JSON, docs/stroke-log.md).
  - name: SceneFile
    type: PATH
    objectType: FILE
    dataFlow: IN
    userInterface:
      control: CHOOSE_INPUT_FILE
      label: Scene
      fileFilters:
        - label: glTF scene
          patterns: ["*.gltf", "*.glb"]
    description: The glTF scene (.gltf with its files beside it, or .glb) with the animation.
  - name: OutputDir
    type: PATH
    objectType: DIRECTORY
    dataFlow: OUT
    userInterface:
      control: CHOOSE_DIRECTORY
      label: Output folder
    description: The shot's folder on shared storage; every chunk writes its frames and report.A-B.json into it, the Assemble step report.json.
  - name: FrameRange
    type: STRING
    minLength: 1
    default: "0-47"
    userInterface:
      label: Frames
    description: The shot's frames, A-B or A-B:step (the CLI's --frames; also an OpenJD range expression).
  - name: ChunkSize
    type: INT
    minValue: 1
    default: 60
    userInterface:
      label: Frames per chunk
    description: Frames per task. 60 by default keeps a chunk's start-up (load, strokes, shader compile; about 0.15 s on a worker whose shader cache is warm) near a tenth of its time at 1280x720 on a CPU worker (docs/farm.md, "Chunk size").
  - name: Size
    type: STRING
    minLength: 3
    default: "1280x720"
    userInterface:
      label: Image size
    description: Image size WIDTHxHEIGHT (the CLI's --size).
  - name: ExportFile
    type: PATH
    objectType: FILE
    dataFlow: OUT
    default: ""
    userInterface:
      control: CHOOSE_OUTPUT_FILE
      label: Edited scene export (optional)
      fileFilters:
        - label: glTF
          patterns: ["*.glb", "*.gltf"]
    description: Optional edited scene (.glb or .gltf), written once by the Assemble step; empty for none.
steps:
  - name: Render
    parameterSpace:
      taskParameterDefinitions:
        - name: Frames
          type: CHUNK[INT]
          range: "{{Param.FrameRange}}"
          chunks:
            defaultTaskCount: "{{Param.ChunkSize}}"
            rangeConstraint: CONTIGUOUS
    script:
      actions:
        onRun:
          command: locshade-replay
          args:
            - "{{Param.LogFile}}"
            - "{{Param.SceneFile}}"
            - "--frames"
            - "{{Task.Param.Frames}}"
            - "--chunk"
            - "--size"
            - "{{Param.Size}}"
            - "-o"
            - "{{Param.OutputDir}}"
  - name: Assemble
    dependencies:
      - dependsOn: Render
    script:
      actions:
        onRun:
          command: locshade-replay
          args:
            - "assemble"
            - "{{Param.OutputDir}}"
            - "--frames"
            - "{{Param.FrameRange}}"
            - "--strokes"
            - "{{Param.LogFile}}"
            - "--scene"
            - "{{Param.SceneFile}}"
            - "--export"
            - "{{Param.ExportFile}}"
