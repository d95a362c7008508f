# hal unit tests (label unit): codec, CRC, counters, actuator buses on the in-process bus.
midaas_gtest(NAME test_hal_codec LABEL unit
  SOURCES crc8_test.cpp codec_test.cpp alive_counter_test.cpp DEPS midaas::hal_can)
midaas_gtest(NAME test_hal_can_bus LABEL unit ALLOC_GUARD
  SOURCES can_bus_test.cpp faulty_frame_transport_test.cpp loopback_links_test.cpp
  DEPS midaas::hal_loopback)

# Test-only DBC reader (independent of the codec) and the .dbc check.
add_library(midaas_test_dbc STATIC support/dbc_reader.cpp)
target_include_directories(midaas_test_dbc PUBLIC ${PROJECT_SOURCE_DIR})
midaas_warnings(midaas_test_dbc)
# GCC 12 with -fsanitize at -O1 (the asan preset) warns that std::regex's own std::function
# members may be used uninitialized: a false positive inside libstdc++ that -Werror would make a
# build failure.
target_compile_options(midaas_test_dbc PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
midaas_gtest(NAME test_hal_dbc LABEL unit SOURCES dbc_test.cpp
  DEPS midaas::hal_can midaas_test_dbc)

# SocketCAN on vcan0 (label integration). Natively each case skips without AF_CAN; the
# hal_vcan_uml entry runs the whole binary inside the User Mode Linux guest (tools/uml-run).
midaas_gtest(NAME test_hal_vcan LABEL integration TIMEOUT 60 ALLOC_GUARD SOURCES vcan_test.cpp
  DEPS midaas::hal_can midaas_test_dbc)
add_test(NAME hal_vcan_uml
  COMMAND ${PROJECT_SOURCE_DIR}/tools/uml-run --timeout 100 $<TARGET_FILE:test_hal_vcan>)
set_tests_properties(hal_vcan_uml PROPERTIES LABELS integration TIMEOUT 110)

# Cyclone DDS on the loopback-only configuration (label integration: it uses lo on the host).
add_executable(midaas_dds_echo dds_echo_main.cpp)
target_link_libraries(midaas_dds_echo PRIVATE midaas::hal_dds)
midaas_warnings(midaas_dds_echo)
set_target_properties(midaas_dds_echo PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
midaas_gtest(NAME test_hal_dds LABEL integration TIMEOUT 60 ALLOC_GUARD SOURCES dds_test.cpp
  DEPS midaas::hal_dds)
add_dependencies(test_hal_dds midaas_dds_echo)

midaas_gtest(NAME test_hal_config LABEL unit SOURCES config_test.cpp
  DEPS midaas::hal_can midaas::hal_dds)
