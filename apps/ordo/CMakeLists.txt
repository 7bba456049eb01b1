# SPDX-License-Identifier: BSD-3-Clause
# The `ordo` command-line tool (target ordo_cli, executable `ordo`, on the library ordo_tool of
# its sources) and its smoke tests: every "Sample runs:" line of main.cpp is a test, plus checks
# of exit statuses, messages and files (label apps).
find_package(nlohmann_json 3 REQUIRED)

# The tool's sources but main.cpp, as a library: the executable and the tests of tests/apps link
# it, so each file is compiled once.
add_library(ordo_tool STATIC
  cli.cpp
  jobs_option.cpp
  method_options.cpp
  build_info.cpp
  provenance.cpp
  problem_options.cpp
  run_summary.cpp
  run_output.cpp
  trajectory_csv.cpp
  output_files.cpp
  interruption.cpp
  child_process.cpp
  cmd_methods.cpp
  cmd_problems.cpp
  cmd_run.cpp
  scene_frame.cpp
  scene_outputs.cpp
  scene_snapshot.cpp
  series_folder.cpp
  vtk_series.cpp
  cmd_converge.cpp
  converge_units.cpp
  cmd_stability.cpp
  cmd_bench.cpp
  results_file.cpp
  results_json.cpp
  study_units.cpp
  mpi_ranks.cpp)
target_link_libraries(ordo_tool PUBLIC
  ordo::ordo Boost::program_options nlohmann_json::nlohmann_json PRIVATE ordo_warnings)
add_executable(ordo_cli main.cpp)
set_target_properties(ordo_cli PROPERTIES OUTPUT_NAME ordo)
target_link_libraries(ordo_cli PRIVATE ordo_tool ordo_warnings)

# `ordo converge`: its files, and the plotting script compiled in (so --plot works wherever the
# tool runs, installed or not); editing the script re-runs the configure step.
set(ordo_plot_script ${PROJECT_SOURCE_DIR}/validation/scripts/plot_convergence.py)
file(READ ${ordo_plot_script} ORDO_PLOT_CONVERGENCE_PY)
configure_file(plot_script.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/plot_script.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${ordo_plot_script})
target_sources(ordo_tool PRIVATE converge_io.cpp ${CMAKE_CURRENT_BINARY_DIR}/plot_script.cpp)
# ordo_compile_in_script(<script> <header> <symbol>): validation/scripts/<script> as the string
# `const char* const ordo::cli::<symbol>` declared in <header>, compiled into the tool the same way.
function(ordo_compile_in_script script header symbol)
  set(path ${PROJECT_SOURCE_DIR}/validation/scripts/${script})
  file(READ ${path} ORDO_SCRIPT_TEXT)
  file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/${symbol}.cpp CONTENT
    "#include \"${header}\"\nnamespace ordo::cli {\nconst char* const \
${symbol} = R\"ORDO_PY(@ORDO_SCRIPT_TEXT@)ORDO_PY\";\n}\n" @ONLY)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${path})
  target_sources(ordo_tool PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/${symbol}.cpp)
endfunction()
ordo_compile_in_script(plot_work_precision.py converge_io.hpp plot_work_precision_script)  # bench
ordo_compile_in_script(plot_stability.py converge_io.hpp plot_stability_script)  # stability --plot
ordo_compile_in_script(plot_scene.py scene_snapshot.hpp plot_scene_script)  # run --snapshot
# `ordo run --vtk`: VTK's headers and libraries for vtk_series.cpp only, when found.
if(ordo_vtk)
  target_link_libraries(ordo_tool PRIVATE
    VTK::CommonCore VTK::CommonDataModel VTK::CommonMisc VTK::IOXML)
  set_property(SOURCE vtk_series.cpp APPEND PROPERTY COMPILE_DEFINITIONS ORDO_HAVE_VTK)
endif()
# MPI (ORDO_WITH_MPI, set by the top-level CMakeLists.txt): mpi_ranks.cpp only; the library
# ordo::ordo never depends on it.
if(ORDO_WITH_MPI)
  target_link_libraries(ordo_tool PRIVATE MPI::MPI_CXX)
  set_property(SOURCE mpi_ranks.cpp APPEND PROPERTY COMPILE_DEFINITIONS ORDO_HAVE_MPI)
endif()
# The provenance block of every result reports the compile flags.
string(TOUPPER "${CMAKE_BUILD_TYPE}" ordo_bt)
set_property(SOURCE provenance.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  ORDO_CXX_FLAGS="${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${ordo_bt}}")
target_include_directories(ordo_tool PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

# Build information for --version and the metadata sidecars, on the one file that uses it so a
# new git description recompiles only that file. git describe is read at configure time (and
# without --dirty, which would write the index).
set(ordo_git_describe "unknown")
find_package(Git QUIET)
if(Git_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --tags
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    OUTPUT_VARIABLE git_out RESULT_VARIABLE git_rc ERROR_QUIET OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(git_rc EQUAL 0)
    set(ordo_git_describe "${git_out}")
  endif()
endif()
set_property(SOURCE build_info.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  ORDO_VERSION="${PROJECT_VERSION}"
  ORDO_GIT_DESCRIBE="${ordo_git_describe}"
  ORDO_BUILD_TYPE="$<CONFIG>"
  ORDO_SUNDIALS_VERSION="${SUNDIALS_VERSION}")

if(ORDO_INSTALL)
  include(GNUInstallDirs)
  install(TARGETS ordo_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

if(NOT ORDO_BUILD_TESTS)
  return()
endif()
# The sample runs: the lines "//   ordo ..." of main.cpp's header, written as typed from the
# repository root, run in a scratch directory where apps/ordo/samples links to the sample scenes.
set(ordo_cli_work_dir ${CMAKE_CURRENT_BINARY_DIR}/tests)
file(MAKE_DIRECTORY ${ordo_cli_work_dir}/apps/ordo)
file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/samples ${ordo_cli_work_dir}/apps/ordo/samples
  SYMBOLIC COPY_ON_ERROR)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS main.cpp)
file(STRINGS main.cpp ordo_cli_samples REGEX "^//   ordo( |$)")
foreach(line IN LISTS ordo_cli_samples)
  string(REGEX REPLACE "^//   ordo ?" "" invocation "${line}")
  separate_arguments(args UNIX_COMMAND "${invocation}")
  string(REPLACE "--" "" name "${invocation}")
  string(REGEX REPLACE "[^A-Za-z0-9_.=-]+" "." name "${name}")
  add_test(NAME apps.sample.${name} COMMAND ordo_cli ${args} WORKING_DIRECTORY ${ordo_cli_work_dir})
  set_tests_properties(apps.sample.${name} PROPERTIES LABELS apps TIMEOUT 300)
endforeach()
# The cloth sweep's growth study (five trajectory states of four stiff sheets) takes some 5 s in
# Release but 290 s under the sanitizers: label slow, which the asan test preset leaves out (the
# stability path is sanitized by the smaller stability tests).
set_tests_properties(apps.sample.stability.problem.cloth.param.N=16.methods.rk4.verlet.sweep.k=1e2.1e5.4
  PROPERTIES LABELS "apps;slow")
# Every fixed-step method on the rope (over 25 with issue 17's methods): some 15 s in Release,
# minutes under the sanitizers, whose paths the per-method unit tests cover.
set_tests_properties(apps.sample.converge.problem.rope.methods.fixed.dt0.1e-3.levels.6.reference.sundials
  PROPERTIES LABELS "apps;slow")

# ordo_cli_check(<name> STATUS <n> [STDOUT re] [STDERR re] [JSON_KEYS a,b] [FILES a,b]
#                [NO_FILES a,b] [CSV f] [CSV_HEADER re] [JSON_FILE f] [JSON_FILE_KEYS a,b]
#                ARGS <ordo arguments...>): see check_cli.cmake.
function(ordo_cli_check name)
  set(keys STATUS STDOUT STDERR JSON_KEYS FILES NO_FILES CSV CSV_HEADER JSON_FILE JSON_FILE_KEYS
           PROVENANCE PROVENANCE_METHODS)
  cmake_parse_arguments(arg "" "${keys}" "ARGS" ${ARGN})
  set(defs "")
  foreach(key IN LISTS keys)
    if(DEFINED arg_${key})
      list(APPEND defs "-D${key}=${arg_${key}}")
    endif()
  endforeach()
  add_test(NAME apps.check.${name}
    COMMAND ${CMAKE_COMMAND} ${defs} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_cli.cmake
            -- $<TARGET_FILE:ordo_cli> ${arg_ARGS}
    WORKING_DIRECTORY ${ordo_cli_work_dir})
  set_tests_properties(apps.check.${name} PROPERTIES LABELS apps TIMEOUT 120)
endfunction()

set(summary_keys "method,problem,steps,failed_steps,rhs_evals,dense_output_evals,jac_evals,lin_setups,lin_solves")
string(APPEND summary_keys ",factorizations,lin_iters,lin_fallbacks,matrix_nonzeros,factor_nonzeros,pattern_changes")
string(APPEND summary_keys ",wall_s,t_end,error,energy_drift,diverged,params,provenance")
set(sidecar_keys "provenance,method,integrator_options,problem,summary")

# Status 0, with the documented output.
ordo_cli_check(version STATUS 0 STDOUT "^ordo [0-9]+\\.[0-9]+\\.[0-9]+\n$" ARGS --version)
ordo_cli_check(methods_json STATUS 0 JSON_KEYS methods ARGS methods --format json)
ordo_cli_check(problems_json STATUS 0 JSON_KEYS source,system_file,problems
  STDOUT "\"name\": \"harmonic\"" ARGS problems --format json)
ordo_cli_check(methods_table STATUS 0 STDOUT "^name +provider +kind.*\nrk4 +ordo +explicit +fixed +4"
  ARGS methods)
ordo_cli_check(run_json_keys STATUS 0 JSON_KEYS ${summary_keys}
  STDOUT "\"diverged\": false" ARGS run --problem harmonic --method rk4 --dt 1e-2 --format json)
ordo_cli_check(run_no_exact_solution_is_null STATUS 0 STDOUT "\"error\": null"
  ARGS run --problem rope --param N=4 --method cvode-bdf --t-end 0.05 --format json)
ordo_cli_check(run_table_error STATUS 0 STDOUT "\nerror +[0-9.e+-]+\nenergy_drift +[0-9.e+-]+\n"
  ARGS run --problem harmonic --method rk4 --dt 1e-2)
ordo_cli_check(run_out STATUS 0 FILES out.csv,out.csv.json NO_FILES out.csv.tmp,out.csv.json.tmp
  CSV out.csv CSV_HEADER "^t,y0,y1$" JSON_FILE out.csv.json JSON_FILE_KEYS ${sidecar_keys}
  ARGS run --problem harmonic --method rk4 --dt 1e-2 --out out.csv --every 7)
ordo_cli_check(run_scene STATUS 0 CSV scene.csv CSV_HEADER "^t,x1,y1,z1,x2,y2,z2,x3,y3,z3,vx1,vy1,vz1,.*,vz3$"
  STDOUT "\nproblem +spring-pendulum\n"
  ARGS run --scene apps/ordo/samples/spring_pendulum.toml --method cvode-bdf --linsol dense
       --out scene.csv --every 20)
ordo_cli_check(run_implicit_linsol_ordering STATUS 0 JSON_KEYS ${summary_keys}
  STDOUT "\"diverged\": false" JSON_FILE implicit.csv.json JSON_FILE_KEYS ${sidecar_keys}
  ARGS run --problem membrane --param N=4 --method implicit-euler --dt 1e-2 --linsol klu
       --ordering colamd --t-end 0.05 --out implicit.csv --format json)
ordo_cli_check(run_out_particle_columns STATUS 0 CSV particles.csv
  CSV_HEADER "^t,x5,y5,z5,x6,y6,z6,x9,y9,z9,x10,y10,z10,vx5,vy5,vz5,.*,vz10$"
  ARGS run --problem membrane --param N=4 --method cvode-bdf --linsol klu --t-end 0.05
       --out particles.csv)

# The provenance block of every command's JSON and of run's sidecar (docs/cli.md, "Provenance").
ordo_cli_check(provenance_run STATUS 0 PROVENANCE stdout PROVENANCE_METHODS cvode-bdf
  ARGS run --problem rope --param N=4 --method cvode-bdf --t-end 0.05 --format json)
ordo_cli_check(provenance_run_sidecar STATUS 0 PROVENANCE prov.csv.json
  PROVENANCE_METHODS implicit-euler
  ARGS run --problem rope --param N=4 --method implicit-euler --dt 1e-3 --t-end 0.01 --out prov.csv)
ordo_cli_check(provenance_converge STATUS 0 PROVENANCE stdout PROVENANCE_METHODS rk4,cvode-bdf
  ARGS converge --problem harmonic --methods rk4,cvode-bdf --dt0 1e-2 --levels 2 --format json)
ordo_cli_check(provenance_bench STATUS 0 PROVENANCE stdout PROVENANCE_METHODS rk4,arkode-dirk
  ARGS bench --problem rope --param N=4 --methods rk4,arkode-dirk --t-end 0.05 --dts 1e-3
       --tols 1e-4 --repeat 1 --warmup 0 --format json)
ordo_cli_check(provenance_bench_sweep STATUS 0 PROVENANCE stdout PROVENANCE_METHODS rk4
  ARGS bench --problem harmonic --methods rk4 --dts 1e-2,5e-3 --repeat 1 --warmup 0
       --sweep k=1:4:2 --format json)
ordo_cli_check(provenance_stability STATUS 0 PROVENANCE stdout PROVENANCE_METHODS rk4,cvode-bdf
  ARGS stability --problem harmonic --methods rk4,cvode-bdf --format json)

# Invariants beyond the energy: a free scene's momenta in run's summary; the drifts and where the
# output times came from in converge; a drift as bench's accuracy axis, refused when absent.
ordo_cli_check(run_scene_invariants STATUS 0
  JSON_KEYS ${summary_keys},momentum_drift,angular_momentum_drift
  STDOUT "\"momentum_drift\": [0-9.]+e-1[4-6]"
  ARGS run --scene apps/ordo/samples/free_spinner.toml --method verlet --dt 1e-3 --format json)
ordo_cli_check(converge_output_at STATUS 0
  STDOUT "^method,expected_order,observed_order,constant,verdict,output_source,tolerance_verdict,.*,energy_drift_max,angular_momentum_drift_max,tolerance_ratio,excluded_kind,excluded\nrk4,[^\n]*,step-ends,.*\ncvode-bdf,[^\n]*,interpolation,pass,"
  ARGS converge --problem kepler --methods rk4,cvode-bdf --dt0 1e-2 --levels 2 --format csv)
# converge --check (issue 14): after the full report, status 4 and one line naming the methods
# whose verdict is not pass or exact (the order of fixed-step methods, the tolerance of adaptive
# ones); without --check the same study exits 0. rk4 on harmonic has order 4.02 over these
# steps, which a declared --order-tol 1e-3 fails; euler-adaptive's error there reaches 3e3
# times its tolerance; cvode-bdf on the stiff rope misses its tolerance 35x (a calibration) but
# follows it (slope 0.93) and passes.
ordo_cli_check(converge_check_order_fails STATUS 4 STDOUT "\n  rk4 +4 +4.02 +4/4 +[^ ]+ +fail\n"
  STDERR "^ordo converge: --check: 1 of 1 methods not confirmed \\(verdict other than pass or exact\\): rk4 \\(order fail\\)\n$"
  ARGS converge --problem harmonic --methods rk4 --dt0 0.1 --levels 4 --order-tol 1e-3 --check)
ordo_cli_check(converge_without_check_exits_0 STATUS 0 STDOUT "\n  rk4 +4 +4.02 +4/4 +[^ ]+ +fail\n"
  ARGS converge --problem harmonic --methods rk4 --dt0 0.1 --levels 4 --order-tol 1e-3)
ordo_cli_check(converge_check_tolerance_fails STATUS 4
  STDERR ": euler-adaptive \\(tolerance fail\\)\n$"
  ARGS converge --problem harmonic --methods euler-adaptive --levels 4 --check)
ordo_cli_check(converge_check_passes STATUS 0
  STDOUT "Tolerance table[^\n]*\n[^\n]*\n  cvode-bdf +0.93 +[^ ]+ +[^ ]+ +4/4 +pass\n"
  ARGS converge --problem rope --methods rk4,cvode-bdf --dt0 1e-3 --levels 4 --check)
ordo_cli_check(converge_excluded_kind STATUS 0 STDOUT "\"excluded_kind\": \"diverged\""
  ARGS converge --problem stiff-decay --methods euler --dt0 1e-3 --levels 3 --format json)
ordo_cli_check(converge_output_at_bad STATUS 2
  STDERR "^ordo converge: --output-at: must be interpolate or stop \\(got end\\)\n$"
  ARGS converge --problem kepler --methods cvode-bdf --output-at end)
ordo_cli_check(converge_output_at_fixed_only STATUS 2
  STDERR "^ordo converge: --output-at: no adaptive method in --methods"
  ARGS converge --problem kepler --methods rk4 --dt0 1e-2 --output-at stop)
ordo_cli_check(bench_accuracy_energy STATUS 0 STDOUT "\"accuracy\": \"energy\""
  ARGS bench --problem kepler --methods verlet,rk4 --dts 1e-2,5e-3 --repeat 1 --warmup 0
       --accuracy energy --format json)
ordo_cli_check(bench_accuracy_missing_invariant STATUS 2
  STDERR "^ordo bench: --accuracy: invariant:momentum: kepler has no invariant 'momentum' \\(it has angular_momentum\\)\n$"
  ARGS bench --problem kepler --methods rk4 --dts 1e-2,5e-3 --accuracy invariant:momentum)
ordo_cli_check(bench_accuracy_bad STATUS 2
  STDERR "^ordo bench: --accuracy: must be error, energy or invariant:NAME \\(got drift\\)\n$"
  ARGS bench --problem kepler --methods rk4 --dts 1e-2,5e-3 --accuracy drift)

# The energy ledger: a damped rope's dissipated energy as a last column, its drift numerical
# error only (rk4 at 1e-3 on N=3: about 2e-10; a ledger that dropped the damping would leave
# the physical loss, about 1e-2, in energy_drift); refused where nothing dissipates or per grid.
ordo_cli_check(run_energy_ledger STATUS 0 CSV ledger.csv
  CSV_HEADER "^t,x1,y1,z1,x2,y2,z2,vx1,vy1,vz1,vx2,vy2,vz2,dissipated_spring_damping$"
  STDOUT "energy_drift +-?[0-9.]+e-(09|1[0-9])\n"
  ARGS run --problem rope --param N=3 --param c=0.5 --method rk4 --dt 1e-3 --energy-ledger
       --out ledger.csv --times 0:1:3)
ordo_cli_check(energy_ledger_nothing_dissipates STATUS 2
  STDERR "^ordo run: --energy-ledger: system harmonic dissipates nothing [^\n]*\n$"
  ARGS run --problem harmonic --method rk4 --dt 1e-2 --energy-ledger)
ordo_cli_check(energy_ledger_not_with_vtk STATUS 2
  STDERR "^ordo run: --vtk: not with --energy-ledger [^\n]*\n$"
  ARGS run --problem rope --param N=3 --param c=0.5 --method rk4 --dt 1e-3 --energy-ledger
       --vtk ledger_vtk)
ordo_cli_check(energy_ledger_not_with_sweep STATUS 2
  STDERR "^ordo bench: --energy-ledger: not with --sweep"
  ARGS bench --problem rope --methods rk4 --sweep k=1e2:1e3:2 --energy-ledger)

# Status 2: bad input, one line naming the flag, nothing written.
set(bad NO_FILES bad.csv,bad.csv.json,bad.csv.tmp,bad.csv.json.tmp)
set(ok_run run --problem harmonic --method rk4 --dt 1e-2 --out bad.csv)
ordo_cli_check(no_command STATUS 2 STDERR "^ordo: missing command")
ordo_cli_check(unknown_command STATUS 2 STDERR "^ordo: unknown command 'frobnicate'"
  ARGS frobnicate)
ordo_cli_check(methods_bad_format STATUS 2
  STDERR "^ordo methods: --format: must be table or json \\(got xml\\)\n$" ARGS methods --format xml)
ordo_cli_check(dt_negative STATUS 2 ${bad} STDERR "^ordo run: --dt: must be > 0 \\(got -1\\)\n$"
  ARGS run --problem harmonic --method rk4 --dt -1 --out bad.csv)
ordo_cli_check(dt_zero STATUS 2 ${bad} STDERR "^ordo run: --dt: must be > 0 \\(got 0\\)"
  ARGS run --problem harmonic --method rk4 --dt 0 --out bad.csv)
ordo_cli_check(dt_not_a_number STATUS 2 ${bad} STDERR "^ordo run: --dt: must be a number \\(got 1e-2x\\)"
  ARGS run --problem harmonic --method rk4 --dt 1e-2x --out bad.csv)
ordo_cli_check(dt_nan STATUS 2 ${bad} STDERR "^ordo run: --dt: must be a finite number"
  ARGS run --problem harmonic --method rk4 --dt nan --out bad.csv)
ordo_cli_check(dt_missing STATUS 2 ${bad} STDERR "^ordo run: --dt: required by the fixed-step method rk4"
  ARGS run --problem harmonic --method rk4 --out bad.csv)
ordo_cli_check(dt_for_adaptive STATUS 2 ${bad} STDERR "^ordo run: --dt: cvode-bdf is adaptive"
  ARGS run --problem harmonic --method cvode-bdf --dt 1e-2 --out bad.csv)
ordo_cli_check(rtol_for_fixed STATUS 2 ${bad} STDERR "^ordo run: --rtol: rk4 is a fixed-step method"
  ARGS ${ok_run} --rtol 1e-6)
ordo_cli_check(rtol_negative STATUS 2 ${bad} STDERR "^ordo run: --rtol: must be > 0 \\(got -1e-6\\)"
  ARGS run --problem harmonic --method cvode-bdf --rtol -1e-6 --out bad.csv)
ordo_cli_check(atol_negative STATUS 2 ${bad} STDERR "^ordo run: --atol: must be >= 0"
  ARGS run --problem harmonic --method cvode-bdf --atol -1 --out bad.csv)
ordo_cli_check(atol_wrong_count STATUS 2 ${bad}
  STDERR "^ordo run: --atol: has 3 values, the state of harmonic has 2 components\n$"
  ARGS run --problem harmonic --method cvode-bdf --atol 1e-8,1e-6,1 --out bad.csv)
ordo_cli_check(atol_file_bad_number STATUS 2 ${bad}
  STDERR "^ordo run: --atol-file: apps/ordo/samples/spring_pendulum.toml:[0-9]+:[0-9]+: must be a number"
  ARGS run --problem harmonic --method cvode-bdf --atol-file apps/ordo/samples/spring_pendulum.toml
       --out bad.csv)
ordo_cli_check(atol_ratio_wrong_count STATUS 2
  STDERR "^ordo converge: --atol-ratio: has 3 values, the state of harmonic has 2 components"
  ARGS converge --problem harmonic --methods rk4-adaptive --levels 2 --atol-ratio 1,1,1)
ordo_cli_check(nvector_unknown STATUS 2 ${bad} STDERR "^ordo run: --nvector: unknown N_Vector 'x'"
  ARGS run --problem harmonic --method cvode-bdf --nvector x --out bad.csv)
ordo_cli_check(nvector_not_used STATUS 2 ${bad}
  STDERR "^ordo run: --nvector: rk4 uses no N_Vector \\(only the SUNDIALS methods do\\)\n$"
  ARGS ${ok_run} --nvector serial)
ordo_cli_check(atol_per_component_json STATUS 0 STDOUT "\"diverged\": false"
  ARGS run --problem harmonic --method cvode-bdf --atol 1e-8,1e-6 --nvector serial --format json)
ordo_cli_check(every_zero STATUS 2 ${bad} STDERR "^ordo run: --every: must be >= 1 \\(got 0\\)\n$"
  ARGS ${ok_run} --every 0)
ordo_cli_check(every_without_out STATUS 2 STDERR "^ordo run: --every: only with --out or --vtk"
  ARGS run --problem harmonic --method rk4 --dt 1e-2 --every 2)
ordo_cli_check(max_steps_zero STATUS 2 ${bad} STDERR "^ordo run: --max-steps: must be >= 1"
  ARGS ${ok_run} --max-steps 0)
# The scene outputs (--vtk, --snapshot; docs/cli.md "Scene outputs"): refused for a problem that
# is not a scene and for bad times, before any work; written for a scene. The series itself is
# read back with VTK's readers by tests/apps/test_vtk_series.cpp.
set(cloth_run run --problem cloth --param N=4 --method rk4 --dt 1e-2 --t-end 0.05)
ordo_cli_check(snapshot_not_a_scene STATUS 2 NO_FILES not_a_scene.png
  STDERR "^ordo run: --snapshot: problem 'harmonic' is not a mass-point scene"
  ARGS run --problem harmonic --method rk4 --dt 1e-2 --snapshot not_a_scene.png)
ordo_cli_check(snapshot_times_outside STATUS 2 NO_FILES outside.png
  STDERR "^ordo run: --snapshot-times: time 0.06 is outside the run \\[0, 0.05\\]\n$"
  ARGS ${cloth_run} --snapshot outside.png --snapshot-times 0,0.06)
ordo_cli_check(snapshot_times_alone STATUS 2 STDERR "^ordo run: --snapshot-times: only with --snapshot"
  ARGS ${cloth_run} --snapshot-times 0,0.05)
execute_process(COMMAND /usr/bin/python3 -c "import matplotlib" RESULT_VARIABLE ordo_no_mpl
  OUTPUT_QUIET ERROR_QUIET)
if(ordo_no_mpl EQUAL 0)
  ordo_cli_check(snapshot_png STATUS 0 FILES snapshot.png ARGS ${cloth_run} --snapshot snapshot.png)
endif()
if(ordo_vtk)
  ordo_cli_check(vtk_not_a_scene STATUS 2 NO_FILES not_a_scene
    STDERR "^ordo run: --vtk: problem 'harmonic' is not a mass-point scene"
    ARGS run --problem harmonic --method rk4 --dt 1e-2 --vtk not_a_scene)
  ordo_cli_check(vtk_series STATUS 0 FILES vtk_cloth/vtk_cloth.pvd,vtk_cloth/vtk_cloth_000005.vtp
    NO_FILES vtk_cloth/vtk_cloth_000006.vtp ARGS ${cloth_run} --vtk vtk_cloth --times 0:0.05:6)
  file(MAKE_DIRECTORY ${ordo_cli_work_dir}/vtk_foreign)
  file(TOUCH ${ordo_cli_work_dir}/vtk_foreign/notes.txt)
  ordo_cli_check(vtk_foreign_file STATUS 2 NO_FILES vtk_foreign/vtk_foreign.pvd
    STDERR "^ordo run: --vtk: 'vtk_foreign' holds 'notes.txt', which is not part of a series"
    ARGS ${cloth_run} --vtk vtk_foreign)
else()
  ordo_cli_check(vtk_without_vtk STATUS 2
    STDERR "^ordo run: --vtk: ordo was built without VTK \\(install libvtk9-dev\\)\n$"
    ARGS ${cloth_run} --vtk vtk_cloth)
endif()
ordo_cli_check(format_unknown STATUS 2 ${bad}
  STDERR "^ordo run: --format: must be table or json \\(got xml\\)\n$" ARGS ${ok_run} --format xml)
ordo_cli_check(t_end_before_t0 STATUS 2 ${bad} STDERR "^ordo run: --t-end: must be > t0 = 0 \\(got -1\\)"
  ARGS ${ok_run} --t-end -1)
ordo_cli_check(param_without_equals STATUS 2 ${bad}
  STDERR "^ordo run: --param: expected KEY=VALUE \\(got k\\)\n$" ARGS ${ok_run} --param k)
ordo_cli_check(param_duplicate STATUS 2 ${bad} STDERR "^ordo run: --param: duplicate key 'k'"
  ARGS ${ok_run} --param k=1 --param k=2)
ordo_cli_check(param_unknown STATUS 2 ${bad} STDERR "^ordo run: --param nosuchkey: unknown parameter of problem 'harmonic'" ARGS ${ok_run} --param nosuchkey=1)
ordo_cli_check(param_bad_value STATUS 2 ${bad} STDERR "^ordo run: .*k" ARGS ${ok_run} --param k=abc)
ordo_cli_check(problem_unknown STATUS 2 ${bad} STDERR "^ordo run: --problem: unknown problem 'nosuchproblem'"
  ARGS run --problem nosuchproblem --method rk4 --dt 1e-2 --out bad.csv)
ordo_cli_check(problem_missing STATUS 2 ${bad} STDERR "^ordo run: --problem: required"
  ARGS run --method rk4 --dt 1e-2 --out bad.csv)
ordo_cli_check(problem_and_scene STATUS 2 ${bad} STDERR "^ordo run: --scene: cannot be combined"
  ARGS ${ok_run} --scene x.toml)
file(WRITE ${ordo_cli_work_dir}/bad_scene.toml
  "name = \"bad\"\n[[particle]]\nposition = [0.0, 0.0]\nmass = 1.0\n")
ordo_cli_check(scene_bad_file STATUS 2 ${bad} STDERR "^ordo run: bad_scene.toml:[0-9]+:[0-9]+: "
  ARGS run --scene bad_scene.toml --method rk4 --dt 1e-2 --out bad.csv)
ordo_cli_check(scene_with_param STATUS 2 ${bad} STDERR "^ordo run: --param: only with --problem"
  ARGS run --scene bad_scene.toml --param N=3 --method rk4 --dt 1e-2 --out bad.csv)
ordo_cli_check(scene_missing_file STATUS 2 ${bad} STDERR "^ordo run: .*no-such-scene.toml"
  ARGS run --scene no-such-scene.toml --method rk4 --dt 1e-2 --out bad.csv)
ordo_cli_check(method_missing STATUS 2 ${bad} STDERR "^ordo run: --method: required"
  ARGS run --problem harmonic --dt 1e-2 --out bad.csv)
ordo_cli_check(method_unknown STATUS 2 ${bad} STDERR "^ordo run: --method: unknown method 'rk5'"
  ARGS run --problem harmonic --method rk5 --dt 1e-2 --out bad.csv)
ordo_cli_check(method_needs_second_order STATUS 2 ${bad} STDERR "^ordo run: --method: verlet needs a second-order"
  ARGS run --problem stiff-decay --method verlet --dt 1e-2 --out bad.csv)
ordo_cli_check(linsol_not_used STATUS 2 ${bad} STDERR "^ordo run: --linsol: rk4 takes no linear solver"
  ARGS ${ok_run} --linsol klu)
ordo_cli_check(linsol_unknown STATUS 2 ${bad} STDERR "^ordo run: --linsol: unknown linear solver 'lu' \\(valid: dense, band, klu, gmres, reduced-klu, reduced-cg\\)"
  ARGS run --problem harmonic --method cvode-bdf --linsol lu --out bad.csv)
ordo_cli_check(ordering_not_used STATUS 2 ${bad} STDERR "^ordo run: --ordering: rk4 takes no linear solver"
  ARGS ${ok_run} --ordering amd)
ordo_cli_check(ordering_unknown STATUS 2 ${bad} STDERR "^ordo run: --ordering: unknown KLU ordering 'metis' \\(valid: amd, colamd\\)"
  ARGS run --problem harmonic --method implicit-euler --dt 1e-2 --ordering metis --out bad.csv)
ordo_cli_check(ordering_without_klu STATUS 2 ${bad} STDERR "^ordo run: --ordering: linear solver gmres uses no KLU"
  ARGS run --problem harmonic --method cvode-bdf --linsol gmres --ordering amd --out bad.csv)
ordo_cli_check(max_order_not_cvode STATUS 2 ${bad}
  STDERR "^ordo run: --max-order: rk4 has no order to limit\n$"
  ARGS ${ok_run} --max-order 2)
ordo_cli_check(max_order_range STATUS 2 ${bad}
  STDERR "^ordo run: --max-order: cvode-bdf has orders 1 to 5 \\(got 6\\)\n$"
  ARGS run --problem harmonic --method cvode-bdf --max-order 6 --out bad.csv)
ordo_cli_check(substeps_not_xpbd STATUS 2 ${bad}
  STDERR "^ordo run: --substeps: rk4 takes no substeps \\(only xpbd does\\)\n$"
  ARGS ${ok_run} --substeps 4)
ordo_cli_check(xpbd_needs_springs STATUS 2 ${bad}
  STDERR "^ordo run: --method: xpbd needs a mass-spring scene \\(springs as constraints\\); harmonic has none\n$"
  ARGS run --problem harmonic --method xpbd --dt 1e-2 --out bad.csv)
ordo_cli_check(bench_max_order_unused STATUS 2
  STDERR "^ordo bench: --max-order: none of the listed methods has an order to limit \\(cvode-bdf, cvode-adams\\)\n$"
  ARGS bench --problem harmonic --methods rk4,arkode-dirk --max-order 2)
# The method options reach every command through one reader (method_options.cpp).
ordo_cli_check(newton_tol_not_for_rk4 STATUS 2 ${bad}
  STDERR "^ordo run: --newton-tol: rk4 has no Newton settings of ordo's \\(only the hand-written implicit methods do\\)\n$"
  ARGS ${ok_run} --newton-tol 1e-8)
ordo_cli_check(newton_tol_bad STATUS 2 ${bad} STDERR "^ordo run: --newton-tol: must be > 0 \\(got 0\\)\n$"
  ARGS run --problem harmonic --method implicit-euler --dt 1e-2 --newton-tol 0 --out bad.csv)
ordo_cli_check(newton_iterations_reach_the_stepper STATUS 1 ${bad}
  STDERR "^ordo run: implicit-midpoint: Newton did not converge at t = 0, .* after 1 iterations"
  ARGS run --problem kepler --method implicit-midpoint --dt 1e-1 --newton-max-iterations 1 --out bad.csv)
ordo_cli_check(converge_linsol_unused STATUS 2
  STDERR "^ordo converge: --linsol: none of the listed methods accepts linear solver klu\n$"
  ARGS converge --problem harmonic --methods rk4,verlet --dt0 1e-2 --linsol klu)
ordo_cli_check(converge_newton_options STATUS 0 STDOUT "implicit-euler +1 +"
  ARGS converge --problem stiff-decay --methods implicit-euler --dt0 1e-2 --levels 3 --linsol klu
       --ordering colamd --newton-tol 1e-10 --newton-iterations-per-setup 2)
ordo_cli_check(stability_table_unused STATUS 2
  STDERR "^ordo stability: --table: none of the listed methods takes a Butcher table \\(erk, erk-adaptive, dirk, arkode-erk, arkode-dirk\\)\n$"
  ARGS stability --problem harmonic --methods rk4 --table ARKODE_HEUN_EULER_2_1_2)
ordo_cli_check(bench_ordering_needs_klu STATUS 2
  STDERR "^ordo bench: --ordering: linear solver gmres uses no KLU"
  ARGS bench --problem harmonic --methods cvode-bdf --linsol gmres --ordering amd)
ordo_cli_check(linsol_not_for_implicit_euler STATUS 2 ${bad}
  STDERR "^ordo run: --linsol: implicit-euler does not accept linear solver gmres \\(valid: dense, klu, reduced-klu, reduced-cg\\)"
  ARGS run --problem harmonic --method implicit-euler --dt 1e-2 --linsol gmres --out bad.csv)
ordo_cli_check(linsol_reduced_needs_second_order STATUS 2 ${bad} STDERR "^ordo run: .*reduced-klu"
  ARGS run --problem stiff-decay --method implicit-midpoint --dt 1e-2 --linsol reduced-klu --out bad.csv)
ordo_cli_check(table_not_taken STATUS 2 ${bad} STDERR "^ordo run: .*--table"
  ARGS run --problem harmonic --method cvode-bdf --table ARK324L2SA_ERK_4_2_3 --out bad.csv)
# The SUNDIALS options (typed flags and the --sundials pass-through), checked before any work.
ordo_cli_check(sundials_options_reach_cvode STATUS 0 JSON_KEYS ${summary_keys}
  ARGS run --problem stiff-decay --method cvode-bdf --h-min 1e-9 --max-nonlin-iters 4
       --stab-lim-det true --sundials eta_max=5 --sundials "eta_fixed_step_bounds=0 2" --format json)
ordo_cli_check(sundials_key_unknown STATUS 2 ${bad}
  STDERR "^ordo run: --sundials: unknown key 'eta_maxx' for cvode-bdf \\(valid: max_num_steps, "
  ARGS run --problem harmonic --method cvode-bdf --sundials eta_maxx=5 --out bad.csv)
ordo_cli_check(sundials_value_bad STATUS 2 ${bad}
  STDERR "^ordo run: --sundials: eta_max=0.5: must be > 1\n$"
  ARGS run --problem harmonic --method cvode-bdf --sundials eta_max=0.5 --out bad.csv)
ordo_cli_check(sundials_key_typed STATUS 2 ${bad}
  STDERR "^ordo run: --h-min: SUNDIALS key 'min_step' of cvode-bdf is set by this option"
  ARGS run --problem harmonic --method cvode-bdf --sundials min_step=1e-3 --out bad.csv)
ordo_cli_check(sundials_not_for_rk4 STATUS 2 ${bad}
  STDERR "^ordo run: --controller: rk4 is not a SUNDIALS method\n$"
  ARGS ${ok_run} --controller pid)
ordo_cli_check(preconditioner_needs_gmres STATUS 2 ${bad}
  STDERR "^ordo run: --preconditioner: a preconditioner needs linear solver gmres\n$"
  ARGS run --problem harmonic --method cvode-bdf --preconditioner block-jacobi --out bad.csv)
ordo_cli_check(block_jacobi_gmres STATUS 0 JSON_KEYS ${summary_keys}
  ARGS run --problem membrane --param N=4 --method cvode-bdf --linsol gmres
       --preconditioner block-jacobi --t-end 0.05 --format json)
ordo_cli_check(option_unknown STATUS 2 ${bad} STDERR "^ordo run: --frobnicate: unknown option"
  ARGS ${ok_run} --frobnicate)
ordo_cli_check(option_twice STATUS 2 ${bad} STDERR "^ordo run: --dt: given more than once"
  ARGS ${ok_run} --dt 1e-3)
ordo_cli_check(option_without_value STATUS 2 ${bad} STDERR "^ordo run: --dt: needs a value"
  ARGS run --problem harmonic --method rk4 --out bad.csv --dt)
ordo_cli_check(stray_argument STATUS 2 ${bad} STDERR "^ordo run: unexpected argument 'extra'"
  ARGS ${ok_run} extra)
ordo_cli_check(out_unwritable STATUS 2
  STDERR "^ordo run: --out: 'no-such-dir/x.csv' is in a folder that does not exist \\('no-such-dir'\\)\n$"
  ARGS run --problem harmonic --method rk4 --dt 1e-2 --out no-such-dir/x.csv)

# Status 1: the solver fails (step budget), the temporary files are removed.
ordo_cli_check(solver_error STATUS 1 NO_FILES budget.csv,budget.csv.json,budget.csv.tmp,budget.csv.json.tmp
  STDERR "^ordo run: " ARGS run --problem stiff-decay --method cvode-bdf --max-steps 3 --out budget.csv)

# Status 3: divergence; the summary is printed and the output so far is kept, valid and finite.
ordo_cli_check(diverged STATUS 3 STDERR "^ordo run: diverged at t = .*, step [0-9]+: "
  STDOUT "\ndiverged +yes\n" FILES diverged.csv,diverged.csv.json NO_FILES diverged.csv.tmp
  CSV diverged.csv CSV_HEADER "^t,y0$" JSON_FILE diverged.csv.json JSON_FILE_KEYS ${sidecar_keys}
  ARGS run --problem stiff-decay --method euler --dt 1e-2 --out diverged.csv)
ordo_cli_check(diverged_json STATUS 3 STDOUT "\"diverged\": true" JSON_KEYS ${summary_keys}
  ARGS run --problem stiff-decay --method euler --dt 1e-2 --format json)

# The cheapest answer's confirmation (docs/bench.md, "Ties"): the JSON keys of the verdict; with
# no confirmation rounds two methods at the target are a tie by rule, in the sentence; bad flags.
set(tie_args bench --problem kepler --methods arkode-erk,cvode-adams --tols 1e-6,1e-7
             --target-error 1e-6 --repeat 1 --warmup 0)
ordo_cli_check(bench_cheapest_tie_json STATUS 0
  STDOUT "\"stopped\": \"(separated|round budget spent|time budget spent)\".*\"ci_s\": .*\"tie\": (true|false),\n +\"tied\": ."
  ARGS ${tie_args} --format json)
ordo_cli_check(bench_cheapest_tie_without_rounds STATUS 0
  STDOUT "\ncheapest   to reach error 1e-06 on kepler, tie between (arkode-erk|cvode-adams) at rtol=1e-0[67] \\([^)]+ s\\) and (arkode-erk|cvode-adams) at rtol=1e-0[67] \\([^)]+ s\\): not separated by more than 5% after 0 interleaved rounds"
  ARGS ${tie_args} --tie-rounds 0)
ordo_cli_check(bench_tie_margin_bad STATUS 2
  STDERR "^ordo bench: --tie-margin: must be in \\[0, 1\\] \\(got 2\\)\n$"
  ARGS ${tie_args} --tie-margin 2)
ordo_cli_check(bench_tie_rounds_bad STATUS 2
  STDERR "^ordo bench: --tie-rounds: must be an integer in \\[0, 100000\\] \\(got -1\\)\n$"
  ARGS ${tie_args} --tie-rounds -1)

# `ordo bench --sweep`: the JSON shape of docs/bench.md, the CSV header, the crossover line, and
# bad sweep flags as one line naming the flag, status 2.
set(crossover_args bench --problem harmonic --methods euler,rk4 --dts 1e-2,5e-3
                   --sweep k=1:9:3 --repeat 1 --warmup 0)
ordo_cli_check(bench_sweep_json STATUS 0
  JSON_KEYS problem,sweeps,target_errors,machine,provenance,grid,crossover,time
  STDOUT "\"answers\": .\n +{\n +\"cheapest\": {\n +\"confirmed\": (null|{[^}]*}),\n +\"error\": [0-9.e+-]+,\n +\"kind\": \"explicit\",\n +\"median_s\": [0-9.e+-]+,\n +\"method\": \"rk4\""
  ARGS ${crossover_args} --format json)
ordo_cli_check(bench_sweep_csv STATUS 0
  STDOUT "^k,target_error,method,setting,kind,error,median_s,runner_up,runner_up_setting,runner_up_kind,runner_up_error,runner_up_median_s,over_budget,tie\n1,0.0001,rk4,dt=0.0"
  ARGS ${crossover_args} --format csv)
ordo_cli_check(bench_sweep_table STATUS 0
  STDOUT "\ncrossover  along k:\n  error <= 1.000e-04: explicit at every k \\(k=1 E, k=3 E, k=9 E\\)\n"
  ARGS ${crossover_args})
ordo_cli_check(bench_sweep_bad STATUS 2
  STDERR "^ordo bench: --sweep: expected KEY=LO:HI:N, e.g. k=1e2:1e6:9 \\(got 'k=1:9'\\)\n$"
  ARGS bench --problem harmonic --methods rk4 --sweep k=1:9)
ordo_cli_check(bench_sweep_unknown_key STATUS 2
  STDERR "^ordo bench: --sweep: 'c' is not a parameter of harmonic \\(known: k, m\\)\n$"
  ARGS bench --problem harmonic --methods rk4 --sweep c=1:9:3)
ordo_cli_check(bench_sweep_errors_without_sweep STATUS 2
  STDERR "^ordo bench: --sweep-errors: only with --sweep\n$"
  ARGS bench --problem harmonic --methods rk4 --sweep-errors 1e-4)
ordo_cli_check(bench_sweep_with_target_error STATUS 2
  STDERR "^ordo bench: --target-error: not with --sweep \\(use --sweep-errors\\)\n$"
  ARGS bench --problem harmonic --methods rk4 --sweep k=1:9:3 --target-error 1e-4)
ordo_cli_check(bench_sweep_bad_errors STATUS 2
  STDERR "^ordo bench: --sweep-errors: must be > 0 \\(got -1\\)\n$"
  ARGS bench --problem harmonic --methods rk4 --sweep k=1:9:3 --sweep-errors 1e-4,-1)

# --jobs: the same report with 1 and 2 threads apart from timing (check_jobs.cmake), and the
# one reader's message in every command that has it.
function(ordo_jobs_check name)
  add_test(NAME apps.jobs.${name}
    COMMAND ${CMAKE_COMMAND} -DJOBS=2 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_jobs.cmake
            -- $<TARGET_FILE:ordo_cli> ${ARGN} --format json
    WORKING_DIRECTORY ${ordo_cli_work_dir})
  set_tests_properties(apps.jobs.${name} PROPERTIES LABELS apps TIMEOUT 120)
endfunction()
ordo_jobs_check(converge converge --problem harmonic --methods euler,rk4,verlet,cvode-bdf
  --dt0 0.05 --levels 4 --reference sundials)
# One unit per method side by side, the later ones waiting for the first's reference.
ordo_jobs_check(converge_units converge --problem harmonic --methods euler,rk4,verlet,midpoint
  --dt0 0.05 --levels 4 --reference sundials)
ordo_jobs_check(bench bench --problem harmonic --methods rk4,verlet,cvode-bdf --reference sundials
  --repeat 1 --warmup 0)
ordo_jobs_check(bench_sweep bench --problem harmonic --methods rk4,cvode-bdf --sweep k=1:100:3
  --repeat 1 --warmup 0)
ordo_jobs_check(stability stability --problem harmonic --param k=1e4
  --methods rk4,symplectic-euler,verlet,cvode-bdf --sweep k=1e2:1e4:3)
# --results FILE, then --resume FILE after its first line: the same report, and an existing
# --results refused (check_jobs.cmake -DRESULTS). Converge as one unit per method, the reference
# computed by the first and found in the cache by the others; and as one unit (mixed kinds).
function(ordo_resume_check name)
  add_test(NAME apps.resume.${name}
    COMMAND ${CMAKE_COMMAND} -DRESULTS=resume_${name}.jsonl
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_jobs.cmake
            -- $<TARGET_FILE:ordo_cli> ${ARGN} --format json
    WORKING_DIRECTORY ${ordo_cli_work_dir})
  set_tests_properties(apps.resume.${name} PROPERTIES LABELS apps TIMEOUT 120)
endfunction()
ordo_resume_check(converge converge --problem harmonic --methods euler,rk4,verlet
  --dt0 0.05 --levels 4 --reference sundials --trace resume_trace.csv --trace-method rk4)
ordo_resume_check(converge_one_unit converge --problem harmonic --methods rk4,cvode-bdf
  --dt0 0.05 --levels 3 --reference precise)
ordo_resume_check(stability stability --problem harmonic --param k=1e4
  --methods rk4,verlet,cvode-bdf --sweep k=1e2:1e4:3)
ordo_resume_check(stability_one_unit stability --problem harmonic --methods rk4,cvode-bdf)
foreach(command converge bench stability)
  set(sweep "")
  if(NOT command STREQUAL "stability")
    set(sweep --dts 0.1,0.05)
  endif()
  ordo_cli_check(${command}_jobs_out_of_range STATUS 2
    STDERR "^ordo ${command}: --jobs: must be an integer in \\[1, 256\\] \\(got 0\\)\n$"
    ARGS ${command} --problem harmonic --methods rk4 ${sweep} --jobs 0)
endforeach()

# The bad-input corpus of issue 12 (tests/bad_inputs/cases.toml): one test per case, run by
# run_case.py (Python >= 3.11 for tomllib); a case marked `pending` is reported as skipped while
# it fails (it waits for a fix on the library side).
find_package(Python3 3.11 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  set(ordo_bad_inputs ${PROJECT_SOURCE_DIR}/tests/bad_inputs)
  set(ordo_bad_input_sanitized "")
  if(ORDO_SANITIZE OR ORDO_TSAN)
    set(ordo_bad_input_sanitized --sanitized)
  endif()
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${ordo_bad_inputs}/cases.toml)
  file(STRINGS ${ordo_bad_inputs}/cases.toml ordo_bad_input_lines REGEX "^name = \"[^\"]+\"")
  foreach(line IN LISTS ordo_bad_input_lines)
    string(REGEX REPLACE "^name = \"([^\"]+)\".*" "\\1" case "${line}")
    add_test(NAME apps.bad_input.${case}
      COMMAND ${Python3_EXECUTABLE} ${ordo_bad_inputs}/run_case.py --ordo $<TARGET_FILE:ordo_cli>
              --cases ${ordo_bad_inputs}/cases.toml --case ${case} ${ordo_bad_input_sanitized})
    set_tests_properties(apps.bad_input.${case} PROPERTIES LABELS apps TIMEOUT 120
      SKIP_RETURN_CODE 77)
  endforeach()
  # Studies in units of work (docs/scaling.md): SIGTERM midway and --resume, --jobs 2, and
  # mpirun -n 2 each give the report of one uninterrupted process apart from timings
  # (tests/scaling/check_units.py). A 3 x 3 grid small enough for the sanitizer passes.
  # About 1 s in Release; the rank_dies check needs longer grid points (about 0.25 s each) to
  # kill rank 1 between them.
  set(ordo_units_study bench --problem membrane --param N=4 --t-end 0.05
      --methods rk4,verlet,cvode-bdf --dts 5e-4,2.5e-4 --tols 1e-4,1e-6
      --sweep k=1e3:1e5:3 --sweep c=0.01:1:3 --tie-budget 0.2 --format json)
  set(ordo_units_longer_study bench --problem membrane --param N=6 --t-end 0.1
      --methods rk4,verlet,cvode-bdf --sweep k=1e3:1e5:3 --sweep c=0.01:1:3 --tie-budget 0.2
      --format json)
  set(ordo_check_units ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/scaling/check_units.py)
  add_test(NAME apps.units.resume_after_sigterm
    COMMAND ${ordo_check_units} resume $<TARGET_FILE:ordo_cli> ${ordo_units_study})
  add_test(NAME apps.units.jobs_2
    COMMAND ${ordo_check_units} jobs $<TARGET_FILE:ordo_cli> ${ordo_units_study})
  add_test(NAME apps.units.reference_cache
    COMMAND ${ordo_check_units} cache $<TARGET_FILE:ordo_cli> ${ordo_units_study})
  set_tests_properties(apps.units.resume_after_sigterm apps.units.reference_cache PROPERTIES
    LABELS "apps;scaling" TIMEOUT 300)
  # Label fork-threads: two threads each forking measuring children. GCC 12's AddressSanitizer
  # allocator is not fork-safe with threads (a child blocks for ever on the allocator mutex that
  # the other thread held at the fork: seen in CI, the child in SizeClassAllocator64::
  # GetFromAllocator), so the sanitizer presets leave it out; glibc's malloc is fork-safe.
  set_tests_properties(apps.units.jobs_2 PROPERTIES LABELS "apps;scaling;fork-threads"
    TIMEOUT 300)
  if(ORDO_WITH_MPI AND MPIEXEC_EXECUTABLE)
    add_test(NAME apps.units.mpirun_2
      COMMAND ${ordo_check_units} mpi ${MPIEXEC_EXECUTABLE} $<TARGET_FILE:ordo_cli>
              ${ordo_units_study})
    add_test(NAME apps.units.mpi_rank_dies
      COMMAND ${ordo_check_units} rank_dies ${MPIEXEC_EXECUTABLE} $<TARGET_FILE:ordo_cli>
              ${ordo_units_longer_study})
    set_tests_properties(apps.units.mpirun_2 apps.units.mpi_rank_dies PROPERTIES
      LABELS "apps;scaling;mpi" TIMEOUT 300)
  endif()
else()
  message(STATUS "ordo: no Python >= 3.11, the bad-input corpus (apps.bad_input.*) is not run")
endif()
# Results files: refused before any work, nothing written.
ordo_cli_check(sweep_jobs_over_cores STATUS 2
  STDERR "^ordo bench: --jobs 256: timed runs take a core each, and this process may use [0-9]+ \\(sched_getaffinity\\); use --jobs [0-9]+ or fewer\n$"
  NO_FILES sweep-jobs.jsonl
  ARGS bench --problem harmonic --methods rk4 --dts 0.1 --sweep k=1:4:2 --jobs 256
       --results sweep-jobs.jsonl)
ordo_cli_check(results_exists STATUS 2
  STDERR "^ordo bench: --results: '[^']*README.md' exists \\(use --resume [^ ]*README.md to continue that study, or another name\\)\n$"
  ARGS bench --problem harmonic --methods rk4 --dts 0.1 --sweep k=1:4:2
       --results ${PROJECT_SOURCE_DIR}/README.md)
ordo_cli_check(resume_not_results STATUS 2
  STDERR "^ordo bench: --resume: [^ ]*CMakeLists.txt:1: not a JSON line"
  ARGS bench --problem harmonic --methods rk4 --dts 0.1 --sweep k=1:4:2
       --resume ${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt)
ordo_cli_check(resume_missing STATUS 2
  STDERR "^ordo bench: --resume: cannot read 'no-such.jsonl' \\(start with --results FILE\\)\n$"
  ARGS bench --problem harmonic --methods rk4 --dts 0.1 --sweep k=1:4:2 --resume no-such.jsonl)

# Issue 12, library side: budgets, NaN step sizes, underflowing sweeps, reference files of
# another problem, scene files too deep (each also has a library test).
set(ordo_fuzz_dir ${PROJECT_SOURCE_DIR}/fuzz/regressions)
ordo_cli_check(fixed_step_budget STATUS 1
  STDERR "^ordo run: rk4: reaching t = 10 from t = 0 with h = 0.01 takes 1000 steps, more than the step budget of 1 \\(max_steps\\)\n$"
  ARGS run --problem harmonic --method rk4 --dt 1e-2 --max-steps 1)
ordo_cli_check(cvode_nan_step STATUS 1 STDERR "the step size is not finite"
  ARGS run --problem harmonic --param k=1e300 --method cvode-bdf --max-steps 100)
ordo_cli_check(converge_refine_underflow STATUS 2 STDERR "^ordo converge: --refine: "
  ARGS converge --problem harmonic --methods rk4 --dt0 1e-2 --refine 1e300)
ordo_cli_check(reference_of_another_problem STATUS 2
  STDERR "made for problem 'kepler e=0.5', not for 'harmonic k=1 m=1'"
  ARGS converge --problem harmonic --methods rk4 --dt0 1e-2 --levels 3
       --reference ${ordo_fuzz_dir}/reference/other_problem.csv)
ordo_cli_check(scene_too_deep STATUS 2 STDERR "nested deeper than 32 levels"
  ARGS run --scene ${ordo_fuzz_dir}/scene/deep_dotted_key.toml --method rk4 --dt 1e-2)
