find_package(GTest REQUIRED)
include(GoogleTest)
# One executable per test file: tests/test_<name>.cpp -> test_<name>. Files named
# test_crosscheck_<code>.cpp hold sphlub to reference data made by another code: label
# `crosscheck`, run against data/reference/ (stored) and, when that code is installed, against a
# set regenerated with a fresh seed in the build tree (live).
file(GLOB SPHLUB_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${SPHLUB_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE sphlub::core sphlub_reference sphlub_validation
    nlohmann_json::nlohmann_json
    GTest::gtest GTest::gtest_main sphlub_warnings sphlub_sanitizers)
  target_compile_definitions(${name} PRIVATE SPHLUB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SPHLUB_BINARY="$<TARGET_FILE:sphlub>")
  if(OpenMP_CXX_FOUND)
    target_link_libraries(${name} PRIVATE OpenMP::OpenMP_CXX)  # test_sph sets thread counts
  endif()
  add_dependencies(${name} sphlub)
  if(name MATCHES "^test_crosscheck_(.*)$")
    set(code ${CMAKE_MATCH_1})
    # Stored reference files.
    add_test(NAME crosscheck_stored_${code} COMMAND ${name})
    set_tests_properties(crosscheck_stored_${code} PROPERTIES LABELS crosscheck TIMEOUT 600
      ENVIRONMENT "SPHLUB_CROSSCHECK_DIR=${PROJECT_SOURCE_DIR}/data/reference")
    # Live: regenerate a small set with a fresh seed, then compare the same way.
    if(TARGET sphlub_ref_${code})
      set(live_dir ${CMAKE_BINARY_DIR}/crosscheck_live/${code})
      add_test(NAME crosscheck_live_${code}_generate
        COMMAND ${CMAKE_COMMAND} -E env LD_LIBRARY_PATH=/usr/lib/x86_64-linux-gnu/openmm
                $<TARGET_FILE:sphlub_ref_${code}> --live --seed random --out-dir ${live_dir})
      set_tests_properties(crosscheck_live_${code}_generate PROPERTIES LABELS crosscheck
        TIMEOUT 900 FIXTURES_SETUP live_${code})
      add_test(NAME crosscheck_live_${code} COMMAND ${name})
      set_tests_properties(crosscheck_live_${code} PROPERTIES LABELS crosscheck TIMEOUT 600
        ENVIRONMENT "SPHLUB_CROSSCHECK_DIR=${live_dir}" FIXTURES_REQUIRED live_${code})
    endif()
  else()
    # one OpenMP thread per test: ctest runs them side by side (tests of thread counts set
    # their own)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit TIMEOUT 1500
      ENVIRONMENT OMP_NUM_THREADS=1)
  endif()
endforeach()

# The SPH tests again with the narrower SIMD passes and list scans (SPHLUB_FLUID_SIMD=4: AVX2,
# =2: SSE2 passes and the scalar scan; the default takes the widest the CPU has, AVX-512 where
# present), each against the same brute-force oracles and scalar loop.
foreach(isa 4 2)
  add_test(NAME test_sph_simd${isa} COMMAND test_sph)
  set_tests_properties(test_sph_simd${isa} PROPERTIES LABELS unit TIMEOUT 600
    ENVIRONMENT "OMP_NUM_THREADS=1;SPHLUB_FLUID_SIMD=${isa}")
endforeach()

# The user-facing LAMMPS cross-check of README ("Cross-checking a configuration with LAMMPS"),
# run end to end when LAMMPS's `lmp` is installed.
find_program(SPHLUB_LMP lmp)
if(SPHLUB_LMP)
  add_test(NAME crosscheck_example_lammps
    COMMAND bash ${PROJECT_SOURCE_DIR}/data/examples/lammps_crosscheck/run_example.sh
            $<TARGET_FILE:sphlub> ${CMAKE_BINARY_DIR}/crosscheck_example)
  set_tests_properties(crosscheck_example_lammps PROPERTIES LABELS crosscheck TIMEOUT 300)
endif()

# Real clients of the run outputs (label `clients`): h5py checks the H5MD layout, MDAnalysis reads
# the trajectory, ParaView (pvpython under Xvfb) opens the XDMF and renders a PNG, and
# `sphlub plot` draws the run with matplotlib. Each runs when its Debian package is present
# (scripts/setup_deps.sh installs them) on one short run made by the fixture below.
set(SPHLUB_PY /usr/bin/python3)
function(sphlub_python_has module out)
  execute_process(COMMAND ${SPHLUB_PY} -c "import ${module}" RESULT_VARIABLE rc OUTPUT_QUIET
                  ERROR_QUIET)
  if(rc EQUAL 0)
    set(${out} ON PARENT_SCOPE)
  else()
    set(${out} OFF PARENT_SCOPE)
  endif()
endfunction()
set(clients_dir ${CMAKE_BINARY_DIR}/clients_run)
add_test(NAME clients_make_run
  COMMAND ${CMAKE_COMMAND} -E env $<TARGET_FILE:sphlub> run ld_thinning --out ${clients_dir}
          --set run.strain=0.2 --set run.transient_strain=0.05 --set output.trajectory_every=100
          --set output.progress=false)
set_tests_properties(clients_make_run PROPERTIES LABELS clients TIMEOUT 300
  FIXTURES_SETUP clients_run)
sphlub_python_has(h5py SPHLUB_HAVE_H5PY)
sphlub_python_has(MDAnalysis SPHLUB_HAVE_MDA)
sphlub_python_has(matplotlib SPHLUB_HAVE_MPL)
find_program(SPHLUB_PVPYTHON pvpython)
find_program(SPHLUB_XVFB Xvfb)
message(STATUS "sphlub: clients h5py ${SPHLUB_HAVE_H5PY}, MDAnalysis ${SPHLUB_HAVE_MDA}, "
               "matplotlib ${SPHLUB_HAVE_MPL}, pvpython ${SPHLUB_PVPYTHON}")
set(clients_src ${CMAKE_CURRENT_SOURCE_DIR}/clients)
if(SPHLUB_HAVE_H5PY)
  add_test(NAME clients_h5md_layout COMMAND ${SPHLUB_PY} ${clients_src}/check_h5md.py ${clients_dir})
  set_tests_properties(clients_h5md_layout PROPERTIES LABELS clients FIXTURES_REQUIRED clients_run)
endif()
if(SPHLUB_HAVE_H5PY AND SPHLUB_HAVE_MDA)
  add_test(NAME clients_mdanalysis
    COMMAND ${SPHLUB_PY} ${clients_src}/check_mdanalysis.py ${clients_dir})
  set_tests_properties(clients_mdanalysis PROPERTIES LABELS clients FIXTURES_REQUIRED clients_run)
endif()
if(SPHLUB_PVPYTHON AND SPHLUB_XVFB AND SPHLUB_HAVE_H5PY)
  # pvpython needs an X server to render: its own Xvfb with a 24-bit screen (GLX), started and
  # awaited by with_xvfb.sh (issue 18: xvfb-run -a raced on a loaded machine)
  add_test(NAME clients_paraview
    COMMAND bash ${clients_src}/with_xvfb.sh ${SPHLUB_PVPYTHON}
            ${clients_src}/check_paraview.py ${clients_dir})
  set_tests_properties(clients_paraview PROPERTIES LABELS clients TIMEOUT 300
    FIXTURES_REQUIRED clients_run)
endif()
# The same clients on a short run of the SPH fluid alone (sph_couette: /particles/fluid with the
# wall particles; frames at steps 0, 20, 40).
set(clients_fluid_dir ${CMAKE_BINARY_DIR}/clients_fluid_run)
add_test(NAME clients_make_fluid_run
  COMMAND $<TARGET_FILE:sphlub> run sph_couette --quiet --out ${clients_fluid_dir}
          --set run.steps=40 --set output.trajectory_every=20)
set_tests_properties(clients_make_fluid_run PROPERTIES LABELS clients TIMEOUT 300
  FIXTURES_SETUP clients_fluid_run)
if(SPHLUB_HAVE_H5PY)
  add_test(NAME clients_h5md_fluid
    COMMAND ${SPHLUB_PY} ${clients_src}/check_h5md_fluid.py ${clients_fluid_dir} 0,20,40)
  set_tests_properties(clients_h5md_fluid PROPERTIES LABELS clients
    FIXTURES_REQUIRED clients_fluid_run)
endif()
if(SPHLUB_PVPYTHON AND SPHLUB_XVFB AND SPHLUB_HAVE_H5PY)
  add_test(NAME clients_paraview_fluid
    COMMAND bash ${clients_src}/with_xvfb.sh ${SPHLUB_PVPYTHON}
            ${clients_src}/check_paraview_fluid.py ${clients_fluid_dir})
  set_tests_properties(clients_paraview_fluid PROPERTIES LABELS clients TIMEOUT 300
    FIXTURES_REQUIRED clients_fluid_run)
endif()
if(SPHLUB_HAVE_H5PY)
  add_test(NAME clients_signals COMMAND bash ${clients_src}/check_signals.sh $<TARGET_FILE:sphlub>
                                        ${CMAKE_BINARY_DIR}/clients_signals)
  set_tests_properties(clients_signals PROPERTIES LABELS clients TIMEOUT 300)
endif()
if(SPHLUB_HAVE_MPL)
  add_test(NAME clients_plot COMMAND $<TARGET_FILE:sphlub> plot ${clients_dir})
  set_tests_properties(clients_plot PROPERTIES LABELS clients FIXTURES_REQUIRED clients_run
    PASS_REGULAR_EXPRESSION "gap_shear_rates.png")
  # the Stokes drag convergence plot of the committed full results, and its error on a bad file
  add_test(NAME clients_plot_stokes_drag
    COMMAND ${SPHLUB_PY} ${PROJECT_SOURCE_DIR}/scripts/plot_stokes_drag.py
            ${PROJECT_SOURCE_DIR}/validation/results/sph_suspension_validation.json
            --out ${CMAKE_BINARY_DIR}/stokes_drag_convergence.png)
  set_tests_properties(clients_plot_stokes_drag PROPERTIES LABELS clients
    PASS_REGULAR_EXPRESSION "stokes_drag_convergence.png")
  add_test(NAME clients_plot_stokes_drag_bad_file
    COMMAND ${SPHLUB_PY} ${PROJECT_SOURCE_DIR}/scripts/plot_stokes_drag.py
            ${CMAKE_BINARY_DIR}/no_such_results.json)
  set_tests_properties(clients_plot_stokes_drag_bad_file PROPERTIES LABELS clients
    PASS_REGULAR_EXPRESSION "no_such_results.json: cannot read")
endif()
# A short run of the default scene (the SPH suspension) with frames at steps 0, 19, 38: the
# trajectory's two groups (h5py, MDAnalysis reads the spheres, ParaView both grids) and `sphlub plot`.
set(clients_susp_dir ${CMAKE_BINARY_DIR}/clients_suspension_run)
add_test(NAME clients_make_suspension_run
  COMMAND $<TARGET_FILE:sphlub> run --quiet --out ${clients_susp_dir}
          --set run.strain=0.05 --set run.transient_strain=0.02 --set output.trajectory_every=19)
set_tests_properties(clients_make_suspension_run PROPERTIES LABELS clients TIMEOUT 300
  FIXTURES_SETUP clients_suspension_run)
if(SPHLUB_HAVE_H5PY)
  add_test(NAME clients_h5md_suspension
    COMMAND ${SPHLUB_PY} ${clients_src}/check_h5md_suspension.py ${clients_susp_dir} 0,19,38)
  set_tests_properties(clients_h5md_suspension PROPERTIES LABELS clients
    FIXTURES_REQUIRED clients_suspension_run)
endif()
if(SPHLUB_HAVE_H5PY AND SPHLUB_HAVE_MDA)
  add_test(NAME clients_mdanalysis_suspension
    COMMAND ${SPHLUB_PY} ${clients_src}/check_mdanalysis.py ${clients_susp_dir})
  set_tests_properties(clients_mdanalysis_suspension PROPERTIES LABELS clients
    FIXTURES_REQUIRED clients_suspension_run)
endif()
if(SPHLUB_PVPYTHON AND SPHLUB_XVFB AND SPHLUB_HAVE_H5PY)
  add_test(NAME clients_paraview_suspension
    COMMAND bash ${clients_src}/with_xvfb.sh ${SPHLUB_PVPYTHON}
            ${clients_src}/check_paraview_suspension.py ${clients_susp_dir})
  set_tests_properties(clients_paraview_suspension PROPERTIES LABELS clients TIMEOUT 300
    FIXTURES_REQUIRED clients_suspension_run)
endif()
if(SPHLUB_HAVE_MPL)
  add_test(NAME clients_plot_suspension COMMAND $<TARGET_FILE:sphlub> plot ${clients_susp_dir})
  set_tests_properties(clients_plot_suspension PROPERTIES LABELS clients
    FIXTURES_REQUIRED clients_suspension_run PASS_REGULAR_EXPRESSION "profiles.png")
endif()

# The studies' campaign workflow (studies/Snakefile, issue 15): unit tests of the campaign
# definition and analysis, a dry run of the whole campaign (the DAG builds, every point is
# scheduled), and a tiny end-to-end study (seconds of simulation) with a resumed point.
add_test(NAME studies_analysis
         COMMAND ${SPHLUB_PY} ${CMAKE_SOURCE_DIR}/studies/tests/test_studies.py)
set_tests_properties(studies_analysis PROPERTIES LABELS studies TIMEOUT 120)
find_program(SPHLUB_SNAKEMAKE snakemake)
if(SPHLUB_SNAKEMAKE)
  set(studies_dir ${CMAKE_BINARY_DIR}/studies_test)
  add_test(NAME studies_dry_run
           COMMAND ${SPHLUB_SNAKEMAKE} -s ${CMAKE_SOURCE_DIR}/studies/Snakefile -n --quiet
                   --directory ${studies_dir}/dry
                   --config runs=${studies_dir}/dry/runs results=${studies_dir}/dry/results
                   -- all)
  set_tests_properties(studies_dry_run PROPERTIES LABELS studies TIMEOUT 300
                       PASS_REGULAR_EXPRESSION "point +[1-9][0-9][0-9]+ ")
  add_test(NAME studies_tiny
           COMMAND bash ${CMAKE_SOURCE_DIR}/studies/tests/run_tiny.sh $<TARGET_FILE:sphlub>
                   ${studies_dir}/tiny)
  set_tests_properties(studies_tiny PROPERTIES LABELS studies TIMEOUT 600
                       PASS_REGULAR_EXPRESSION "studies_tiny: ok")
else()
  # the setup script installs Debian's snakemake: its absence is a broken setup, not a skip
  add_test(NAME studies_snakemake_missing
           COMMAND ${CMAKE_COMMAND} -E echo "snakemake not found: run scripts/setup_deps.sh")
  set_tests_properties(studies_snakemake_missing PROPERTIES WILL_FAIL TRUE LABELS studies)
endif()
