# The engineer's Tuesday-afternoon beam model (Chapter 25), as an nav2 AMCL config.
amcl:
  ros__parameters:
    alpha1: 0.2
    base_frame_id: "base_footprint"
    laser_max_range: 8.0
    laser_min_range: -1.0
    laser_model_type: "beam"  # graded as it stands
    max_beams: 60
    max_particles: 2000
    sigma_hit: 0.05
    lambda_short: 1.0
    z_hit: 0.92
    z_short: 0.0
    z_max: 0.03
    z_rand: 0.05
    scan_topic: scan

# another node, kept as it is
bt_navigator:
  ros__parameters:
    global_frame: map
