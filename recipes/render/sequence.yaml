# Tracking sequences: the camera rides on the power tool (with vibration), the tool moves through
# a workshop towards a timber beam on trestles and drills into it, up to full occlusion. A
# ground-truth pose for every frame; one BOP scene per sequence.
# Format: docs/formats/render-recipe.md. Lengths in mm, angles in degrees.
#   ttool render --recipe recipes/render/sequence.yaml --library lib --out data/sequence --count 120
format_version: 1
kind: sequence
name: sequence
seed: 1
count: 120        # two sequences of 60 frames
tools: all        # sequence k shows the k-th tool
camera:
  calibration: ${TTOOL_REAL_DATA}/ttool/calibration_orange_A_1280_720_r.yml
  inline:
    model: radtan
    width: 1280
    height: 720
    fx: 561.79718862595769
    fy: 561.46049053435411
    cx: 643.49424059711373
    cy: 344.30617832682464
    distortion: [-0.24776321654659408, 0.074589742789025762, 0.00020010415733276928, 0.00023476155179987635, -0.010510058960990047]
output:
  size: [640, 360]   # half resolution; remove for the full 1280x720
  format: png
render:
  samples_per_pixel: 16
  max_bounces: 8
lighting:
  hdri_folder: ${TTOOL_REAL_DATA}/hdri
  procedural_probability: 0.25
  intensity: [0.6, 1.5]
  temperature_k: [3500, 7000]
  rotation_deg: [0, 360]
split:
  validation_fraction: 0.2   # whole sequences, never single frames
writers: {bop: true, classify: false, coco: true}
sequence:
  frames: 60
  fps: 30
  mount:
    chuck_mm: [0, 75, 25]
    axis_pitch_deg: 13
    jitter_mm: 2
    jitter_deg: 0.7
    # Chain bars and saber blades do not spin while the saw cuts; their roll is the rig's.
    fixed_typologies: [chain_saw_blade, chain_swordsaw_blade, saber_saw_blade]
    fixed_roll_deg: [-30, 30]
  vibration_mm: 0.4
  vibration_deg: 0.3
  approach_mm: [500, 900]
  penetration: [0.6, 1.1]
  drilling_share: 0.4
  drill_pitch_down_deg: [35, 70]
  clutter_boxes: 6
