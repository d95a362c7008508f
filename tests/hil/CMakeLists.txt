# Hardware-in-the-loop: midaas-plant and midaas-fcs as two processes over vcan0 + DDS on lo.
# fcs_hil_uml runs the flights in the User Mode Linux guest (tools/uml-run); fcs_hil_native runs
# them on the host where `ip link add type vcan` works and is skipped (77) elsewhere. Both use
# the lockstep clock (250 Hz of simulated time: the plant steps when the command for its frame is
# on the bus), which the guest sustains whatever the host load. The MIDAAS flight flies the
# default set `midaas synth` writes for the export (its >= 40 % resonant response / <= 5 %
# tracking checks); without a valid gain file the test fails.
# The same flights on the real-time clock (250 Hz CLOCK_MONOTONIC in the guest) do not pass on a
# loaded 2-core host (guest syscalls ~0.2 ms, ~20 per frame): off by default.
if(TARGET midaas-fcs AND TARGET midaas-plant)
  foreach(mode uml native)
    add_test(NAME fcs_hil_${mode}
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_hil.sh ${mode} ${CMAKE_BINARY_DIR}/bin
                     ${CMAKE_BINARY_DIR}/hil_${mode})
    set_tests_properties(fcs_hil_${mode} PROPERTIES LABELS hil TIMEOUT 960 RUN_SERIAL TRUE
                         SKIP_RETURN_CODE 77)
  endforeach()
  option(MIDAAS_HIL_REALTIME "Register the HIL flights on the real-time clock (not passing)" OFF)
  if(MIDAAS_HIL_REALTIME)
    add_test(NAME fcs_hil_uml_realtime
             COMMAND ${CMAKE_COMMAND} -E env MIDAAS_HIL_CLOCK=realtime
                     ${CMAKE_CURRENT_SOURCE_DIR}/run_hil.sh uml ${CMAKE_BINARY_DIR}/bin
                     ${CMAKE_BINARY_DIR}/hil_uml_realtime)
    set_tests_properties(fcs_hil_uml_realtime PROPERTIES LABELS hil TIMEOUT 320 RUN_SERIAL TRUE)
  endif()
endif()
