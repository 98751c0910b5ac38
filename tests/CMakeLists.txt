include(Catch)

# Under root OpenMPI refuses to start without these; --oversubscribe lets 2 ranks share fewer cores.
set(CGC_MPIEXEC ${MPIEXEC_EXECUTABLE} --allow-run-as-root --oversubscribe)

# Unit tests: pure kernels and the oracle, one binary, every TEST_CASE its own ctest entry.
file(GLOB CGC_UNIT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
add_executable(cgc_unit ${CGC_UNIT_SOURCES})
target_link_libraries(cgc_unit PRIVATE cgc::cgc Catch2::Catch2 cgc_warnings)
catch_discover_tests(cgc_unit TEST_PREFIX "unit: ")

# MPI tests: their own main (PETSc initialise/finalise), run on 1 and on 2 ranks.
file(GLOB CGC_MPI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mpi/*.cpp)
add_executable(cgc_mpi ${CGC_MPI_SOURCES})
target_link_libraries(cgc_mpi PRIVATE cgc::cgc Catch2::Catch2 cgc_warnings)
# (Run from the build directory: with ccache's CCACHE_BASEDIR, __FILE__ is relative to it, and
# test_gmsh.cpp finds data/meshes/ from __FILE__.)
foreach(np 1 2)
  add_test(NAME "mpi: ${np} rank(s)"
           COMMAND ${CGC_MPIEXEC} -n ${np} $<TARGET_FILE:cgc_mpi> WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
  set_tests_properties("mpi: ${np} rank(s)" PROPERTIES PROCESSORS ${np}
                       ENVIRONMENT "OMPI_MCA_rmaps_base_oversubscribe=1")
endforeach()

# The installed package must serve a downstream CMake project.
add_test(NAME "install: downstream find_package(cgc)"
         COMMAND ${CMAKE_COMMAND}
           -DCGC_BUILD_DIR=${PROJECT_BINARY_DIR}
           -DDOWNSTREAM_SOURCE=${CMAKE_CURRENT_SOURCE_DIR}/downstream
           -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/downstream
           -P ${CMAKE_CURRENT_SOURCE_DIR}/downstream/run.cmake)

# Bad input is refused in one line naming the parameter, with a non-zero exit, before any result.
function(cgc_refusal_test app name message)
  add_test(NAME "cli: ${app} refuses ${name}"
           COMMAND ${CMAKE_COMMAND} -DAPP=$<TARGET_FILE:${app}> "-DARGS=${ARGN}" "-DMESSAGE=${message}"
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
cgc_refusal_test(indent non_numeric_gamma_w "-gamma_w: Input string ten has no numeric value" "-gamma_w|ten")
cgc_refusal_test(indent unreadable_options_file "Unable to open YAML option file" "-options_file|missing.yaml")
cgc_refusal_test(indent resume_without_checkpoint "cannot read the checkpoint" "-resume")
cgc_refusal_test(sphere negative_gamma_w "-gamma_w (E/w0) must be > 0" "-gamma_w|-1")
cgc_refusal_test(sphere incompressible_nu1 "-nu1" "-nu1|0.5")
cgc_refusal_test(sphere unknown_option "unknown option -bogus" "-bogus|1")
cgc_refusal_test(sphere mesh_not_resolving_r0 "-h (element size at contact) must be <= 2 r0" "-h|3")
cgc_refusal_test(sphere quadrature_not_resolving_r0 "-h / -quadrature (contact point spacing) must be <= 0.5 r0" "-h|2|-quadrature|1")
cgc_refusal_test(sphere unknown_formulation "-formulation must be SF or BF, got sf" "-formulation|sf")
cgc_refusal_test(sphere unknown_partitioner "-partitioner must be metis, ptscotch or simple" "-partitioner|parmetis")
cgc_refusal_test(sphere unreadable_options_file "Unable to open options file missing.txt" "-options_file|missing.txt")
cgc_refusal_test(sphere unknown_path "-path must be trace or jump, got jumps" "-path|jumps")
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

# The layering rule of docs/architecture.md: a layer includes only the layers below it.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME "layers: each includes only those below it"
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check_layers.py ${PROJECT_SOURCE_DIR})
