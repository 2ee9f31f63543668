# Serial devices (Qt6 Core + SerialPort): GRBL reply parsing, streaming, the emulator.
add_library(ink_hw
  grbl_reply.cpp
  grbl_engine.cpp
  pty_emulator.cpp
  session_log.cpp
  grbl_channel.cpp
  program_streamer.cpp
  serial_port.cpp
  device_session.cpp
)
add_library(ink::hw ALIAS ink_hw)
set_target_properties(ink_hw PROPERTIES AUTOMOC ON)
target_include_directories(ink_hw PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ink_hw PUBLIC ink_program ink_util Qt6::Core Qt6::SerialPort Threads::Threads)
