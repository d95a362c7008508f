# Step accounting at overrun boundaries on a stepped clock (deterministic, milliseconds).
midaas_gtest(NAME test_tick_audit LABEL unit ALLOC_GUARD
             SOURCES tick_audit_test.cpp
             DEPS midaas::platform)

# The loop's real-time timing beside a bare clock_nanosleep loop, 250 Hz and 1 kHz, with the
# flight computer's adaptation thread cycling on the other core (label timing, ~45 s, serial).
midaas_gtest(NAME test_fcs_timing LABEL timing TIMEOUT 150 ALLOC_GUARD
             SOURCES loop_timing_test.cpp
             DEPS midaas::fcs midaas::hal_loopback midaas::hal_can midaas::eigen_no_malloc
                  midaas::adaptation midaas::plant midaas::lti)
