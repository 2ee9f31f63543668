add_subdirectory(inkctl)
