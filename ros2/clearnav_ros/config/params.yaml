# Parameters of clearnav's ROS 2 nodes, with the library's defaults.
# Generated from clearnav's parameter schema by ros2/generate_params.py: do not edit by hand;
# copy it and pass yours with `ros2 launch clearnav_ros clearnav.launch.py params_file:=...`.
# A value that fails validation is refused at start-up and by `ros2 param set`, with the reason.

clearnav_map_server:
  ros__parameters:
    # the map to publish: a map_server YAML, or any map clearnav loads (scenario:NAME); default: '' (none: required)
    yaml_filename: ''

clearnav_planner:
  ros__parameters:
    # search strategy; default: clearance-astar
    planner: clearance-astar
    # neighbourhood: 4 or 8 cells; default: 8
    connectivity: 8
    # allow a diagonal step past an obstacle's corner (never into the robot's clearance band); default: off
    corner_cutting: false
    # A* heuristic; default: octile (8-connected), manhattan (4-connected)
    heuristic: ''
    # search budget; running out is a status, not an error (>= 1); default: no limit
    max_expansions: 0
    # jump point search, for uniform step costs (A*, Dijkstra, Clearance A* at λ = 0) on 8 neighbours without corner cutting, with the same optimal cost: auto where it pays off (everywhere but random clutter, whose scattered single obstacles stop every jump), on wherever it applies, off to expand every cell; default: auto
    jump_points: auto
    # clearance: among equally short paths return the one with the most clearance (least sum of step length/(d+1)), at no extra length, for the uniform step costs of A*, Dijkstra and Clearance A* at λ = 0 (jump point search then does not apply); none: any shortest path (the fastest, with jump points); default: clearance
    tie_break: clearance
    # seed: the paper's planner bit for bit (Manhattan clearance, f-only penalty, open border, unknown free); reproduces its results table; default: clearnav's planners
    compat: ''
    # penalty weight λ of Clearance A* (the paper's recommended 8) (in [0, 1e+06]); default: 8
    lambda: 8.0
    # path: each step costs length × (1 + λ/(d+1)), optimal for that cost; priority: the paper's formula, λ/(d+1) added to f only; inflation: Nav2's inflation-layer cost as Smac 2D's step cost (λ ignored), optimal for that cost; band: clearance in metres, length × (1 + λ·((P-d)/(P-F))^p) below the preferred clearance P, flat above it; centre: length × (1 + λ·t^p) with t the position across the passage (0 on its medial axis, 1 at the robot's floor), every passage centred whatever its width; voronoi: Dolgov et al.'s Voronoi field as written (2010), for comparison; all optimal for their cost; default: path
    penalty: path
    # --penalty band: the preferred clearance P to obstacle edges; cells with more cost their length only, below it the cost rises to 1 + λ at the robot's floor (it must exceed the floor: robot radius + safety margin) [m] (in (0, 1e+06]); default: 0.6
    preferred_clearance: 0.6
    # --penalty voronoi: Dolgov's α, the fall-off of the field with clearance (its d_max is --preferred-clearance) [m] (in (0, 1e+06]); default: 0.5
    voronoi_alpha: 0.5
    # --penalty band and centre: the shape p of the rise (1 linear; larger: flat in the middle, steep near the floor) (in [1, 16]); default: 2
    penalty_exponent: 2.0
    # --penalty inflation: Nav2's inflation_radius, the cost is 0 beyond it (nav2_params.yaml's 0.7) [m] (in [0, 1e+06]); default: 0.7
    inflation_radius: 0.7
    # --penalty inflation: Nav2's cost_scaling_factor, the decay rate per metre of 252·exp(-K·(d - inscribed radius)) (nav2_params.yaml's 3.0) (in [0, 1e+06]); default: 3
    cost_scaling_factor: 3.0
    # --penalty inflation: Smac 2D's cost_travel_multiplier, a step costs length × (1 + C·cost/252) (Smac 2D's default 2.0; 0 gives A*) (in [0, 1e+06]); default: 2
    cost_travel_multiplier: 2.0
    # smooth the grid path, keeping the clearance floor along every segment: shortcut (any-angle line-of-sight) or elastic (Nav2 Simple Smoother-like, with a clearance term); clearance-seeking planners also keep the path's minimum clearance; default: none
    smooth: none
    # elastic: pull of each point back to its grid cell (Nav2 Simple Smoother's w_data) (in [0, 1]); default: 0.2
    smooth_w_data: 0.2
    # elastic: pull of each point to the middle of its neighbours (Nav2's w_smooth; above 0.5 the sweep overshoots) (in [0, 0.5]); default: 0.3
    smooth_w_smooth: 0.3
    # elastic: push back up the clearance gradient where a point has come closer to obstacles than its grid cell (in [0, 1]); default: 0.2
    smooth_w_clearance: 0.2
    # elastic: rounds re-run with the last result as the data the points are pulled to (Nav2 Simple Smoother's refinement_num) (in [0, 100]); default: 2
    smooth_refinements: 2
    # elastic: most sweeps over the path (Nav2's max_its) (in [1, 1e+06]); default: 1000
    smooth_max_iterations: 1000
    # elastic: straighten turns tighter than this where the floor allows (Nav2 Constrained Smoother's minimum_turning_radius; 0 for a diff-drive robot) [m] (in [0, 1000]); default: 0
    min_turning_radius: 0.0
    # clearance metric: exact Euclidean, or the paper's Manhattan BFS, or chessboard; default: euclidean
    clearance: euclidean
    # unknown cells are obstacles (safe) or free (the paper); default: obstacle
    unknown: obstacle
    # the space beyond the map edge: an obstacle, or open (the paper); default: as --unknown (outside the map is unknown space)
    border: ''
    # extra distance kept beyond the robot radius for tracking and localisation error (like Nav2's footprint_padding) [m] (in [0, 1000]); default: 0.1
    safety_margin: 0.1
    # literal floor on the centre-to-centre clearance; overrides the robot radius (no footprint guarantee) [cells] (>= 0); default: from the robot radius, measured to obstacle edges
    d_min: .nan
    # robot radius; planners keep the whole disc clear of obstacles (measured to obstacle edges) unless --d-min is given [m] (in [0, 1000]); default: 0.2
    robot_radius: 0.2
    # move a start inside the robot's clearance floor to the nearest cell where it fits (within --escape-distance); default: on
    escape_start: true
    # move a goal inside the robot's clearance floor to the nearest cell where it fits (within --escape-distance); default: off
    escape_goal: false
    # the farthest an escaped start or goal may move, between cell centres [m] (> 0); default: 0.5
    escape_distance: 0.5
    # keep the current path unless the new one is cheaper by this fraction of the rest of the current one's cost (0: always take the new plan); an invalid path is always replaced (in [0, 1)); default: 0.05
    replan_hysteresis: 0.05
    # the robot is still on its path within this distance of it (a straight bridge joins it back); farther, the path is replaced [m] (in [0, 1e+06]); default: 0.3
    rejoin_distance: 0.3
    # a replacement counts as a path flip when the new path runs farther than this from the rest of the old one (Hausdorff distance) [m] (in (0, 1e+06]); default: 0.5
    flip_distance: 0.5
    # keep-out and speed zones in the map frame: a YAML zone layer, GeoJSON or a Nav2 costmap-filter mask YAML (clearnav.maps.load_zones); empty for none; default: '' (none: required)
    zones_file: ''
    # the CostmapFilterInfo of a mask zones_file (a costmap_filter_info_server parameter file); empty: a keep-out mask; default: '' (none: required)
    zones_filter_info: ''

clearnav_follower:
  ros__parameters:
    # path follower: the paper's, geometric pure pursuit, adaptive lookahead, or Nav2's Regulated Pure Pursuit; default: regulated
    controller: regulated
    # goal tolerance: closer than this to the goal (the last path point) the controller stops and the run counts as reached [m] (> 0); default: the controller's own: 0.35 for paper, 0.25 for pure-pursuit, adaptive and regulated
    goal_tolerance: .nan
    # carrot distance: the first path point at least this far [m] (> 0); default: 0.6
    paper_lookahead_m: 0.6
    # v_max in v = v_max·(1 − speed_drop·|e|/π) [m/s] (> 0); default: 0.6
    paper_max_speed_mps: 0.6
    # fraction of v_max lost at a heading error of π (in [0, 1]); default: 0.6
    paper_speed_drop: 0.6
    # k in ω = k·e [1/s] (> 0); default: 1.8
    paper_heading_gain_per_s: 1.8
    # yaw-rate clamp [rad/s] (> 0); default: 1.2
    paper_max_omega_radps: 1.2
    # radius L of the lookahead circle (Nav2's lookahead_dist) [m] (> 0); default: 0.6
    pure_pursuit_lookahead_m: 0.6
    # forward speed, until the approach slow-down [m/s] (> 0); default: 0.5
    pure_pursuit_desired_speed_mps: 0.5
    # the slow-down starts this far (path length) before the goal tolerance circle, where the robot stops; 0 = none (Nav2 approach_velocity_scaling_dist 0.6) [m] (>= 0); default: 0.6
    pure_pursuit_approach_velocity_scaling_dist_m: 0.6
    # floor of the approach speed, so the robot never stalls short of the goal (Nav2 min_approach_linear_velocity 0.05) [m/s] (> 0); default: 0.05
    pure_pursuit_min_approach_linear_velocity_mps: 0.05
    # cruise speed, until the approach slow-down [m/s] (> 0); default: 0.5
    adaptive_desired_speed_mps: 0.5
    # lookahead floor [m] (> 0); default: 0.3
    adaptive_min_lookahead_m: 0.3
    # lookahead cap [m] (> 0); default: 0.9
    adaptive_max_lookahead_m: 0.9
    # k_v: seconds of travel added to the lookahead floor [s] (>= 0); default: 1
    adaptive_lookahead_time_s: 1.0
    # k_κ: how strongly path curvature shortens the lookahead [m] (>= 0); default: 0.5
    adaptive_curvature_gain_m: 0.5
    # h: spacing of the points of each Menger curvature estimate [m] (> 0); default: 0.25
    adaptive_curvature_spacing_m: 0.25
    # yaw rate above which the speed is lowered to keep the arc [rad/s] (> 0); default: 1.8
    adaptive_max_omega_radps: 1.8
    # the slow-down starts this far (path length) before the goal tolerance circle, where the robot stops; 0 = none (Nav2 approach_velocity_scaling_dist 0.6) [m] (>= 0); default: 0.6
    adaptive_approach_velocity_scaling_dist_m: 0.6
    # floor of the approach speed, so the robot never stalls short of the goal (Nav2 min_approach_linear_velocity 0.05) [m/s] (> 0); default: 0.05
    adaptive_min_approach_linear_velocity_mps: 0.05
    # cruise speed (Nav2 0.5) [m/s] (> 0); default: 0.5
    regulated_desired_linear_vel_mps: 0.5
    # lookahead = measured speed × this (Nav2 1.5) [s] (> 0); default: 1.5
    regulated_lookahead_time_s: 1.5
    # lookahead floor (Nav2 0.3) [m] (> 0); default: 0.3
    regulated_min_lookahead_dist_m: 0.3
    # lookahead cap (Nav2 0.9) [m] (> 0); default: 0.9
    regulated_max_lookahead_dist_m: 0.9
    # turning radius below which speed is scaled down (Nav2 0.9) [m] (> 0); default: 0.9
    regulated_linear_scaling_min_radius_m: 0.9
    # floor of the regulated speed (Nav2 0.25) [m/s] (>= 0); default: 0.25
    regulated_linear_scaling_min_speed_mps: 0.25
    # curvature regulation (Nav2 true); default: on
    regulated_use_regulated_linear_velocity_scaling: true
    # proximity regulation (Nav2 true); default: on
    regulated_use_cost_regulated_linear_velocity_scaling: true
    # clearance below which speed is scaled down (Nav2 0.6) [m] (> 0); default: 0.6
    regulated_cost_scaling_dist_m: 0.6
    # gain of the proximity scaling (Nav2 1.0) (in (0, 1]); default: 1
    regulated_cost_scaling_gain: 1.0
    # the slow-down starts this far (path length) before the goal tolerance circle, where the robot stops; 0 = none (Nav2 approach_velocity_scaling_dist 0.6) [m] (>= 0); default: 0.6
    regulated_approach_velocity_scaling_dist_m: 0.6
    # floor of the approach speed, so the robot never stalls short of the goal (Nav2 min_approach_linear_velocity 0.05) [m/s] (> 0); default: 0.05
    regulated_min_approach_linear_velocity_mps: 0.05
    # rotate in place when the carrot is far off the heading (Nav2 true); default: on
    regulated_use_rotate_to_heading: true
    # bearing that triggers rotation in place [rad] (in (0, 3.14159)); default: 0.785
    regulated_rotate_to_heading_min_angle_rad: 0.785
    # yaw rate of the rotation in place (Nav2 1.8) [rad/s] (> 0); default: 1.8
    regulated_rotate_to_heading_angular_vel_radps: 1.8
    # forward collision check (Nav2 true); default: on
    regulated_use_collision_detection: true
    # horizon of the forward collision check (Nav2 1.0) [s] (> 0); default: 1
    regulated_max_allowed_time_to_collision_up_to_carrot_s: 1.0
    # stop when the last /odom is older than this [s] (in (0, 60]); default: 0.5
    odom_timeout_s: 0.5
    # control rate (the paper's 20 Hz) [Hz] (in (0, 1000]); default: 20
    rate_hz: 20.0
    # clearance metric: exact Euclidean, or the paper's Manhattan BFS, or chessboard; default: euclidean
    clearance: euclidean
    # unknown cells are obstacles (safe) or free (the paper); default: obstacle
    unknown: obstacle
    # the space beyond the map edge: an obstacle, or open (the paper); default: as --unknown (outside the map is unknown space)
    border: ''
    # extra distance kept beyond the robot radius for tracking and localisation error (like Nav2's footprint_padding) [m] (in [0, 1000]); default: 0.1
    safety_margin: 0.1
    # literal floor on the centre-to-centre clearance; overrides the robot radius (no footprint guarantee) [cells] (>= 0); default: from the robot radius, measured to obstacle edges
    d_min: .nan
    # robot radius; planners keep the whole disc clear of obstacles (measured to obstacle edges) unless --d-min is given [m] (in [0, 1000]); default: 0.2
    robot_radius: 0.2
    # keep-out and speed zones in the map frame: a YAML zone layer, GeoJSON or a Nav2 costmap-filter mask YAML (clearnav.maps.load_zones); empty for none; default: '' (none: required)
    zones_file: ''
    # the CostmapFilterInfo of a mask zones_file (a costmap_filter_info_server parameter file); empty: a keep-out mask; default: '' (none: required)
    zones_filter_info: ''
    # the CostmapFilterInfo of the follower's /speed_zones mask (a costmap_filter_info_server parameter file, type 1 or 2); empty: type 1, the mask value is the cap in percent of the top speed; default: '' (none: required)
    speed_zones_filter_info: ''

clearnav_odometry:
  ros__parameters:
    # integration and /odom rate (the paper's 20 Hz) [Hz] (in (0, 1000]); default: 20
    rate_hz: 20.0
    # a /cmd_vel older than this counts as zero (as diff_drive_controller's timeout) [s] (in (0, 60]); default: 0.5
    cmd_timeout_s: 0.5
    # initial x [m]; default: 0
    initial_x: 0.0
    # initial y [m]; default: 0
    initial_y: 0.0
    # initial heading [rad]; default: 0
    initial_yaw: 0.0
    # robot radius; planners keep the whole disc clear of obstacles (measured to obstacle edges) unless --d-min is given [m] (in [0, 1000]); default: 0.2
    robot_radius: 0.2
    # largest forward speed [m/s] (> 0); default: 1
    max_speed_mps: 1.0
    # largest backward speed, as a magnitude (0 = no reversing) [m/s] (>= 0); default: 0
    max_reverse_speed_mps: 0.0
    # largest yaw rate magnitude [rad/s] (> 0); default: 2
    max_omega_radps: 2.0
    # largest change of speed per s [m/s²] (> 0); default: 2
    max_accel_mps2: 2.0
    # largest change of yaw rate per second [rad/s²] (> 0); default: 4
    max_alpha_radps2: 4.0
    # unknown cells are obstacles (safe) or free (the paper); default: obstacle
    unknown: obstacle
    # collision model: the exact disc, or the paper's 9 sampled points; default: exact
    footprint: exact
    # rim samples of the sampled footprint (in [1, 4096]); default: 8
    rim_points: 8

clearnav_joint_states:
  ros__parameters:
    # wheel radius [m] (in (0, 10]); default: 0.033
    wheel_radius_m: 0.033
    # distance between the wheels' contact points [m] (in (0, 100]); default: 0.16
    wheel_separation_m: 0.16
