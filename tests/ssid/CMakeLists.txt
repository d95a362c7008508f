midaas_gtest(NAME test_ssid LABEL unit
             SOURCES slicot_example_test.cpp daisy_test.cpp hankel_correlation_test.cpp
                     synthetic_test.cpp bad_input_test.cpp excitation_test.cpp
                     foreign_model_test.cpp band_limited_test.cpp
             DEPS midaas::ssid midaas::lti TIMEOUT 120)
# Aircraft acceptance (plant_sim flights, fcs SAS in lockstep; seeds 1-3 each; 19 ctest cases,
# 12-20 s): the problem modes within 1 % / 0.01 and the rigid-body poles within 10 %, open and
# closed loop. Seeds 1-14 pass both; on seeds 15-42 the roll subsidence misses 10 % on 7 of 56
# flights (adapt/ssid/README.md, Aircraft acceptance).
if(TARGET midaas::plant AND TARGET midaas::fcs)
  midaas_gtest(NAME test_ssid_aircraft LABEL adaptation SOURCES aircraft_test.cpp
               DEPS midaas::ssid midaas::lti midaas::plant midaas::fcs
                    nlohmann_json::nlohmann_json TIMEOUT 120)
  # Paper Figure 10 (gains synthesised on the identified model damp the truth), for the 5.58 and
  # 8.01 Hz modes, and the nominal-model stability check on a design that fails it: 7 more cases,
  # ~0.7 s each.
  if(TARGET midaas::envelope)
    target_link_libraries(test_ssid_aircraft PRIVATE midaas::synthesis midaas::envelope)
    target_compile_definitions(test_ssid_aircraft PRIVATE MIDAAS_SSID_HAVE_SYNTHESIS)
  endif()
endif()
