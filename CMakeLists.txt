cmake_minimum_required(VERSION 3.13.4)

find_package(deal.II 9.4 REQUIRED HINTS ${DEAL_II_DIR} $ENV{DEAL_II_DIR})
if(NOT DEAL_II_WITH_P4EST OR NOT DEAL_II_WITH_TRILINOS OR NOT DEAL_II_WITH_MPI)
  message(FATAL_ERROR "Gyre needs deal.II configured with MPI, p4est and Trilinos.")
endif()

# Release unless asked otherwise: the solver loops are the product.
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Debug or Release" FORCE)
endif()
deal_ii_initialize_cached_variables()

project(gyre CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

# AddressSanitizer and UBSan over Gyre's own code (scripts/sanitize.sh);
# deal.II and Trilinos stay as installed.
option(GYRE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(GYRE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

# The layers, each a static library of its folder (include/gyre/<layer>,
# source/<layer>), from the bottom up, with the layers each one uses
# directly. This is the one place the graph is written: the libraries are
# linked from it and the test unit.layering checks every #include against
# it (a layer may include itself and what it reaches through these arrows).
# doc/developer/architecture.md draws it.
set(GYRE_LAYERS physics mesh interface fv base solver app)
set(GYRE_USES_physics)
set(GYRE_USES_mesh)
set(GYRE_USES_interface mesh)
set(GYRE_USES_fv interface mesh)
set(GYRE_USES_base fv)
set(GYRE_USES_solver base fv mesh physics)
set(GYRE_USES_app base physics solver)
# The gyre executable (source/main.cc).
set(GYRE_USES_main app)

set(GYRE_LAYER_GRAPH)
foreach(layer ${GYRE_LAYERS})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/source/${layer}/*.cc)
  add_library(gyre_${layer} STATIC ${sources})
  target_include_directories(gyre_${layer} PUBLIC ${CMAKE_SOURCE_DIR}/include)
  set(uses)
  foreach(used ${GYRE_USES_${layer}})
    list(APPEND uses gyre_${used})
  endforeach()
  # The plain signature, as deal_ii_setup_target uses it on the same target
  # (CMake refuses a mix); for a library it is transitive, like PUBLIC.
  target_link_libraries(gyre_${layer} ${uses})
  deal_ii_setup_target(gyre_${layer})
  string(REPLACE ";" "," uses "${GYRE_USES_${layer}}")
  list(APPEND GYRE_LAYER_GRAPH "${layer}:${uses}")
endforeach()
string(REPLACE ";" "," uses "${GYRE_USES_main}")
list(APPEND GYRE_LAYER_GRAPH "main:${uses}")

# All of Gyre, for the tests and benchmarks.
add_library(gyre_lib INTERFACE)
target_link_libraries(gyre_lib INTERFACE gyre_app)

add_executable(gyre source/main.cc)
target_link_libraries(gyre gyre_app)
deal_ii_setup_target(gyre)

enable_testing()
add_subdirectory(tests)

# Benchmarks print figures; they are not tests (scripts/bench-interface.sh).
add_executable(bench_interface benchmarks/interface_rebuild.cc)
target_link_libraries(bench_interface gyre_lib)
deal_ii_setup_target(bench_interface)
