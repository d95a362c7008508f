midaas_gtest(NAME test_fcs_units LABEL unit
             SOURCES sas_test.cpp gain_blender_test.cpp limits_health_test.cpp config_test.cpp
                     excitation_source_test.cpp
             DEPS midaas::fcs)
if(TARGET midaas::hal_loopback)
  midaas_gtest(NAME test_fcs_loop LABEL unit ALLOC_GUARD SOURCES flight_loop_test.cpp
               DEPS midaas::fcs midaas::hal_loopback midaas::eigen_no_malloc)
endif()
if(TARGET midaas::plant)
  midaas_gtest(NAME test_fcs_sas_design LABEL unit SOURCES sas_design_test.cpp
               DEPS midaas::fcs midaas::plant)
endif()
if(TARGET midaas::fcs_app)
  midaas_gtest(NAME test_fcs_app LABEL unit
               SOURCES adaptation_status_sample_test.cpp lockstep_pilot_wait_test.cpp
               DEPS midaas::fcs_app)
endif()
if(TARGET midaas::fcs_app)
  midaas_gtest(NAME test_fcs_sensor_consistency LABEL unit SOURCES sensor_consistency_test.cpp
               DEPS midaas::fcs_app midaas::fcs)
endif()
if(TARGET midaas::plant AND TARGET midaas::fcs_app)
  midaas_gtest(NAME test_fcs_closed_loop LABEL unit SOURCES closed_loop_test.cpp
               DEPS midaas::fcs_app midaas::fcs midaas::plant)
endif()
# Lockstep flights through `midaas fly` (target of tools/): the SAS-only tracking flight is stable
# and repeatable; the open-loop scripted pilot's attitude random walk is judged out of bounds.
add_test(NAME fcs_fly_sas_only
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fly_repeatable.sh $<TARGET_FILE:midaas>
                 ${CMAKE_CURRENT_BINARY_DIR}/fly_sas_only)
add_test(NAME fcs_fly_open_loop_pilot_judged_unstable
         COMMAND $<TARGET_FILE:midaas> fly --seconds 20 --pilot open-loop)
# The default gain set (best damping inside the safety envelope) flown in light turbulence against
# SAS only: the resonant response of each mode it takes to zeta 0.10.
add_test(NAME fcs_fly_midaas_turbulence
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fly_default_set.sh $<TARGET_FILE:midaas>
                 ${CMAKE_CURRENT_BINARY_DIR}/fly_midaas_turbulence)
# The adaptive path through the command line: identified model -> MIDAAS gains -> flown.
add_test(NAME fcs_fly_identified_midaas
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fly_identified_midaas.sh $<TARGET_FILE:midaas>
                 ${PROJECT_SOURCE_DIR}/plant_sim/scenarios
                 ${CMAKE_CURRENT_BINARY_DIR}/fly_identified_midaas)
# The sensor consistency check switched on in the config: a bias flagged, nothing else.
add_test(NAME fcs_fly_sensor_bias
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fly_sensor_bias.sh $<TARGET_FILE:midaas>
                 ${PROJECT_SOURCE_DIR}/fcs/config/fcs.json
                 ${PROJECT_SOURCE_DIR}/plant_sim/node/scenarios/tracking_task.json
                 ${CMAKE_CURRENT_BINARY_DIR}/fly_sensor_bias)
set_tests_properties(fcs_fly_sensor_bias PROPERTIES LABELS integration TIMEOUT 60)
set_tests_properties(fcs_fly_sas_only PROPERTIES LABELS integration TIMEOUT 60)
set_tests_properties(fcs_fly_identified_midaas PROPERTIES LABELS integration TIMEOUT 120)
set_tests_properties(fcs_fly_midaas_turbulence PROPERTIES LABELS integration TIMEOUT 120)
set_tests_properties(fcs_fly_open_loop_pilot_judged_unstable PROPERTIES LABELS integration
                     TIMEOUT 60 PASS_REGULAR_EXPRESSION "closed loop stable +NO -- attitude")
