# midaas::hal_dds — sensor and pilot samples over Cyclone DDS (types generated from the .idl).
idlc_generate(TARGET midaas_dds_types FILES ${CMAKE_CURRENT_SOURCE_DIR}/midaas_sensors.idl)
midaas_library(NAME midaas_hal_dds ALIAS midaas::hal_dds
  SOURCES dds_link.cpp dds_config.cpp sample_wire.cpp
  DEPS midaas::hal midaas::platform midaas_dds_types CycloneDDS::ddsc nlohmann_json::nlohmann_json
       Threads::Threads)
