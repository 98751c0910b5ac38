include(Catch)
find_package(Python3 REQUIRED COMPONENTS Interpreter)

# Under root OpenMPI refuses to start without these; --oversubscribe lets 2 ranks share fewer cores.
set(CGC_MPIEXEC ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe)

# Unit tests: pure kernels and the oracle, one binary, every TEST_CASE its own ctest entry.
file(GLOB CGC_UNIT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
add_executable(cgc_unit ${CGC_UNIT_SOURCES})
target_link_libraries(cgc_unit PRIVATE cgc::cgc Catch2::Catch2 cgc_warnings)
catch_discover_tests(cgc_unit TEST_PREFIX "unit: ")
# Under the sanitizers' instrumentation GCC's -Wmaybe-uninitialized misfires in libstdc++'s
# <regex> (Catch2's runner, test_fields.cpp).
set(CGC_TEST_SANITIZE_OPTIONS $<$<BOOL:${CGC_SANITIZE}>:-Wno-maybe-uninitialized>)
target_compile_options(cgc_unit PRIVATE ${CGC_TEST_SANITIZE_OPTIONS})

# MPI tests: their own main (PetscInitialize/Finalize), every TEST_CASE its own ctest entry on 1
# and on 2 ranks ("mpi 2: <case>"), so that ctest names the case that failed and runs cases side
# by side. The names are read from the sources at configure time (running an MPI binary at build
# time, as catch_discover_tests does, would need mpiexec there); "mpi: every test case has its
# entries" checks them against the binary's own list.
file(GLOB CGC_MPI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mpi/*.cpp)
add_executable(cgc_mpi ${CGC_MPI_SOURCES})
target_link_libraries(cgc_mpi PRIVATE cgc::cgc Catch2::Catch2 cgc_warnings)
target_compile_options(cgc_mpi PRIVATE ${CGC_TEST_SANITIZE_OPTIONS})
# (A name's ";" would split CMake's lists: it is carried as "<semicolon>" until the test is added.)
set(CGC_MPI_CASES "")
foreach(source ${CGC_MPI_SOURCES})
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${source})  # a new case: reconfigure
  file(READ ${source} text)
  string(REPLACE ";" "<semicolon>" text "${text}")
  string(REGEX MATCHALL "TEST_CASE\\(\"[^\"]*\"" declarations "${text}")
  foreach(declaration ${declarations})
    string(REGEX REPLACE "^TEST_CASE\\(\"(.*)\"$" "\\1" name "${declaration}")
    list(APPEND CGC_MPI_CASES "${name}")
  endforeach()
endforeach()
# OpenMPI polls for messages at full speed while it waits; with more ranks than free cores (two
# cases side by side, or other jobs on the machine) the waiting rank takes the core from the
# working one. Yielding when idle gives it back. And OpenMPI binds the ranks of each job to cores
# from core 0 on: two 1-rank cases side by side (ctest -j) would share core 0, the other idle.
set(CGC_MPI_ENVIRONMENT
    "OMPI_MCA_rmaps_base_oversubscribe=1;OMPI_MCA_mpi_yield_when_idle=1;OMPI_MCA_hwloc_base_binding_policy=none")
# (Run from the build directory: with ccache's CCACHE_BASEDIR, __FILE__ is relative to it, and
# test_gmsh.cpp finds data/meshes/ from __FILE__.)
foreach(case ${CGC_MPI_CASES})
  string(REPLACE "<semicolon>" "\\;" spec "${case}")  # a Catch2 test spec: its commas and brackets escaped
  foreach(char , [)
    string(REPLACE "${char}" "\\${char}" spec "${spec}")
  endforeach()
  string(REPLACE "<semicolon>" ";" case "${case}")
  foreach(np 1 2)
    # -w NoTests: a spec that matches no case fails instead of passing with nothing run.
    add_test(NAME "mpi ${np}: ${case}"
             COMMAND ${CGC_MPIEXEC} -n ${np} $<TARGET_FILE:cgc_mpi> "${spec}" -w NoTests
             WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
    set_tests_properties("mpi ${np}: ${case}" PROPERTIES PROCESSORS ${np} ENVIRONMENT "${CGC_MPI_ENVIRONMENT}")
  endforeach()
endforeach()
string(REPLACE ";" "\n" CGC_MPI_CASE_LINES "${CGC_MPI_CASES}")
string(REPLACE "<semicolon>" ";" CGC_MPI_CASE_LINES "${CGC_MPI_CASE_LINES}")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/mpi_cases.txt "${CGC_MPI_CASE_LINES}\n")
add_test(NAME "mpi: every test case has its entries"
         COMMAND ${CMAKE_COMMAND} -DBINARY=$<TARGET_FILE:cgc_mpi> -DCASES=${CMAKE_CURRENT_BINARY_DIR}/mpi_cases.txt
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/mpi/expect_cases.cmake)
set_tests_properties("mpi: every test case has its entries" PROPERTIES ENVIRONMENT "${CGC_MPI_ENVIRONMENT}")

# The installed package must serve a downstream CMake project.
add_test(NAME "install: downstream find_package(cgc)"
         COMMAND ${CMAKE_COMMAND}
           -DCGC_BUILD_DIR=${PROJECT_BINARY_DIR}
           -DDOWNSTREAM_SOURCE=${CMAKE_CURRENT_SOURCE_DIR}/downstream
           -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/downstream
           -P ${CMAKE_CURRENT_SOURCE_DIR}/downstream/run.cmake)

# Bad input is refused in one line naming the parameter, with exit status 1, before any result:
# cgc_refusal_test(app name message "-option|value..." [OUTPUT dir] [PREPARE "command|args..."]),
# tests/cli/expect_refusal.cmake.
function(cgc_refusal_test app name message)
  cmake_parse_arguments(PARSE_ARGV 3 T "" "OUTPUT;PREPARE" "")
  add_test(NAME "cli: ${app} refuses ${name}"
           COMMAND ${CMAKE_COMMAND} -DAPP=$<TARGET_FILE:${app}> "-DARGS=${T_UNPARSED_ARGUMENTS}" "-DMESSAGE=${message}"
                   "-DOUTPUT=${T_OUTPUT}" "-DPREPARE=${T_PREPARE}"
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/cli/${app}_${name} -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect_refusal.cmake)
endfunction()
cgc_refusal_test(indent negative_gamma_w "-gamma_w (E/w0) must be > 0" "-gamma_w|-1")
cgc_refusal_test(indent incompressible_nu "-nu must be in (-1, 0.5)" "-nu|0.5")
cgc_refusal_test(indent unknown_option "unknown option -bogus" "-bogus|1")
cgc_refusal_test(indent one_element_mesh "-mesh must be coarse, fine or a number" "-mesh|1")
cgc_refusal_test(indent unknown_indenter "-indenter must be pyramid or cone" "-indenter|sphere")
cgc_refusal_test(indent unknown_far_side "-far_side must be free, roller or clamped, got hinged" "-far_side|hinged")
cgc_refusal_test(indent narrow_segment "-segment (the segment's half-width, R0) must be in [1, 20], got 0.5" "-segment|0.5")
cgc_refusal_test(indent segment_inside_fine_zone "-fine_extent must be in (0, -segment] R0, got 1.5" "-segment|1.2")
cgc_refusal_test(indent refine_h_not_resolving_r0 "-refine_h (the finest element size, r0) must be 0 (off) or in [0.05, 1] to resolve r0, got 2" "-refine_h|2")
cgc_refusal_test(indent refine_depth_beyond_film "-refine_depth (R0) must hold one element of -refine_h and lie within the film (< 1), got 1.2" "-refine_h|0.5|-refine_depth|1.2")
cgc_refusal_test(indent refine_radius_beyond_segment "-refine_radius must be in (0, -segment] R0, got 4" "-refine_h|0.5|-refine_radius|4")
cgc_refusal_test(indent mesh_too_large "-mesh / -refine_h / -refine_radius / -refine_depth / -segment: the film mesh would need some" "-mesh|60")
cgc_refusal_test(indent mesh_over_memory_limit "over -memory_limit 0.1 GB" "-indenter|cone|-memory_limit|0.1|-refine_h|0.1")
cgc_refusal_test(indent non_numeric_gamma_w "-gamma_w: Input string ten has no numeric value" "-gamma_w|ten")
cgc_refusal_test(indent unreadable_options_file "Unable to open YAML option file" "-options_file|missing.yaml")
cgc_refusal_test(indent resume_without_checkpoint "cannot read the checkpoint" "-resume")
cgc_refusal_test(indent negative_corrector_atol "-corrector_atol must be > 0 and finite" "-corrector_atol|-1e-5")
cgc_refusal_test(sphere negative_gamma_w "-gamma_w (E/w0) must be > 0" "-gamma_w|-1")
cgc_refusal_test(sphere incompressible_nu1 "-nu1" "-nu1|0.5")
cgc_refusal_test(sphere unknown_option "unknown option -bogus" "-bogus|1")
cgc_refusal_test(sphere mesh_not_resolving_r0 "-h (element size at contact) must be <= 2 r0" "-h|3")
cgc_refusal_test(sphere fine_depth_too_deep "-fine_depth (r0) must be 0 (the graded mesh) or in (0, R0 / 4], got 20" "-fine_depth|20")
cgc_refusal_test(sphere quadrature_not_resolving_r0 "-h / -quadrature (contact point spacing) must be <= 0.5 r0" "-h|2|-quadrature|1")
cgc_refusal_test(sphere unknown_formulation "-formulation must be SF or BF, got sf" "-formulation|sf")
cgc_refusal_test(sphere unknown_projection "-projection must be closest or normal_field, got nearest" "-projection|nearest")
cgc_refusal_test(sphere unknown_partitioner "-partitioner must be metis, ptscotch or simple" "-partitioner|parmetis")
cgc_refusal_test(sphere unreadable_options_file "Unable to open options file missing.txt" "-options_file|missing.txt")
cgc_refusal_test(sphere unknown_path "-path must be trace, jump or auto, got jumps" "-path|jumps")
cgc_refusal_test(sphere small_body_force "-kinematics small (the linear theory) is built for -formulation SF only" "-kinematics|small|-formulation|BF")
cgc_refusal_test(sphere unknown_densities "-densities must be current or reference, got curent" "-densities|curent")
# A checkpoint damaged or of another cgc, an earlier run's results beside it left as they were.
set(short_cone "-indenter|cone|-mesh|4|-quadrature|13|-max_steps|3|-checkpoint_interval|0")
foreach(kind truncated other_version)
  set(expected "the checkpoint out/checkpoint.bin is truncated")
  if(kind STREQUAL other_version)
    set(expected "the checkpoint out/checkpoint.bin is of format 9, written by another version of cgc")
  endif()
  cgc_refusal_test(indent ${kind}_checkpoint "${expected}" "${short_cone}|-resume" OUTPUT out
                   PREPARE "${Python3_EXECUTABLE}|${CMAKE_CURRENT_SOURCE_DIR}/cli/make_checkpoint.py|$<TARGET_FILE:indent>|out|${kind}|${short_cone}")
endforeach()
set(options_files ${CMAKE_CURRENT_SOURCE_DIR}/cli/unparsable_options)
cgc_refusal_test(indent unparsable_yaml_options_file "unparsable_options.yaml: YAML parser loading error" "-options_file|${options_files}.yaml")
cgc_refusal_test(indent unparsable_options_file "Unknown first token in options file ${options_files}.txt line 2" "-options_file|${options_files}.txt")
cgc_refusal_test(indent nan_gamma_w "-gamma_w must be a finite number, got nan" "-gamma_w|nan")
cgc_refusal_test(indent infinite_azimuth "-azimuth must be a finite number, got inf" "-azimuth|inf")
cgc_refusal_test(indent overflowing_u_max "-u_max must be a finite number, got 1e999" "-u_max|1e999")
cgc_refusal_test(indent gap_inside_the_law "-gap (initial gap, R0) must be in [r0/R0, 0.5)" "-gap|0.02")
cgc_refusal_test(indent cutoff_inside_the_law "-cutoff (law cut-off, in r0) must be > 2" "-cutoff|0.9")
# (Tests run as root, for whom no permission is missing: a path under a regular file cannot be made.)
cgc_refusal_test(indent unwritable_output_dir "cannot create the output directory /etc/passwd/x: Not a directory" "" OUTPUT /etc/passwd/x)
cgc_refusal_test(sphere unwritable_output_dir "cannot create the output directory /etc/passwd/x: Not a directory" "" OUTPUT /etc/passwd/x)
cgc_refusal_test(sphere infinite_lambda "-lambda must be a finite number, got inf" "-lambda|inf")
cgc_refusal_test(sphere nan_in_a_list "-record_a must be a finite number, got nan" "-record_a|0.1,nan")
cgc_refusal_test(sphere third_order "-order (of the elements) must be 1 (Q1P0) or 2 (Q2P1)" "-order|3")
cgc_refusal_test(sphere second_order_body_force "-order 2 (Q2P1) is built for -formulation SF only" "-order|2|-formulation|BF")
cgc_refusal_test(sphere second_order_linear_two_bodies "-order 2 (Q2P1) meets the deformable block with -kinematics finite only (the linear theory's pairing is of order 1)" "-order|2|-kinematics|small")
cgc_refusal_test(sphere second_order_closest_point "-order 2 (Q2P1) meets the deformable block along the normal field only (-projection normal_field): the closest point on curved segments is not built" "-order|2|-projection|closest")
cgc_refusal_test(indent second_order_pyramid "-order 2 (Q2P1) is axisymmetric: it needs -indenter cone" "-order|2")
cgc_refusal_test(maugis nan_gamma_w "-gamma_w must be a finite number, got nan" "-gamma_w|nan")
cgc_refusal_test(maugis unwritable_output_dir "cannot create the output directory /etc/passwd/x: Not a directory" "" OUTPUT /etc/passwd/x)
cgc_refusal_test(maugis negative_lambda "-lambda must be > 0" "-lambda|-1")
cgc_refusal_test(maugis unknown_option "unknown option -bogus" "-bogus|1")
cgc_refusal_test(maugis infinite_stress_unit "-E1 must be > 0 and finite" "-E1|inf")
cgc_refusal_test(maugis radius_twice "give -R or -gamma_l, not both" "-R|10|-gamma_l|10")
cgc_refusal_test(halfspace too_few_rings "-rings must be in [50, 4000]" "-rings|10")
cgc_refusal_test(halfspace unknown_profile "-profile must be sphere or paraboloid, got cone" "-profile|cone")
cgc_refusal_test(halfspace sphere_option_checked "-nu1" "-nu1|0.5")

# -help lists the options with their defaults and stops before the case runs.
function(cgc_help_test app option)
  add_test(NAME "cli: ${app} -help lists its options and stops"
           COMMAND ${CMAKE_COMMAND} -DAPP=$<TARGET_FILE:${app}> "-DOPTION=${option}"
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/cli/${app}_help -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect_help.cmake)
endfunction()
cgc_help_test(indent "-gamma_w <1000.")
cgc_help_test(sphere "-gamma_w <11.55")
cgc_help_test(maugis "-lambda <1.3")
cgc_help_test(halfspace "-rings <now 400")
# apps/sphere with no options runs the scene of data/sphere.yaml (its defaults, key by key).
add_test(NAME "cli: sphere defaults are data/sphere.yaml's"
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/defaults_match.py $<TARGET_FILE:sphere>
                 ${PROJECT_SOURCE_DIR}/data/sphere.yaml ${CMAKE_CURRENT_BINARY_DIR})

# A run resumed where it stopped (at its -max_steps) is not warned of options it never set.
add_test(NAME "cli: indent resumed at its max_steps warns of nothing"
         COMMAND ${CMAKE_COMMAND} -DAPP=$<TARGET_FILE:indent> -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/cli/quiet_resume
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect_quiet_resume.cmake)

# The layering rule of docs/architecture.md: a layer includes only the layers below it.
add_test(NAME "layers: each includes only those below it"
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check_layers.py ${PROJECT_SOURCE_DIR})

# A run killed by SIGKILL mid-path leaves whole CSV rows, no summary, a checkpoint of its last
# state or the one before; resumed, it reports the states of the run never killed.
add_test(NAME "kill: a run killed by SIGKILL mid-path resumes to the states of one never killed"
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/kill_resume.py $<TARGET_FILE:indent>
                 ${CMAKE_CURRENT_BINARY_DIR}/kill_resume)
set_tests_properties("kill: a run killed by SIGKILL mid-path resumes to the states of one never killed" PROPERTIES TIMEOUT 600)

# The hard-case matrix's tiny set (bench/hard_cases.py): the strongest adhesion and nu nearest 1/2
# on tiny meshes, each run completed or stopped with its reason, its curve whole and finite, its
# summary and checkpoint kept.
add_test(NAME "hard cases: each tiny case completes or stops with a diagnosis, keeping its curve"
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/bench/hard_cases.py --build ${PROJECT_BINARY_DIR}
                 --set tiny --work ${CMAKE_CURRENT_BINARY_DIR}/hard_cases)
set_tests_properties("hard cases: each tiny case completes or stops with a diagnosis, keeping its curve" PROPERTIES
                     TIMEOUT 2400 ENVIRONMENT "${CGC_MPI_ENVIRONMENT}")
