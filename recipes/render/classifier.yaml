# Classifier training images: the tool head as TTool's onboard camera sees it (the camera is fixed
# on the power tool, the tool head in the lower part of the 1280x720 wide-angle frame), in random
# workshops, with timber, lighting variation and camera-side augmentation.
# Format: docs/formats/render-recipe.md. Lengths in mm, angles in degrees.
#   ttool render --recipe recipes/render/classifier.yaml --library lib --out data/classifier --count 2000
format_version: 1
kind: classifier
name: classifier
seed: 1
count: 1000
tools: all
camera:
  # TTool's onboard camera (ibois-epfl/TTool assets/, GPL-3.0). Without TTOOL_REAL_DATA the inline
  # copy of the same intrinsics below is used.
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
  crop: [280, 0, 720, 720]   # the centre square of the frame, as the classifier sees it
  size: [384, 384]           # the TTool paper's classifier input
  format: jpg
  jpeg_quality: 95
render:
  samples_per_pixel: 32
  max_bounces: 8
  tone_curve: filmic
  exposure_stops: 0
lighting:
  hdri_folder: ${TTOOL_REAL_DATA}/hdri
  procedural_probability: 0.25
  intensity: [0.6, 1.6]
  temperature_k: [3500, 7500]
  rotation_deg: [0, 360]
tool_finish: {bare_steel: 0.5, black_oxide: 0.25, chrome: 0.15, painted: 0.1}
split:
  validation_fraction: 0.1
writers: {bop: true, classify: true, coco: true}
classifier:
  images_per_scene: 50
  mount:
    chuck_mm: [0, 75, 25]
    axis_pitch_deg: 13
    axis_yaw_deg: 0
    disc_centre_mm: [-20, 150, 160]
    disc_arbor_yaw_deg: 45
    jitter_mm: 3
    jitter_deg: 1
    spin_deg: [0, 360]
    # Chain bars and saber blades do not turn in the saw as a bit turns in the chuck: their roll is
    # the rig's. This rig has the camera above the blade's face, the blade's plane within 30 deg
    # of the camera's horizontal (0: the plane through the camera's x axis; 90 would be edge-on).
    fixed_typologies: [chain_saw_blade, chain_swordsaw_blade, saber_saw_blade]
    fixed_roll_deg: [-30, 30]
  camera_pitch_down_deg: [15, 45]
  camera_height_mm: [900, 1500]
  # background_folder: backgrounds/   # photos (jpg/png) hung behind the tool instead of a workshop
  background_image_probability: 0
  timber_probability: 0.5
  penetration: [0, 0.35]
  # A bit in the wood leaves its bore, whose width shows the size when the head is hidden.
  timber_bore: true
  clutter_boxes: 4
  augment:
    hue_shift_deg: 4
    brightness: [0.8, 1.2]
    temperature_shift: 0.06
    blur_probability: 0.3
    blur_sigma_px: [0.3, 1.2]
    noise_sigma: [1, 4]
    jpeg_probability: 0.5
    jpeg_quality: [55, 95]
