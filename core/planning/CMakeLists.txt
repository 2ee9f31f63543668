add_library(ink_planning
  blocking_edges.cpp
  cost_map.cpp
  surface_path.cpp
  path_search.cpp
  anyangle_search.cpp
  paper_search.cpp
  reference_search.cpp
  gap_search.cpp
  circuit_planner.cpp
  episode.cpp
  diagnosis.cpp
  plan_image.cpp
  palette.cpp
)
add_library(ink::planning ALIAS ink_planning)
target_include_directories(ink_planning PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ink_planning PUBLIC ink_terrain ink_util)
