# midaas::lti — state-space type, c2d/d2c, modal decomposition, Lyapunov, model file I/O.
find_package(ZLIB REQUIRED)  # mat_element_check inflates compressed .mat variables
file(GLOB lti_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
midaas_library(NAME midaas_lti ALIAS midaas::lti SOURCES ${lti_sources}
               DEPS midaas::platform Eigen3::Eigen midaas::lapacke PkgConfig::MATIO ZLIB::ZLIB
                    nlohmann_json::nlohmann_json)
