# Fixed stereo rig calibration written by vigor calibrate-rig (40 poses, patches effector_patches.yaml, distortion k1)
cameras:
  left:
    image_size: [1024, 768]
    intrinsics: [1656.98967049, 1643.12947678, 863.789639684, 77.0577057785]
    distortion: [-0.224847629919, 0, 0, 0, 0]
    base_from_camera:
      translation: [2.1935450255, -0.191514366859, 0.98419380374]
      rotation: [-1.50095589812, -1.14920593801, 0.823288520988]
    residual_rms_px: 5.19219916596
    points: 160
    std:
      camera_from_base_translation: [0.568873418546, 0.516370796095, 0.284995156849]
      camera_from_base_rotation: [0.169160419299, 0.233953143673, 0.226118230698]
      focal: [216.781781457, 217.507036709]
      principal_point: [405.550173289, 359.375969512]
  right:
    image_size: [1024, 768]
    intrinsics: [1799.85243576, 1799.79969666, 511.81188432, 383.767968529]
    distortion: [-0.00135541043998, 0, 0, 0, 0]
    base_from_camera:
      translation: [2.3124483621, 0.199994092554, 1.04514775513]
      rotation: [-1.45031778228, -1.61892743867, 1.03378560915]
    residual_rms_px: 0.0187827516328
    points: 156
    std:
      camera_from_base_translation: [0.000654230098126, 0.00202755696093, 0.00101296140433]
      camera_from_base_rotation: [0.000505268021739, 0.000653905718165, 0.000509627123342]
      focal: [0.930839105968, 0.901927253445]
      principal_point: [0.462490051161, 1.4387516211]
