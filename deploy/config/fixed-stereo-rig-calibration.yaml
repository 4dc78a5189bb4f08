# Fixed stereo rig calibration written by vigor calibrate-rig (40 poses, patches effector_patches.yaml, distortion k1)
cameras:
  left:
    image_size: [1024, 768]
    intrinsics: [1799.92667263, 1799.95102589, 511.426418583, 382.735151831]
    distortion: [0.0011094820327, 0, 0, 0, 0]
    base_from_camera:
      translation: [2.31249914602, -0.200004385937, 1.04518192483]
      rotation: [-1.58702687514, -1.42162071799, 0.908406175029]
    residual_rms_px: 0.0173479345646
    points: 152
    std:
      camera_from_base_translation: [0.000691553512651, 0.00190681928205, 0.000949817624199]
      camera_from_base_rotation: [0.00054294143101, 0.000556343289727, 0.000451183376924]
      focal: [0.871847323876, 0.841747408728]
      principal_point: [0.488506341637, 1.35326965241]
  right:
    image_size: [1024, 768]
    intrinsics: [1800.06834311, 1800.00972656, 511.816962225, 384.012469475]
    distortion: [-0.00143004742571, 0, 0, 0, 0]
    base_from_camera:
      translation: [2.31268273519, 0.200022095431, 1.04523214048]
      rotation: [-1.45039827723, -1.61901883263, 1.03369961645]
    residual_rms_px: 0.0185021681879
    points: 156
    std:
      camera_from_base_translation: [0.000644317701844, 0.00199890794828, 0.000997960904019]
      camera_from_base_rotation: [0.000498091166202, 0.000644451478322, 0.000502415317745]
      focal: [0.917071627711, 0.888524807056]
      principal_point: [0.455490185386, 1.41844739244]
