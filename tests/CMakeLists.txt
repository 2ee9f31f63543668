add_subdirectory(core)
if(NOT INK_CORE_ONLY)
  add_subdirectory(hw)
endif()
