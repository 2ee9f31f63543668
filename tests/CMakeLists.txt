add_subdirectory(core)
if(INK_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
