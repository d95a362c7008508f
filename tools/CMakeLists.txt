# The `midaas` command line. Each subcommand is a tools/midaas/cmd_*.cpp that registers itself.
file(GLOB midaas_cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/midaas/*.cpp)
add_executable(midaas ${midaas_cli_sources})
target_include_directories(midaas PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(midaas PRIVATE CLI11::CLI11 spdlog::spdlog nlohmann_json::nlohmann_json
                                     Eigen3::Eigen)
# Link every project library that exists; components appear as their folders fill in.
foreach(lib midaas::platform midaas::lti midaas::ssid midaas::synthesis midaas::envelope midaas::baseline
            midaas::plant midaas::fcs midaas::hal midaas::hal_can midaas::hal_dds
            midaas::hal_loopback midaas::plant_node midaas::fcs_app)
  if(TARGET ${lib})
    target_link_libraries(midaas PRIVATE ${lib})
  endif()
endforeach()
midaas_warnings(midaas)
