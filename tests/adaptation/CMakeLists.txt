# The adaptation thread's window, monitor, guard, schedule and config (unit); the flight
# computer's own adaptation in lockstep flights of the reference aircraft (label adaptation).
midaas_gtest(NAME test_adaptation LABEL unit
             SOURCES loop_data_window_test.cpp adaptation_config_test.cpp swap_guard_test.cpp
                     excitation_schedule_test.cpp
             DEPS midaas::adaptation)
# The thread alone, on a scripted cycle runner (no numerics: the tsan preset builds it cheaply).
midaas_gtest(NAME test_adaptation_thread LABEL unit SOURCES adaptation_thread_test.cpp
             DEPS midaas::adaptation_thread)
# Issue 12's scenarios, each a lockstep flight of the flight computer with its adaptation thread
# on a truth its nominal library does not hold (tools/adaptation_scenario.py prints the table and
# checks).
foreach(scenario cold_start stores_release frozen_aileron frozen_aileron_cold bad_sensor
                 towards_flutter guard_rollback)
  add_test(NAME adaptation_${scenario}
           COMMAND ${PROJECT_SOURCE_DIR}/tools/adaptation_scenario.py $<TARGET_FILE:midaas>
                   ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/${scenario}.json
                   ${CMAKE_CURRENT_BINARY_DIR}/${scenario})
  set_tests_properties(adaptation_${scenario} PROPERTIES LABELS adaptation TIMEOUT 300
                       ENVIRONMENT OPENBLAS_NUM_THREADS=1)
endforeach()
set_tests_properties(adaptation_cold_start PROPERTIES FIXTURES_SETUP adaptation_run_log)
# `midaas report` turns that flight's run log into the cycle and stage tables.
add_test(NAME adaptation_report
         COMMAND sh -c "\"$0\" report \"$1\" > \"$2\" && grep -q 'new window' \"$2\" && grep -q 'synthesis ms' \"$2\" && ! \"$0\" report \"$1.missing\" 2>/dev/null"
                 $<TARGET_FILE:midaas> ${CMAKE_CURRENT_BINARY_DIR}/cold_start/run.jsonl
                 ${CMAKE_CURRENT_BINARY_DIR}/report.txt)
set_tests_properties(adaptation_report PROPERTIES LABELS adaptation FIXTURES_REQUIRED adaptation_run_log)
