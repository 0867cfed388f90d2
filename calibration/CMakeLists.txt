# Camera intrinsics and camera-LIDAR extrinsics (see calibration/README in docs).
