# Regression tests: every driver's CI variant run with --check (exit 0 only when its accuracy
# criteria hold against exact solutions). Labelled "regression". Each bound sits about 1.3x above
# the value measured on 17 Dec 2026 (given next to it, or in the case's ci.toml), a margin for
# compiler and library differences: where a test sits closer than that, the bound was kept and
# the comment says so. The order checks are lower bounds from the issues' targets.
function(mlsale_driver_test name driver case)
  add_test(NAME ${name} COMMAND ${PROJECT_BINARY_DIR}/bin/${driver}
    --case ${PROJECT_SOURCE_DIR}/cases/${driver}/${case}.toml --check --force
    --out ${CMAKE_CURRENT_BINARY_DIR}/out/${name} ${ARGN})
  set_tests_properties(${name} PROPERTIES LABELS regression ENVIRONMENT "OMP_NUM_THREADS=1")
endfunction()

# The 40-across Poiseuille start-up (cases/poiseuille/default.toml) at several diffusion times,
# each with its own bound: t_bounds is a list of t:bound, the rest are the run's settings.
function(mlsale_poiseuille_times prefix t_bounds)
  foreach(t_bound ${t_bounds})
    string(REPLACE ":" ";" pair ${t_bound})
    list(GET pair 0 t)
    list(GET pair 1 bound)
    mlsale_driver_test(${prefix}${t} poiseuille default --set t_diffusion=${t} ${ARGN}
      --set check.velocity_rel=${bound})
  endforeach()
endfunction()

mlsale_driver_test(driver_mls_convergence mls_convergence ci)
mlsale_driver_test(driver_mls_convergence_periodic mls_convergence ci --set periodic=true)
mlsale_driver_test(driver_sod sod ci)  # measured 5.70e-3; ci.toml: check 7.5e-3
# ALE through a shock, limited (the default closed areas): measured density L1 6.54e-3. Before
# the closure projected each connected component of the pair graph, its CG diverged here.
# Sod extruded in 3D (dim = 3, issue 20): 100 x 6 x 6 particles, periodic in y and z, the 3D box
# walls at the tube's ends. Measured density L1 5.84e-3 (2D strip 6 wide: 5.70e-3), 8.4 CPU s.
mlsale_driver_test(driver_sod_3d sod ci --set dim=3 --set strip_width=6 --set check.density_l1=7.6e-3)
mlsale_driver_test(driver_sod_ale sod ci --set scheme.transport=ale --set check.density_l1=8.5e-3)
# The moving presets on Sod (issue 23; cases/sod/moving.toml, here at 200 particles to stay fast):
# star plateaus within 2 % of the exact state, no particle outside the tube. Measured density L1
# 1.21e-2 (fvpm), 1.17e-2 (sph-ale), 3.68e-3 (gizmo-mfv, limited), 3.33e-3 (mls-sph-ale
# Lagrangian, limited); plateaus within 0.5 %. With the Eq. 81 areas fvpm and sph-ale gave
# 7.4e-2 with the left plateau 60 % high, and gizmo-mfv lost particles through the end walls.
foreach(entry fvpm:1.6e-2 sph-ale:1.5e-2 gizmo-mfv:4.8e-3 mls-sph-ale:4.3e-3)
  string(REPLACE ":" ";" pair ${entry})
  list(GET pair 0 preset)
  list(GET pair 1 bound)
  set(extra)
  if(preset STREQUAL "gizmo-mfv" OR preset STREQUAL "mls-sph-ale")
    set(extra --set scheme.limiter=barth_jespersen)
  endif()
  if(preset STREQUAL "mls-sph-ale")
    list(APPEND extra --set scheme.transport=lagrangian)
  endif()
  mlsale_driver_test(driver_sod_moving_${preset} sod moving --scheme ${preset} ${extra}
    --set resolution=200 --set check.density_l1=${bound})
endforeach()
# gizmo-mfv with its own limiter (GIZMO's pairwise limiter, Hopkins 2015 Eq. B2-B3; issue 23,
# item 3): measured density L1 3.24e-3 at 200 (3.68e-3 with Barth-Jespersen above), plateaus
# within 0.24 %, 7.2 CPU s. Bound 1.3x the measured value.
mlsale_driver_test(driver_sod_moving_gizmo-mfv_own_limiter sod moving --scheme gizmo-mfv
  --set resolution=200 --set check.density_l1=4.2e-3)
# mls-sph-ale Lagrangian with h following the volume (scheme.smoothing_length = volume, an
# option; strip 12 so that the grown support fits the periodic strip): measured 3.22e-3 at 200
# (3.33e-3 with fixed h), plateaus within 0.16 %; at 400 1.64e-3 against 7.0e-2 with fixed h
# (40 CPU s, too slow for CI). Bound 1.3x the measured value.
mlsale_driver_test(driver_sod_moving_mls-sph-ale_volume_h sod moving --scheme mls-sph-ale
  --set scheme.limiter=barth_jespersen --set scheme.transport=lagrangian
  --set scheme.smoothing_length=volume --set strip_width=12 --set resolution=200
  --set check.density_l1=4.2e-3)
mlsale_driver_test(driver_isentropic_vortex isentropic_vortex ci)  # measured 1.68e-2; check 2e-2
# measured 1.92e-2 against the ci.toml's 2e-2 (1.04x): already tight, kept
mlsale_driver_test(driver_isentropic_vortex_jittered isentropic_vortex ci --set jitter=0.25)
# Second order on a jittered cloud with the consistent areas (the default on fixed clouds):
# measured 2.13-2.25 in every measure over 40 -> 80; the plain Eq. 81 areas give 1.75-1.84.
# Density L2 measured 7.56e-3 at 40 and 1.67e-3 at 80 (bound at every rung).
mlsale_driver_test(driver_isentropic_vortex_jittered_order isentropic_vortex ci --set jitter=0.25
  --ladder 40,80 --set check.min_order=2.0 --set check.density_l2=1e-2)
# Moving clouds, two periods at 20^2 with the default scheme (closed areas, volume relaxation
# 0.05): measured density L2 4.49e-2 (Lagrangian) and 4.12e-2 (ALE), mass, momentum and energy
# to 1e-14. Without the relaxation and with Eq. 81 areas the Lagrangian run failed at t = 8.6.
mlsale_driver_test(driver_isentropic_vortex_lagrangian isentropic_vortex ci --set resolution=20
  --set t_end=20 --set scheme.transport=lagrangian --set check.density_l2=6e-2)
mlsale_driver_test(driver_isentropic_vortex_ale isentropic_vortex ci --set resolution=20
  --set t_end=20 --set scheme.transport=ale --set check.density_l2=6e-2)
# measured 1.68e-2 against the ci.toml's 2e-2 (1.19x), as the adaptive run
mlsale_driver_test(driver_isentropic_vortex_fixed_step isentropic_vortex ci
  --set integrator.table=ARKODE_DORMAND_PRINCE_7_4_5 --set integrator.fixed_dt=0.05)
mlsale_driver_test(driver_isentropic_vortex_quadratic isentropic_vortex ci  # measured 3.41e-3
  --set scheme.degree=2 --set scheme.reconstruction=quadratic --set check.density_l2=4.5e-3)
mlsale_driver_test(driver_shear_wave shear_wave ci)  # measured 9.23e-3; ci.toml: check 1.2e-2
mlsale_driver_test(driver_taylor_green taylor_green ci)  # measured 1.07e-3; ci.toml: check 1.4e-3
# 3D (issue 20): the Beltrami (ABC) flow, measured 9.78e-3 at 8^3; ci.toml: check 1.27e-2. Jittered
# (0.25, MLS degree 2 chosen from the cloud): measured 2.07e-2.
mlsale_driver_test(driver_beltrami beltrami ci)
mlsale_driver_test(driver_beltrami_jittered beltrami ci --set jitter=0.25
  --set check.velocity_rel=2.7e-2)
# The isentropic vortex extruded along z (ci_3d.toml): measured density L2 1.65e-2, check 2.1e-2
mlsale_driver_test(driver_isentropic_vortex_3d isentropic_vortex ci_3d)
mlsale_driver_test(driver_couette couette ci)  # measured 7.30e-3; ci.toml: check 9.5e-3
# Wall rows first-moment exact and closed in the diffusive sum: measured 3.82e-3 (the default
# areas 7.30e-3, which fail this bound).
mlsale_driver_test(driver_couette_viscous_area_closed couette ci
  --set scheme.viscous_area=consistent_walls_closed --set check.velocity_rel=5e-3)
mlsale_driver_test(driver_poiseuille poiseuille ci)  # measured 1.86e-2; ci.toml: check 2.4e-2
# The wall rows made consistent too: measured 9.6e-4 (the default consistent areas: 1.86e-2)
mlsale_driver_test(driver_poiseuille_consistent_walls poiseuille ci
  --set scheme.area=consistent_walls --set check.velocity_rel=1.25e-3)
# Consistent wall rows in the diffusive pair sum only (the advective areas stay the default):
# measured 9.5e-4, as with consistent_walls everywhere.
mlsale_driver_test(driver_poiseuille_viscous_area poiseuille ci
  --set scheme.viscous_area=consistent_walls --set check.velocity_rel=1.25e-3)
# The issue's channel target (1e-3), 40 across, with viscous_area = consistent_walls and degree-2
# viscous gradients: measured 5.82e-4, 1.30e-4, 1.53e-4 at t = 0.1, 0.5, 2 H^2/nu, so each time
# gets its own bound. The default scheme gives 3.45e-3 to 3.52e-3 (docs/viscous.md).
mlsale_poiseuille_times(driver_poiseuille_target_t "0.1:7.5e-4;0.5:1.7e-4;2:2e-4"
  --set scheme.viscous_area=consistent_walls --set scheme.viscous_degree=2)
# viscous_area = consistent_closed (both moments on every row, degree-2 viscous gradients on the
# wall rows; docs/viscous.md, issue 25), 40 across: measured 1.20e-3, 2.01e-4, 1.55e-4 at
# t = 0.1, 0.5, 2 H^2/nu (the defaults 3.45e-3 to 3.52e-3). t = 0.1 misses the issue's 1e-3
# target: these bounds guard the measured values, not the target.
mlsale_poiseuille_times(driver_poiseuille_consistent_closed_t "0.1:1.6e-3;0.5:2.6e-4;2:2e-4"
  --set scheme.viscous_area=consistent_closed)
# viscous_area = consistent_walls_conservative (issue 25 items 2-3: the wall band's first moments
# exact and every row closed, with the viscous wall flux's spreading weights as unknowns beside
# the areas; degree-2 viscous gradients on the wall rows; docs/viscous.md), 40 across: measured
# 6.13e-4, 1.26e-4, 1.55e-4 at t = 0.1, 0.5, 2 H^2/nu (the defaults 3.42e-3 to 3.48e-3), so the
# issue's 1e-3 target is met at every time; bounds 1.3x the measured values.
mlsale_poiseuille_times(driver_poiseuille_walls_conservative_t "0.1:8e-4;0.5:1.65e-4;2:2e-4"
  --set scheme.viscous_area=consistent_walls_conservative)
# CI variants with it: measured 9.49e-4 (Poiseuille, 16 across; the defaults 1.848e-2) and
# 1.736e-3 (Couette, against the series; the defaults 7.21e-3).
mlsale_driver_test(driver_poiseuille_walls_conservative poiseuille ci
  --set scheme.viscous_area=consistent_walls_conservative --set check.velocity_rel=1.25e-3)
mlsale_driver_test(driver_couette_walls_conservative couette ci
  --set scheme.viscous_area=consistent_walls_conservative --set check.velocity_rel=2.3e-3)
# The square duct (poiseuille dim = 3, issue 20), 10 across, t = 0.1 H^2/nu, consistent_walls:
# measured 3.17e-2 (cases/poiseuille/duct_ci.toml: bound 4.1e-2).
mlsale_driver_test(driver_poiseuille_duct poiseuille duct_ci)
# CI variants: measured 6.44e-3 (Poiseuille; the defaults 1.86e-2) and 2.06e-3 (Couette; 7.30e-3).
mlsale_driver_test(driver_poiseuille_consistent_closed poiseuille ci
  --set scheme.viscous_area=consistent_closed --set check.velocity_rel=8.4e-3)
mlsale_driver_test(driver_couette_consistent_closed couette ci
  --set scheme.viscous_area=consistent_closed --set check.velocity_rel=2.7e-3)
# Jittered cloud, default settings: the cloud is measured irregular (0.046 > 0.018), so MLS degree 2
# (scheme.irregular_degree, docs/viscous.md). Measured 3.64e-3; MLS degree 1 gives 7.26e-3 with the
# consistent areas and 1.45e-2 with the plain Eq. 81 areas.
mlsale_driver_test(driver_taylor_green_jittered taylor_green ci --set jitter=0.25
  --set check.velocity_rel=4.5e-3)
mlsale_driver_test(driver_taylor_green_jittered_degree1 taylor_green ci --set jitter=0.25
  --set scheme.degree=1 --set check.velocity_rel=1e-2)
# Viscous flow on a moving (ALE) cloud, explicit: measured 6.99e-3 (Eulerian 1.07e-3,
# docs/viscous.md)
mlsale_driver_test(driver_taylor_green_ale taylor_green ci --set scheme.transport=ale
  --set check.velocity_rel=1e-2)
# The same with IMEX on the moving cloud (GMRES, J v in the conserved unknowns): measured
# 6.987e-3 against the explicit run's 6.990e-3.
mlsale_driver_test(driver_taylor_green_ale_imex taylor_green ci --set scheme.transport=ale
  --set integrator.method=imex --set check.velocity_rel=1e-2)
# The acoustic IMEX split (integrator.split = acoustic, docs/all-speed.md) at Mach 0.01, steps
# ~ h/|u|: measured 6.07e-4 (at Mach 0.1 1.29e-3; the default explicit run at Mach 0.1 1.07e-3).
mlsale_driver_test(driver_taylor_green_acoustic taylor_green ci --set integrator.method=imex
  --set integrator.split=acoustic --set mach=0.01 --set check.velocity_rel=8e-4)
# measured 1.643e-2 at 16^2 (consistent_conservative; the consistent areas 1.659e-2); ci.toml:
# check 2.5e-2
mlsale_driver_test(driver_cavity cavity ci)
# The cavity is stable with consistent wall rows in the diffusive sum only (measured 2.03e-2;
# scheme.area = consistent_walls fails at t = 1.38 with a negative density at a lid corner).
mlsale_driver_test(driver_cavity_viscous_area cavity ci --set scheme.viscous_area=consistent_walls)
# measured 3.70e-2 against the ci.toml's 4e-2 (1.08x; 3.48e-2 with the Eq. 81 areas): kept
mlsale_driver_test(driver_ns_manufactured ns_manufactured ci --set scheme.degree=1)
# With default settings the jittered cloud gets MLS degree 2 (scheme.irregular_degree), which is
# second order from 32^2 on (driver_ns_manufactured_order_jittered) but has the larger error at
# this coarse 16^2: measured 4.49e-2 (degree 1: 3.70e-2; docs/viscous.md).
mlsale_driver_test(driver_ns_manufactured_default ns_manufactured ci --set check.velocity_rel=5e-2)
# The cylinder's CI variant run to steady state (tests/cli/cylinder.sh checks the format of the
# t = 2 run): Re 20, 10 across, 20 D far field, steady tolerance 1e-3. Measured cd 2.0259 at
# t = 26.05 (1.3007 pressure + 0.7252 viscous) with the consistent_conservative areas (issue 25;
# the consistent areas gave 2.0450 at t = 26.1, 1.3018 + 0.7432, 3578 steps, 19 CPU s) against
# the reference 2.05 (docs/cases/cylinder.md). The 0.005 is partly a cancellation: resolution 20 on the same far
# field gives 2.075, so the bound is 1.2x that spread of the measured cd, 0.03, not 1.3x the
# 0.005. The code before the low-Mach wall correction gave cd 0.077 higher at resolution 20.
mlsale_driver_test(driver_cylinder_steady cylinder ci --set t_end=60 --set steady.tolerance=1e-3
  --set check.cd_expected=2.05 --set check.cd_tolerance=0.03 --set integrator.method=explicit)
# Steady solves (integrator.method = steady, docs/steady.md), from the impulsive start with the
# default CFL law. Cavity 16^2 with the closed areas: measured ghia_max_deviation 1.66e-2
# (ci.toml bound 2.5e-2), converged to 1e-8 in 16 iterations, 0.21 CPU s. Cylinder resolution 10,
# Re 20: cd 2.0224 in 17 iterations with the consistent_conservative areas (the consistent ones
# 2.0417, 0.49 CPU s), against the same 2.05 +- 0.03 as the march.
mlsale_driver_test(driver_cavity_steady cavity ci --set integrator.method=steady
  --set scheme.area=closed)
# The same with the default areas (consistent_conservative: no mass leaks through the walls, so
# the steady state of the initial mass exists; the consistent areas stall, cli_steady_plateau):
# measured 1.665e-2, converged to 1e-8 in 16 iterations, mass drift 5.6e-16.
mlsale_driver_test(driver_cavity_steady_default cavity ci --set integrator.method=steady)
# With a steady target, auto picks the steady solve for the cylinder (open domain).
mlsale_driver_test(driver_cylinder_steady_solve cylinder ci --set steady.tolerance=1e-4
  --set check.cd_expected=2.05 --set check.cd_tolerance=0.03)
# Observed order on a lattice over 24 -> 32 (measured: density 1.93, velocity 2.74, pressure 1.92
# in L2): every error measure at least 1.8, the issue's target for MLS degree 1. Velocity error
# measured 9.55e-3 at 24, 4.34e-3 at 32 (bound at every rung).
mlsale_driver_test(driver_ns_manufactured_order ns_manufactured ci --set jitter=0
  --ladder 24,32 --set check.min_order=1.8 --set check.velocity_rel=1.25e-2)
# Jittered cloud (0.25), default settings (MLS degree 2 chosen from the cloud), consistent areas, 32 -> 48: measured 2.47-2.98 in every
# measure; the plain Eq. 81 areas give 1.69-2.21. Velocity error 7.03e-3 at 32, 2.10e-3 at 48.
mlsale_driver_test(driver_ns_manufactured_order_jittered ns_manufactured ci --set jitter=0.25
  --ladder 32,48 --set check.min_order=2.2 --set check.velocity_rel=9e-3)
# 3D (dim = 3, the unit cube, issue 20), the jittered cloud of ci.toml (MLS degree 2 chosen
# from the cloud), 8^3 -> 12^3: measured orders 2.05-2.22 in every measure, relative velocity
# error 0.220 at 8, 8.98e-2 at 12 (bound at every rung 1.3x the coarser; ~10 CPU s).
mlsale_driver_test(driver_ns_manufactured_3d ns_manufactured ci --set dim=3 --ladder 8,12
  --set check.min_order=1.8 --set check.velocity_rel=0.29)
# The same cloud with MLS degree 1 everywhere except the gradients inside the viscous flux
# (scheme.viscous_degree = 2), 32 -> 48: measured 2.03-2.79 in every measure (the issue's 1.8 for
# degree 1); with degree-1 viscous gradients the velocity stalls (2.07e-3 at 48^2, 2.08e-3 at 64^2).
# Velocity error 6.07e-3 at 32, 1.96e-3 at 48.
mlsale_driver_test(driver_ns_manufactured_order_jittered_viscous_degree2 ns_manufactured ci
  --set jitter=0.25 --set scheme.degree=1 --set scheme.viscous_degree=2 --ladder 32,48 --set check.min_order=1.8
  --set check.velocity_rel=8e-3)
