distance_resolution: 0.002
lasers:
- {laser_id: 0, vert_correction: -0.1, rot_correction: 0.01, dist_correction: 1.2, two_pt_correction_available: true, dist_correction_x: 1.3, dist_correction_y: 1.1}
- {laser_id: 1, vert_correction: 0.1}
