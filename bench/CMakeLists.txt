if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/benchmarks.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/benchmarks.cmake)
endif()
