# midaas::platform — OS and target support; depends on nothing of the project.
file(GLOB_RECURSE platform_sources CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/rt/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/timing/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/sync/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/service/*.cpp)
midaas_library(NAME midaas_platform ALIAS midaas::platform
               SOURCES ${platform_sources} DEPS Threads::Threads)

# midaas::alloc_guard — per-thread heap-allocation counting for tests (platform/testing/).
# An OBJECT library so the replacement operator new/delete and malloc family are linked into
# every test binary that names it, even when the test never calls the counter API (a static
# archive member that nothing references would be dropped by the linker).
add_library(midaas_alloc_guard OBJECT ${CMAKE_CURRENT_SOURCE_DIR}/testing/allocation_counter.cpp)
target_include_directories(midaas_alloc_guard PUBLIC ${PROJECT_SOURCE_DIR})
midaas_warnings(midaas_alloc_guard)
add_library(midaas::alloc_guard ALIAS midaas_alloc_guard)

# midaas::eigen_no_malloc — Eigen with EIGEN_RUNTIME_NO_MALLOC when MIDAAS_EIGEN_NO_MALLOC is ON,
# for the loop and its tests. Eigen checks it with eigen_assert, i.e. only where NDEBUG is not
# defined (Debug / asan preset); see platform/testing/README.md.
add_library(midaas_eigen_no_malloc INTERFACE)
target_link_libraries(midaas_eigen_no_malloc INTERFACE Eigen3::Eigen)
if(MIDAAS_EIGEN_NO_MALLOC)
  target_compile_definitions(midaas_eigen_no_malloc INTERFACE EIGEN_RUNTIME_NO_MALLOC)
endif()
add_library(midaas::eigen_no_malloc ALIAS midaas_eigen_no_malloc)
