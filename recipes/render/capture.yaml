# A photo set for `ttool scan`: the tool head standing in a stand on a printed marker board on a
# table, photographed from 3 rings of a hemisphere with a real camera model. Besides the BOP
# files, `ttool render` writes OUT/capture/<scene>/images/*.jpg, sparse_gt/ (the ground-truth
# cameras as a COLMAP text model in mm, world = board frame) and board.yaml.
# Format: docs/formats/render-recipe.md. Lengths in mm, angles in degrees.
#   ttool board --layout charuco --rows 7 --cols 5 --square 36 --marker 27 --out board
#   ttool render --recipe recipes/render/capture.yaml --library lib --out data/capture --count 28
format_version: 1
kind: capture
name: capture
seed: 1
count: 28          # one capture: 10 + 10 + 8 views
tools: all         # capture k shows the k-th tool
camera:
  # A typical 12 MP phone main camera scaled to 1600x1200 (about 66 degrees across), mild barrel
  # distortion. Give `calibration: my_phone.yml` (OpenCV FileStorage YAML) for your own camera.
  inline:
    model: radtan
    width: 1600
    height: 1200
    fx: 1230
    fy: 1230
    cx: 801.3
    cy: 598.2
    distortion: [0.08, -0.18, 0.0004, -0.0003, 0.1]
output:
  format: jpg
  jpeg_quality: 92
render:
  samples_per_pixel: 32
  max_bounces: 8
lighting:
  hdri_folder: ${TTOOL_REAL_DATA}/hdri
  procedural_probability: 0.3
  intensity: [0.8, 1.3]
  temperature_k: [4500, 6500]
  rotation_deg: [0, 360]
tool_finish: {bare_steel: 0.6, black_oxide: 0.25, chrome: 0.15, painted: 0}
split:
  validation_fraction: 0
writers: {bop: true, classify: false, coco: false}
capture:
  board: board.yaml        # relative to this file; `ttool board ... --out recipes/render` makes it
  rings:
    - {elevation_deg: 25, views: 10}
    - {elevation_deg: 45, views: 10}
    - {elevation_deg: 65, views: 8}
  distance_mm: [420, 520]
  aim_jitter_mm: 8
  roll_jitter_deg: 2
  stand_height_mm: 30
  stand_insert_mm: 25
  # table_texture: table.jpg  # a photo of a table top, tiled every 600 mm; default: wood grain
