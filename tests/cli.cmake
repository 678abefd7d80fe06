# Command-line tests of the drivers (labels regression and cli): exit codes and messages for bad
# input, refusal to clobber, SIGINT/SIGTERM checkpoints, and restarts (docs/exit-codes.md).
add_executable(snapshot_tool ${CMAKE_CURRENT_SOURCE_DIR}/cli/snapshot_tool.cpp)
target_link_libraries(snapshot_tool PRIVATE mlsale)

set(MLSALE_CLI ${CMAKE_CURRENT_SOURCE_DIR}/cli)
set(MLSALE_CLI_OUT ${CMAKE_CURRENT_BINARY_DIR}/cli)
set(MLSALE_SOD ${PROJECT_BINARY_DIR}/bin/sod)
set(MLSALE_SOD_CI ${PROJECT_SOURCE_DIR}/cases/sod/ci.toml)
file(MAKE_DIRECTORY ${MLSALE_CLI_OUT})

# mlsale_cli_test(name RC REGEX NOT_REGEX command...): exit status RC, output matching REGEX and
# not NOT_REGEX ("" for none).
function(mlsale_cli_test name rc regex not_regex)
  add_test(NAME ${name} COMMAND bash ${MLSALE_CLI}/expect.sh ${rc} ${regex} ${not_regex} -- ${ARGN})
  set_tests_properties(${name} PROPERTIES LABELS "regression;cli" ENVIRONMENT "OMP_NUM_THREADS=1")
endfunction()

mlsale_cli_test(cli_unknown_key 2 "unknown (key|parameter).*'?foo" "particles"
  ${MLSALE_SOD} --case ${MLSALE_SOD_CI} --set foo=1)
mlsale_cli_test(cli_unknown_option 2 "unknown option '--bogus'" "particles"
  ${MLSALE_SOD} --case ${MLSALE_SOD_CI} --bogus)
mlsale_cli_test(cli_out_of_range 2 "resolution.*1" "particles"
  ${MLSALE_SOD} --case ${MLSALE_SOD_CI} --set resolution=1)
mlsale_cli_test(cli_missing_case 3 "case file '.*no_such.toml' does not exist" ""
  ${MLSALE_SOD} --case ${MLSALE_CLI_OUT}/no_such.toml)
mlsale_cli_test(cli_unwritable_out 3 "cannot create output directory" "particles"
  ${MLSALE_SOD} --case ${MLSALE_SOD_CI} --out ${MLSALE_SOD_CI}/sub)
# An existing result file is refused before any work starts (no "particles" line).
file(MAKE_DIRECTORY ${MLSALE_CLI_OUT}/existing)
file(TOUCH ${MLSALE_CLI_OUT}/existing/sod.h5)
mlsale_cli_test(cli_no_clobber 3 "sod.h5 exists. pass --force" "particles"
  ${MLSALE_SOD} --case ${MLSALE_SOD_CI} --out ${MLSALE_CLI_OUT}/existing)
mlsale_cli_test(cli_restart_missing 3 "restart file '.*missing.h5' does not exist" ""
  ${MLSALE_SOD} --restart ${MLSALE_CLI_OUT}/missing.h5)
mlsale_cli_test(cli_restart_not_hdf5 3 "ci.toml" "particles"
  ${MLSALE_SOD} --restart ${MLSALE_SOD_CI})
mlsale_cli_test(cli_restart_with_case 2 "--restart takes the parameters" ""
  ${MLSALE_SOD} --restart x.h5 --case ${MLSALE_SOD_CI})

add_test(NAME cli_restart COMMAND bash ${MLSALE_CLI}/restart.sh ${PROJECT_BINARY_DIR}
  ${PROJECT_SOURCE_DIR} ${MLSALE_CLI_OUT}/restart)
add_test(NAME cli_sigterm COMMAND bash ${MLSALE_CLI}/signal.sh ${PROJECT_BINARY_DIR}
  ${PROJECT_SOURCE_DIR} ${MLSALE_CLI_OUT}/sigterm TERM)
add_test(NAME cli_sigint COMMAND bash ${MLSALE_CLI}/signal.sh ${PROJECT_BINARY_DIR}
  ${PROJECT_SOURCE_DIR} ${MLSALE_CLI_OUT}/sigint INT)
set_tests_properties(cli_restart cli_sigterm cli_sigint PROPERTIES LABELS "regression;cli"
  ENVIRONMENT "OMP_NUM_THREADS=1" TIMEOUT 300)

add_test(NAME cli_numerical_failure COMMAND bash ${MLSALE_CLI}/failure.sh ${PROJECT_BINARY_DIR}
  ${PROJECT_SOURCE_DIR} ${MLSALE_CLI_OUT}/failure)
add_test(NAME cli_sigkill COMMAND bash ${MLSALE_CLI}/kill.sh ${PROJECT_BINARY_DIR}
  ${PROJECT_SOURCE_DIR} ${MLSALE_CLI_OUT}/sigkill)
add_test(NAME cli_geometry_failure COMMAND bash ${MLSALE_CLI}/geometry_failure.sh
  ${PROJECT_BINARY_DIR} ${MLSALE_CLI_OUT}/geometry_failure)
set_tests_properties(cli_numerical_failure cli_sigkill cli_geometry_failure PROPERTIES LABELS "regression;cli"
  ENVIRONMENT "OMP_NUM_THREADS=1" TIMEOUT 300)

# integrator.method = auto: IMEX for a long stiff run, explicit when the run is too short in
# explicit steps to amortise the factorisations, even though the viscous limit is far below the
# advective one (flow_case.cpp, docs/viscous.md).
mlsale_cli_test(cli_auto_imex_long_stiff 0 "method: imex \\(auto\\)" ""
  ${PROJECT_BINARY_DIR}/bin/couette --set resolution=8 --set re=0.0125
  --set t_diffusion=2)
mlsale_cli_test(cli_auto_explicit_short 0 "method: explicit \\(auto\\)" ""
  ${PROJECT_BINARY_DIR}/bin/couette --set resolution=8 --set re=0.0125
  --set t_diffusion=0.05)
# With GMRES and the diffusion preconditioner (periodic clouds) a few dozen explicit steps
# already pay: Taylor-Green, Re 1, 24^2, one e-fold (~81 explicit steps) runs IMEX, a tenth of it
# (~8) explicit.
mlsale_cli_test(cli_auto_imex_gmres 0 "method: imex \\(auto\\).*with gmres" ""
  ${PROJECT_BINARY_DIR}/bin/taylor_green --set resolution=24 --set re=1 --set t_end=0.0127)
mlsale_cli_test(cli_auto_explicit_gmres_short 0 "method: explicit \\(auto\\).*with gmres" ""
  ${PROJECT_BINARY_DIR}/bin/taylor_green --set resolution=24 --set re=1 --set t_end=0.00127)

# The cavity warns where the wall low-Mach correction is known to break the flow (Re / resolution
# above 10 with scheme.low_mach = thornber; docs/riemann.md), and its Re 1000 case file does not
# need the warning.
mlsale_cli_test(cli_cavity_low_mach_warning 0 "warning: Re / resolution = 62.5.*thornber_pairs" ""
  ${PROJECT_BINARY_DIR}/bin/cavity --set re=1000 --set resolution=16 --set t_end=0.02)
mlsale_cli_test(cli_cavity_re1000_case 0 "low_mach = \"thornber_pairs\"" "warning"
  ${PROJECT_BINARY_DIR}/bin/cavity --case ${PROJECT_SOURCE_DIR}/cases/cavity/re1000.toml
  --set resolution=16 --set t_end=0.02)

# Viscous flow with MLS degree 1 on a jittered cloud warns (its error floor, docs/viscous.md);
# degree 2, or degree-2 viscous gradients alone, do not. By default the jittered cloud is
# measured irregular and gets degree 2 (scheme.irregular_degree), a lattice keeps degree 1.
mlsale_cli_test(cli_viscous_degree1_jitter_warning 0 "warning: MLS degree 1 viscous.*viscous_degree=2" ""
  ${PROJECT_BINARY_DIR}/bin/taylor_green --set resolution=12 --set jitter=0.25 --set t_end=0.001
  --set scheme.degree=1)
mlsale_cli_test(cli_irregular_cloud_degree2 0 "cloud irregularity 0.0[0-9]+ over 144 interior particles > 0.018: MLS degree 2" "warning"
  ${PROJECT_BINARY_DIR}/bin/taylor_green --set resolution=12 --set jitter=0.25 --set t_end=0.001)
mlsale_cli_test(cli_irregular_cloud_h 0 "^h_over_dx = 1.60*1?$" ""
  ${PROJECT_BINARY_DIR}/bin/taylor_green --set resolution=12 --set jitter=0.25 --set t_end=0.001)
mlsale_cli_test(cli_regular_cloud_degree1 0 "<= 0.018: MLS degree 1 " "warning"
  ${PROJECT_BINARY_DIR}/bin/taylor_green --set resolution=12 --set t_end=0.001)
# The degree is chosen once from the initial cloud: a moving cloud cannot ask for it.
mlsale_cli_test(cli_irregular_degree_moving 2 "scheme.irregular_degree = 2 needs .*fixed cloud" "particles"
  ${PROJECT_BINARY_DIR}/bin/taylor_green --set resolution=12 --set scheme.transport=lagrangian
  --set scheme.irregular_degree=2)
# Inviscid flow is second order on jittered clouds at degree 1: nothing is measured or raised.
mlsale_cli_test(cli_irregular_cloud_inviscid 0 "^degree = 1$" "cloud irregularity"
  ${PROJECT_BINARY_DIR}/bin/isentropic_vortex --set resolution=12 --set jitter=0.25 --set t_end=0.001)
mlsale_cli_test(cli_viscous_degree2_jitter_quiet 0 "velocity" "warning"
  ${PROJECT_BINARY_DIR}/bin/taylor_green --set resolution=12 --set jitter=0.25 --set t_end=0.001
  --set scheme.degree=2)
mlsale_cli_test(cli_viscous_gradient_degree2_jitter_quiet 0 "^viscous_degree = 2$" "warning"
  ${PROJECT_BINARY_DIR}/bin/taylor_green --set resolution=12 --set jitter=0.25 --set t_end=0.001
  --set scheme.degree=1 --set scheme.viscous_degree=2)
# Bad input: degree-2 viscous gradients need an MLS gradient strategy.
mlsale_cli_test(cli_viscous_degree_kernel 2 "scheme.viscous_degree = 2 needs scheme.gradient = mls" ""
  ${PROJECT_BINARY_DIR}/bin/taylor_green --set resolution=12 --set t_end=0.001
  --scheme sph-ale --set scheme.viscous_degree=2)
# Bad input: consistent_walls_conservative changes the viscous wall flux's spreading weights, so
# it is a scheme.viscous_area only (exit 2, naming the key), and it needs a fixed cloud.
mlsale_cli_test(cli_walls_conservative_area 2
  "scheme.area = consistent_walls_conservative is for scheme.viscous_area only" ""
  ${PROJECT_BINARY_DIR}/bin/couette --set resolution=8 --set t_diffusion=0.001
  --set scheme.area=consistent_walls_conservative)
mlsale_cli_test(cli_walls_conservative_moving 2
  "consistent_walls_conservative needs a fixed cloud" ""
  ${PROJECT_BINARY_DIR}/bin/couette --set resolution=8 --set t_diffusion=0.001
  --set scheme.transport=ale --set scheme.viscous_area=consistent_walls_conservative)
# Viscous flow on a moving cloud: IMEX runs with GMRES (auto's linear solver there); a direct
# solve, which needs the assembled Jacobian, is refused with the reason (exit 2).
mlsale_cli_test(cli_viscous_moving_imex 0 "linear_solver=gmres" "warning"
  ${PROJECT_BINARY_DIR}/bin/taylor_green --set resolution=12 --set scheme.transport=ale
  --set integrator.method=imex --set t_end=0.001)
mlsale_cli_test(cli_viscous_moving_direct 2 "needs the assembled Jacobian.*moving cloud" "run:"
  ${PROJECT_BINARY_DIR}/bin/taylor_green --set resolution=12 --set scheme.transport=ale
  --set integrator.method=imex --set integrator.linear_solver=direct --set t_end=0.001)

# Cylinder machinery (coarse, short): forces, zero lift, wake measures, series in the output.
add_test(NAME cli_cylinder COMMAND bash ${MLSALE_CLI}/cylinder.sh ${PROJECT_BINARY_DIR}
  ${PROJECT_SOURCE_DIR} ${MLSALE_CLI_OUT}/cylinder)
set_tests_properties(cli_cylinder PROPERTIES LABELS "regression;cli"
  ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=PASSIVE")

# The steady solve equals the time-marched steady state of the same small cavity and cylinder
# (docs/steady.md).
foreach(case cavity cylinder)
  add_test(NAME steady_sameness_${case} COMMAND bash ${MLSALE_CLI}/steady_sameness.sh
    ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${MLSALE_CLI_OUT}/steady_sameness_${case} ${case})
  set_tests_properties(steady_sameness_${case} PROPERTIES LABELS "regression;cli"
    ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=PASSIVE")
endforeach()
# A steady solve that cannot converge says why: the consistent areas (the default before
# consistent_conservative, issue 25) leak mass through the cavity's walls (no steady state at
# fixed mass), and the hint names the fix.
mlsale_cli_test(cli_steady_plateau 7 "hint: the mass residual is a net leak.*in this closed domain the g_minus_fi flux" ""
  ${PROJECT_BINARY_DIR}/bin/cavity --case ${PROJECT_SOURCE_DIR}/cases/cavity/ci.toml --check
  --set integrator.method=steady --set scheme.area=consistent)
# The default areas conserve mass in the closed cavity (consistent_conservative, docs/schemes.md):
# the CI march's mass drift is round-off, measured 6.2e-15 at t = 12.07 (the consistent areas:
# 6.85e-4); the pattern accepts below 1e-13.
mlsale_cli_test(cli_cavity_mass_conserved 0
  "conservation drift \\(mass, momentum\\.\\.\\., energy\\): [0-9.]+e-1[4-9] " ""
  ${PROJECT_BINARY_DIR}/bin/cavity --case ${PROJECT_SOURCE_DIR}/cases/cavity/ci.toml --check)
# With a steady target on an open domain, integrator.method = auto picks the steady solve.
mlsale_cli_test(cli_auto_steady 0 "method: steady \\(auto\\)" "method: explicit"
  ${PROJECT_BINARY_DIR}/bin/cylinder --case ${PROJECT_SOURCE_DIR}/cases/cylinder/ci.toml --check
  --set steady.tolerance=1e-4 --set resolution=8)
# Grid sequencing (initial_from) with the steady solve.
add_test(NAME steady_sequencing_cavity COMMAND bash ${MLSALE_CLI}/steady_sequencing.sh
  ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${MLSALE_CLI_OUT}/steady_sequencing)
set_tests_properties(steady_sequencing_cavity PROPERTIES LABELS "regression;cli"
  ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=PASSIVE")

# --plot (issue 22, item 3): the pictures of a finished run, drawn by tools/mlsale_tools from its
# file. The steady cavity has series (its residual history), so it gets both pictures.
mlsale_cli_test(cli_plot 0 "wrote .*/plot/cavity_series.png" ": error:"
  ${PROJECT_BINARY_DIR}/bin/cavity --case ${PROJECT_SOURCE_DIR}/cases/cavity/ci.toml
  --set integrator.method=steady --set scheme.area=closed --out ${MLSALE_CLI_OUT}/plot --force
  --plot)
mlsale_cli_test(cli_plot_field 0 "wrote .*/plot_field/sod_field.png" ": error:"
  ${MLSALE_SOD} --case ${MLSALE_SOD_CI} --out ${MLSALE_CLI_OUT}/plot_field --force
  --plot-field pressure)
mlsale_cli_test(cli_plot_needs_out 2 "--plot draws from the run's file: give --out" "particles"
  ${MLSALE_SOD} --case ${MLSALE_SOD_CI} --plot)
mlsale_cli_test(cli_plot_bad_field 3 "unknown field 'bogus'.*|--plot: .* exited with 2" ""
  ${MLSALE_SOD} --case ${MLSALE_SOD_CI} --out ${MLSALE_CLI_OUT}/plot_bad --force
  --plot-field bogus)

# The general flow driver (issue 22, item 2, first part; docs/flow.md): the cavity as a case
# file reproduces the cavity driver bit for bit, and bad case input exits 2 naming the key.
add_test(NAME flow_cavity_sameness COMMAND bash ${MLSALE_CLI}/flow_sameness.sh
  ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${MLSALE_CLI_OUT}/flow_sameness)
set_tests_properties(flow_cavity_sameness PROPERTIES LABELS "regression;cli"
  ENVIRONMENT "OMP_NUM_THREADS=1")
# The cylinder as a rings case (domain.shape = rings, the cylinder driver's body-fitted cloud
# from particles/ring_cloud.hpp): its CI run equals the cylinder driver's bit for bit and in
# cd, cl to 1e-10 relative; the rings' unsupported combinations exit 2 naming the key.
add_test(NAME flow_cylinder_sameness COMMAND bash ${MLSALE_CLI}/flow_cylinder_sameness.sh
  ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${MLSALE_CLI_OUT}/flow_cylinder_sameness)
set_tests_properties(flow_cylinder_sameness PROPERTIES LABELS "regression;cli"
  ENVIRONMENT "OMP_NUM_THREADS=1")
mlsale_cli_test(cli_flow_unknown_name 2 "initial.u = \"sin\\(z\\)\": Unexpected token \"z\"" "particles"
  ${PROJECT_BINARY_DIR}/bin/flow --set "initial.u=sin(z)")
mlsale_cli_test(cli_flow_bad_syntax 2 "boundary.top.u = \"x \\+\": Unexpected end of expression" "particles"
  ${PROJECT_BINARY_DIR}/bin/flow --set "boundary.top.u=x +")
mlsale_cli_test(cli_flow_negative_density 2 "initial.density and initial.pressure must be positive. at \\(" ""
  ${PROJECT_BINARY_DIR}/bin/flow --set resolution=8 --set "initial.density=1 - 2*x")
mlsale_cli_test(cli_flow_bad_side 2 "boundary.top.type.*not one of the allowed choices" "particles"
  ${PROJECT_BINARY_DIR}/bin/flow --set boundary.top.type=wall)
mlsale_cli_test(cli_flow_empty_box 2 "domain: x_max must exceed x_min" "particles"
  ${PROJECT_BINARY_DIR}/bin/flow --set domain.x_max=0)
mlsale_cli_test(cli_flow_shear_layer 0 "relative|wrote .*flow.h5" "error"
  ${PROJECT_BINARY_DIR}/bin/flow --case ${PROJECT_SOURCE_DIR}/cases/flow/shear_layer.toml
  --set resolution=16 --set t_end=0.02 --out ${MLSALE_CLI_OUT}/flow_shear --force --check)
# An inflow/outflow channel solved for its steady state against the parabola (exact.u): measured
# 1.16e-2 at 16 across (bound 2e-2 in the case file), in 24 iterations.
mlsale_cli_test(cli_flow_channel 0 "check: 0.01[0-9]* <= 0.02" ": error:"
  ${PROJECT_BINARY_DIR}/bin/flow --case ${PROJECT_SOURCE_DIR}/cases/flow/channel.toml
  --set integrator.method=steady --check)

# Bodies: twelve malformed ones exit 2 naming the piece, before any work; the square body's
# steady flow is symmetric (to 1e-6; measured 1e-10) and recirculates behind it.
add_test(NAME flow_geometry_errors COMMAND bash ${MLSALE_CLI}/flow_geometry.sh
  ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
add_test(NAME flow_square_body COMMAND bash ${MLSALE_CLI}/flow_body.sh
  ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${MLSALE_CLI_OUT}/flow_body)
set_tests_properties(flow_geometry_errors flow_square_body PROPERTIES LABELS "regression;cli"
  ENVIRONMENT "OMP_NUM_THREADS=1")
# Conditions by pieces along a side: the channel with its sides split into pieces of the same type
# gives the unsplit state bit for bit; malformed pieces exit 2 naming the side.
add_test(NAME flow_pieces COMMAND bash ${MLSALE_CLI}/flow_pieces.sh
  ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${MLSALE_CLI_OUT}/flow_pieces)
# The backward-facing step (Re 100, expansion ratio 2) at 8 particles per step height: one
# recirculation bubble behind the step, its reattachment from the lower wall's shear (measured
# x / S = 2.865, Erturk 2008: 2.922). The wall shear is taken on a no-slip side at rest only.
add_test(NAME flow_backward_step COMMAND bash ${MLSALE_CLI}/flow_backward_step.sh
  ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${MLSALE_CLI_OUT}/flow_backward_step)
# Several bodies and bodies from files: one body given as body2 or as a file is the polygon's run
# bit for bit; two mirrored bodies have equal drags and opposite lifts; malformed ones exit 2
# (3 for a missing file). The example of two bodies, one from a file, at 5 across D.
add_test(NAME flow_bodies COMMAND bash ${MLSALE_CLI}/flow_bodies.sh
  ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${MLSALE_CLI_OUT}/flow_bodies)
set_tests_properties(flow_pieces flow_backward_step flow_bodies PROPERTIES LABELS "regression;cli"
  ENVIRONMENT "OMP_NUM_THREADS=1")
mlsale_cli_test(cli_flow_two_bodies 0 "body wedge: cd [0-9.]+ .*" ": error:"
  ${PROJECT_BINARY_DIR}/bin/flow --case ${PROJECT_SOURCE_DIR}/cases/flow/two_bodies.toml
  --set resolution=5 --check)
mlsale_cli_test(cli_flow_wall_shear_inflow 2 "wall_shear.side = left: the side is not a no-slip wall at rest" "particles"
  ${PROJECT_BINARY_DIR}/bin/flow --case ${PROJECT_SOURCE_DIR}/cases/flow/channel.toml
  --set wall_shear.side=left)
mlsale_cli_test(cli_flow_wall_shear_moving 2 "wall_shear.side = top: the side is not a no-slip wall at rest" "particles"
  ${PROJECT_BINARY_DIR}/bin/flow --case ${PROJECT_SOURCE_DIR}/cases/flow/cavity_ci.toml
  --set wall_shear.side=top)
mlsale_cli_test(cli_flow_probe_outside 2 "probes: the point \\(2.000000, 2.000000\\) is not in the fluid" "particles"
  ${PROJECT_BINARY_DIR}/bin/flow --set "probes.points=2 2")
mlsale_cli_test(cli_flow_probe_line 2 "probes.line: a line is two points" "particles"
  ${PROJECT_BINARY_DIR}/bin/flow --set "probes.line=0 0")
# An irregular cloud in a periodic strip too narrow for the degree-2 support (h/dx 1.6) keeps
# degree 1 and says so, instead of failing at the first neighbour search (found by the preset
# comparison's jittered Couette run, bench/comparison/run.py).
mlsale_cli_test(cli_irregular_degree_strip 0 "MLS degree 1 kept: degree 2" "error:"
  ${PROJECT_BINARY_DIR}/bin/couette --case ${PROJECT_SOURCE_DIR}/cases/couette/ci.toml
  --set jitter=0.25)

# MPI (issue 21; docs/scaling.md): CI cases on 1, 2 and 4 ranks (tests/cli/mpi_sameness.sh)
# against the serial run, final snapshot and step counts. With a fixed step the ranks' runs are
# the serial one bit for bit (each owned particle's right-hand side is the serial one). Adaptive,
# ARKODE's error norms sum over the ranks in another order, so a step moves by an ulp; measured
# 6e-16 relative on Taylor-Green at 2 ranks, checked to 1e-12 with the same steps and RHS counts.
# Couette and Sod have walls: their quadrature points go with the particles of their support.
if(MLSALE_MPI)
  function(mlsale_mpi_test name rtol driver case)
    add_test(NAME ${name} COMMAND bash ${MLSALE_CLI}/mpi_sameness.sh ${PROJECT_BINARY_DIR}
      ${PROJECT_SOURCE_DIR} ${MLSALE_CLI_OUT}/${name} ${MLSALE_MPIEXEC} ${rtol} ${driver}
      --case ${PROJECT_SOURCE_DIR}/cases/${driver}/${case}.toml --set integrator.method=explicit
      ${ARGN})
    set_tests_properties(${name} PROPERTIES LABELS "regression;cli;mpi"
      ENVIRONMENT "OMP_NUM_THREADS=1" PROCESSORS 2)
  endfunction()
  mlsale_mpi_test(mpi_taylor_green 1e-12 taylor_green ci)
  mlsale_mpi_test(mpi_taylor_green_fixed_step 0 taylor_green ci --set integrator.fixed_dt=2e-3)
  mlsale_mpi_test(mpi_couette_fixed_step 0 couette ci --set integrator.fixed_dt=1e-4
    --set t_diffusion=0.02)
  mlsale_mpi_test(mpi_sod_fixed_step 0 sod ci --set integrator.fixed_dt=1e-3)
  mlsale_mpi_test(mpi_sod 1e-12 sod ci)

  # IMEX (ARKStep, GMRES with J v by differences, the diffusion preconditioner as restricted
  # additive Schwarz over the halo) on 2 and 4 ranks against the serial run with the same
  # solver (tests/cli/mpi_imex.sh). The preconditioner differs by rank count (each rank's local
  # factor), so GMRES stops at other iterates: not bitwise. With a fixed step and tight Newton
  # tolerances (rtol/atol set the Newton test's weights) the final states agree to 1e-10
  # (measured 5.5e-12 relative on the conserved variables); adaptive (the cases' own
  # tolerances), the velocity error against the exact solution to 1e-6 relative (measured
  # 1.9e-10). GMRES iterations per Newton iteration may grow by 30 % from 1 to 4 ranks (issue
  # 21's target; measured 0 % at these sizes, 30 % on Taylor-Green 64^2 at Re 1).
  function(mlsale_mpi_imex_test name mode rtol driver case)
    add_test(NAME ${name} COMMAND bash ${MLSALE_CLI}/mpi_imex.sh ${PROJECT_BINARY_DIR}
      ${PROJECT_SOURCE_DIR} ${MLSALE_CLI_OUT}/${name} ${MLSALE_MPIEXEC} ${mode} ${rtol} 1.3
      ${driver} --case ${PROJECT_SOURCE_DIR}/cases/${driver}/${case}.toml
      --set integrator.method=imex --set integrator.linear_solver=gmres ${ARGN})
    set_tests_properties(${name} PROPERTIES LABELS "regression;cli;mpi"
      ENVIRONMENT "OMP_NUM_THREADS=1" PROCESSORS 2)
  endfunction()
  set(MLSALE_MPI_TIGHT --set integrator.rtol=1e-10 --set integrator.atol=1e-12)
  mlsale_mpi_imex_test(mpi_imex_taylor_green_fixed_step fixed 1e-10 taylor_green ci
    --set integrator.fixed_dt=5e-3 ${MLSALE_MPI_TIGHT})
  mlsale_mpi_imex_test(mpi_imex_couette_fixed_step fixed 1e-10 couette ci
    --set integrator.fixed_dt=1e-3 ${MLSALE_MPI_TIGHT})
  mlsale_mpi_imex_test(mpi_imex_taylor_green adaptive 1e-6 taylor_green ci)
  mlsale_mpi_imex_test(mpi_imex_couette adaptive 1e-6 couette ci)
  # The block-Jacobi alternative (MLSALE_MPI_PRECONDITIONER): each rank factors its owned block.
  # Fixed step: 5.5e-12 (conserved) from the serial run; GMRES iterations per Newton +23 % at
  # 4 ranks here (and +250 % on Taylor-Green 64^2 at Re 1, hence not the default).
  mlsale_mpi_imex_test(mpi_imex_couette_block_jacobi fixed 1e-10 couette ci
    --set integrator.fixed_dt=1e-3 ${MLSALE_MPI_TIGHT})
  set_tests_properties(mpi_imex_couette_block_jacobi PROPERTIES
    ENVIRONMENT "OMP_NUM_THREADS=1;MLSALE_MPI_PRECONDITIONER=block_jacobi")

  # Restarts across rank counts: written on 4 ranks, read on 2 and 1 (tests/cli/mpi_restart.sh).
  add_test(NAME mpi_restart COMMAND bash ${MLSALE_CLI}/mpi_restart.sh ${PROJECT_BINARY_DIR}
    ${PROJECT_SOURCE_DIR} ${MLSALE_CLI_OUT}/mpi_restart ${MLSALE_MPIEXEC})
  set_tests_properties(mpi_restart PROPERTIES LABELS "regression;cli;mpi"
    ENVIRONMENT "OMP_NUM_THREADS=1" PROCESSORS 2)
endif()
# What MPI runs refuse in this version: a configuration error (exit 2) on every rank, before any
# step, and mpirun passes the exit status on.
if(MLSALE_MPI)
  foreach(entry "steady:integrator.method=steady:integrator.method = steady"
      "lagrangian:scheme.transport=lagrangian:fixed cloud")
    string(REPLACE ":" ";" parts "${entry}")
    list(GET parts 0 what)
    list(GET parts 1 setting)
    list(GET parts 2 message)
    mlsale_cli_test(mpi_refuses_${what} 2 "${message}" "^run:"
      ${MLSALE_MPIEXEC} --oversubscribe -np 2 ${PROJECT_BINARY_DIR}/bin/taylor_green
      --case ${PROJECT_SOURCE_DIR}/cases/taylor_green/ci.toml --set ${setting})
    set_tests_properties(mpi_refuses_${what} PROPERTIES LABELS "regression;cli;mpi"
      ENVIRONMENT "OMP_NUM_THREADS=1;OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
  endforeach()
  # IMEX runs matrix-free on MPI: what needs the assembled Jacobian is refused, naming the key.
  mlsale_cli_test(mpi_refuses_imex_direct 2 "integrator.linear_solver = direct" "^run:"
    ${MLSALE_MPIEXEC} --oversubscribe -np 2 ${PROJECT_BINARY_DIR}/bin/taylor_green
    --case ${PROJECT_SOURCE_DIR}/cases/taylor_green/ci.toml --set integrator.method=imex
    --set integrator.linear_solver=direct)
  set_tests_properties(mpi_refuses_imex_direct PROPERTIES LABELS "regression;cli;mpi"
    ENVIRONMENT "OMP_NUM_THREADS=1;OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
endif()
