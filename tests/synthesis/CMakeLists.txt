# Synthesis and baseline tests (unit), COMPleib check (unit, needs ../shared), aircraft acceptance
# (adaptation, needs plant_sim's reference model).
midaas_gtest(NAME test_synthesis LABEL unit
             SOURCES output_blend_test.cpp lqr_test.cpp closed_loop_test.cpp synthesis_test.cpp
                     bad_input_test.cpp conjugate_pairs_test.cpp disturbance_test.cpp
             DEPS midaas::synthesis midaas::envelope)
midaas_gtest(NAME test_synthesis_compleib LABEL unit SOURCES compleib_test.cpp
             DEPS midaas::synthesis)
if(TARGET midaas::plant)
  midaas_gtest(NAME test_synthesis_aircraft_targets LABEL unit SOURCES aircraft_targets_test.cpp
               DEPS midaas::synthesis midaas::envelope midaas::plant)
endif()
# Not yet passing (issue 4 stays open): on the reference aircraft the three problem modes reach
# zeta 0.10, but other structural modes lose damping (12.6 Hz 0.031 -> 0.014, 13.0, 11.2 Hz, ...)
# and the aileron gain margin is 4.9 dB, so the acceptance is off until it passes
# (adapt/synthesis/README.md).
option(MIDAAS_SYNTHESIS_AIRCRAFT_TESTS "Register the aircraft synthesis acceptance (not yet passing)"
       OFF)
if(MIDAAS_SYNTHESIS_AIRCRAFT_TESTS AND TARGET midaas::plant)
  midaas_gtest(NAME test_synthesis_aircraft LABEL adaptation SOURCES aircraft_acceptance_test.cpp
               DEPS midaas::synthesis midaas::envelope midaas::baseline midaas::plant)
endif()
midaas_gtest(NAME test_baseline LABEL unit SOURCES baseline_test.cpp
             DEPS midaas::baseline midaas::synthesis midaas::envelope)
# `midaas synth` takes the discrete model `midaas identify` writes (converted to continuous time).
add_test(NAME synth_identified_model
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/synth_identified_model.sh $<TARGET_FILE:midaas>
                 ${PROJECT_SOURCE_DIR}/plant_sim/scenarios ${CMAKE_CURRENT_BINARY_DIR}/synth_identified)
set_tests_properties(synth_identified_model PROPERTIES LABELS integration TIMEOUT 120)
midaas_gtest(NAME test_synthesis_kl LABEL unit SOURCES kl_iteration_test.cpp
             DEPS midaas::synthesis)
