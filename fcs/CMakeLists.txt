# midaas::fcs — the inner loop (sas, gains, limits, health, telemetry, loop) and its config.
# Depends on platform and the hal interfaces only; app/ is the composition root (midaas-fcs).
set(fcs_sources
    ${CMAKE_CURRENT_SOURCE_DIR}/config/fcs_config.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/sas/stability_augmentation.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/excitation/excitation_source.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/gains/gain_blender.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/health/frozen_surface_monitor.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/loop/flight_loop.cpp)
midaas_library(NAME midaas_fcs ALIAS midaas::fcs SOURCES ${fcs_sources}
               DEPS midaas::platform midaas::hal midaas::eigen_no_malloc
                    nlohmann_json::nlohmann_json)
target_compile_definitions(midaas_fcs PUBLIC
  MIDAAS_FCS_DEFAULT_CONFIG="${CMAKE_CURRENT_SOURCE_DIR}/config/fcs.json")

midaas_add_components()
