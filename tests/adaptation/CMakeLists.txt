# The adaptation thread: its window, monitor and config (unit); the flight computer's own
# adaptation in lockstep flights of the reference aircraft (label adaptation).
midaas_gtest(NAME test_adaptation LABEL unit
             SOURCES loop_data_window_test.cpp adaptation_config_test.cpp
             DEPS midaas::adaptation)
