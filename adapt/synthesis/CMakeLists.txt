# midaas::synthesis — the design pipeline by stage (ALGORITHM.md sections 1-6): model/ (canonical
# coordinates, rigid-body split, eigenbasis, closure, pole tracking, responses), blend/ (output
# blend), lqr/ (output-feedback LQR and its descent), design/ (K/L iteration per mode, rho search,
# nesting, the best damping a judge calls safe), verdict/ (the verdict type, gain-set files). The
# judge, the safety envelope, is adapt/envelope.
file(GLOB_RECURSE synthesis_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
midaas_library(NAME midaas_synthesis ALIAS midaas::synthesis SOURCES ${synthesis_sources}
               DEPS midaas::lti midaas::platform Eigen3::Eigen midaas::lapacke
                    nlohmann_json::nlohmann_json)
