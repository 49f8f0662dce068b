cmake_minimum_required(VERSION 3.18)
project(winkrock VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(WR_WERROR "Treat warnings as errors" OFF)
option(WR_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(WR_FUZZ "Build the libFuzzer harnesses (clang; scripts/fuzz.sh)" OFF)
option(WR_MPI "winkrock sweep on MPI ranks (OpenMPI: Debian libopenmpi-dev)" OFF)

add_compile_options(-Wall -Wextra -Wshadow -Wno-unused-parameter)
if(WR_WERROR)
  add_compile_options(-Werror)
endif()
if(WR_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(WR_FUZZ)  # coverage instrumentation everywhere; the harnesses link libFuzzer's main
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# --- dependencies (Debian: libsundials-dev, libsuitesparse-dev, libyaml-dev)
find_package(SUNDIALS REQUIRED CONFIG)
find_path(KLU_INCLUDE_DIR klu.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(KLU_LIBRARY klu REQUIRED)
find_path(YAML_INCLUDE_DIR yaml.h REQUIRED)
find_library(YAML_LIBRARY yaml REQUIRED)
find_library(MATH_LIBRARY m REQUIRED)
# measured records and fitting (Debian: libcsv-dev, libmatio-dev, libnlopt-dev)
find_path(CSV_INCLUDE_DIR csv.h REQUIRED)
find_library(CSV_LIBRARY csv REQUIRED)
find_path(MATIO_INCLUDE_DIR matio.h REQUIRED)
find_library(MATIO_LIBRARY matio REQUIRED)
find_path(NLOPT_INCLUDE_DIR nlopt.h REQUIRED)
find_library(NLOPT_LIBRARY nlopt REQUIRED)
find_package(ZLIB REQUIRED) # a .mat file's compressed headers are checked before libmatio reads them
find_library(LAPACK_LIBRARY lapack REQUIRED)
find_library(BLAS_LIBRARY blas REQUIRED)
find_package(Threads REQUIRED) # diagnose screens the catalogue on the machine's cores

file(GLOB WR_LIB_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/*.c ${CMAKE_SOURCE_DIR}/src/effects/*.c)
add_library(winkrock ${WR_LIB_SOURCES})
target_include_directories(winkrock
  PUBLIC ${CMAKE_SOURCE_DIR}/include
  PRIVATE ${CMAKE_SOURCE_DIR}/src ${KLU_INCLUDE_DIR} ${YAML_INCLUDE_DIR}
          ${CSV_INCLUDE_DIR} ${MATIO_INCLUDE_DIR} ${NLOPT_INCLUDE_DIR})
target_link_libraries(winkrock PUBLIC
  SUNDIALS::idas_shared SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared
  SUNDIALS::sunmatrixsparse_shared SUNDIALS::sunlinsolklu_shared
  SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared
  ${KLU_LIBRARY} ${YAML_LIBRARY} ${CSV_LIBRARY} ${MATIO_LIBRARY} ${NLOPT_LIBRARY}
  ${LAPACK_LIBRARY} ${BLAS_LIBRARY} ${MATH_LIBRARY} ZLIB::ZLIB Threads::Threads)

file(GLOB WR_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/cli/*.c)
add_executable(winkrock_cli ${WR_CLI_SOURCES})
set_target_properties(winkrock_cli PROPERTIES OUTPUT_NAME winkrock)
# --plot runs plots/wrplot of this source tree (a build-time path, not committed)
set(WR_PLOTS_DIR ${CMAKE_SOURCE_DIR}/plots)
configure_file(${CMAKE_SOURCE_DIR}/cli/wr_paths.h.in ${CMAKE_BINARY_DIR}/generated/wr_paths.h @ONLY)
target_include_directories(winkrock_cli PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(winkrock_cli PRIVATE winkrock)
if(WR_MPI)  # the default build needs no MPI; cli/sweep_mpi.c only with it
  find_package(MPI REQUIRED COMPONENTS C)
  target_link_libraries(winkrock_cli PRIVATE MPI::MPI_C)
  target_compile_definitions(winkrock_cli PRIVATE WR_MPI=1)
else()
  list(REMOVE_ITEM WR_CLI_SOURCES ${CMAKE_SOURCE_DIR}/cli/sweep_mpi.c)
  set_property(TARGET winkrock_cli PROPERTY SOURCES ${WR_CLI_SOURCES})
endif()

enable_testing()
file(GLOB WR_TESTS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/test_*.c)
foreach(src ${WR_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR}/tests)
  target_link_libraries(${name} PRIVATE winkrock)
  add_test(NAME ${name} COMMAND ${name} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(${name} PROPERTIES TIMEOUT 300
    ENVIRONMENT "WR_CLI=$<TARGET_FILE:winkrock_cli>;WR_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
endforeach()
# the diagnose loop runs hundreds of models: release build only (scripts/test.sh
# skips the label under the sanitizers)
set_tests_properties(test_diagnose PROPERTIES LABELS slow TIMEOUT 1200)
# the sweep on MPI ranks (issue 15): only in a -DWR_MPI=ON build (scripts/test.sh
# builds one and runs this test in it)
if(WR_MPI)
  add_test(NAME sweep_mpi COMMAND test_sweep --mpi WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(sweep_mpi PROPERTIES TIMEOUT 300 ENVIRONMENT
    "WR_CLI=$<TARGET_FILE:winkrock_cli>;WR_SOURCE_DIR=${CMAKE_SOURCE_DIR};WR_MPIRUN=${MPIEXEC_EXECUTABLE};OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
endif()

# plots (issue 6): every figure script on small outputs, the missing-column
# messages, --plot; and the gallery's short run, so a broken script cannot land.
# Both need a Python 3 with matplotlib and numpy (scripts/setup.sh) and fail
# without one.
add_test(NAME test_plots COMMAND bash ${CMAKE_SOURCE_DIR}/tests/test_plots.sh
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(test_plots PROPERTIES TIMEOUT 300 ENVIRONMENT "WR_CLI=$<TARGET_FILE:winkrock_cli>")
# valgrind-clean (memcheck: no invalid access, no uninitialised use, no
# definite leak) for one run and one analyze, in the release build
find_program(VALGRIND valgrind)
if(VALGRIND AND NOT WR_SANITIZE AND NOT WR_FUZZ)
  set(vg ${VALGRIND} -q --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite)
  add_test(NAME valgrind_run COMMAND ${vg} $<TARGET_FILE:winkrock_cli> run cases/system1_cr_5p5kip_3pct.yaml
           --duration 0.25 --quiet --out ${CMAKE_BINARY_DIR}/valgrind-run WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  add_test(NAME valgrind_analyze COMMAND ${vg} $<TARGET_FILE:winkrock_cli> analyze fuzz/corpus/csv/cr_leds_tendon.csv
           --case cases/system1_cr_5p5kip_3pct.yaml --out ${CMAKE_BINARY_DIR}/valgrind-analyze
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(valgrind_run valgrind_analyze PROPERTIES TIMEOUT 600)
endif()
# the toe's and the foundation's compliance (pad.compliance) against the
# separately written study scripts/compliance_study.py (numpy, scipy, yaml)
if(NOT WR_SANITIZE AND NOT WR_FUZZ)
  add_test(NAME test_compliance COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/test_compliance.py
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(test_compliance PROPERTIES TIMEOUT 300 ENVIRONMENT "WR_CLI=$<TARGET_FILE:winkrock_cli>")
endif()
# the FE reference's closed-form checks (issue 12, scripts/fe.py --check):
# only where CalculiX (ccx) is installed; skipped otherwise (status 77)
if(NOT WR_SANITIZE AND NOT WR_FUZZ)
  add_test(NAME fe_check COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/fe.py --check
           --out ${CMAKE_BINARY_DIR}/fe-check WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(fe_check PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)
  # the explicit FE of the dynamic release (scripts/fe_release.py, numpy/scipy):
  # cantilever frequencies, the body's M, CG and I_o, the hold's statics and
  # energy through an impact, each against its closed form
  add_test(NAME fe_release_check COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/fe_release.py --check
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(fe_release_check PROPERTIES TIMEOUT 300)
endif()
if(NOT WR_SANITIZE)  # the gallery runs once, in the release build
  add_test(NAME gallery_short
           COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/gallery.sh ${CMAKE_BINARY_DIR}/gallery-short --short
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(gallery_short PROPERTIES TIMEOUT 900 ENVIRONMENT "WR_CLI=$<TARGET_FILE:winkrock_cli>")
endif()

# fuzzing (issue 11): each harness fuzz/fuzz_NAME.c is a libFuzzer target in
# a WR_FUZZ build (clang, scripts/fuzz.sh), and in every other build a replay
# of its corpus (the seeds and every input a fuzzer found) as a test
file(GLOB WR_FUZZERS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/fuzz/fuzz_*.c)
foreach(src ${WR_FUZZERS})
  get_filename_component(name ${src} NAME_WE)
  string(REPLACE "fuzz_" "" kind ${name})
  if(WR_FUZZ)
    add_executable(${name} ${src})
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  else()
    set(name replay_${kind})
    add_executable(${name} ${src} ${CMAKE_SOURCE_DIR}/fuzz/replay.c)
    set(corpus ${CMAKE_SOURCE_DIR}/fuzz/corpus/${kind})
    if(kind STREQUAL "case")
      list(APPEND corpus ${CMAKE_SOURCE_DIR}/cases)
    endif()
    add_test(NAME ${name} COMMAND ${name} ${corpus} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
    set_tests_properties(${name} PROPERTIES TIMEOUT 300)
  endif()
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/src)
  target_link_libraries(${name} PRIVATE winkrock)
endforeach()
