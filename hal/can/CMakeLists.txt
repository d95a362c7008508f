# midaas::hal_can — the CAN frame profile and codec, the actuator buses on a frame transport,
# the SocketCAN and in-process loopback transports.
midaas_library(NAME midaas_hal_can ALIAS midaas::hal_can
  SOURCES alive_counter.cpp bus_state_machine.cpp can_actuator_bus.cpp can_bus_config.cpp
          can_ecu_bus.cpp codec.cpp crc8.cpp faulty_frame_transport.cpp link_accounting.cpp
          loopback_frame_bus.cpp
          socketcan_transport.cpp
  DEPS midaas::hal midaas::platform nlohmann_json::nlohmann_json)
