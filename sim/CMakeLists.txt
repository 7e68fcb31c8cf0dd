# gran::sim and gran-sim: the event-driven engine (issue 3).

add_library(gran_sim
  src/parabolic_contact.cpp
)
add_library(gran::sim ALIAS gran_sim)
target_include_directories(gran_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(gran_sim
  PUBLIC gran::formats Eigen3::Eigen
  PRIVATE gran::warnings gran::tuning)
