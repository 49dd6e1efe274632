find_package(CLI11 REQUIRED)
add_executable(fitconnect_cli
  main.cpp
  cmd_reconstruct.cpp
  cmd_sample.cpp
  cmd_eval.cpp
)
set_target_properties(fitconnect_cli PROPERTIES OUTPUT_NAME fitconnect
                      RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(fitconnect_cli PRIVATE fitconnect CLI11::CLI11 fitconnect_warnings)
install(TARGETS fitconnect_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
