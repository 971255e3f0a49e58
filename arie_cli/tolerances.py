"""Every tolerance and default in one place, with its unit in the name."""

from __future__ import annotations

# --- ingest ---------------------------------------------------------------------------------
# STEP tessellation through cascadio (tol_linear is passed in mm after our conversion).
STEP_TOL_LINEAR_MM = 0.001
STEP_TOL_ANGULAR_RAD = 0.1
# Merge vertices closer than this (mm).
MERGE_DIGITS = 6
# Plausible part size (largest bounding-box extent), mm.
PLAUSIBLE_MIN_EXTENT_MM = 0.5
PLAUSIBLE_MAX_EXTENT_MM = 3000.0

# --- features -------------------------------------------------------------------------------
# Slice at least this far from a planar face (float32 faces in STEP meshes).
SECTION_FACE_OFFSET_MM = 1e-3
# A vertex is a true corner when it turns more than this ...
CORNER_MIN_TURN_DEG = 10.0
# Layers: sections whose dimensions differ by less than this are the same layer (mm).
LAYER_SAME_MM = 1e-3
# Surface patches (arie_cli/features/patches.py): faces meeting at less than this dihedral
# angle are one smooth patch (deg). A 26-segment circle turns 13.8 deg per face and is one
# cylinder patch (so is an unstructured mesh of 16 or more elements round); the sides of a
# polygon of up to 14 corners meet more sharply (more corners read as a tessellated circle).
PATCH_DIHEDRAL_DEG = 25.0
# A primitive (plane, cylinder, cone) fits a patch when every vertex is within the larger of
# these of it: a length (mm) and a multiple of the estimated vertex noise.
FIT_MIN_MM = 5e-3
FIT_NOISE_FACTOR = 8.0
# Planar patches whose vertices stray at most this x FIT_NOISE_FACTOR from their plane enter the
# noise estimate (mm).
FIT_MAX_NOISE_MM = 0.02
# A fitted patch is aligned with a candidate axis (plane normal parallel or perpendicular,
# cylinder/cone axis parallel) within this angle (rad).
AXIS_ALIGN_RAD = 1e-3
# A curved patch whose normals have a mean component above this along its axis is a cone.
CONE_MIN_SIN = 0.02
# Sections: rings are simplified (Douglas-Peucker) within the larger of COLLINEAR_MM and this
# multiple of the vertex noise; a section is non-convex when a point of it lies farther than
# the larger of CONVEX_HULL_MM and CONVEX_NOISE_FACTOR x the noise inside its convex hull.
COLLINEAR_NOISE_FACTOR = 5.0
CONVEX_HULL_MM = 1e-4
CONVEX_NOISE_FACTOR = 10.0
# The chord error (sagitta) of a tessellated round feature is reported when it exceeds this
# fraction of the pair's radial clearance.
CHORD_WARN_FRACTION = 0.1

# --- cspace / strategy defaults -------------------------------------------------------------
DEFAULT_FRICTION = 0.1           # Coulomb mu between peg and hole (documented in README)
DEFAULT_UNCERTAINTY_DEG = 1.5    # orientation uncertainty of the robot, deg
DEFAULT_UNCERTAINTY_MM = 0.5     # position uncertainty of the robot, mm
TILT_MIN_DEG = 5.0               # paper: 5-10 deg
TILT_MAX_DEG = 10.0
TILT_MARGIN_DEG = 1.0            # margin added above a geometric lower bound
# The first phase must slide: slope of z* at the two-point rim contact ~ tan(theta)/2 must exceed
# this factor x mu (1.0 stuck in the simulator at mu = 0.1, see the cspace tilt choice).
TILT_FRICTION_SAFETY = 1.5
TILT_UNCERTAINTY_FACTOR = 3.0    # "well above" the orientation uncertainty

# --- robot program safety -------------------------------------------------------------------
MAX_CONTACT_SPEED_MM_S = 10.0    # any linear speed in the contact phase is capped at this
DEFAULT_PUSH_SPEED_MM_S = 2.0    # paper: about 2 mm/s
DEFAULT_FORCE_CAP_N = 20.0

# --- sim (PyBullet dry run; measured settings of shared/reference/simulation.md) -----------
# The fixed time step. 2 ms halves a trial's steps against 1 ms with the closed-form checks
# inside their tolerances (the servo gains follow the step: sim.wrist.servo_gains). Peak contact
# penetration of crankshaft ARIE trials 0-7 (seed 2017, every step sampled): 2.9-10.7 um
# against the 25 um invalid limit, and 18.3 um once (trial 6: the peg sliding into the valley
# at ~15 mm/s travels that far in one step before the contact is found).
# A longer step fails the closed-form checks (issue 12, measured): the rigid 0.5 deg wedge of
# tests/test_sim_validation.py then holds 0.49892 deg at 2.5 ms and 0.49862 deg at 3 ms
# against 0.5 +- 0.001 (the deadbeat servo's stiffness goes as 1 / dt^2); 3 ms also tripled the
# crankshaft ARIE trials' peak penetration (3.9 -> 12.5 um, trial 0).
SIM_TIME_STEP_S = 2e-3
# 200 for final figures. Fewer buy little (issue 12, crankshaft ARIE trials 0-2, seed 2017):
# stepSimulation is mostly collision detection (0.18-0.29 ms a step in the bore without any
# contact, 0.5-0.65 ms with ~35 contact points); 30 iterations cut the trials' step CPU by
# 12 % and raised their peak penetration from 3.8-4.0 um to 5.9-11.2 um; 5 iterations cut 24 %,
# trial 0 sank 24.9 um and trial 3 went invalid (25 um). Bullet's solverResidualThreshold
# (an early end of the iterations) saved nothing measurable until it changed the results (1.0).
SIM_SOLVER_ITERATIONS = 50
# The yaw probes' pushes and holds run at more iterations (issue 10, session 8): the probe's turn is
# a creep close to the friction bound (a triangle's V side falls 0.52 mm/rad against mu x
# circumradius 0.35), where the solver at 50 is short of converged and two probes that are exact
# mirror images read different turns (6.00 in 6.07 triangle, dp +1.3 deg: 1.381 / 0.003 deg at
# 50, 1.401 / -0.656 at 100, 1.489 / -1.315 at 400; the test: tests/test_sim_yaw.py, the block
# turned 17 deg). Seed 2017, 20 trials: unseen tri6r 16 -> 20, tri8b 18 -> 20, every other probe
# pair within a trial of before. The whole trial at 400 costs 2.4x the CPU; the probes alone took a
# library-triangle trial from 2.03-2.06 to 2.27-2.70 s CPU (two runs each).
SIM_PROBE_SOLVER_ITERATIONS = 400
SIM_COLLISION_MARGIN_MM = 0.001      # on every body; convex pieces are shrunk by it
SIM_CONTACT_STIFFNESS = 1e8          # world units (kg/s^2); damping 2*sqrt(k*0.02)
# Bullet's contact breaking threshold (setPhysicsEngineParameter). Bullet multiplies it by each
# shape's bounding radius (about 20 mm for a 40 mm peg), keeps manifold points closer than that
# and drops cached ones that drift further. Its default, 0.02, kept points 0.4 mm out: a stale
# point 0.08 mm off its witness held a whole 20 N push (6 of 20 'jams' of an 11.94/12.00 pair,
# all gone below 0.002). At 0.0002 (a few um) no more than the touching points are kept and a
# step costs half (measured 0.53 -> 0.29 ms with 92 bore pieces); closed-form checks unchanged.
SIM_CONTACT_BREAKING_THRESHOLD = 0.0002
# (Bullet's per-body contactProcessingThreshold is left at its default, every manifold point to
# the solver: 70 % of the points of a crankshaft ARIE trial are 0-4 um apart, and they are what
# keeps the step's penetration down -- at 1 um crankshaft trial 3 (seed 2017) sank 22.6 um
# against 5.7, at 0 trials 0 and 3 went invalid; issue 12, measured.)
SIM_PEG_DENSITY_KG_MM3 = 7.85e-6     # steel
SIM_GRIP_TORQUE_CAP_NMM = 2000.0     # moment at which the peg slips in the grip, N mm
SIM_GRIP_STIFFNESS_NMM_RAD = 1e4     # rotational compliance of the grip (RCC-like), N mm/rad
SIM_GRIP_HEIGHT_MAX_MM = 40.0        # the wrist's centre of rotation, at most this above O_p
SIM_PENETRATION_TOL_MM = 0.002       # the closed-form checks must stay below this, mm
SIM_UPRIGHT_TOL_DEG = 0.5            # inserted only if the peg axis is within this of Z_h
SIM_DEPTH_TOL_MM = 0.1               # inserted when O_p is within this of the required depth
SIM_STALL_TIME_S = 0.6               # no progress for this long at the force cap = stuck
SIM_STALL_PROGRESS_MM = 0.02         # ... "no progress" means O_p z moved less than this
SIM_MAX_TRIAL_TIME_S = 30.0          # simulated time limit of one trial
SIM_RECORD_EVERY_STEPS = 5           # time series and penetration-check period, in time steps (10 ms)
SIM_SEGMENTS_MIN = 64                # fallback bore polygon resolution for the scene

# --- cad builders and the part library (arie_cli/cad, parts/) ---------------------------------
CAD_DEFAULT_SEGMENTS = 256       # segments per full circle in built meshes (STL)
CAD_TOOL_OVERSHOOT_MM = 1.0      # cutting tools overshoot the faces they open (no coplanar booleans)
CAD_PAIR_GAP_MM = 5.0            # two-body files: peg insertion end this far above the mouth
CAD_STEP_TIMESTAMP = "2000-01-01T00:00:00"   # fixed FILE_NAME time stamp: byte-identical STEP
CAD_GMSH_TIMEOUT_S = 120.0       # a gmsh (OpenCASCADE) STEP build must finish within this

# --- cspace (constrained region, height map, ARIE test; arie_cli/cspace) ---------------------
CSPACE_DEFAULT_CLEARANCE_MM = 0.05   # diametral clearance assumed when none is given, mm
PIECES_SAGITTA_FRACTION = 0.04       # round features rebuilt with sagitta <= this x radial clearance
PIECES_MIN_SEGMENTS = 32             # polygon resolution bounds for rebuilt circles
PIECES_MAX_SEGMENTS = 720
CSPACE_PARTITION_MAX_VERTICES = 5000  # a non-convex section with more corners is refused (not partitioned)
CSPACE_ANALYSIS_MAX_S = 60.0         # Algorithm 1 stops with a clear error past this wall time
CSPACE_GRID_N = 121                  # height-map grid points per axis for the ARIE test
CSPACE_GRID_MARGIN = 0.35            # grid half-width = mouth radius x (1 + margin) + L_p offset
CSPACE_RIM_SAMPLES = 48              # samples per closed curve before golden-section refinement
CSPACE_GOLDEN_ITERS = 16             # golden-section steps on the height-map grid (x0.618 each)
CSPACE_REFINE_XTOL_MM = 1e-7         # stable-point refinement: lateral tolerance, mm
CSPACE_STRICT_RISE_MM = 1e-7         # a strict minimum rises at least this 5 um away, mm
CSPACE_FLAT_SLOPE = 1e-9             # slopes below this are flat (no motion even at mu = 0)
CSPACE_WEDGE_JUMP_MM = 1e-3           # a z* jump this large next to the minimum is a vertical C-wall
CSPACE_ROTATE_BACK_MAX_STEP_DEG = 2.0    # largest rotate-back step considered, deg
CSPACE_ROTATE_BACK_XTOL_MM = 1e-4        # rotate-back stable points: lateral tolerance, mm (0.1 um: far below
                                         # the basin margins the schedule tests; 1e-6 took 0.2 s more per crankshaft analysis)
CSPACE_COARSE_XTOL_MM = 1e-3            # the orientation-error regions' stable points (cspace.uncertainty): 1 um,
                                         # a report of their spread (1e-4 cost 0.5 s more per crankshaft analysis)
CSPACE_YAW_SAMPLES = 13              # polygon yaw sweep samples over one symmetry period

# --- ingest / features (ingest engineer) ----------------------------------------------------
# Vertex heights along an axis closer than this are one level (mm); slices go between levels.
LEVEL_MERGE_MM = 1e-4
# A face is lateral (parallel to the axis) / an end face (perpendicular) within this |cos|.
AXIS_PARALLEL_COS = 1e-3
# Face adjacency angles below this join a smooth patch (deg); a 256-gon turns 1.4 deg.
PATCH_SMOOTH_DEG = 30.0
# Candidate axes whose parallel/perpendicular area score is within this of the best compete.
AXIS_SCORE_SLACK = 1e-3
# A polygon vertex closer than this to the line through its neighbours is a seam vertex (mm).
COLLINEAR_MM = 1e-5
# Non-convex when area / convex-hull area falls below 1 - this.
CONVEX_AREA_SLACK = 1e-4
# Snap a measured round radius to an exact B-rep cylinder within this (mm).
BREP_SNAP_MM = 2e-3
# Yaw samples for the clearance of non-round pairs over a full turn.
CLEARANCE_YAW_SAMPLES = 720

# --- IR, synthesis and FANUC back-ends (arie compile) ---------------------------------------
MAX_FORCE_CAP_N = 100.0          # a force cap above this is clamped (N)
PROGRAM_NAME_MAX_CHARS = 8       # TP program name (FILE_NAME holds 8)
TP_CALL_NAME_MAX_CHARS = 8       # a called program's name (release_program)
TP_COMMENT_MAX_CHARS = 16        # /ATTR COMMENT
TP_LABEL_COMMENT_MAX_CHARS = 16  # LBL[n:comment]
TP_REMARK_MAX_CHARS = 29         # `!` remarks (about 30 on the pendant)
TP_MESSAGE_MAX_CHARS = 24        # MESSAGE[...]
TP_MAX_LINES = 9999              # /MN lines in one program
TP_MAX_REGISTER = 200            # default R[] count
TP_MAX_POSITION_REGISTER = 100   # default PR[] count
TP_MAX_LABEL = 9999
TP_MAX_UFRAME = 10
TP_MAX_UTOOL = 10
KAREL_NAME_MAX_CHARS = 12        # identifiers on V6.40 / program names on V7-V8
DEFAULT_PROGRAM_DATE = ""        # "" -> SOURCE_DATE_EPOCH, else 1970-01-01 00:00:00
SAFE_DISTANCE_MIN_MM = 1.0       # epsilon may not be smaller than this
ROTATE_BACK_STEP_DEG = 0.5       # default rotate-back step when the analysis gives none
YAW_SWEEP_STEP_DEG = 0.5         # yaw alignment sweep step
# The yaw probe's hold with the turn about the peg axis free: the corner's V turns the peg with a
# torque little above the contacts' friction (push 20 N x about 2 mm/rad of depth against yaw),
# so the turn is slow: in simulation a 1.43 deg yaw error of the library square at 45 deg tilt
# was 1.1 deg after the 1.2 s sweep and 0.07 deg after a 4 s hold.
YAW_PROBE_DWELL_S = 4.0
# A probe read as the larger of the two turns (cspace.yaw.probe_reading: one side of the V creeps):
# the hold lets the steep side finish but not the creep. Measured with the probes' solver
# converged (SIM_PROBE_SOLVER_ITERATIONS, which slows the steep side: the library cross's trial 8
# turned -0.34 / -0.49 / -0.80 deg after 1 / 2 / 4 s): seed 2017, 20 trials, the library cross
# 19 / 20 / 20 at 1 / 2 / 4 s, unseen cross_a, cross_d, cross_e 20 at 2 and 4 s; seed 7 the same
# at 2 and 4 s (18, 20, 19, 19); a cross held at 25 deg (unseen cross_c) 20 at 2 s, 12 at 4 s.
YAW_PROBE_KNEE_DWELL_S = 2.0
# the side of the V the cross-tilt turns the peg down creeps where its excess slope over friction
# is below this fraction of the other side's (cross_a 0.17, the library cross about 0.1)
YAW_PROBE_SLOW_RATIO = 0.5
PUSH_OVERTRAVEL_MM = 1.0         # push target below the expected stable point (force via soft float)
STOP_TOLERANCE_MM = 0.3          # expected stop height tolerance along Z_h

# --- lint (arie lint: TP and KAREL checkers; the TP_* limits above are shared) --------------
LINT_TP_NAME_MAX_CHARS = 36      # longer TP program names are an error (V9 controllers);
                                 # names over PROGRAM_NAME_MAX_CHARS get a warning
LINT_KAREL_NAME_MAX_CHARS = 36   # KAREL identifiers on V9 (KAREL_NAME_MAX_CHARS on V6.40-V8)
# Lateral vertices of a round layer all within this of one radius: use their mean radius (mm).
ROUND_ON_CIRCLE_MM = 1e-4
# --- sim (continued) ---------------------------------------------------------------------
SIM_WRIST_INERTIA_KG_MM2 = 1e4       # rotary inertia of the robot wrist (lets its servo be stiff)
SIM_SOLVER = "pgs"                   # Bullet's iterative solver (its MLCP Dantzig sticks: friction >> mu N)
SIM_GLOBAL_CFM = 1e-6                # regularisation of the MLCP solvers (solver='dantzig'/'lcp_pgs')
SIM_SAGITTA_FRACTION = 0.12          # scene bore polygons: sagitta <= this x radial clearance
                                     # (centred on the circle: radius within +-0.06 c)
# Fewer pieces would be faster (64 instead of the crankshaft bearing's 92: -21 % trial CPU) but
# the trial-settings wedge check fails: 1 deg rigid wedge (9.75 in 9.80, mu 0.3, 50 iterations)
# stops at 2.881 mm with 92 segments, 2.783 with 80, 2.757 with 72, 2.632 with 64 (theory 2.950,
# tolerance 0.1; issue 12, measured).
SIM_SEGMENTS_MAX = 256               # (resolution costs time: every piece is a contact candidate)
SIM_TRIAL_PENETRATION_FRACTION = 1.0  # a trial sinking deeper than the radial clearance x this is invalid
SIM_ENTERED_DEPTH_MM = 0.05         # O_p this far below the mouth: the peg has entered the hole
SIM_ROBOT_MASS_KG = 2.0             # effective mass of the robot moving the wrist (x, y, z), kg
SIM_FLOAT_DAMPING_N_S_MM = 0.1      # viscous damping of the floating axes, N per mm/s
