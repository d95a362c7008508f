# adapt/lti acceptance tests (label unit): discretisation, modal table, Lyapunov (SLICOT
# examples + random 106-state problems), model file I/O and its error paths, disturbance inputs,
# rigid-body output directions.
set(lti_test_sources discretize_test.cpp modal_test.cpp lyapunov_test.cpp model_file_test.cpp
                     mat_file_test.cpp disturbances_test.cpp)
set(lti_test_deps midaas::lti PkgConfig::MATIO)
# The crafted MATLAB-object files need zlib (a libmatio dependency, so normally present).
find_package(ZLIB)
if(ZLIB_FOUND)
  list(APPEND lti_test_sources mat_object_test.cpp)
  list(APPEND lti_test_deps ZLIB::ZLIB)
endif()
midaas_gtest(NAME test_lti LABEL unit SOURCES ${lti_test_sources} DEPS ${lti_test_deps})
