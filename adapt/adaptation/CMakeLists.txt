# midaas::adaptation — the adaptation thread of the flight computer: the window of the loop's
# own data, the cycle (SSID -> synthesis inside the envelope -> agreement), the guard, and the
# small interfaces the composition root (fcs/app) connects to the loop.
# midaas::adaptation_thread is the thread without the cycle's numerics (it runs a CycleRunner):
# its scheduling, hand-over and guard build and test alone, under ThreadSanitizer too.
midaas_library(NAME midaas_adaptation_thread ALIAS midaas::adaptation_thread
               SOURCES adaptation_thread.cpp cycle_report.cpp excitation_schedule.cpp
                       flexible_response_monitor.cpp loop_data_window.cpp swap_guard.cpp
               DEPS midaas::platform Eigen3::Eigen Threads::Threads)
midaas_library(NAME midaas_adaptation ALIAS midaas::adaptation
               SOURCES adaptation_config.cpp adaptation_cycle.cpp design_library.cpp
                       report_json.cpp
               DEPS midaas::adaptation_thread midaas::envelope midaas::ssid midaas::synthesis
                    midaas::lti midaas::platform Eigen3::Eigen nlohmann_json::nlohmann_json)
