# The composition root: gain-file reading, the telemetry writer, the loop's RT thread and the
# systemd heartbeat (midaas::fcs_app, shared with `midaas fly`), and the midaas-fcs executable
# that wires the loop to SocketCAN and Cyclone DDS.
midaas_library(NAME midaas_fcs_app ALIAS midaas::fcs_app
               SOURCES gain_file.cpp telemetry_writer.cpp closed_loop.cpp loop_thread.cpp adaptation_link.cpp
                       adaptation_status_sample.cpp sensor_consistency_setup.cpp
                       service_heartbeat.cpp
               DEPS midaas::fcs midaas::adaptation midaas::envelope midaas::lti midaas::platform
                    nlohmann_json::nlohmann_json
                    Threads::Threads)

if(TARGET midaas::hal_dds)
  add_executable(midaas-fcs main.cpp)
  target_link_libraries(midaas-fcs PRIVATE midaas::fcs_app midaas::fcs midaas::hal_can
                                           midaas::hal_dds midaas::platform CLI11::CLI11)
  midaas_warnings(midaas-fcs)
endif()
