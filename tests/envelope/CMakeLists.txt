# The safety envelope (unit): each check can fail, the nominal-model judgement, the search's
# partial sets; `midaas synth`'s exit statuses on the exported aircraft (integration).
midaas_gtest(NAME test_envelope LABEL unit
             SOURCES envelope_on_test.cpp spill_over_test.cpp surface_activity_test.cpp
                     partial_set_test.cpp activity_model_file_test.cpp
             DEPS midaas::envelope midaas::synthesis)
if(TARGET midaas::plant)
  midaas_gtest(NAME test_envelope_aircraft LABEL unit SOURCES aircraft_envelope_test.cpp
               DEPS midaas::envelope midaas::synthesis midaas::plant)
endif()
add_test(NAME synth_exit_status
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/synth_exit_status.sh $<TARGET_FILE:midaas>
                 ${CMAKE_CURRENT_BINARY_DIR}/synth_exit_status)
set_tests_properties(synth_exit_status PROPERTIES LABELS integration TIMEOUT 300
                     ENVIRONMENT OPENBLAS_NUM_THREADS=1)
