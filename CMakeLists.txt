# Builds LIGGGHTS 3.8.0 from its pristine upstream source with the slaking add-on
# styles of src-liggghts-addons/ compiled in. Upstream code is never vendored: it is
# fetched (Debian's source package, sha256-checked) or taken from a user's checkout,
# copied into the build tree, patched there and overlaid with our files.
cmake_minimum_required(VERSION 3.16)
project(SlakingDEM C CXX)

set(LIGGGHTS_SOURCE_DIR "" CACHE PATH
    "A LIGGGHTS-PUBLIC 3.8.0 checkout (the folder holding src/). Empty: fetch Debian's pristine tarball.")
set(LIGGGHTS_TARBALL "" CACHE FILEPATH
    "A local liggghts_3.8.0+repack1.orig.tar.xz to use instead of downloading it.")
set(LIGGGHTS_DOWNLOAD_DIR "$ENV{HOME}/.cache/slaking-dem" CACHE PATH
    "Where the downloaded tarball is cached between builds.")
option(SLAKING_NATIVE "Compile with -march=native (binaries are then not portable)" OFF)
option(SLAKING_UNIT_TESTS "Build the GoogleTest unit tests of the physics kernels" ON)
option(SLAKING_BENCH_BOND_LIST "Build bench/bond_list_floor, the floor of a bond list (issue 25)" OFF)
set(SLAKING_MODEL_WHITELIST ${CMAKE_CURRENT_SOURCE_DIR}/src-liggghts-addons/contact_models.whitelist
    CACHE STRING "The contact-model combinations to compile; 'upstream' for LIGGGHTS' generated default list")

set(LIGGGHTS_TARBALL_NAME liggghts_3.8.0+repack1.orig.tar.xz)
set(LIGGGHTS_TARBALL_SHA256 c18721d9a870c5170f03b91e4f1ffe13335c66ed1f0ff2c64ebd3be91c37867a)
set(ADDONS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/src-liggghts-addons)
set(WORK_SRC ${CMAKE_BINARY_DIR}/liggghts-src/src)

# ---------------------------------------------------------------- upstream source
if(LIGGGHTS_SOURCE_DIR)
  if(NOT EXISTS ${LIGGGHTS_SOURCE_DIR}/src/lammps.cpp OR NOT EXISTS ${LIGGGHTS_SOURCE_DIR}/src/pair_gran.h)
    message(FATAL_ERROR
      "LIGGGHTS_SOURCE_DIR='${LIGGGHTS_SOURCE_DIR}' is not a LIGGGHTS-PUBLIC checkout: "
      "it has no src/lammps.cpp and src/pair_gran.h.\n"
      "Point it at the top folder of a LIGGGHTS-PUBLIC 3.8.0 clone, or leave it empty to "
      "download Debian's pristine source.")
  endif()
  set(UPSTREAM_SRC ${LIGGGHTS_SOURCE_DIR}/src)
else()
  if(LIGGGHTS_TARBALL)
    set(tarball ${LIGGGHTS_TARBALL})
    if(NOT EXISTS ${tarball})
      message(FATAL_ERROR "LIGGGHTS_TARBALL='${tarball}' does not exist.")
    endif()
  else()
    set(tarball ${LIGGGHTS_DOWNLOAD_DIR}/${LIGGGHTS_TARBALL_NAME})
    execute_process(
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/fetch-liggghts-source.sh ${LIGGGHTS_DOWNLOAD_DIR}
      RESULT_VARIABLE fetch_result)
    if(NOT fetch_result EQUAL 0)
      message(FATAL_ERROR
        "Could not download the LIGGGHTS source (see the messages above).\n"
        "Either download ${LIGGGHTS_TARBALL_NAME} yourself and pass -DLIGGGHTS_TARBALL=<file>, "
        "or pass -DLIGGGHTS_SOURCE_DIR=<LIGGGHTS-PUBLIC checkout>.")
    endif()
  endif()
  file(SHA256 ${tarball} actual_sha256)
  if(NOT actual_sha256 STREQUAL LIGGGHTS_TARBALL_SHA256)
    message(FATAL_ERROR
      "${tarball} has sha256 ${actual_sha256}, but the pristine LIGGGHTS 3.8.0 tarball has "
      "${LIGGGHTS_TARBALL_SHA256}.\n"
      "The file is corrupt or not the upstream release: delete it and configure again to "
      "download it anew, or pass -DLIGGGHTS_SOURCE_DIR=<LIGGGHTS-PUBLIC checkout>.")
  endif()
  set(unpacked ${CMAKE_BINARY_DIR}/upstream)
  if(NOT EXISTS ${unpacked}/LIGGGHTS-PUBLIC-3.8.0/src/lammps.cpp)
    file(REMOVE_RECURSE ${unpacked})
    file(MAKE_DIRECTORY ${unpacked})
    execute_process(COMMAND ${CMAKE_COMMAND} -E tar xf ${tarball}
                    WORKING_DIRECTORY ${unpacked} RESULT_VARIABLE untar_result)
    if(NOT untar_result EQUAL 0)
      message(FATAL_ERROR "Could not unpack ${tarball}.")
    endif()
  endif()
  set(UPSTREAM_SRC ${unpacked}/LIGGGHTS-PUBLIC-3.8.0/src)
endif()

# ------------------------------------------- working copy: patches, then our styles
file(GLOB PATCHES CONFIGURE_DEPENDS ${ADDONS_DIR}/patches/*.patch)
list(SORT PATCHES)
set(patch_key "${UPSTREAM_SRC}")
foreach(p ${PATCHES})
  file(SHA256 ${p} h)
  string(APPEND patch_key ";${h}")
endforeach()
string(SHA256 patch_key "${patch_key}")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PATCHES})

if(NOT EXISTS ${WORK_SRC}/.patched-${patch_key})
  message(STATUS "Preparing patched LIGGGHTS copy in ${WORK_SRC}")
  file(REMOVE_RECURSE ${CMAKE_BINARY_DIR}/liggghts-src)
  file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/liggghts-src)
  file(COPY ${UPSTREAM_SRC} DESTINATION ${CMAKE_BINARY_DIR}/liggghts-src
       PATTERN ".git" EXCLUDE PATTERN "Obj_*" EXCLUDE)
  find_program(PATCH_EXECUTABLE patch REQUIRED)
  foreach(p ${PATCHES})
    execute_process(COMMAND ${PATCH_EXECUTABLE} -p1 --batch --forward --silent -i ${p}
                    WORKING_DIRECTORY ${CMAKE_BINARY_DIR}/liggghts-src
                    RESULT_VARIABLE patch_result)
    if(NOT patch_result EQUAL 0)
      message(FATAL_ERROR "Patch ${p} does not apply to ${UPSTREAM_SRC}: is it LIGGGHTS 3.8.0?")
    endif()
  endforeach()
  file(TOUCH ${WORK_SRC}/.patched-${patch_key})
endif()

# Our styles: configure_file copies only on change and re-runs cmake when they change.
file(GLOB ADDON_FILES CONFIGURE_DEPENDS ${ADDONS_DIR}/*.h ${ADDONS_DIR}/*.cpp)
foreach(f ${ADDON_FILES})
  get_filename_component(name ${f} NAME)
  configure_file(${f} ${WORK_SRC}/${name} COPYONLY)
endforeach()
# The compiled contact-model combinations: our documented list replaces upstream's.
if(SLAKING_MODEL_WHITELIST STREQUAL "upstream")
  file(REMOVE ${WORK_SRC}/style_contact_model.whitelist)
else()
  configure_file(${SLAKING_MODEL_WHITELIST} ${WORK_SRC}/style_contact_model.whitelist COPYONLY)
endif()

foreach(what style models)
  execute_process(COMMAND sh Make.sh ${what} WORKING_DIRECTORY ${WORK_SRC}
                  RESULT_VARIABLE make_sh_result OUTPUT_QUIET)
  if(NOT make_sh_result EQUAL 0)
    message(FATAL_ERROR "LIGGGHTS' 'Make.sh ${what}' failed in ${WORK_SRC}.")
  endif()
endforeach()

# ---------------------------------------------------------------------- compiling
set(CMAKE_CXX_STANDARD 11)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

find_package(MPI REQUIRED COMPONENTS CXX)
# Name the components: a bare find_package(VTK) drags Qt5 targets onto the link line.
find_package(VTK 9 REQUIRED COMPONENTS CommonCore CommonDataModel CommonExecutionModel
             FiltersCore IOLegacy IOXML IOParallelXML ParallelCore ParallelMPI)
find_package(JPEG)

file(GLOB LIGGGHTS_SOURCES CONFIGURE_DEPENDS ${WORK_SRC}/*.cpp)
add_executable(liggghts ${LIGGGHTS_SOURCES})
target_include_directories(liggghts PRIVATE ${WORK_SRC})
target_compile_definitions(liggghts PRIVATE LAMMPS_VTK)
target_compile_options(liggghts PRIVATE -funroll-loops -fstrict-aliasing
                       -Wno-uninitialized -Wno-literal-suffix -Wno-deprecated-declarations)
# -march=native with fused multiply-adds kept apart (-ffp-contract=off): the same results bit
# for bit as the portable build. GCC's default contraction would run the 3D block's bonds
# faster still (0.56 / 0.72 of stock plain, against 0.66 / 0.87), but it rounds otherwise:
# the bit-for-bit and resume tests then fail (bench/README.md, session 15).
set(SLAKING_NATIVE_FLAGS -march=native -ffp-contract=off)
if(SLAKING_NATIVE)
  target_compile_options(liggghts PRIVATE ${SLAKING_NATIVE_FLAGS})
endif()
# GCC caps the growth that inlining may add to a unit (inline-unit-growth, 40 %). The
# unit that instantiates every contact law (lammps.cpp) reaches the cap, and then stock's
# NormalModel<1>::surfacesIntersect, shared by all laws, loses an inlined call and gains a
# stack frame: 4 instructions more per contact, depending on how much of our code is in
# the unit (bench/HISTORY.md, issue 11). A wider cap makes it independent of that.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(${WORK_SRC}/lammps.cpp PROPERTIES
                              COMPILE_OPTIONS "--param=inline-unit-growth=80")
  # pair_gran_bonded.cpp instantiates the bonded laws' pair loop (and walls): the models'
  # surfacesIntersect are inlined into it (the bond's own step stays a call, noinline).
  # No errno for sqrt (its argument, a sum of squares, is never negative: no test and
  # call after each sqrtsd) and no SLP vectorisation (in this loop it pairs scalars with
  # shuffles that cost more than they save): together 45 (bond), 28 (paper's law, 3D) and
  # 64 (2D) instructions fewer per contact-step (bench/HISTORY.md, issue 25, session 12).
  # Neither changes a result. No fused multiply-adds (-ffp-contract=off): the bond index's
  # AVX-512 lanes (step_block_in_lanes) must round as the scalar kernels do; the portable
  # build has no FMA, so its code is the same either way.
  set_source_files_properties(${WORK_SRC}/pair_gran_bonded.cpp PROPERTIES
                              COMPILE_OPTIONS "--param=inline-unit-growth=80;--param=max-inline-insns-single=2000;--param=large-function-growth=400;-fno-math-errno;-fno-tree-slp-vectorize;-ffp-contract=off")
endif()
target_link_libraries(liggghts PRIVATE MPI::MPI_CXX ${VTK_LIBRARIES})
if(JPEG_FOUND)
  target_compile_definitions(liggghts PRIVATE LAMMPS_JPEG)
  target_link_libraries(liggghts PRIVATE JPEG::JPEG)
endif()

# ------------------------------------------------------------------- unit tests
if(SLAKING_UNIT_TESTS)
  find_package(GTest REQUIRED)
  file(GLOB UNIT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/unit/*.cpp)
  if(UNIT_TEST_SOURCES)
    add_executable(unit_tests ${UNIT_TEST_SOURCES})
    target_include_directories(unit_tests PRIVATE ${ADDONS_DIR})
    target_link_libraries(unit_tests PRIVATE GTest::gtest_main)
    # the lanes' test compiles them as pair_gran_bonded.cpp does: no fused multiply-adds
    target_compile_options(unit_tests PRIVATE -ffp-contract=off -fno-math-errno)
  endif()
endif()

# ------------------------------------------------------- bond-list floor (issue 25)
# Our pure kernels on a bond list, no LIGGGHTS (bench/bench_bond_list_floor.py runs it):
# compiled as the liggghts target is (Release -O3, its options, -march only with SLAKING_NATIVE)
if(SLAKING_BENCH_BOND_LIST)
  add_executable(bond_list_floor ${CMAKE_CURRENT_SOURCE_DIR}/bench/bond_list_floor.cpp)
  target_include_directories(bond_list_floor PRIVATE ${ADDONS_DIR})
  # -g: source lines for the driver's counts by part (GCC's code is the same without it)
  target_compile_options(bond_list_floor PRIVATE -funroll-loops -fstrict-aliasing -g)
  if(SLAKING_NATIVE)
    target_compile_options(bond_list_floor PRIVATE ${SLAKING_NATIVE_FLAGS})
  endif()
endif()
