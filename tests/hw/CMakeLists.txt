ink_add_test(test_hw_engine SOURCES test_grbl_reply.cpp test_grbl_engine.cpp test_session_log.cpp
  LIBS ink_hw)
ink_add_test(test_hw_streaming SOURCES test_streaming.cpp qt_environment.cpp LIBS ink_hw)
ink_add_test(test_hw_faults SOURCES test_faults.cpp qt_environment.cpp LIBS ink_hw)
ink_add_test(test_hw_device_session SOURCES test_device_session.cpp qt_environment.cpp LIBS ink_hw)
ink_add_test(test_hw_export SOURCES test_export.cpp LIBS ink_hw ink_program)

# Pump firmware: the parser on the host, and the whole sketch with avr-g++ when it is installed.
ink_add_test(test_pump_firmware SOURCES test_pump_firmware.cpp
  ${PROJECT_SOURCE_DIR}/hw/firmware/pump/pump_parser.cpp LIBS ink_hw)
target_include_directories(test_pump_firmware PRIVATE ${PROJECT_SOURCE_DIR})
find_program(INK_AVR_GXX avr-g++)
if(INK_AVR_GXX)
  set(fw ${PROJECT_SOURCE_DIR}/hw/firmware/pump)
  add_test(NAME firmware_pump_avr_build
    COMMAND ${INK_AVR_GXX} -mmcu=atmega328p -DF_CPU=16000000UL -Os -std=gnu++11 -Wall -Wextra
            -Werror -fno-exceptions -fno-rtti -x c++ ${fw}/pump.ino -x none ${fw}/pump_parser.cpp
            -o ${CMAKE_CURRENT_BINARY_DIR}/pump.elf)
  message(STATUS "InkStudio: pump firmware is built by ctest with ${INK_AVR_GXX}")
else()
  message(STATUS "InkStudio: avr-g++ not found, the pump firmware build test is skipped")
endif()

# inkctl emulate + send end to end (the CLI itself lives in app/, built when not core-only).
add_test(NAME inkctl_send_end_to_end
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/inkctl_send_test.sh $<TARGET_FILE:inkctl>
          ${CMAKE_CURRENT_SOURCE_DIR}/data/remove-obstacle.plan.json
          ${CMAKE_CURRENT_BINARY_DIR}/inkctl_send)
set_tests_properties(inkctl_send_end_to_end PROPERTIES TIMEOUT 120)
