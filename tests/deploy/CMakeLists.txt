# Deployment: the flight computer's refusal to fly without its real-time settings, and its
# override (fcs/app/README.md).
# The scripts that run a program of this build prefix it with $MIDAAS_EMULATOR (qemu-aarch64 in the
# cross build), which also tells tools/test --target aarch64 that they can run there.
list(JOIN CMAKE_CROSSCOMPILING_EMULATOR " " emulator)
if(TARGET midaas-fcs)
  add_test(NAME fcs_refuses_without_rt
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fcs_rt_refusal.sh $<TARGET_FILE:midaas-fcs>
                   ${CMAKE_CURRENT_BINARY_DIR}/rt_refusal)
  set_tests_properties(fcs_refuses_without_rt PROPERTIES LABELS integration TIMEOUT 60
                       ENVIRONMENT "MIDAAS_EMULATOR=${emulator}")
  # The override's flight needs a CAN interface: the User Mode Linux guest's vcan0.
  add_test(NAME fcs_flies_with_allow_non_rt_uml
           COMMAND ${PROJECT_SOURCE_DIR}/tools/uml-run --timeout 120 --
                   ${CMAKE_CURRENT_SOURCE_DIR}/fcs_rt_override_flight.sh
                   $<TARGET_FILE:midaas-fcs> ${CMAKE_CURRENT_BINARY_DIR}/rt_override_flight)
  set_tests_properties(fcs_flies_with_allow_non_rt_uml PROPERTIES LABELS hil TIMEOUT 180
                       RUN_SERIAL TRUE)
endif()
if(TARGET midaas::fcs_app)
  midaas_gtest(NAME test_service_notifier LABEL unit SOURCES service_notifier_test.cpp
               DEPS midaas::fcs_app midaas::platform GTest::gmock)
endif()
# The Debian package of this build and what it holds (platform/deploy/README.md).
if(TARGET midaas-fcs AND TARGET midaas-plant AND TARGET midaas)
  add_test(NAME deploy_deb_package
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/deb_package.sh ${CMAKE_BINARY_DIR}
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/deb_package)
  set_tests_properties(deploy_deb_package PROPERTIES LABELS integration TIMEOUT 300
                       ENVIRONMENT "MIDAAS_EMULATOR=${emulator}")
endif()
if(TARGET midaas::hal_dds)
  midaas_gtest(NAME test_deploy_dds_config LABEL unit SOURCES dds_config_test.cpp
               DEPS midaas::hal_dds)
endif()
