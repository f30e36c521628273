find_package(CLI11 2.1 REQUIRED)

# Every examples/<name>.cpp becomes the program liex-<name>; examples/common/ holds their shared helpers.
file(GLOB example_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(source IN LISTS example_sources)
  get_filename_component(name ${source} NAME_WE)
  set(target liex-${name})
  add_executable(${target} ${source})
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${target} PRIVATE liex::liex liex_dev_flags CLI11::CLI11)
  # With LIEX_WITH_CNN the species programs also run the CNN baseline (examples/baselines).
  if(LIEX_WITH_CNN AND name MATCHES "^(fish|mouse|hand)$")
    target_compile_definitions(${target} PRIVATE LIEX_WITH_CNN=1)
    target_link_libraries(${target} PRIVATE liex_cnn_baseline)
  endif()
  if(LIEX_INSTALL)
    install(TARGETS ${target} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endforeach()
