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

file(GLOB_RECURSE GYRE_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/source/*/*.cc)
add_library(gyre_lib ${GYRE_SOURCES})
target_include_directories(gyre_lib PUBLIC ${CMAKE_SOURCE_DIR}/include)
deal_ii_setup_target(gyre_lib)

add_executable(gyre source/main.cc)
target_link_libraries(gyre gyre_lib)
deal_ii_setup_target(gyre)

enable_testing()
add_subdirectory(tests)

# Benchmarks print figures; they are not tests (scripts/bench-interface.sh).
add_executable(bench_interface benchmarks/interface_rebuild.cc)
target_link_libraries(bench_interface gyre_lib)
deal_ii_setup_target(bench_interface)
