# Classifier benchmark, size set: the eval set's lighting and HDR maps (seed 303), but only the tools of the typologies with two sizes, as full 1280x720 frames: the classifier crops its centre square as it does at run time, and the contour fit settles the size on the whole frame, as `ttool track --classifier` does.
format_version: 1
kind: classifier
name: classify_bench_size
seed: 303
count: 1000
tools: [auger_drill_bit_20_235, auger_drill_bit_34_235, self_feeding_bit_40_90, self_feeding_bit_50_90]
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
  format: jpg
  jpeg_quality: 95
render:
  samples_per_pixel: 2
  max_bounces: 3
  tone_curve: filmic
  exposure_stops: 0
lighting:
  hdri_folder: ${TTOOL_CLS_HDRI_EVAL}
  procedural_probability: 0.35
  intensity: [0.45, 2.0]
  temperature_k: [3000, 8500]
  rotation_deg: [0, 360]
tool_finish: {bare_steel: 0.5, black_oxide: 0.25, chrome: 0.15, painted: 0.1}
split:
  validation_fraction: 0.1
writers: {bop: false, classify: true, coco: false}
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
  timber_probability: 0.6
  penetration: [0, 0.35]
  # A bit in the wood leaves its bore, whose width shows the size when the head is hidden.
  timber_bore: true
  clutter_boxes: 4
  augment:
    hue_shift_deg: 6
    brightness: [0.8, 1.2]
    temperature_shift: 0.06
    blur_probability: 0.3
    blur_sigma_px: [0.3, 1.2]
    noise_sigma: [1, 4]
    jpeg_probability: 0.5
    jpeg_quality: [55, 95]
