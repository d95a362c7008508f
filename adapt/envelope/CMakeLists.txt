# midaas::envelope — the safety envelope a gain set must lie in before it may fly (ALGORITHM.md
# sections 8 and 10): stability, rigid body, bounded spill-over, surface activity in turbulence
# and sensor noise, loop margins; on the design model and on every nominal model given; and the
# judge the synthesis search asks about each candidate.
file(GLOB envelope_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
midaas_library(NAME midaas_envelope ALIAS midaas::envelope SOURCES ${envelope_sources}
               DEPS midaas::synthesis midaas::lti Eigen3::Eigen)
