# GUI-free core library: one target per submodule, dependencies point downward only.
# Nothing here may link Qt (checked by the core-only CI step).
add_subdirectory(util)
add_subdirectory(scene)
add_subdirectory(terrain)
add_subdirectory(planning)
add_subdirectory(program)
add_subdirectory(perception)
add_subdirectory(sim)
add_subdirectory(learning)
