# The Python tools (tools/mlsale_tools, docs/tools.md), label "tools": one CTest test that runs
# three small cases (shear_wave ci, the cavity ci as a steady solve, the cylinder ci; about 3 s
# together on one thread) and every command on their output.
#
# Included from tests/CMakeLists.txt it declares the test; the test runs this same file with
# cmake -P (CMAKE_SCRIPT_MODE_FILE set), which does the checks:
#   - each plot command writes a non-empty PNG (checked by its 8-byte signature), the old script
#     path (tools/plot_profile.py) too;
#   - `list` prints the snapshots, the fields, the series and the summary keys of each file;
#   - a missing file, an unknown field and an unknown series exit 2 with one line naming them;
#   - mlsale_tools.__version__ equals project(VERSION).
if(NOT CMAKE_SCRIPT_MODE_FILE)
  find_program(MLSALE_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
  if(NOT MLSALE_PYTHON3)
    message(STATUS "tools test: no /usr/bin/python3, skipped")
    return()
  endif()
  add_test(NAME tools_commands COMMAND ${CMAKE_COMMAND} -DPYTHON=${MLSALE_PYTHON3}
    -DSOURCE=${PROJECT_SOURCE_DIR} -DBIN=${PROJECT_BINARY_DIR}/bin
    -DOUT=${CMAKE_CURRENT_BINARY_DIR}/out/tools -DVERSION=${PROJECT_VERSION}
    -P ${CMAKE_CURRENT_LIST_FILE})
  set_tests_properties(tools_commands PROPERTIES LABELS tools TIMEOUT 120
    ENVIRONMENT "OMP_NUM_THREADS=1;MPLBACKEND=Agg")
  return()
endif()

# ---- script mode: the checks ----
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
set(ENV{PYTHONPATH} ${SOURCE}/tools)
set(ENV{MPLCONFIGDIR} ${OUT}/mpl)  # a writable matplotlib cache, whoever runs the test

# run(NAME EXPECT_RC command...): runs the command, keeps its output in ${NAME}_out and
# ${NAME}_err, fails the test unless it exits EXPECT_RC.
function(run name rc_want)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT "${rc}" STREQUAL "${rc_want}")
    message(FATAL_ERROR "${name}: exit status ${rc}, want ${rc_want}\n  ${ARGN}\n${out}\n${err}")
  endif()
  set(${name}_out "${out}" PARENT_SCOPE)
  set(${name}_err "${err}" PARENT_SCOPE)
endfunction()

function(expect_png path)
  if(NOT EXISTS ${path})
    message(FATAL_ERROR "${path} was not written")
  endif()
  file(SIZE ${path} size)
  file(READ ${path} magic LIMIT 8 HEX)
  if(size LESS 1000 OR NOT magic STREQUAL "89504e470d0a1a0a")
    message(FATAL_ERROR "${path} is not a PNG (${size} bytes, starts ${magic})")
  endif()
endfunction()

function(expect_match name text)
  foreach(regex ${ARGN})
    if(NOT text MATCHES "${regex}")
      message(FATAL_ERROR "${name}: output lacks /${regex}/:\n${text}")
    endif()
  endforeach()
endfunction()

set(tools ${PYTHON} -m mlsale_tools)

# The runs.
run(shear_wave 0 ${BIN}/shear_wave --case ${SOURCE}/cases/shear_wave/ci.toml --out ${OUT}/sw)
run(cavity 0 ${BIN}/cavity --case ${SOURCE}/cases/cavity/ci.toml --set integrator.method=steady
  --set scheme.area=closed --out ${OUT}/cavity)
run(cylinder 0 ${BIN}/cylinder --case ${SOURCE}/cases/cylinder/ci.toml --out ${OUT}/cylinder)
set(sw ${OUT}/sw/shear_wave.h5)
set(cav ${OUT}/cavity/cavity.h5)
set(cyl ${OUT}/cylinder/cylinder.h5)

# list: snapshots, fields, series, summary keys.
run(list_sw 0 ${tools} list ${sw})
expect_match(list_sw "${list_sw_out}" "case 'shear_wave', dim 2" "snapshots \\([0-9]+ complete\\)"
  "\n +0 +000000 +time 0 " "\n  velocity  float64  [0-9]+x2\n" "\n  exact_velocity " "\n  density "
  "\nseries:\nsummary:\n" "\n  velocity_l1 = ")
run(list_cav 0 ${tools} list ${cav})
expect_match(list_cav "${list_cav_out}" "\n  steady_residual_history  [0-9]+ rows  columns: iteration "
  "\n  centreline_u  129 rows  columns: y u\n" "\n  ghia_max_deviation = 0\\.0")
run(list_cyl 0 ${tools} list ${cyl})
expect_match(list_cyl "${list_cyl_out}" "\n  forces  [0-9]+ rows  columns: time cd cd_pressure cd_viscous cl\n"
  "\n  wall_shear  " "\n  cd = [0-9]" "\n  recirculation_length = ")

# Every plot command.
run(field_sw 0 ${tools} plot-field ${sw} -o ${OUT}/field_sw.png)
run(field_cav 0 ${tools} plot-field ${cav} --field pressure --snapshot 0 -o ${OUT}/field_cav.png)
run(field_cyl 0 ${tools} plot-field ${cyl} --field velocity:0 --xlim -3 8 --ylim -4 4
  -o ${OUT}/field_cyl.png)
run(series_cav 0 ${tools} plot-series ${cav} -o ${OUT}/series_cav.png)
run(series_cyl 0 ${tools} plot-series ${cyl} --series forces -o ${OUT}/series_cyl.png)
run(profile 0 ${tools} plot-profile ${sw} --axis 1 -o ${OUT}/profile.png)
run(cavity_plot 0 ${tools} plot-cavity --file ${cav} -o ${OUT}/cavity.png)
run(cylinder_plot 0 ${tools} plot-cylinder ${cyl} -o ${OUT}/cyl)
run(steady_plot 0 ${tools} plot-steady -o ${OUT}/steady.png cavity=${cav})
run(wrapper 0 ${PYTHON} ${SOURCE}/tools/plot_profile.py ${sw} -o ${OUT}/wrapper.png)
foreach(png field_sw field_cav field_cyl series_cav series_cyl profile cavity cyl_forces cyl_field
    steady wrapper)
  expect_png(${OUT}/${png}.png)
endforeach()

# Bad input: exit 2, one line on stderr naming the culprit.
run(missing 2 ${tools} plot-field ${OUT}/no_such.h5 -o ${OUT}/x.png)
expect_match(missing "${missing_err}" "^mlsale_tools plot-field: error: file '[^\n]*no_such\\.h5' does not exist\n$")
run(bad_field 2 ${tools} plot-field ${sw} --field vorticityx -o ${OUT}/x.png)
expect_match(bad_field "${bad_field_err}" "^[^\n]*unknown field 'vorticityx'[^\n]*\n$")
run(bad_series 2 ${tools} plot-series ${cyl} --series forces dragx -o ${OUT}/x.png)
expect_match(bad_series "${bad_series_err}" "^[^\n]*unknown series 'dragx'[^\n]*\n$")
run(no_series 2 ${tools} plot-series ${sw} -o ${OUT}/x.png)
expect_match(no_series "${no_series_err}" "^[^\n]*has no series\n$")
# --allow-empty (what the drivers' --plot passes): no series is not an error, and nothing is drawn.
run(no_series_allowed 0 ${tools} plot-series ${sw} --allow-empty -o ${OUT}/x.png)
expect_match(no_series_allowed "${no_series_allowed_out}" "no series, nothing plotted")
run(list_missing 2 ${tools} list ${OUT}/no_such.h5)
if(EXISTS ${OUT}/x.png)
  message(FATAL_ERROR "a failed command left ${OUT}/x.png")
endif()

# One version: the package's equals project(VERSION).
run(version 0 ${tools} --version)
expect_match(version "${version_out}${version_err}" "^mlsale_tools ${VERSION}\n$")
message(STATUS "tools: all commands ok")
