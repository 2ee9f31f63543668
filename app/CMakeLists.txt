add_subdirectory(inkctl)
add_subdirectory(inkstudio)
