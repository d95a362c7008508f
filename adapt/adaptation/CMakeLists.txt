# midaas::adaptation — the adaptation thread of the flight computer: the window of the loop's
# own data, the cycle (SSID -> synthesis inside the envelope -> agreement), the guard, and the
# small interfaces the composition root (fcs/app) connects to the loop.
file(GLOB adaptation_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
midaas_library(NAME midaas_adaptation ALIAS midaas::adaptation SOURCES ${adaptation_sources}
               DEPS midaas::envelope midaas::ssid midaas::synthesis midaas::lti midaas::platform
                    Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads)
