# The fault campaign (issue 13): a long lockstep flight under a seeded random fault schedule.
# ctest runs the fixed default seed; `build/tests/test_fault_campaign --seed N` runs any other.
if(TARGET midaas::plant_node AND TARGET midaas::hal_loopback)
  add_executable(test_fault_campaign fault_campaign_main.cpp campaign_flight.cpp fault_events.cpp
                                     fault_expectations.cpp fault_schedule.cpp)
  target_link_libraries(test_fault_campaign PRIVATE midaas::fcs midaas::fcs_app midaas::hal_loopback midaas::hal_can
                                                    midaas::plant_node midaas::plant)
  target_include_directories(test_fault_campaign PRIVATE ${PROJECT_SOURCE_DIR})
  midaas_warnings(test_fault_campaign)
  set_target_properties(test_fault_campaign PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  add_test(NAME fault_campaign COMMAND test_fault_campaign)
  set_tests_properties(fault_campaign PROPERTIES LABELS integration TIMEOUT 60)
endif()
